#pragma once
// Reads any schema'd struct from YAML: unknown keys, missing required fields, wrong types and
// out-of-range values all throw ConfigError naming the file and the dotted field path.
// Input hygiene (docs/architecture.md, "Limits and guards"): files above LoadPolicy::max_file_bytes
// are refused before parsing; a directory, a missing or unreadable file is an UnreadableFile error;
// duplicate keys and a second document are errors naming both lines; an unterminated quoted string is a
// YAML syntax error with its line and column. Values outside a field's plausible range are warnings
// (collected, passed to LoadPolicy::on_warning), errors when LoadPolicy::strict is set.
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "trackdyn/core/schema.hpp"
#include "trackdyn/io/cache.hpp"
#include "trackdyn/io/document.hpp"

namespace trackdyn::io {

inline constexpr std::size_t kDefaultMaxYamlBytes = std::size_t{1} << 20;  // 1 MiB

struct LoadPolicy {
  std::size_t max_file_bytes = kDefaultMaxYamlBytes;  // larger files (and strings) are refused unread
  bool strict = false;                                 // plausibility warnings become ConfigErrors
  std::string strict_switch = "--strict";              // how the user asked for `strict` (named in errors)
  std::function<void(const schema::Warning&)> on_warning;  // called for every warning (e.g. print it)
};
// The process-wide policy (the CLI sets it from --strict and --max-yaml-bytes).
LoadPolicy& load_policy();

// Collects every plausibility warning reported on this thread while it is alive: values of files
// (also of a file read before from io/cache.hpp's caches, whose LoadPolicy::on_warning is not
// repeated) and of overrides. Collectors nest; each receives every warning once. A strict collector
// makes warnings on this thread ConfigErrors while it lives, as LoadPolicy::strict does for the
// process (Python's strict=True); `strict_switch` is how the caller asked for it, named in the errors.
// Create and destroy on the same thread, innermost first.
class WarningCollector {
 public:
  explicit WarningCollector(bool strict = false, std::string strict_switch = "strict mode");
  ~WarningCollector();
  WarningCollector(const WarningCollector&) = delete;
  WarningCollector& operator=(const WarningCollector&) = delete;
  const std::vector<schema::Warning>& warnings() const { return warnings_; }
  // Passes `w` to every collector alive on this thread (each keeps one copy of a warning's text).
  static void report(const schema::Warning& w);

 private:
  bool strict_;
  std::string strict_switch_;
  std::vector<schema::Warning> warnings_;
  friend bool strict_loading();
  friend std::string strict_error_suffix();
};
// LoadPolicy::strict, or a strict WarningCollector alive on this thread: warnings are errors.
bool strict_loading();
// ", an error with S": S names the switch that made warnings errors (the innermost strict collector's,
// e.g. Python's "strict=True", else LoadPolicy::strict_switch, the CLI's "--strict").
std::string strict_error_suffix();
// One plausibility warning `w` of a value read or given: a ConfigError (with strict_error_suffix())
// while strict_loading(), else passed to every WarningCollector of this thread and, if `print`, to
// LoadPolicy::on_warning.
void report_warning(const schema::Warning& w, bool print = true);

// A path that cannot be read as a file: missing, a directory, unreadable, too large. file() is the path.
class UnreadableFile : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

// Runs `load()` (which loads a file named in `referrer`'s field `field`); an UnreadableFile becomes a
// ConfigError naming the referring file and the field, e.g. "scenario.yaml: field 'vehicle': cannot
// read 'tanks/': is a directory". Errors inside the referenced file keep naming that file.
template <class F>
auto referenced(const std::string& referrer, const std::string& field, F&& load) -> decltype(load()) {
  try {
    return load();
  } catch (const UnreadableFile& e) {
    throw ConfigError(referrer, field, "cannot read '" + e.file() + "': " + e.problem());
  }
}

class YamlReader : public schema::ArchiveBase<YamlReader> {
 public:
  // `label` names the source in messages (normally the file path). Both apply load_policy().
  // from_file parses a file once per thread while an io::CacheScope is alive (io/cache.hpp): later
  // readers of it share the parsed document (a file changed since is parsed again), and its plausibility
  // warnings are reported on the first read only.
  static YamlReader from_file(const std::string& path);
  static YamlReader from_string(const std::string& text, const std::string& label);
  // The document's file, or its text in memory, named by its label.
  static YamlReader open(const Document& doc);
  YamlReader(YamlReader&&) noexcept;
  YamlReader& operator=(YamlReader&&) noexcept;
  ~YamlReader();

