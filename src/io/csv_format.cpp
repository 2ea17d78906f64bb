#include "trackdyn/io/csv_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace trackdyn::io {

namespace {
inline long long round_pos(double x) { return static_cast<long long>(x + 0.5); }
}  // namespace

// One CSV cell: 7 significant digits; NaN ("not defined here") is an empty cell. Profiling showed
// std::to_chars / fmt with a precision at ~100 ns per value, 90 % of a run's cost with 100 Hz output;
// rounding to a 7-digit integer mantissa and printing its digits costs ~15 ns. Values outside
// [1e-4, 1e15) and zero go through std::to_chars (rare).
char* format_number7(double v, char* out) {
  if (v != v) return out;
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const double a = std::abs(v);
  if (!(a >= 1e-4 && a < 1e15)) return std::to_chars(out, out + 32, v, std::chars_format::general, 7).ptr;
  // Decimal exponent of the leading digit from the binary exponent (log10(2) ~ 1233/4096), corrected
  // by the table: no log10 call.
  std::uint64_t bits;
  std::memcpy(&bits, &a, sizeof bits);
  const int e2 = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  int e = (e2 * 1233) >> 12;
  if (e >= 0 ? a >= kPow10[e + 1] : a * kPow10[-e - 1] >= 1.0) ++e;
  const int shift = 6 - e;                              // digits after the point for 7 significant
  double scaled = shift >= 0 ? a * kPow10[shift] : a / kPow10[-shift];
  long long m = round_pos(scaled);
  if (m >= 10000000LL) {  // rounding carried into an 8th digit (or log10 was one low)
    ++e;
    m = round_pos(shift - 1 >= 0 ? a * kPow10[shift - 1] : a / kPow10[1 - shift]);
  } else if (m < 1000000LL) {  // log10 one high
    --e;
    m = round_pos(shift + 1 >= 0 ? a * kPow10[shift + 1] : a / kPow10[-shift - 1]);
  }
  int frac = 6 - e;  // digits of m after the decimal point (may be <= 0)
  char digits[8];
  for (int i = 6; i >= 0; --i) {
    digits[i] = static_cast<char>('0' + m % 10);
    m /= 10;
  }
  int nd = 7;
  while (frac > 0 && nd > 1 && digits[nd - 1] == '0') {  // trailing zeros after the point
    --nd;
    --frac;
  }
  char* p = out;
  if (v < 0) *p++ = '-';
  const int int_digits = nd - frac;  // digits before the point
  if (frac <= 0) {  // an integer: all digits, then zeros
    for (int i = 0; i < nd; ++i) *p++ = digits[i];
    for (int i = 0; i < -frac; ++i) *p++ = '0';
  } else if (int_digits <= 0) {
    *p++ = '0';
    *p++ = '.';
    for (int i = 0; i < -int_digits; ++i) *p++ = '0';
    for (int i = 0; i < nd; ++i) *p++ = digits[i];
  } else {
    for (int i = 0; i < int_digits; ++i) *p++ = digits[i];
    *p++ = '.';
    for (int i = int_digits; i < nd; ++i) *p++ = digits[i];
  }
  return p;
}

}  // namespace trackdyn::io
