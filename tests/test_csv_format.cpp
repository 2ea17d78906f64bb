// The CSV number formatters against the C library: format_number7 must give the digits of
// printf("%.7g") laid out in the CSV notation (no exponent in [1e-4, 1e15), trailing zeros dropped),
// allowing one unit in the 7th digit only in the documented case (the value scaled to 7 digits in
// double precision lands exactly halfway between two integers). format_fixed6 likewise against
// std::to_chars(fixed, 6). And the table writer io::OutputCsv on a small model.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "trackdyn/core/error.hpp"
#include "trackdyn/io/csv_format.hpp"

using namespace trackdyn;

namespace {
std::string fmt7(double v) {
  char buf[40];
  return std::string(buf, io::format_number7(v, buf));
}
std::string fixed6(double v) {
  char buf[40];
  return std::string(buf, io::format_fixed6(v, buf));
}
std::string to_chars_str(double v, std::chars_format f, int precision) {
  char b[400];
  const auto r = std::to_chars(b, b + sizeof b, v, f, precision);
  return std::string(b, r.ptr);
}

// printf's 7 correctly rounded digits and decimal exponent of |v|, laid out in the formatter's notation.
std::string reference7(double v) {
  if (std::isnan(v)) return "";
  const double a = std::abs(v);
  if (!(a >= 1e-4 && a < 1e15)) return to_chars_str(v, std::chars_format::general, 7);
  char b[64];
  std::snprintf(b, sizeof b, "%.6e", a);  // d.dddddde+XX
  std::string digits = std::string(1, b[0]) + std::string(b + 2, 6);
  const int x = std::atoi(b + 9);
  std::string s = std::signbit(v) ? "-" : "";
  if (x >= 6) return s + digits + std::string(static_cast<std::size_t>(x - 6), '0');
  std::string int_part, frac;
  if (x >= 0) {
    int_part = digits.substr(0, static_cast<std::size_t>(x + 1));
    frac = digits.substr(static_cast<std::size_t>(x + 1));
  } else {
    int_part = "0";
    frac = std::string(static_cast<std::size_t>(-x - 1), '0') + digits;
  }
  while (!frac.empty() && frac.back() == '0') frac.pop_back();
  return s + int_part + (frac.empty() ? "" : "." + frac);
}

// The documented exception: |v| 10^(6 - e) in double precision (one multiplication or division by an
// exact power of ten) is exactly an integer and a half, for e the decimal exponent of v or one above.
bool scaled_lands_on_half(double v, int x) {
  for (int e : {x - 1, x}) {
    const double a = std::abs(v);
    const double q = e <= 6 ? a * std::pow(10.0, 6 - e) : a / std::pow(10.0, e - 6);
    if (q - std::floor(q) == 0.5) return true;
  }
  return false;
}

int decimal_exponent_of(const std::string& printf_e) { return std::atoi(printf_e.c_str() + printf_e.find('e') + 1); }

// Compares one value; counts the documented one-unit cases.
void check7(double v, long& half_cases) {
  const std::string got = fmt7(v), want = reference7(v);
  if (got == want) return;
  char e[64];
  std::snprintf(e, sizeof e, "%.6e", std::abs(v));
  const int x = decimal_exponent_of(e);
  const double unit = std::pow(10.0, x - 6);
  const double diff = std::abs(std::strtod(got.c_str(), nullptr) - std::strtod(want.c_str(), nullptr));
  const bool one_unit = std::abs(diff - unit) <= 1e-6 * unit;
  EXPECT_TRUE(one_unit && scaled_lands_on_half(v, x))
      << "v = " << to_chars_str(v, std::chars_format::general, 17) << ": got " << got << ", printf gives " << want;
  ++half_cases;
}

// Parsing back: within half a unit in the 7th digit (5e-7 relative), a little more in the one-unit case.
void check_round_trip(double v) {
  if (!std::isfinite(v) || v == 0.0) return;
  const std::string s = fmt7(v);
  const double back = std::strtod(s.c_str(), nullptr);
  EXPECT_LE(std::abs(back - v), 5.000001e-7 * std::abs(v)) << v << " -> " << s;
}
}  // namespace

