#include "trackdyn/io/yaml.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <set>

namespace trackdyn::io {

namespace {
struct Level {
  YAML::Node node;  // Null when the group is absent from the file
  std::set<std::string> used;
};

// Levenshtein distance for "did you mean" hints on unknown keys.
std::size_t edit_distance(const std::string& a, const std::string& b) {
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

std::string scalar_text(const YAML::Node& n) { return n.IsScalar() ? n.Scalar() : std::string("<") + (n.IsSequence() ? "list" : "mapping") + ">"; }

double to_double(const YAML::Node& n, const std::string& path, const schema::Spec& spec) {
  if (!n.IsScalar()) throw ConfigError({}, path, "expected a number, got " + scalar_text(n));
  const std::string& s = n.Scalar();
  double v = 0.0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v))
    throw ConfigError({}, path, "expected a number, got '" + s + "'");
  if (auto why = schema::range_violation(v, spec); !why.empty()) throw ConfigError({}, path, why);
  return v;
}
}  // namespace

struct YamlReader::Impl {
  std::string label;
  std::vector<Level> stack;
  schema::PathStack path;
  std::set<std::string> root_allowed;

  Level& top() { return stack.back(); }
  // The value node for `name` in the current mapping (Null-typed when absent).
  YAML::Node get(std::string_view name) {
    Level& l = top();
    if (!l.node || !l.node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    l.used.insert(std::string(name));
    const YAML::Node& map = l.node;  // const access never inserts keys
    return map[std::string(name)];
  }
  bool present(const YAML::Node& n) const { return n.IsDefined() && !n.IsNull(); }
  void check_unknown(const Level& l) {
    if (!l.node || !l.node.IsMap()) return;
    for (const auto& kv : l.node) {
      const std::string key = kv.first.as<std::string>();
      if (l.used.count(key) || (stack.size() == 1 && root_allowed.count(key))) continue;
      std::string hint;
      std::size_t best = 3;
      for (const auto& k : l.used)
        if (auto d = edit_distance(key, k); d < best) best = d, hint = k;
      throw ConfigError({}, path.at(key), "unknown field" + (hint.empty() ? std::string() : " (did you mean '" + hint + "'?)"));
    }
  }
};

YamlReader::YamlReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
YamlReader::YamlReader(YamlReader&&) noexcept = default;
YamlReader& YamlReader::operator=(YamlReader&&) noexcept = default;
YamlReader::~YamlReader() = default;

static std::unique_ptr<YamlReader::Impl> make_impl(YAML::Node root, const std::string& label) {
  if (root.IsNull() || !root.IsDefined()) throw ConfigError(label, {}, "the document is empty");
  if (!root.IsMap()) throw ConfigError(label, {}, "expected a mapping of fields at the top level");
  auto impl = std::make_unique<YamlReader::Impl>();
  impl->label = label;
  impl->stack.push_back({root, {}});
  return impl;
}

YamlReader YamlReader::from_file(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path, {}, "cannot open file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, {}, fmt::format("not valid YAML (line {}, column {}): {}", e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  return YamlReader(make_impl(root, path));
}

YamlReader YamlReader::from_string(const std::string& text, const std::string& label) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(label, {}, fmt::format("not valid YAML (line {}, column {}): {}", e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  return YamlReader(make_impl(root, label));
}

const std::string& YamlReader::label() const { return impl_->label; }
const schema::PathStack& YamlReader::path() const { return impl_->path; }

bool YamlReader::has_key(const std::string& key) const {
  const auto& root = impl_->stack.front().node;
  return root[key].IsDefined() && !root[key].IsNull();
}
std::string YamlReader::scalar(const std::string& key, const std::string& fallback) const {
  const YAML::Node& root = impl_->stack.front().node;
  const auto n = root[key];
  if (!n.IsDefined() || n.IsNull()) return fallback;
  if (!n.IsScalar()) throw ConfigError(impl_->label, key, "expected a text value");
  return n.Scalar();
}
void YamlReader::allow_root_key(const std::string& key) { impl_->root_allowed.insert(key); }
void YamlReader::finish_root() {
  try {
    impl_->check_unknown(impl_->stack.front());
  } catch (const ConfigError& e) {
    throw e.with_file(impl_->label);
  }
}

void YamlReader::field(std::string_view name, double& v, const schema::Spec& spec) {
  const auto n = impl_->get(name);
  const std::string p = impl_->path.at(name);
  if (!impl_->present(n)) {
    if (spec.required) throw ConfigError({}, p, "missing required field (" + std::string(spec.doc) + ")");
    return;
  }
  v = to_double(n, p, spec);
}

void YamlReader::field(std::string_view name, int& v, const schema::Spec& spec) {
  const auto n = impl_->get(name);
  const std::string p = impl_->path.at(name);
  if (!impl_->present(n)) {
    if (spec.required) throw ConfigError({}, p, "missing required field (" + std::string(spec.doc) + ")");
    return;
  }
  const double d = to_double(n, p, spec);
  if (d != std::floor(d) || std::abs(d) > 1e9) throw ConfigError({}, p, "expected an integer, got '" + n.Scalar() + "'");
  v = static_cast<int>(d);
}

void YamlReader::field(std::string_view name, bool& v, const schema::Spec& spec) {
  const auto n = impl_->get(name);
  const std::string p = impl_->path.at(name);
  if (!impl_->present(n)) {
    if (spec.required) throw ConfigError({}, p, "missing required field");
    return;
  }
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  if (s == "true") v = true;
  else if (s == "false") v = false;
  else throw ConfigError({}, p, "expected true or false, got '" + scalar_text(n) + "'");
}

void YamlReader::field(std::string_view name, std::string& v, const schema::Spec& spec) {
  const auto n = impl_->get(name);
  const std::string p = impl_->path.at(name);
  if (!impl_->present(n)) {
    if (spec.required) throw ConfigError({}, p, "missing required field");
    return;
  }
  if (!n.IsScalar()) throw ConfigError({}, p, "expected text, got " + scalar_text(n));
  v = n.Scalar();
}

void YamlReader::field(std::string_view name, std::vector<double>& v, const schema::Spec& spec) {
  const auto n = impl_->get(name);
  const std::string p = impl_->path.at(name);
  if (!impl_->present(n)) {
    if (spec.required) throw ConfigError({}, p, "missing required field");
    return;
  }
  if (!n.IsSequence()) throw ConfigError({}, p, "expected a list of numbers, got " + scalar_text(n));
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(to_double(n[i], fmt::format("{}[{}]", p, i), spec));
  v = std::move(out);
}

void YamlReader::field(std::string_view name, std::optional<double>& v, const schema::Spec& spec) {
  const auto n = impl_->get(name);
  if (!impl_->present(n)) return;
  v = to_double(n, impl_->path.at(name), spec);
}

void YamlReader::enum_field(std::string_view name, std::string& token, std::span<const std::string_view> options,
                            const schema::Spec& spec) {
  const auto n = impl_->get(name);
  const std::string p = impl_->path.at(name);
  if (!impl_->present(n)) {
    if (spec.required) throw ConfigError({}, p, "missing required field");
    return;
  }
  const std::string s = n.IsScalar() ? n.Scalar() : scalar_text(n);
  for (auto o : options)
    if (o == s) {
      token = s;
      return;
    }
  std::string list;
  for (auto o : options) list += (list.empty() ? "" : ", ") + std::string(o);
  throw ConfigError({}, p, "expected one of " + list + ", got '" + s + "'");
}

void YamlReader::enter(std::string_view name, std::string_view, bool) {
  const auto n = impl_->get(name);
  const std::string p = impl_->path.at(name);
  if (impl_->present(n) && !n.IsMap()) throw ConfigError({}, p, "expected a mapping of fields, got " + scalar_text(n));
  impl_->path.push(name);
  impl_->stack.push_back({impl_->present(n) ? n : YAML::Node(YAML::NodeType::Undefined), {}});
}

void YamlReader::fields_done() { impl_->check_unknown(impl_->top()); }

void YamlReader::leave() {
  impl_->stack.pop_back();
  impl_->path.pop();
}

bool YamlReader::has_group(std::string_view name, bool) const {
  const auto& l = impl_->stack.back();
  if (!l.node || !l.node.IsMap()) return false;
  const YAML::Node& map = l.node;
  const auto n = map[std::string(name)];
  const bool present = n.IsDefined() && !n.IsNull();
  if (present) const_cast<Level&>(l).used.insert(std::string(name));
  return present;
}

}  // namespace trackdyn::io
