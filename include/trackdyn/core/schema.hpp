#pragma once
// One schema per parameter struct, written once. Each struct has
//     template <class V> void visit(V& v) { v.field("mass_kg", mass_kg, {.unit = "kg", ...}); ... }
// and every archive (YAML reader, validator, --set, docs table, JSON writer) walks that one function.
// Defaults are the members' initialisers; `required` fields have no default and must be given.
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <functional>
#include <memory>

#include "trackdyn/core/error.hpp"

namespace trackdyn::io {
class YamlReader;
class JsonWriter;
}  // namespace trackdyn::io

namespace trackdyn::schema {

class Validator;
class Setter;
class Describer;
class KeyWriter;
class RequirementChecker;

// A schema'd struct behind a type-erased handle, for parameter groups chosen at run time from a
// registry (the contact model's own parameters, ...). Made by io::make_block<T>() (io/param_block.hpp).
class ParamBlock {
 public:
  virtual ~ParamBlock() = default;
  virtual std::unique_ptr<ParamBlock> clone() const = 0;
  virtual void accept(Validator& a) = 0;
  virtual void accept(Setter& a) = 0;
  virtual void accept(Describer& a) = 0;
  virtual void accept(io::YamlReader& a) = 0;
  virtual void accept(io::JsonWriter& a) = 0;
  virtual void accept(KeyWriter& a) = 0;
  virtual void accept(RequirementChecker& a) = 0;
  virtual void check() const = 0;  // the struct's cross-field check, if it has one
};

// One registered option: its token, what it is, and how to make its default parameters.
struct PolyOption {
  std::string_view name;
  std::string_view doc;
  std::function<std::unique_ptr<ParamBlock>()> make_params;
};

// The PolyOptions of a registry (any range of entries with name, doc and make_params).
template <class Entries>
std::vector<PolyOption> poly_options(const Entries& entries) {
  std::vector<PolyOption> o;
  for (const auto& e : entries) o.push_back({e.name, e.doc, e.make_params});
  return o;
}

// The chosen option's token and its parameter block (a group of the same name in files).
struct Poly {
  std::string token;
  std::unique_ptr<ParamBlock> params;
  std::string params_token;  // the option `params` was made for
  Poly() = default;
  explicit Poly(std::string t) : token(std::move(t)) {}
  Poly(const Poly& o) : token(o.token), params(o.params ? o.params->clone() : nullptr), params_token(o.params_token) {}
  Poly& operator=(const Poly& o) {
    if (this != &o) {
      token = o.token;
      params = o.params ? o.params->clone() : nullptr;
      params_token = o.params_token;
    }
    return *this;
  }
  Poly(Poly&&) noexcept = default;
  Poly& operator=(Poly&&) noexcept = default;
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct Spec {
  std::string_view unit = "-";
  std::string_view doc = {};
  double min = -kInf;
  double max = kInf;
  bool min_open = false;  // true: value must be > min, else >= min
  bool max_open = false;  // true: value must be < max, else <= max
  bool required = false;  // true: no default, the file must give it
  // Plausible range: values inside the valid range but outside this one are accepted with a warning
  // (a typo such as mm for m, or a unit slip); `--strict` makes the warning an error.
  double plausible_min = -kInf;
  double plausible_max = kInf;
  bool zero_is_unset = false;  // 0 means "not given" and is never implausible
  // A text field naming a file that may instead hold that file's fields inline (a mapping): readers
  // leave the text empty and the loader reads the mapping (io::YamlReader::inline_mapping).
  bool or_mapping = false;
  // The choices elsewhere (in the file that uses this struct, e.g. a scenario) that make this optional
  // field required: "PATH=TOKEN|TOKEN" conditions joined by "; ", e.g. "contact.model=shear_cells|soft_soil".
  // Not given means 0 (with zero_is_unset), an empty text or an absent value. Shown by the docs tables
  // ("required with contact.model shear_cells or soft_soil") and checked by check_required().
  std::string_view required_by = {};
};

// "required with contact.model shear_cells or soft_soil, or with load_transfer suspension" ("" if none).
std::string describe_required_by(std::string_view required_by);
// The condition of `required_by` that `choice` (the token chosen at a dotted path, "" if none) meets:
// {path, token}, or empty strings when none is met.
std::pair<std::string, std::string> required_condition(std::string_view required_by,
                                                       const std::function<std::string(std::string_view)>& choice);

// A value that is valid but implausible (outside Spec::plausible_min/max), or another non-fatal remark.
struct Warning {
  std::string file, field, message;
  std::string text() const;  // "file: field 'a.b': message"
};

template <class E>
struct Choice {
  std::string_view token;
  E value;
};

// "a number > 0", "a number in [0, 90)", ...
std::string describe_range(const Spec& spec);
// Empty when `value` satisfies spec, else what was expected.
std::string range_violation(double value, const Spec& spec);
// "[0.3, 6]" or "" when the spec gives no plausible range.
std::string describe_plausible(const Spec& spec);
// Empty when `value` is inside the plausible range, else "value 1716 m is outside the plausible range ...".
std::string plausibility_violation(double value, const Spec& spec);

// Passed to a struct's optional `check(const Context&) const` for checks across fields.
class Context {
 public:
  explicit Context(std::string prefix) : prefix_(std::move(prefix)) {}
  [[noreturn]] void fail(std::string_view field, const std::string& problem) const {
    throw ConfigError({}, join(field), problem);
  }
  std::string join(std::string_view field) const {
    return prefix_.empty() ? std::string(field) : prefix_ + "." + std::string(field);
  }

