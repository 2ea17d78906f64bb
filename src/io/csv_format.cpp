#include "trackdyn/io/csv_format.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "trackdyn/core/error.hpp"

namespace trackdyn::io {

// Why hand-written: a 10 s run at 100 Hz writes 50 000 numbers; std::to_chars / fmt with a precision
// cost ~100 ns each, several times the simulation itself. Here a value is scaled to a 7-digit integer
// by one exact power of ten and rounded, its digits come from two look-ups in a small table and are
// stored eight at a time: ~60 instructions. Zero, |v| outside [1e-4, 1e7), NaN and infinities branch off.

namespace {

constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
// kBounds[i] = 10^(i - 4), the nearest double.
constexpr double kBounds[] = {1e-4, 1e-3, 1e-2, 1e-1, 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7};

constexpr double k2p52 = 0x1p52;

// q (0 <= q < 2^52) rounded to an integer, ties to even: adding and removing 2^52 leaves no fraction
// bits (in the default rounding mode). Applied to q = a 10^k, a product or quotient already rounded
// once, this gives the correctly rounded digits of a except when q lands exactly halfway between two
// integers while the exact a 10^k does not (then the last digit may be one unit off).
inline double round_int(double q) { return (q + k2p52) - k2p52; }

// "000" .. "999": three ASCII digits per entry, the first in the lowest byte (so that a little-endian
// store writes them in reading order), the fourth byte zero. 4 kB, so it stays in the L1 cache beside
// the model's data (a table of 4-digit groups, 40 kB, would need one look-up less but misses the cache
// in a run that formats a row between integration steps).
constexpr auto kTriples = [] {
  std::array<std::uint32_t, 1000> t{};
  for (std::uint32_t i = 0; i < 1000; ++i) t[i] = (0x30 + i / 100) | (0x30 + i / 10 % 10) << 8 | (0x30 + i % 10) << 16;
  return t;
}();

// n / 10^3 (n < 2^26) and n / 10^6 (n < 2^30) by a multiply and a shift (2^38 / 10^3 and 2^50 / 10^6
// rounded up; exact in these ranges).
inline std::uint32_t div1000(std::uint32_t n) {
  return static_cast<std::uint32_t>((static_cast<std::uint64_t>(n) * 274877907ULL) >> 38);
}
inline std::uint32_t div1000000(std::uint32_t n) {
  return static_cast<std::uint32_t>((static_cast<std::uint64_t>(n) * 1125899907ULL) >> 50);
}

// The six digits of n < 10^6 in ASCII, the first in the lowest byte, two zero bytes after them.
inline std::uint64_t ascii6(std::uint32_t n) {
  const std::uint32_t hi = div1000(n);
  return kTriples[hi] | static_cast<std::uint64_t>(kTriples[n - hi * 1000]) << 24;
}

inline void store8(char* p, std::uint64_t w) {
  if constexpr (std::endian::native == std::endian::big) w = __builtin_bswap64(w);
  std::memcpy(p, &w, 8);
}

inline std::uint64_t bits_of(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

constexpr std::uint64_t kAsciiZeros = 0x3030303030303030ULL;

// The digits of m (an integer in [10^6, 10^7]) whose first digit has the decimal exponent e
// (-4 <= e <= 14), written at p; trailing zeros after the point dropped. The caller's buffer has room
// for 32 characters: whole words are stored and bytes past the end are left for the next cell.
inline char* put_digits(std::uint32_t m, int e, char* p) {
  if (m >= 10000000) [[unlikely]] {  // rounding carried into an 8th digit: 9999999.5 -> 1.000000 x 10
    m = 1000000;
    ++e;
  }
  // The seven digits in ASCII (a zero byte after them) and their count without trailing zeros.
  const std::uint32_t first = div1000000(m);
  const std::uint64_t ascii = (0x30 + first) | ascii6(m - first * 1000000) << 8;
  const int nd = (63 - __builtin_clzll(ascii - (kAsciiZeros >> 8))) / 8 + 1;  // the first digit is not 0
  if (e >= 6) [[unlikely]] {  // an integer: the 7 digits, then zeros
    store8(p, ascii | (0x30ULL << 56));
    store8(p + 8, kAsciiZeros);
    return p + e + 1;
  }
  if (e >= 0) {  // e + 1 digits, the point, the other digits (the point only if one follows)
    store8(p, ascii);
    p[e + 1] = '.';
    store8(p + e + 2, ascii >> (8 * (e + 1)));
    return p + (nd > e + 1 ? nd + 1 : e + 1);
  }
  store8(p, 0x3030303030302E30ULL);  // "0.", -e - 1 zeros, the digits
  store8(p + 1 - e, ascii);
  return p + 1 - e + nd;
}

// Per binary exponent e2 of values in [2^-14, 2^24): the decimal exponent of the leading digit is
// lo = floor(e2 log10(2)) (1233 / 4096 ~ log10(2), exact for these e2) below 10^(lo + 1) (the bound,
// compared as bits: positive doubles order like their bit patterns), lo + 1 from there on; for each,
// the exact power of ten that scales to 7 digits.
constexpr int kOctaveMin = -14, kOctaveMax = 23, kOctaves = kOctaveMax - kOctaveMin + 1;
struct Scale {
  double scale;  // 10^(6 - e)
  int e;
};
constexpr auto kOctaveBounds = [] {
  std::array<std::uint64_t, kOctaves> t{};
  for (int e2 = kOctaveMin; e2 <= kOctaveMax; ++e2)
    t[static_cast<std::size_t>(e2 - kOctaveMin)] = std::bit_cast<std::uint64_t>(kBounds[((e2 * 1233) >> 12) + 5]);
  return t;
}();
constexpr auto kOctaveScales = [] {  // [2 octave + (a >= bound)]
  std::array<Scale, 2 * kOctaves> t{};
  for (int e2 = kOctaveMin; e2 <= kOctaveMax; ++e2) {
    const int lo = (e2 * 1233) >> 12;
    const auto i = static_cast<std::size_t>(2 * (e2 - kOctaveMin));
    t[i] = {kPow10[6 - lo], lo};
    t[i + 1] = {lo < 6 ? kPow10[5 - lo] : 0.0, lo + 1};  // lo = 6: a >= 10^7 never takes this path
  }
  return t;
}();
constexpr std::uint64_t kFastMin = std::bit_cast<std::uint64_t>(1e-4), kFastEnd = std::bit_cast<std::uint64_t>(1e7);

// Zero, |v| in [1e7, 1e15) (divisions by exact powers of ten), NaN (nothing), and the rest through
// to_chars.
[[gnu::noinline]] char* put_other7(double v, char* p) {
  if (v == 0.0) {  // "0", "-0" (as to_chars writes them)
    *p = '-';
    p += std::signbit(v);
    *p = '0';
    return p + 1;
  }
  if (v != v) return p;
  const double a = std::abs(v);
  if (!(a >= 1e7 && a < 1e15)) return std::to_chars(p, p + 32, v, std::chars_format::general, 7).ptr;
  int e = 7;
  while (e < 14 && a >= kPow10[e + 1]) ++e;
  const auto m = static_cast<std::uint32_t>(round_int(a / kPow10[e - 6]));
  *p = '-';
  return put_digits(m, e, p + (v < 0));
}

// One number: the fast path for |v| in [1e-4, 1e7).
inline char* put_number7(double v, char* p) {
  const std::uint64_t bits = bits_of(v);
  const std::uint64_t abits = bits & ~(1ULL << 63);
  if (abits - kFastMin >= kFastEnd - kFastMin) [[unlikely]]
    return put_other7(v, p);
  *p = '-';
  p += bits >> 63;
  const std::size_t octave = (abits >> 52) - (1023 + kOctaveMin);
  const Scale& sc = kOctaveScales[2 * octave + (abits >= kOctaveBounds[octave])];
  // a 10^(6 - e), rounded, is in [10^6, 10^7]: a >= 10^lo (10^lo <= 2^e2) or a >= the bound.
  const auto m = static_cast<std::uint32_t>(round_int(std::abs(v) * sc.scale));
  return put_digits(m, sc.e, p);
}

}  // namespace

char* format_number7(double v, char* out) { return put_number7(v, out); }

char* format_fixed6(double v, char* out) {
  if (!(v >= 0.0 && v < 1e9) || std::signbit(v)) [[unlikely]] {
    if (std::abs(v) < 1e20) return std::to_chars(out, out + 32, v, std::chars_format::fixed, 6).ptr;
    return std::to_chars(out, out + 32, v).ptr;  // would not fit: shortest round trip instead
  }
  const auto m = static_cast<std::uint64_t>(round_int(v * 1e6));
  char* p = std::to_chars(out, out + 32, m / 1000000).ptr;
  *p++ = '.';
  const auto f = static_cast<std::uint32_t>(m % 1000000);
  store8(p, ascii6(f));
  return p + 6;
}

namespace {
constexpr std::size_t kRoom = 33;  // a comma and a number
}

OutputCsv::OutputCsv(const sim::Model& model, std::size_t chunk_bytes) : OutputCsv(model, {}, chunk_bytes) {}

OutputCsv::OutputCsv(const sim::Model& model, std::vector<std::size_t> columns, std::size_t chunk_bytes)
    : model_(model), columns_(std::move(columns)), chunk_(chunk_bytes) {
  const auto& outs = model.output_variables();
  const std::size_t n = columns_.empty() ? outs.size() : columns_.size();
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t k = columns_.empty() ? j : columns_[j];
    if (k >= outs.size()) throw ConfigError({}, "columns", "no output " + std::to_string(k) + " in this model");
    if (outs[k].unit == "mode") mode_columns_.push_back(j);
  }
  picked_.resize(columns_.size());
  reserve(chunk_ + 2 * kRoom * (n + 1));  // a full chunk and a row: grows only for long mode names
}

void OutputCsv::set_time_resolution(double interval_s) {
  time_decimals_ = 6;
  if (interval_s > 0.0 && interval_s < 1e-5)  // a row's room (kRoom) holds up to 15 decimals of |t| < 1e15
    time_decimals_ = std::min(15, static_cast<int>(std::ceil(-std::log10(interval_s))) + 2);
}

VariableList OutputCsv::variables() const {
  const auto& outs = model_.output_variables();
  if (columns_.empty()) return outs;
  VariableList v;
  for (const std::size_t k : columns_) v.push_back(outs[k]);
  return v;
}

std::string OutputCsv::header() const {
  std::string h = "t_s";
  for (const auto& v : variables()) h += "," + v.name;
  return h + "\n";
}

char* OutputCsv::reserve(std::size_t extra) {
  if (size_ + extra > capacity_) {
    const std::size_t cap = std::max(2 * capacity_, size_ + extra);
    auto b = std::make_unique_for_overwrite<char[]>(cap);
    if (size_ > 0) std::memcpy(b.get(), buf_.get(), size_);
    buf_ = std::move(b);
    capacity_ = cap;
  }
  return buf_.get() + size_;
}

// One number cell: a value bitwise equal to the previous row's in the same column (a constant load, a
// mode's torque, an empty cell) copies that row's text instead of formatting it again. The copy moves 32
// bytes whatever the length (loaded before stored, so an overlap cannot corrupt it; bytes past the
// length are overwritten by what follows), which stays inside the room reserved for the row.
inline char* OutputCsv::put_cell(std::size_t k, double v, char* p) {
  *p++ = ',';
  const std::uint64_t b = bits_of(v);
  Memo& m = memo_[k];
  if (b == m.bits && memo_valid_) {
    char tmp[32];
    std::memcpy(tmp, buf_.get() + m.offset, sizeof tmp);
    std::memcpy(p, tmp, sizeof tmp);
    return p + m.length;
  }
  char* e = put_number7(v, p);
  m = {b, static_cast<std::uint32_t>(p - buf_.get()), static_cast<std::uint32_t>(e - p)};
  return e;
}

void OutputCsv::add_row(double t, std::span<const double> y) {
  if (!columns_.empty()) {
    for (std::size_t j = 0; j < columns_.size(); ++j) picked_[j] = y[columns_[j]];
    y = picked_;
  }
  if (memo_.size() < y.size()) {
    memo_.resize(y.size());
    memo_valid_ = false;
  }
  // Offsets are kept in 32 bits: a table never cleared past 4 GB stops copying (and stays correct).
  const std::size_t room = kRoom * (y.size() + 1);
  const bool memo_fits = size_ + room < (std::size_t{1} << 32) - (std::size_t{1} << 20);
  memo_valid_ = memo_valid_ && memo_fits;
  char* p = reserve(room);
  p = time_decimals_ == 6 || !std::isfinite(t) || !(std::abs(t) < 1e15)
          ? format_fixed6(t, p)
          : std::to_chars(p, p + 32, t, std::chars_format::fixed, time_decimals_).ptr;
  std::size_t k = 0;
  for (const std::size_t mode_column : mode_columns_) {
    for (const std::size_t end = std::min(mode_column, y.size()); k < end; ++k) p = put_cell(k, y[k], p);
    if (k == y.size()) break;
    const auto name = model_.mode_name(static_cast<int>(y[k++]));
    size_ = static_cast<std::size_t>(p - buf_.get());
    p = reserve(2 + name.size() + kRoom * (y.size() - k));  // with the comma and the row's end
    *p++ = ',';
    std::memcpy(p, name.data(), name.size());
    p += name.size();
  }
  for (; k < y.size(); ++k) p = put_cell(k, y[k], p);
  *p++ = '\n';
  size_ = static_cast<std::size_t>(p - buf_.get());
  memo_valid_ = memo_fits;
}

std::string table_csv(const VariableList& columns, std::span<const double> rows) {
  std::string out;
  for (std::size_t k = 0; k < columns.size(); ++k) {
    if (k) out += ',';
    out += columns[k].name;
  }
  out += '\n';
  if (columns.empty()) return out;
  out.reserve(out.size() + rows.size() * 12);
  char tmp[40];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::size_t k = i % columns.size();
    if (k) out += ',';
    out.append(tmp, format_number7(rows[i], tmp));
    if (k + 1 == columns.size()) out += '\n';
  }
  return out;
}

}  // namespace trackdyn::io
