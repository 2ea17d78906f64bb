#include "trackdyn/core/schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace trackdyn::schema {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0u : 1u)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string suggest(std::string_view path, const std::vector<std::string>& known) {
  const auto leaf = [](std::string_view p) { return p.substr(p.rfind('.') == std::string_view::npos ? 0 : p.rfind('.') + 1); };
  std::vector<std::string> hits;
  // A known path that ends with the whole of `path` (a missing prefix), then one with the same last part.
  for (const auto& k : known)
    if (k.size() > path.size() && k.ends_with(path) && k[k.size() - path.size() - 1] == '.') hits.push_back(k);
  if (hits.empty())
    for (const auto& k : known)
      if (leaf(k) == leaf(path) && k != path) hits.push_back(k);
  if (hits.empty() && leaf(path).size() >= 3)  // a unit left off: yaw_rate -> yaw_rate_radps
    for (const auto& k : known)
      if (leaf(k).starts_with(leaf(path)) && k.size() - leaf(k).size() == path.size() - leaf(path).size() &&
          k.starts_with(path.substr(0, path.size() - leaf(path).size())))
        hits.push_back(k);
  if (hits.empty()) {
    const std::size_t limit = std::max<std::size_t>(2, path.size() / 5);
    std::size_t best = limit + 1;
    for (const auto& k : known) {
      const std::size_t d = edit_distance(path, k);
      if (d < best) best = d, hits.assign(1, k);
      else if (d == best) hits.push_back(k);
    }
  }
  std::string out;
  for (std::size_t i = 0; i < hits.size() && i < 4; ++i) out += (i ? ", " : "") + hits[i];
  return out;
}

std::string no_such_parameter(std::string_view path, const std::vector<std::string>& known, std::string_view where) {
  const std::string hint = suggest(path, known);
  return std::string(kNoSuchParameter) + " (" + (hint.empty() ? "" : "did you mean " + hint + "?; ") +
         "every parameter: " + std::string(where) + ")";
}

namespace {
std::string num(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return fmt::format("{:g}", x);
}

// A value as given: 6 digits when they are exact, else the shortest text that reads back as it (so a
// message never calls 0.9999999 "1").
std::string value_text(double x) {
  const std::string s = num(x);
  if (!std::isfinite(x) || std::strtod(s.c_str(), nullptr) == x) return s;
  return fmt::format("{}", x);
}

double parse_double(const std::string& path, const std::string& text) {
  double v = 0.0;
  const char* b = text.data();
  const char* e = b + text.size();
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || ptr != e || !std::isfinite(v))
    throw ConfigError({}, path, "expected a number, got '" + text + "'");
  return v;
}

int parse_int(const std::string& path, const std::string& text) {
  int v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || ptr != e) throw ConfigError({}, path, "expected an integer, got '" + text + "'");
  return v;
}

bool parse_bool(const std::string& path, const std::string& text) {
  if (text == "true" || text == "1" || text == "yes") return true;
  if (text == "false" || text == "0" || text == "no") return false;
  throw ConfigError({}, path, "expected true or false, got '" + text + "'");
}

std::string join_tokens(std::span<const std::string_view> options) {
  std::string s;
  for (auto o : options) {
    if (!s.empty()) s += ", ";
    s += o;
  }
  return s;
}
}  // namespace

std::string describe_range(const Spec& spec) {
  const bool lo = std::isfinite(spec.min), hi = std::isfinite(spec.max);
  if (lo && hi)
    return fmt::format("{}{}, {}{}", spec.min_open ? "(" : "[", num(spec.min), num(spec.max), spec.max_open ? ")" : "]");
  if (lo) return fmt::format("{} {}", spec.min_open ? ">" : ">=", num(spec.min));
  if (hi) return fmt::format("{} {}", spec.max_open ? "<" : "<=", num(spec.max));
  return "any";
}

std::string range_violation(double value, const Spec& spec) {
  const bool bad = !std::isfinite(value) || (spec.min_open ? !(value > spec.min) : !(value >= spec.min)) ||
                   (spec.max_open ? !(value < spec.max) : !(value <= spec.max));
  if (!bad) return {};
  const std::string range = describe_range(spec);
  const std::string_view unit = spec.unit == "-" ? std::string_view() : spec.unit;
  return fmt::format("expected a finite number {}{}{}, got {}", range == "any" ? "" : range, unit.empty() ? "" : " ",
                     unit, value_text(value));
}

std::string describe_plausible(const Spec& spec) {
  const bool lo = std::isfinite(spec.plausible_min), hi = std::isfinite(spec.plausible_max);
  if (lo && hi) return fmt::format("[{}, {}]", num(spec.plausible_min), num(spec.plausible_max));
  if (lo) return fmt::format(">= {}", num(spec.plausible_min));
  if (hi) return fmt::format("<= {}", num(spec.plausible_max));
  return {};
}

