// The CSV number formatter: 7 significant digits, round-trips within half a unit in the 7th digit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "trackdyn/io/csv_format.hpp"

namespace {
std::string fmt7(double v) {
  char buf[40];
  return std::string(buf, trackdyn::io::format_number7(v, buf));
}
}  // namespace

TEST(CsvFormat, KnownValues) {
  EXPECT_EQ(fmt7(0.0), "0");
  EXPECT_EQ(fmt7(4.0), "4");
  EXPECT_EQ(fmt7(-10377.32), "-10377.32");
  EXPECT_EQ(fmt7(4087.5), "4087.5");
  EXPECT_EQ(fmt7(0.007916152), "0.007916152");
  EXPECT_EQ(fmt7(9999999.6), "10000000");
  EXPECT_EQ(fmt7(0.99999996), "1");
  EXPECT_EQ(fmt7(123456789.0), "123456800");
  EXPECT_EQ(fmt7(1e-4), "0.0001");
  EXPECT_EQ(fmt7(std::nan("")), "");
}

TEST(CsvFormat, RoundTripsToSevenDigitsOverManyMagnitudes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mant(1.0, 10.0);
  std::uniform_int_distribution<int> ex(-12, 20);
  for (int i = 0; i < 200000; ++i) {
    const double v = (i % 2 ? -1.0 : 1.0) * mant(rng) * std::pow(10.0, ex(rng));
    const std::string s = fmt7(v);
    const double back = std::stod(s);
    EXPECT_LE(std::abs(back - v), 5.0000001e-7 * std::abs(v)) << v << " -> " << s;
    char ref[40];
    std::snprintf(ref, sizeof ref, "%.7g", v);
    EXPECT_EQ(std::stod(ref), back) << v << " -> " << s << " vs " << ref;
  }
}