 private:
  std::string prefix_;
};

template <class T>
concept HasCheck = requires(const T& t, const Context& c) { t.check(c); };

// The path element of list item i: "[i]".
inline std::string item_name(std::size_t i) {
  std::string s(1, '[');
  s += std::to_string(i);
  s += ']';
  return s;
}

// Keeps a dotted path while archives descend into groups.
class PathStack {
 public:
  // A name starting with '[' is a list item ("[2]", or "[]" in docs) and joins without a dot:
  // parameters[2].from.
  void push(std::string_view name) {
    sizes_.push_back(path_.size());
    if (!path_.empty() && !name.starts_with('[')) path_ += '.';
    path_ += name;
  }
  void pop() {
    path_.resize(sizes_.back());
    sizes_.pop_back();
  }
  std::string at(std::string_view name) const {
    return path_.empty() ? std::string(name) : path_ + (name.starts_with('[') ? "" : ".") + std::string(name);
  }
  const std::string& current() const { return path_; }
  // Whether `target` is at(name), compared without forming that string.
  bool names(std::string_view name, std::string_view target) const {
    if (path_.empty()) return target == name;
    const std::size_t dot = name.starts_with('[') ? 0 : 1;
    return target.size() == path_.size() + dot + name.size() && target.starts_with(path_) &&
           (dot == 0 || target[path_.size()] == '.') && target.substr(path_.size() + dot) == name;
  }

 private:
  std::string path_;
  std::vector<std::size_t> sizes_;
};

// Mixin giving archives the enum, group and optional-group handling in terms of the
// derived archive's primitive `field` overloads and `enter`/`leave`/`has_group` hooks.
template <class Derived>
class ArchiveBase {
 public:
  template <class E>
  void choice(std::string_view name, E& value, std::initializer_list<Choice<E>> choices, const Spec& spec) {
    std::vector<std::string_view> tokens;
    std::string token;
    for (const auto& c : choices) {
      tokens.push_back(c.token);
      if (c.value == value) token = std::string(c.token);
    }
    self().enum_field(name, token, std::span<const std::string_view>(tokens), spec);
    for (const auto& c : choices)
      if (c.token == token) value = c.value;
  }

  template <class T>
  void group(std::string_view name, T& sub, std::string_view doc = {}) {
    self().enter(name, doc, true);
    sub.visit(self());
    self().fields_done();  // e.g. unknown keys are reported before cross-field checks
    if constexpr (HasCheck<T>) self().check_group(sub);
    self().leave();
  }