std::string plausibility_violation(double value, const Spec& spec) {
  if (!(value < spec.plausible_min) && !(value > spec.plausible_max)) return {};
  if (spec.zero_is_unset && value == 0.0) return {};
  const std::string_view unit = spec.unit == "-" ? std::string_view() : spec.unit;
  return fmt::format("value {}{}{} is outside the plausible range {}{}{} (check the unit)",
                     value_text(value), unit.empty() ? "" : " ", unit, describe_plausible(spec), unit.empty() ? "" : " ", unit);
}

std::string Warning::text() const {
  std::string msg;
  if (!file.empty()) msg += file + ": ";
  if (!field.empty()) msg += "field '" + field + "': ";
  return msg + message;
}

void PlausibilityChecker::field(std::string_view name, double& v, const Spec& spec) {
  if (auto why = plausibility_violation(v, spec); !why.empty()) warnings.push_back({{}, path_.at(name), why});
}

// ---- Validator ----
void Validator::field(std::string_view name, double& v, const Spec& spec) {
  if (auto why = range_violation(v, spec); !why.empty()) throw ConfigError({}, path_.at(name), why);
}
void Validator::field(std::string_view name, int& v, const Spec& spec) {
  if (auto why = range_violation(v, spec); !why.empty()) throw ConfigError({}, path_.at(name), why);
}
void Validator::field(std::string_view name, std::vector<double>& v, const Spec& spec) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (auto why = range_violation(v[i], spec); !why.empty())
      throw ConfigError({}, fmt::format("{}[{}]", path_.at(name), i), why);
}

