#pragma once
// CLI11 checks of option values with messages for users (CLI11 puts the option's name in front):
// numbers must be finite (never NaN, which passes every comparison) and within a stated range;
// integers must be integers within range (a negative value for an unsigned option would wrap).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "trackdyn/core/schema.hpp"

namespace trackdyn::cli {

inline constexpr double kNoLimit = std::numeric_limits<double>::infinity();

// A finite number in [lo, hi] (lo excluded with lo_open; an infinite bound is no bound), checked and
// described as the schema checks and describes a field's valid range. `unit` follows the range in the
// message and the help, e.g. "m/s".
inline CLI::Validator finite_number(double lo = -kNoLimit, double hi = kNoLimit, bool lo_open = false,
                                    const std::string& unit = "") {
  schema::Spec spec;
  spec.min = lo;
  spec.max = hi;
  spec.min_open = lo_open;
  const std::string described = schema::describe_range(spec);  // "(0, 1e+15]", "> 0", "any"
  const std::string u = unit.empty() ? "" : " " + unit;
  std::string range;
  if (described != "any") range = (std::isfinite(lo) && std::isfinite(hi) ? " in " : " ") + described + u;
  else if (!unit.empty()) range = fmt::format(" ({})", unit);
  const std::string expected = "expected a finite number" + range;
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0;
        const char* b = text.data() + (!text.empty() && text[0] == '+' ? 1 : 0);
        const char* e = text.data() + text.size();
        const auto [p, ec] = std::from_chars(b, e, v);
        const bool number = !text.empty() && ec == std::errc() && p == e && std::isfinite(v);
        if (!number || !schema::range_violation(v, spec).empty()) return fmt::format("{}, got '{}'", expected, text);
        return {};
      },
      "NUMBER" + range, "finite_number");
}

// An integer in [lo, hi].
inline CLI::Validator whole_number(long long lo, long long hi = std::numeric_limits<long long>::max()) {
  const std::string range = hi == std::numeric_limits<long long>::max() ? fmt::format(" >= {}", lo)
                                                                        : fmt::format(" in [{}, {}]", lo, hi);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        long long v = 0;
        const char* b = text.data() + (!text.empty() && text[0] == '+' ? 1 : 0);
        const char* e = text.data() + text.size();
        const auto [p, ec] = std::from_chars(b, e, v);
        if (text.empty() || p != e || (ec != std::errc() && ec != std::errc::result_out_of_range))
          return fmt::format("expected an integer{}, got '{}'", range, text);
        if (ec == std::errc::result_out_of_range || v < lo || v > hi)
          return fmt::format("expected an integer{}, got '{}'", range, text);
        return {};
      },
      "INT" + range, "whole_number");
}

}  // namespace trackdyn::cli