  // A selector field `selector` (one of the options' tokens) and the group named by the chosen token
  // holding that option's own parameters (defaults when the group is absent). Describing lists every
  // option's group.
  void poly(std::string_view selector, Poly& p, std::span<const PolyOption> options, const Spec& spec) {
    std::vector<std::string_view> tokens;
    for (const auto& o : options) tokens.push_back(o.name);
    self().enum_field(selector, p.token, std::span<const std::string_view>(tokens), spec);
    if constexpr (std::is_same_v<Derived, Describer>) {
      for (const auto& o : options) {
        auto block = o.make_params();
        self().enter(o.name, o.doc, true);
        block->accept(self());
        self().leave();
      }
    } else {
      const PolyOption* chosen = nullptr;
      for (const auto& o : options)
        if (o.name == p.token) chosen = &o;
      if (!chosen) return;  // enum_field has reported the bad token
      // Another option's group beside the chosen one is a mistake worth its own message.
      for (const auto& o : options)
        if (o.name != chosen->name && self().has_group(o.name, false))
          throw ConfigError({}, self().path().at(o.name),
                            "not used with " + std::string(selector) + " '" + p.token + "' (remove it or change " +
                                std::string(selector) + ")");
      if (!p.params || p.params_token != p.token) {
        p.params = chosen->make_params();
        p.params_token = p.token;
      }
      const bool given = self().has_group(chosen->name, true);
      const std::string where = self().path().at(chosen->name);
      try {
        self().enter(chosen->name, chosen->doc, true);
        p.params->accept(self());
        self().fields_done();
        self().poly_check(*p.params);
        self().leave();
      } catch (const ConfigError& e) {
        if (given) throw;
        throw ConfigError(e.file(), where,
                          "missing: " + std::string(selector) + " '" + p.token + "' needs this group (" + e.problem() + ")");
      }
    }
  }

  // `required_by`: as Spec::required_by, the choices that make the group required.
  template <class T>
  void optional_group(std::string_view name, std::optional<T>& sub, std::string_view doc = {},
                      std::string_view required_by = {}) {
    const bool present = self().has_group(name, sub.has_value());
    if (!required_by.empty()) self().group_requirement(name, present, doc, required_by);
    if (!present) return;
    if (!sub) sub.emplace();
    group(name, *sub, doc);
  }

  // A list of groups (in YAML a sequence of mappings), each item read and checked like a group; an
  // item's fields are named `name[i].field`. Absent: an empty list (a struct's check() may require items).
  template <class T>
  void list(std::string_view name, std::vector<T>& items, std::string_view doc = {}) {
    const std::size_t n = self().begin_list(name, items.size(), doc);
    items.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      self().enter_item(i);
      items[i].visit(self());
      self().fields_done();
      if constexpr (HasCheck<T>) self().check_group(items[i]);
      self().leave_item();
    }
    self().end_list();
  }

 protected:
  // List hooks of archives over in-memory values: the items there are, item i as the group "[i]".
  std::size_t begin_list(std::string_view name, std::size_t n, std::string_view doc) {
    self().enter(name, doc, true);
    return n;
  }
  void enter_item(std::size_t i) { self().enter(item_name(i), {}, true); }
  void leave_item() { self().leave(); }
  void end_list() { self().leave(); }

  template <class T>
  void check_group(const T& sub) {
    sub.check(Context(self().path().current()));
  }
  void fields_done() {}
  void group_requirement(std::string_view, bool, std::string_view, std::string_view) {}
  void poly_check(const ParamBlock& b) {
    try {
      b.check();
    } catch (const ConfigError& e) {
      throw ConfigError(e.file(), self().path().at(e.field()), e.problem());
    }
  }

 private:
  Derived& self() { return static_cast<Derived&>(*this); }
};

// Checks ranges and cross-field rules of an in-memory struct.
class Validator : public ArchiveBase<Validator> {
 public:
  void field(std::string_view name, double& v, const Spec& spec);
  void field(std::string_view name, int& v, const Spec& spec);
  void field(std::string_view name, bool&, const Spec&) { (void)name; }
  void field(std::string_view name, std::string&, const Spec&) { (void)name; }
  void field(std::string_view name, std::vector<double>& v, const Spec& spec);
  void field(std::string_view, std::vector<std::string>&, const Spec&) {}
  void field(std::string_view name, std::optional<double>& v, const Spec& spec) {
    if (v) field(name, *v, spec);
  }
  void enum_field(std::string_view, std::string&, std::span<const std::string_view>, const Spec&) {}
  void enter(std::string_view name, std::string_view, bool) { path_.push(name); }
  void leave() { path_.pop(); }
  bool has_group(std::string_view, bool present) const { return present; }
  const PathStack& path() const { return path_; }

