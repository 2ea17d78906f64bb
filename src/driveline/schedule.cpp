#include "trackdyn/driveline/schedule.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>

namespace trackdyn::driveline {

namespace {
const char* type_token(ScheduleType t) {
  switch (t) {
    case ScheduleType::Constant: return "constant";
    case ScheduleType::Step: return "step";
    case ScheduleType::Ramp: return "ramp";
    case ScheduleType::Table: return "table";
  }
  return "?";
}

void require(const schema::Context& ctx, ScheduleType t, std::string_view name, const std::optional<double>& v) {
  if (!v) ctx.fail(name, fmt::format("missing: a {} schedule needs it", type_token(t)));
  if (!std::isfinite(*v)) ctx.fail(name, fmt::format("expected a finite number, got {}", *v));
}

void forbid(const schema::Context& ctx, ScheduleType t, std::string_view name, bool given) {
  if (given) ctx.fail(name, fmt::format("not used by a schedule of type '{}'", type_token(t)));
}
}  // namespace

void Schedule::check(const schema::Context& ctx) const {
  const bool is_const = type == ScheduleType::Constant, is_step = type == ScheduleType::Step,
             is_ramp = type == ScheduleType::Ramp, is_table = type == ScheduleType::Table;
  // Fields that belong to other types must be absent: a typo in `type` must not pass silently.
  forbid(ctx, type, "value", !is_const && constant_value.has_value());
  forbid(ctx, type, "t0_s", !(is_step || is_ramp) && t0_s.has_value());
  forbid(ctx, type, "t1_s", !is_ramp && t1_s.has_value());
  forbid(ctx, type, "before", !is_step && before.has_value());
  forbid(ctx, type, "after", !is_step && after.has_value());
  forbid(ctx, type, "from", !is_ramp && from.has_value());
  forbid(ctx, type, "to", !is_ramp && to.has_value());
  forbid(ctx, type, "t_s", !is_table && !t_s.empty());
  forbid(ctx, type, "values", !is_table && !values.empty());

  switch (type) {
    case ScheduleType::Constant:
      require(ctx, type, "value", constant_value);
      break;
    case ScheduleType::Step:
      require(ctx, type, "t0_s", t0_s);
      require(ctx, type, "before", before);
      require(ctx, type, "after", after);
      break;
    case ScheduleType::Ramp:
      require(ctx, type, "t0_s", t0_s);
      require(ctx, type, "t1_s", t1_s);
      require(ctx, type, "from", from);
      require(ctx, type, "to", to);
      if (!(*t1_s > *t0_s))
        ctx.fail("t1_s", fmt::format("expected a ramp end time > t0_s = {:g} s, got {:g} (use a step for a jump)",
                                     *t0_s, *t1_s));
      break;
    case ScheduleType::Table:
      if (t_s.empty()) ctx.fail("t_s", "expected at least one point");
      if (values.size() != t_s.size())
        ctx.fail("values", fmt::format("expected {} values (one per entry of t_s), got {}", t_s.size(), values.size()));
      for (std::size_t i = 0; i < t_s.size(); ++i) {
        if (!std::isfinite(t_s[i])) ctx.fail(fmt::format("t_s[{}]", i), fmt::format("expected a finite number, got {}", t_s[i]));
        if (!std::isfinite(values[i]))
          ctx.fail(fmt::format("values[{}]", i), fmt::format("expected a finite number, got {}", values[i]));
        if (i > 0 && !(t_s[i] > t_s[i - 1]))
          ctx.fail(fmt::format("t_s[{}]", i),
                   fmt::format("expected times strictly increasing: {:g} s does not follow {:g} s", t_s[i], t_s[i - 1]));
      }
      break;
  }
}

Schedule Schedule::constant(double value) {
  Schedule s;
  s.type = ScheduleType::Constant;
  s.constant_value = value;
  s.check(schema::Context({}));
  return s;
}

Schedule Schedule::step(double t0, double before_value, double after_value) {
  Schedule s;
  s.type = ScheduleType::Step;
  s.t0_s = t0;
  s.before = before_value;
  s.after = after_value;
  s.check(schema::Context({}));
  return s;
}

Schedule Schedule::ramp(double t0, double t1, double from_value, double to_value) {
  Schedule s;
  s.type = ScheduleType::Ramp;
  s.t0_s = t0;
  s.t1_s = t1;
  s.from = from_value;
  s.to = to_value;
  s.check(schema::Context({}));
  return s;
}

Schedule Schedule::table(std::vector<double> times, std::vector<double> vals) {
  Schedule s;
  s.type = ScheduleType::Table;
  s.t_s = std::move(times);
  s.values = std::move(vals);
  s.check(schema::Context({}));
  return s;
}

double Schedule::value(double t) const {
  switch (type) {
    case ScheduleType::Constant:
      return constant_value.value_or(0.0);
    case ScheduleType::Step:
      return t < t0_s.value_or(0.0) ? before.value_or(0.0) : after.value_or(0.0);
    case ScheduleType::Ramp: {
      const double a = t0_s.value_or(0.0), b = t1_s.value_or(0.0);
      const double y0 = from.value_or(0.0), y1 = to.value_or(0.0);
      if (t <= a) return y0;
      if (t >= b) return y1;
      return y0 + (y1 - y0) * ((t - a) / (b - a));
    }
    case ScheduleType::Table: {
      const std::size_t n = std::min(t_s.size(), values.size());
      if (n == 0) return 0.0;
      if (t <= t_s.front()) return values.front();
      if (t >= t_s[n - 1]) return values[n - 1];
      // first point strictly after t; t lies in [t_s[k-1], t_s[k])
      const auto it = std::upper_bound(t_s.begin(), t_s.begin() + static_cast<std::ptrdiff_t>(n), t);
      const auto k = static_cast<std::size_t>(it - t_s.begin());
      const double ta = t_s[k - 1], tb = t_s[k];
      return values[k - 1] + (values[k] - values[k - 1]) * ((t - ta) / (tb - ta));
    }
  }
  return 0.0;
}

std::vector<double> Schedule::breakpoints() const {
  switch (type) {
    case ScheduleType::Constant: return {};
    case ScheduleType::Step: return {t0_s.value_or(0.0)};
    case ScheduleType::Ramp: return {t0_s.value_or(0.0), t1_s.value_or(0.0)};
    case ScheduleType::Table: return t_s;
  }
  return {};
}

double Schedule::min_value() const {
  switch (type) {
    case ScheduleType::Constant: return constant_value.value_or(0.0);
    case ScheduleType::Step: return std::min(before.value_or(0.0), after.value_or(0.0));
    case ScheduleType::Ramp: return std::min(from.value_or(0.0), to.value_or(0.0));
    case ScheduleType::Table: return values.empty() ? 0.0 : *std::min_element(values.begin(), values.end());
  }
  return 0.0;
}

double Schedule::max_value() const {
  switch (type) {
    case ScheduleType::Constant: return constant_value.value_or(0.0);
    case ScheduleType::Step: return std::max(before.value_or(0.0), after.value_or(0.0));
    case ScheduleType::Ramp: return std::max(from.value_or(0.0), to.value_or(0.0));
    case ScheduleType::Table: return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
  }
  return 0.0;
}

std::vector<double> merge_breakpoints(std::vector<double> a, const std::vector<double>& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end()), a.end());
  return a;
}

}  // namespace trackdyn::driveline