TEST(CsvFormat, KnownValues) {
  EXPECT_EQ(fmt7(0.0), "0");
  EXPECT_EQ(fmt7(-0.0), "-0");
  EXPECT_EQ(fmt7(4.0), "4");
  EXPECT_EQ(fmt7(-10377.32), "-10377.32");
  EXPECT_EQ(fmt7(4087.5), "4087.5");
  EXPECT_EQ(fmt7(0.007916152), "0.007916152");
  EXPECT_EQ(fmt7(9999999.6), "10000000");        // rounding carries into an 8th digit
  EXPECT_EQ(fmt7(9999999.4), "9999999");
  EXPECT_EQ(fmt7(0.99999996), "1");
  EXPECT_EQ(fmt7(999999.96), "1000000");
  EXPECT_EQ(fmt7(123456789.0), "123456800");    // no exponent below 1e15
  EXPECT_EQ(fmt7(1e-4), "0.0001");
  EXPECT_EQ(fmt7(-0.000123456789), "-0.0001234568");
  EXPECT_EQ(fmt7(1.5e-5), "1.5e-05");           // below 1e-4: to_chars
  EXPECT_EQ(fmt7(2.5e15), "2.5e+15");
  EXPECT_EQ(fmt7(1234567.5), "1234568");        // exact ties: to even, as printf
  EXPECT_EQ(fmt7(1234566.5), "1234566");
  EXPECT_EQ(fmt7(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(fmt7(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(fmt7(std::nan("")), "");
  EXPECT_EQ(fmt7(-std::nan("")), "");
  EXPECT_EQ(fmt7(std::numeric_limits<double>::denorm_min()), "4.940656e-324");
}

TEST(CsvFormat, MatchesPrintfOverManyMagnitudes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mant(1.0, 10.0);
  std::uniform_int_distribution<int> ex(-12, 20);
  long half_cases = 0;
  for (int i = 0; i < 300000; ++i) {
    const double v = (i % 2 ? -1.0 : 1.0) * mant(rng) * std::pow(10.0, ex(rng));
    check7(v, half_cases);
    check_round_trip(v);
  }
  EXPECT_EQ(half_cases, 0) << "random values should practically never land on a half";
}

TEST(CsvFormat, MatchesPrintfForArbitraryBitPatterns) {
  std::mt19937_64 rng(11);
  long half_cases = 0;
  for (int i = 0; i < 300000; ++i) {
    std::uint64_t bits = rng();
    if (i % 4 == 0) bits = (bits & 0x800FFFFFFFFFFFFFULL) | ((1023ULL - 16 + bits % 44) << 52);  // [2^-16, 2^28)
    double v;
    std::memcpy(&v, &bits, sizeof v);
    check7(v, half_cases);  // subnormals, infinities and NaNs included
    check_round_trip(v);
  }
  EXPECT_EQ(half_cases, 0);
}

TEST(CsvFormat, MatchesPrintfNearPowersOfTenAndCarries) {
  long half_cases = 0;
  for (int k = -6; k <= 16; ++k) {
    const double p = std::pow(10.0, k);
    for (double base : {p, 9.9999995 * p / 10.0, 9.999999 * p / 10.0, 9.9999994999 * p / 10.0, 1.0000005 * p,
                        4.9999995 * p, 1.2345675 * p}) {
      double lo = base, hi = base;
      for (int j = 0; j < 8; ++j) {
        check7(lo, half_cases);
        check7(-hi, half_cases);
        check_round_trip(lo);
        lo = std::nextafter(lo, 0.0);
        hi = std::nextafter(hi, 1e300);
      }
    }
  }
  // Decimal 8-digit numbers ending in 5 are where the scaled product lands on a half most often.
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> n8(10000000, 99999999), ex(-11, 7);
  for (int i = 0; i < 100000; ++i) {
    const double v = (n8(rng) / 10 * 10 + 5) * std::pow(10.0, ex(rng));
    check7(v, half_cases);
    check_round_trip(v);
  }
  RecordProperty("one_unit_cases", static_cast<int>(half_cases));  // about a fifth of these decimal ties
}

TEST(CsvFormat, IntegersAndSmallDecimalsAreExact) {
  long half_cases = 0;
  for (int i = 0; i <= 100000; ++i) {
    check7(static_cast<double>(i), half_cases);
    check7(i * 0.001, half_cases);
    check7(-i * 0.25, half_cases);
  }
  for (double v = 1e6; v < 1e15; v *= 7.0) check7(std::floor(v), half_cases);
  EXPECT_EQ(half_cases, 0);
}

TEST(CsvFormat, FixedSixDecimalsMatchesToChars) {
  auto check = [](double t) {
    const std::string got = fixed6(t), want = to_chars_str(t, std::chars_format::fixed, 6);
    if (got == want) return;
    // The same documented exception: t 10^6 in double precision lands on a half.
    const double q = std::abs(t) * 1e6;
    EXPECT_TRUE(q - std::floor(q) == 0.5 &&
                std::abs(std::strtod(got.c_str(), nullptr) - std::strtod(want.c_str(), nullptr)) <= 1.000001e-6)
        << t << ": got " << got << ", to_chars gives " << want;
  };
  for (long k = 0; k <= 200000; ++k) check(static_cast<double>(k) * 0.01);  // an output grid
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 200000; ++i) check(std::pow(10.0, 9.0 * u(rng) - 3.0) * u(rng));
  EXPECT_EQ(fixed6(0.0078125), "0.007812");  // an exact tie: to even
  EXPECT_EQ(fixed6(0.0234375), "0.023438");
  EXPECT_EQ(fixed6(999999999.9999996), to_chars_str(999999999.9999996, std::chars_format::fixed, 6));
  EXPECT_EQ(fixed6(-0.0), "-0.000000");
  EXPECT_EQ(fixed6(-1.5), "-1.500000");
  EXPECT_EQ(fixed6(1e25), "1e+25");  // would not fit in fixed notation
}

namespace {
// Two numbers, a mode name and one more number per instant (or the mode name last).
class TableModel final : public sim::Model {
 public:
  explicit TableModel(bool mode_last = false) {
    if (mode_last) std::swap(outputs_[2], outputs_[3]);
  }
  std::string_view name() const override { return "table"; }
  const VariableList& state_variables() const override { return states_; }
  const VariableList& output_variables() const override { return outputs_; }
  void initial_state(sim::ModelData&, std::span<double> x, int& mode) const override {
    x[0] = 0.0;
    mode = 0;
  }
  void derivatives(double, std::span<const double>, int, sim::ModelData&, std::span<double> dx) const override {
    dx[0] = 1.0;
  }
  void outputs(double, std::span<const double>, int, sim::ModelData&, std::span<double>) const override {}
  std::string_view mode_name(int mode) const override {
    return mode == 0 ? "a" : "a mode name far longer than the room the writer keeps for one number";
  }

 private:
  VariableList states_{{"s_m", "m", "s"}};
  VariableList outputs_{{"x_m", "m", "x"}, {"f_N", "N", "f"}, {"mode", "mode", "mode"}, {"e_J", "J", "e"}};
};
}  // namespace

TEST(CsvFormat, OutputTableRowsFromDeclaredOutputs) {
  TableModel m;
  io::OutputCsv csv(m);
  EXPECT_EQ(csv.header(), "t_s,x_m,f_N,mode,e_J\n");
  const double nan = std::nan("");
  csv.add_row(0.0, std::vector<double>{1.5, -10377.32, 0.0, nan});
  csv.add_row(0.01, std::vector<double>{0.0, 2.5e-5, 1.0, 1e300});
  EXPECT_EQ(csv.text(), "0.000000,1.5,-10377.32,a,\n0.010000,0,2.5e-05,"
                        "a mode name far longer than the room the writer keeps for one number,1e+300\n");
  csv.clear();
  EXPECT_EQ(csv.size(), 0u);
  // Many rows: the buffer grows and every row is intact.
  std::string expected;
  for (int i = 0; i < 5000; ++i) {
    const double x = 1e-3 * i - 2.0, t = 0.01 * i;
    csv.add_row(t, std::vector<double>{x, -x * 1e5, static_cast<double>(i % 2), 1e7 / (i + 1)});
    expected += fixed6(t) + "," + fmt7(x) + "," + fmt7(-x * 1e5) + "," + std::string(m.mode_name(i % 2)) + "," +
                fmt7(1e7 / (i + 1)) + "\n";
  }
  EXPECT_EQ(csv.text(), expected);
}

// Output instants closer than the 6 decimals of t_s: the table takes enough decimals that every row's
// time stays distinct (before: 1001 rows 1e-7 s apart had 101 distinct times).
TEST(CsvFormat, TimeColumnKeepsCloseInstantsApart) {
  TableModel m;
  for (const double interval : {1e-7, 3e-6, 1e-5, 0.01}) {
    io::OutputCsv csv(m);
    csv.set_time_resolution(interval);
    std::vector<std::string> times;
    for (int i = 0; i < 200; ++i) csv.add_row(interval * i, std::vector<double>{0.0, 0.0, 0.0, 0.0});
    std::istringstream rows{std::string(csv.text())};
    std::string line;
    while (std::getline(rows, line)) times.push_back(line.substr(0, line.find(',')));
    ASSERT_EQ(times.size(), 200u);
    for (std::size_t i = 1; i < times.size(); ++i) {
      EXPECT_LT(std::stod(times[i - 1]), std::stod(times[i])) << interval << ": " << times[i - 1] << " " << times[i];
      EXPECT_NEAR(std::stod(times[i]), interval * static_cast<double>(i), 0.01 * interval);
    }
    if (interval >= 1e-5) {
      EXPECT_EQ(times[1], fixed6(interval));  // the usual 6 decimals otherwise
    }
  }
}

TEST(CsvFormat, OutputTableWithTheModeNameLast) {
  TableModel m(true);
  io::OutputCsv csv(m, 256);  // small chunks: full() after a few rows
  EXPECT_EQ(csv.header(), "t_s,x_m,f_N,e_J,mode\n");
  std::string all, expected;
  for (int i = 0; i < 2000; ++i) {
    csv.add_row(0.5 * i, std::vector<double>{-1.0 * i, 1e-3 * i, 7.0, 1.0});
    expected += fixed6(0.5 * i) + "," + fmt7(-1.0 * i) + "," + fmt7(1e-3 * i) + ",7," +
                std::string(m.mode_name(1)) + "\n";
    if (csv.full()) {
      EXPECT_LT(csv.size(), 256u + 200u);
      all += csv.text();
      csv.clear();
    }
  }
  all += csv.text();
  EXPECT_EQ(all, expected);
}

TEST(CsvFormat, OutputTableOfChosenColumns) {
  TableModel m;  // outputs x_m, f_N, mode, e_J
  io::OutputCsv csv(m, std::vector<std::size_t>{3, 2, 0});
  EXPECT_EQ(csv.header(), "t_s,e_J,mode,x_m\n");
  csv.add_row(0.0, std::vector<double>{1.5, -10377.32, 1.0, 2.0});
  csv.add_row(0.5, std::vector<double>{1.5, 3.0, 0.0, 2.0});  // repeated values are copied, as in a full table
  EXPECT_EQ(csv.text(), "0.000000,2,a mode name far longer than the room the writer keeps for one number,1.5\n"
                        "0.500000,2,a,1.5\n");
  EXPECT_THROW((io::OutputCsv{m, std::vector<std::size_t>{4}}), trackdyn::ConfigError);
}