 private:
  PathStack path_;
};

// Collects plausibility warnings of an in-memory struct (values set from the command line, --set).
class PlausibilityChecker : public ArchiveBase<PlausibilityChecker> {
 public:
  void field(std::string_view name, double& v, const Spec& spec);
  void field(std::string_view name, int& v, const Spec& spec) {
    double d = v;
    field(name, d, spec);
  }
  void field(std::string_view name, bool&, const Spec&) { (void)name; }
  void field(std::string_view name, std::string&, const Spec&) { (void)name; }
  void field(std::string_view name, std::vector<double>& v, const Spec& spec) {
    for (double& x : v) field(name, x, spec);
  }
  void field(std::string_view, std::vector<std::string>&, const Spec&) {}
  void field(std::string_view name, std::optional<double>& v, const Spec& spec) {
    if (v) field(name, *v, spec);
  }
  void enum_field(std::string_view, std::string&, std::span<const std::string_view>, const Spec&) {}
  void enter(std::string_view name, std::string_view, bool) { path_.push(name); }
  void leave() { path_.pop(); }
  bool has_group(std::string_view, bool present) const { return present; }
  const PathStack& path() const { return path_; }
  template <class T>
  void check_group(const T&) {}
  std::vector<Warning> warnings;

 private:
  PathStack path_;
};

template <class T>
std::vector<Warning> plausibility_warnings(const T& value, const std::string& prefix = {}) {
  T copy = value;
  PlausibilityChecker c;
  if (!prefix.empty()) c.enter(prefix, {}, true);
  copy.visit(c);
  return c.warnings;
}

// Applies one `dotted.path=value` override (the CLI's --set).
class Setter : public ArchiveBase<Setter> {
 public:
  // collect_paths: also list every path visited in known_paths (for the message when the target is
  // not found; a second visit, so that the usual one forms no strings).
  Setter(std::string target, std::string value, bool collect_paths = false)
      : target_(std::move(target)), value_(std::move(value)), collect_(collect_paths) {}
  void field(std::string_view name, double& v, const Spec& spec);
  void field(std::string_view name, int& v, const Spec& spec);
  void field(std::string_view name, bool& v, const Spec& spec);
  void field(std::string_view name, std::string& v, const Spec& spec);
  void field(std::string_view name, std::vector<double>& v, const Spec& spec);
  void field(std::string_view name, std::vector<std::string>& v, const Spec& spec);
  void field(std::string_view name, std::optional<double>& v, const Spec& spec) {
    double x = v.value_or(0.0);
    const bool was = applied_;
    field(name, x, spec);
    if (applied_ && !was) v = x;
  }
  void enum_field(std::string_view name, std::string& token, std::span<const std::string_view> options,
                  const Spec& spec);
  void enter(std::string_view name, std::string_view, bool) { path_.push(name); }
  void leave() { path_.pop(); }
  bool has_group(std::string_view name, bool present) const;
  const PathStack& path() const { return path_; }
  bool applied() const { return applied_; }
  // Why the value set lies outside its field's plausible range (empty when it does not): the same
  // warning a file's value gets.
  const std::string& plausibility() const { return plausibility_; }
  std::vector<std::string> known_paths;  // collected for the "unknown key" message

 private:
  bool matches(std::string_view name);
  PathStack path_;
  std::string target_, value_, plausibility_;
  bool collect_ = false;
  bool applied_ = false;
};

// Appends the exact values of a struct to `key`: every field in visit order (numbers as their bytes,
// strings and lists with their lengths), group boundaries and the presence of optional groups marked.
// Equal values give equal keys and different values different keys: a cache key for results that the
// values determine, far cheaper to make than a JSON or YAML text. Fields and groups whose dotted path
// is in `skip` (and everything under a skipped group) are left out.
class KeyWriter : public ArchiveBase<KeyWriter> {
 public:
  explicit KeyWriter(std::vector<std::string> skip = {}) : skip_(std::move(skip)) {}
  std::string key;