  // Reads the document root (or the mapping under `key` when given) into `value`, then validates it.
  template <class T>
  void read(T& value, const std::string& key = {}) {
    try {
      if (!key.empty()) enter(key, {}, true);
      value.visit(*this);
      if (key.empty()) finish_root();
      else fields_done();
      if constexpr (schema::HasCheck<T>) check_group(value);
      if (!key.empty()) leave();
    } catch (const ConfigError& e) {
      throw e.with_file(label());
    }
  }
  // True when the root mapping has `key`.
  bool has_key(const std::string& key) const;
  // The scalar string under root `key`, or `fallback`.
  std::string scalar(const std::string& key, const std::string& fallback = {}) const;
  // The mapping under root `key` as a reader of its own: messages name this document and the fields
  // as `key.<field>`. nullopt when the key is absent or holds a scalar (a file name: Spec::or_mapping).
  std::optional<YamlReader> inline_mapping(const std::string& key) const;
  // Declares a root key as known, for documents that hold more than one struct.
  void allow_root_key(const std::string& key);
  void finish_root();
  const std::string& label() const;
  // Non-empty for a file's reader while an io::CacheScope is alive: the file (path, size, modification
  // time) and the load policy, which determine what reading its root gives (load_yaml keeps that).
  const std::string& cache_identity() const;
  // Plausibility warnings met so far (each also passed to load_policy().on_warning).
  const std::vector<schema::Warning>& warnings() const;

  void field(std::string_view name, double& v, const schema::Spec& spec);
  void field(std::string_view name, int& v, const schema::Spec& spec);
  void field(std::string_view name, bool& v, const schema::Spec& spec);
  void field(std::string_view name, std::string& v, const schema::Spec& spec);
  void field(std::string_view name, std::vector<double>& v, const schema::Spec& spec);
  void field(std::string_view name, std::vector<std::string>& v, const schema::Spec& spec);
  void field(std::string_view name, std::optional<double>& v, const schema::Spec& spec);
  void enum_field(std::string_view name, std::string& token, std::span<const std::string_view> options,
                  const schema::Spec& spec);
  void enter(std::string_view name, std::string_view doc, bool);
  void leave();
  void fields_done();  // unknown keys of the current mapping
  std::size_t begin_list(std::string_view name, std::size_t, std::string_view);  // the number of items given
  void enter_item(std::size_t i);
  void leave_item();
  void end_list();
  bool has_group(std::string_view name, bool present) const;
  const schema::PathStack& path() const;

  struct Impl;  // yaml-cpp stays out of the public headers

 private:
  explicit YamlReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// An override's value outside its field's plausible range, as a file's value: an error under
// LoadPolicy::strict, else passed to LoadPolicy::on_warning (once per file and field while an
// io::CacheScope is alive: a sweep's cases do not repeat it) and appended to `warnings` if given.
void report_override_warning(const std::string& label, const std::string& path, const std::string& why,
                             std::vector<schema::Warning>* warnings);

// Reads a struct from `reader`, applies `key=value` overrides, validates. Throws ConfigError.
// While an io::CacheScope is alive, a file's root is read into T once (many cases of a sweep differ in
// their overrides only, which apply to the struct afterwards).
template <class T>
T load_yaml(YamlReader& reader, const std::vector<std::string>& overrides = {},
            std::vector<schema::Warning>* warnings = nullptr) {
  const auto read = [&] {
    T v{};
    reader.read(v);
    return v;
  };
  T value;
  if (warnings || reader.cache_identity().empty()) {
    value = read();
  } else {
    // The warnings of the read are kept with the struct: a case that finds it in the cache reports
    // them to its WarningCollector too.
    bool fresh = false;
    auto hit = cached<std::pair<T, std::vector<schema::Warning>>>(reader.cache_identity(), [&] {
      fresh = true;
      T v = read();
      return std::pair<T, std::vector<schema::Warning>>(std::move(v), reader.warnings());
    });
    if (!fresh)
      for (const auto& w : hit.second) WarningCollector::report(w);
    value = std::move(hit.first);
  }
  if (warnings) warnings->insert(warnings->end(), reader.warnings().begin(), reader.warnings().end());
  for (const auto& kv : overrides) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw ConfigError("--set", kv, "expected key=value");
    std::string implausible;
    try {
      implausible = schema::set_field(value, kv.substr(0, eq), kv.substr(eq + 1));
    } catch (const ConfigError& e) {
      throw e.with_file(reader.label() + " (--set)");
    }
    if (!implausible.empty()) report_override_warning(reader.label(), kv.substr(0, eq), implausible, warnings);
  }
  return value;
}

// The same from a document (a file path converts to one). Throws ConfigError.
template <class T>
T load_yaml_file(const Document& doc, const std::vector<std::string>& overrides = {},
                 std::vector<schema::Warning>* warnings = nullptr) {
  auto reader = YamlReader::open(doc);
  return load_yaml<T>(reader, overrides, warnings);
}

}  // namespace trackdyn::io