// ---- Setter ----
bool Setter::matches(std::string_view name) {
  if (collect_) known_paths.push_back(path_.at(name));
  return path_.names(name, target_);
}
void Setter::field(std::string_view name, double& v, const Spec& spec) {
  if (!matches(name)) return;
  v = parse_double(target_, value_);
  applied_ = true;
  plausibility_ = plausibility_violation(v, spec);
}
void Setter::field(std::string_view name, int& v, const Spec& spec) {
  if (!matches(name)) return;
  v = parse_int(target_, value_);
  applied_ = true;
  plausibility_ = plausibility_violation(v, spec);
}
void Setter::field(std::string_view name, bool& v, const Spec&) {
  if (matches(name)) v = parse_bool(target_, value_), applied_ = true;
}
void Setter::field(std::string_view name, std::string& v, const Spec&) {
  if (matches(name)) v = value_, applied_ = true;
}
void Setter::field(std::string_view name, std::vector<double>& v, const Spec& spec) {
  if (!matches(name)) return;
  // Accepts "[a, b, c]" or "a,b,c".
  std::string s = value_;
  std::erase_if(s, [](char c) { return c == '[' || c == ']' || c == ' '; });
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= s.size() && !s.empty()) {
    const auto comma = s.find(',', start);
    out.push_back(parse_double(target_, s.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  for (double x : out)
    if (plausibility_ = plausibility_violation(x, spec); !plausibility_.empty()) break;
  v = std::move(out);
  applied_ = true;
}
void Setter::field(std::string_view name, std::vector<std::string>& v, const Spec&) {
  if (!matches(name)) return;
  // Accepts "[a, b, c]" or "a,b,c".
  std::string s = value_;
  std::erase_if(s, [](char c) { return c == '[' || c == ']' || c == ' '; });
  std::vector<std::string> out;
  for (std::size_t start = 0; !s.empty();) {
    const auto comma = s.find(',', start);
    out.push_back(s.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  v = std::move(out);
  applied_ = true;
}
void Setter::enum_field(std::string_view name, std::string& token, std::span<const std::string_view> options,
                        const Spec&) {
  if (!matches(name)) return;
  for (auto o : options)
    if (o == value_) {
      token = value_;
      applied_ = true;
      return;
    }
  throw ConfigError({}, target_, "expected one of " + join_tokens(options) + ", got '" + value_ + "'");
}
bool Setter::has_group(std::string_view name, bool present) const {
  if (present) return true;
  // The target is under this group: it starts with the group's path and a dot.
  const std::string& at = path_.current();
  const std::string_view t = target_;
  const std::size_t n = at.empty() ? name.size() : at.size() + (name.starts_with('[') ? 0 : 1) + name.size();
  return t.size() > n && t[n] == '.' && path_.names(name, t.substr(0, n));
}

// ---- Describer ----
void Describer::add(std::string_view name, std::string type, const Spec& spec, std::string default_value) {
  const bool numeric = type == "number" || type == "integer" || type == "list of numbers";
  rows.push_back({path_.at(name), std::move(type), std::string(spec.unit),
                  spec.required ? std::string("required") : std::move(default_value),
                  numeric ? describe_range(spec) : std::string(), std::string(spec.doc),
                  numeric ? describe_plausible(spec) : std::string(), describe_required_by(spec.required_by)});
}
void Describer::field(std::string_view name, double& v, const Spec& spec) { add(name, "number", spec, num(v)); }
void Describer::field(std::string_view name, int& v, const Spec& spec) { add(name, "integer", spec, std::to_string(v)); }
void Describer::field(std::string_view name, bool& v, const Spec& spec) {
  add(name, "bool", spec, v ? "true" : "false");
}
void Describer::field(std::string_view name, std::string& v, const Spec& spec) {
  add(name, spec.or_mapping ? "string or mapping" : "string", spec, v.empty() ? "\"\"" : v);
}
void Describer::field(std::string_view name, std::vector<double>& v, const Spec& spec) {
  std::string d = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) d += ", ";
    d += num(v[i]);
  }
  d += "]";
  add(name, "list of numbers", spec, d);
}
void Describer::field(std::string_view name, std::vector<std::string>& v, const Spec& spec) {
  std::string d = "[";
  for (std::size_t i = 0; i < v.size(); ++i) d += (i ? ", " : "") + v[i];
  add(name, "list of text", spec, d + "]");
}
void Describer::field(std::string_view name, std::optional<double>& v, const Spec& spec) {
  add(name, "number", spec, v ? num(*v) : std::string("not set"));
}
void Describer::enum_field(std::string_view name, std::string& token, std::span<const std::string_view> options,
                           const Spec& spec) {
  add(name, "one of: " + join_tokens(options), spec, token);
}
void Describer::enter(std::string_view name, std::string_view, bool) { path_.push(name); }
void Describer::group_requirement(std::string_view name, bool, std::string_view doc, std::string_view required_by) {
  rows.push_back({path_.at(name), "group", "-", "absent", "", std::string(doc), "", describe_required_by(required_by)});
}

// ---- required_by ----
namespace {
// Calls f(path, tokens) for each "PATH=T1|T2" condition of `required_by`.
template <class F>
void each_condition(std::string_view required_by, F&& f) {
  while (!required_by.empty()) {
    const auto end = required_by.find(';');
    std::string_view c = required_by.substr(0, end);
    required_by = end == std::string_view::npos ? std::string_view{} : required_by.substr(end + 1);
    while (!c.empty() && c.front() == ' ') c.remove_prefix(1);
    while (!c.empty() && c.back() == ' ') c.remove_suffix(1);
    const auto eq = c.find('=');
    if (c.empty() || eq == std::string_view::npos) continue;
    std::vector<std::string_view> tokens;
    for (std::string_view t = c.substr(eq + 1); !t.empty();) {
      const auto bar = t.find('|');
      tokens.push_back(t.substr(0, bar));
      t = bar == std::string_view::npos ? std::string_view{} : t.substr(bar + 1);
    }
    f(c.substr(0, eq), tokens);
  }
}
}  // namespace

std::string describe_required_by(std::string_view required_by) {
  std::string out;
  each_condition(required_by, [&](std::string_view path, const std::vector<std::string_view>& tokens) {
    out += out.empty() ? "required with " : ", or with ";
    out += path;
    for (std::size_t i = 0; i < tokens.size(); ++i) {
      out += i == 0 ? " " : i + 1 == tokens.size() ? " or " : ", ";
      out += tokens[i];
    }
  });
  return out;
}

std::pair<std::string, std::string> required_condition(std::string_view required_by,
                                                       const std::function<std::string(std::string_view)>& choice) {
  std::pair<std::string, std::string> met;
  each_condition(required_by, [&](std::string_view path, const std::vector<std::string_view>& tokens) {
    if (!met.first.empty()) return;
    const std::string chosen = choice(path);
    if (std::find(tokens.begin(), tokens.end(), chosen) != tokens.end()) met = {std::string(path), chosen};
  });
  return met;
}

void RequirementChecker::need(std::string_view name, bool missing, const Spec& spec) {
  if (!missing || spec.required_by.empty()) return;
  const auto [path, token] = required_condition(spec.required_by, choice_);
  if (path.empty()) return;
  throw ConfigError({}, path_.at(name),
                    fmt::format("not given, but required with {} {}{}{}", path, token, spec.doc.empty() ? "" : ": ",
                                spec.doc));
}

void RequirementChecker::group_requirement(std::string_view name, bool present, std::string_view doc,
                                           std::string_view required_by) {
  if (present) return;
  const auto [path, token] = required_condition(required_by, choice_);
  if (path.empty()) return;
  throw ConfigError({}, path_.at(name),
                    fmt::format("missing group, required with {} {}{}{}", path, token, doc.empty() ? "" : ": ", doc));
}

std::string markdown_table(const std::vector<DocRow>& rows) {
  const auto cell = [](const std::string& text) {  // a '|' would end the cell
    std::string out;
    for (char c : text) {
      if (c == '|') out += '\\';
      out += c;
    }
    return out;
  };
  std::string out =
      "| parameter | type | unit | default | valid range | plausible range | meaning |\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows)
    out += fmt::format("| `{}` | {} | {} | {} | {} | {} | {} |\n", r.path, cell(r.type), cell(r.unit),
                       cell(r.required_by.empty() ? r.default_value : r.default_value + "; " + r.required_by),
                       cell(r.range), cell(r.plausible), cell(r.doc));
  return out;
}

}  // namespace trackdyn::schema