  void field(std::string_view name, double& v, const Spec&) { keep(name) && raw(v); }
  void field(std::string_view name, int& v, const Spec&) { keep(name) && raw(v); }
  void field(std::string_view name, bool& v, const Spec&) { keep(name) && raw(static_cast<char>(v)); }
  void field(std::string_view name, std::string& v, const Spec&) { keep(name) && text(v); }
  void field(std::string_view name, std::vector<double>& v, const Spec&) {
    if (!keep(name)) return;
    raw(v.size());
    key.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));  // NOLINT: bytes of doubles
  }
  void field(std::string_view name, std::vector<std::string>& v, const Spec&) {
    if (!keep(name)) return;
    raw(v.size());
    for (const auto& x : v) text(x);
  }
  void field(std::string_view name, std::optional<double>& v, const Spec&) {
    if (!keep(name)) return;
    raw(static_cast<char>(v.has_value()));
    if (v) raw(*v);
  }
  void enum_field(std::string_view name, std::string& token, std::span<const std::string_view>, const Spec&) {
    keep(name) && text(token);
  }
  void enter(std::string_view name, std::string_view, bool) {
    if (skipping_ > 0 || skipped(name)) ++skipping_;
    else key += '{';
    path_.push(name);
  }
  void leave() {
    path_.pop();
    if (skipping_ > 0) --skipping_;
    else key += '}';
  }
  std::size_t begin_list(std::string_view name, std::size_t n, std::string_view doc) {
    enter(name, doc, true);
    if (skipping_ == 0) raw(n);
    return n;
  }
  bool has_group(std::string_view, bool present) {
    if (skipping_ == 0) key += present ? '+' : '-';
    return present;
  }
  const PathStack& path() const { return path_; }
  template <class T>
  void check_group(const T&) {}
  void poly_check(const ParamBlock&) {}

 private:
  template <class T>
  bool raw(const T& v) {
    key.append(reinterpret_cast<const char*>(&v), sizeof v);  // NOLINT: the value's bytes
    return true;
  }
  bool text(const std::string& v) {
    raw(v.size());
    key += v;
    return true;
  }
  // Whether `name` at the current path is in the skip list.
  bool skipped(std::string_view name) const {
    for (const auto& s : skip_)
      if (path_.names(name, s)) return true;
    return false;
  }
  bool keep(std::string_view name) const { return skipping_ == 0 && !skipped(name); }
  std::vector<std::string> skip_;
  PathStack path_;
  int skipping_ = 0;
};

// The KeyWriter key of a struct (copied: visiting takes a mutable struct).
template <class T>
void append_key(const T& value, KeyWriter& w) {
  T copy = value;
  copy.visit(w);
}

// One row of the parameter table in docs/ (and `trackdyn schema`).
struct DocRow {
  std::string path, type, unit, default_value, range, doc;
  std::string plausible = {};  // plausible range (warning outside), empty when none
  std::string required_by = {};  // describe_required_by(Spec::required_by): when an optional field is required
};

class Describer : public ArchiveBase<Describer> {
 public:
  void field(std::string_view name, double& v, const Spec& spec);
  void field(std::string_view name, int& v, const Spec& spec);
  void field(std::string_view name, bool& v, const Spec& spec);
  void field(std::string_view name, std::string& v, const Spec& spec);
  void field(std::string_view name, std::vector<double>& v, const Spec& spec);
  void field(std::string_view name, std::vector<std::string>& v, const Spec& spec);
  void field(std::string_view name, std::optional<double>& v, const Spec& spec);
  void enum_field(std::string_view name, std::string& token, std::span<const std::string_view> options,
                  const Spec& spec);
  void enter(std::string_view name, std::string_view doc, bool);
  // A list is described by one item with defaults, its fields named `name[].field`.
  std::size_t begin_list(std::string_view name, std::size_t, std::string_view doc) {
    enter(name, doc, true);
    return 1;
  }
  void enter_item(std::size_t) { enter("[]", {}, true); }
  void leave() { path_.pop(); }
  bool has_group(std::string_view, bool) const { return true; }
  const PathStack& path() const { return path_; }
  template <class T>
  void check_group(const T&) {}  // describing never validates
  void poly_check(const ParamBlock&) {}
  // An optional group that some choices make required gets a row of its own.
  void group_requirement(std::string_view name, bool, std::string_view doc, std::string_view required_by);
  std::vector<DocRow> rows;

 private:
  void add(std::string_view name, std::string type, const Spec& spec, std::string default_value);
  PathStack path_;
};

// Checks Spec::required_by (and optional groups' required_by) of an in-memory struct: an optional field
// or group that the choices made elsewhere require must be given. `choice(path)` is the token chosen at
// a dotted path of the using file ("" if none). The first one missing is a ConfigError naming its path
// and the choice that requires it.
class RequirementChecker : public ArchiveBase<RequirementChecker> {
 public:
  explicit RequirementChecker(std::function<std::string(std::string_view)> choice) : choice_(std::move(choice)) {}
  void field(std::string_view name, double& v, const Spec& spec) { need(name, v == 0.0 || std::isnan(v), spec); }
  void field(std::string_view name, int& v, const Spec& spec) { need(name, v == 0, spec); }
  void field(std::string_view, bool&, const Spec&) {}
  void field(std::string_view name, std::string& v, const Spec& spec) { need(name, v.empty(), spec); }
  void field(std::string_view name, std::vector<double>& v, const Spec& spec) { need(name, v.empty(), spec); }
  void field(std::string_view name, std::vector<std::string>& v, const Spec& spec) { need(name, v.empty(), spec); }
  void field(std::string_view name, std::optional<double>& v, const Spec& spec) { need(name, !v, spec); }
  void enum_field(std::string_view, std::string&, std::span<const std::string_view>, const Spec&) {}
  void enter(std::string_view name, std::string_view, bool) { path_.push(name); }
  void leave() { path_.pop(); }
  bool has_group(std::string_view, bool present) const { return present; }
  const PathStack& path() const { return path_; }
  template <class T>
  void check_group(const T&) {}
  void poly_check(const ParamBlock&) {}
  void group_requirement(std::string_view name, bool present, std::string_view doc, std::string_view required_by);

 private:
  void need(std::string_view name, bool missing, const Spec& spec);
  std::function<std::string(std::string_view)> choice_;
  PathStack path_;
};

// RequirementChecker over `value`, its paths under `prefix` (e.g. "vehicle").
template <class T>
void check_required(const T& value, const std::string& prefix,
                    const std::function<std::string(std::string_view)>& choice) {
  T copy = value;
  RequirementChecker c(choice);
  if (!prefix.empty()) c.enter(prefix, {}, true);
  copy.visit(c);
}

template <class T>
void validate(const T& value) {
  T copy = value;  // visit() is non-const by design (one function for read and write)
  Validator v;
  copy.visit(v);
  if constexpr (HasCheck<T>) copy.check(Context({}));
}

// The start of the problem set_field reports for a path the struct does not have (front ends that
// must tell an unknown path from a bad value, e.g. a sweep, test for it).
inline constexpr std::string_view kNoSuchParameter = "no such parameter";

// Levenshtein distance (for "did you mean" hints).
std::size_t edit_distance(std::string_view a, std::string_view b);
// The "did you mean" of a mistyped dotted path among `known`: the paths ending in the same last part
// (cog.height_m -> vehicle.cog.height_m), else those it begins (a unit left off: yaw_rate ->
// yaw_rate_radps), else the closest by edit distance (at most 2, or a fifth of
// the path's length: vehicle.cog.heigth_m -> vehicle.cog.height_m). Empty when none is close; else
// "vehicle.cog.height_m" or "a, b" (at most 4). One rule for --set, study files and Python overrides.
std::string suggest(std::string_view path, const std::vector<std::string>& known);
// The problem for an unknown override path: "no such parameter (did you mean X?; every parameter:
// `where`)", `where` telling how to list them (e.g. "trackdyn schema scenario --model planar").
std::string no_such_parameter(std::string_view path, const std::vector<std::string>& known, std::string_view where);

// Applies `path=value`; throws ConfigError naming the path if unknown or invalid. Returns why the value
// is implausible (outside the field's plausible range), empty if it is not.
template <class T>
std::string set_field(T& value, const std::string& path, const std::string& text) {
  Setter s(path, text);
  value.visit(s);
  if (!s.applied()) {
    T copy = value;
    Setter c(path, text, true);
    copy.visit(c);
    throw ConfigError({}, path, no_such_parameter(path, c.known_paths, "trackdyn schema"));
  }
  validate(value);
  return s.plausibility();
}

template <class T>
std::vector<DocRow> describe() {
  T value{};
  Describer d;
  value.visit(d);
  return d.rows;
}

std::string markdown_table(const std::vector<DocRow>& rows);

}  // namespace trackdyn::schema
