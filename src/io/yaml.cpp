#include "trackdyn/io/yaml.hpp"

#include "trackdyn/io/cache.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace trackdyn::io {

namespace {
struct Level {
  YAML::Node node;  // Null when the group is absent from the file
  std::set<std::string> used;
};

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

LoadPolicy& load_policy() {
  static LoadPolicy policy;
  return policy;
}

namespace {
std::vector<WarningCollector*>& collectors() {
  thread_local std::vector<WarningCollector*> stack;
  return stack;
}
}  // namespace

WarningCollector::WarningCollector(bool strict, std::string strict_switch)
    : strict_(strict), strict_switch_(std::move(strict_switch)) {
  collectors().push_back(this);
}
WarningCollector::~WarningCollector() {
  auto& s = collectors();
  if (const auto it = std::find(s.begin(), s.end(), this); it != s.end()) s.erase(it);
}
void WarningCollector::report(const schema::Warning& w) {
  const std::string text = w.text();
  for (auto* c : collectors())
    if (std::none_of(c->warnings_.begin(), c->warnings_.end(), [&](const schema::Warning& x) { return x.text() == text; }))
      c->warnings_.push_back(w);
}
bool strict_loading() {
  if (load_policy().strict) return true;
  const auto& s = collectors();
  return std::any_of(s.begin(), s.end(), [](const WarningCollector* c) { return c->strict_; });
}
std::string strict_error_suffix() {
  const auto& s = collectors();
  for (auto it = s.rbegin(); it != s.rend(); ++it)
    if ((*it)->strict_) return ", an error with " + (*it)->strict_switch_;
  return ", an error with " + load_policy().strict_switch;
}
void report_warning(const schema::Warning& w, bool print) {
  if (strict_loading()) throw ConfigError(w.file, w.field, w.message + strict_error_suffix());
  WarningCollector::report(w);
  if (print && load_policy().on_warning) load_policy().on_warning(w);
}

namespace {
std::string syntax_error(const YAML::Mark& m, const std::string& what) {
  if (m.line < 0) return "not valid YAML: " + what;
  return fmt::format("not valid YAML (line {}, column {}): {}", m.line + 1, m.column + 1, what);
}

// yaml-cpp ends a quoted scalar at the end of the stream without complaint, so an unterminated quote
// swallows the rest of the file. A quoted scalar must find its closing quote in the raw text.
bool quote_closed(const std::string& text, std::size_t pos) {
  if (pos >= text.size()) return true;
  const char q = text[pos];
  if (q != '"' && q != '\'') return true;  // plain or block scalar
  for (std::size_t i = pos + 1; i < text.size(); ++i) {
    if (q == '"' && text[i] == '\\') {
      ++i;
      continue;
    }
    if (text[i] == q) {
      if (q == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {  // '' is an escaped quote
        ++i;
        continue;
      }
      return true;
    }
  }
  return false;
}

std::string key_path(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

// Duplicate keys (yaml-cpp keeps the first silently), unterminated quotes, nesting deeper than 64
// levels, and documents that expand to more than kMaxNodes values are all rejected here. Aliases
// (`*name`) are expanded where they stand, so a file of a few lines with aliases of aliases would
// expand exponentially (a "billion laughs"): the count stops the walk at the first kMaxNodes + 1
// values, long before it takes time or memory.
constexpr std::size_t kMaxNodes = 1000000;

void check_tree(const YAML::Node& n, const std::string& text, const std::string& label, const std::string& path,
                int depth, std::size_t& nodes) {
  if (depth > 64) throw ConfigError(label, path, "nested more than 64 levels deep");
  if (++nodes > kMaxNodes)
    throw ConfigError(label, path,
                      fmt::format("the document expands to more than {} values (aliases of aliases?): give the values "
                                  "themselves", kMaxNodes));
  if (n.IsScalar()) {
    const auto m = n.Mark();
    if (n.Tag() == "!" && m.pos >= 0 && !quote_closed(text, static_cast<std::size_t>(m.pos)))
      throw ConfigError(label, path, syntax_error(m, "unterminated quoted string (no closing quote before the end of the file)"));
    return;
  }
  if (n.IsSequence()) {
    std::size_t i = 0;
    for (const auto& e : n) check_tree(e, text, label, fmt::format("{}[{}]", path, i++), depth + 1, nodes);
    return;
  }
  if (!n.IsMap()) return;
  std::map<std::string, YAML::Mark> seen;
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) throw ConfigError(label, path, syntax_error(kv.first.Mark(), "expected a plain text key"));
    check_tree(kv.first, text, label, path, depth + 1, nodes);
    const std::string key = kv.first.Scalar();
    const auto [it, fresh] = seen.emplace(key, kv.first.Mark());
    if (!fresh)
      throw ConfigError(label, key_path(path, key),
                        fmt::format("duplicate key: given on line {} and again on line {} (give it once)",
                                    it->second.line + 1, kv.first.Mark().line + 1));
    check_tree(kv.second, text, label, key_path(path, key), depth + 1, nodes);
  }
}

// Document markers are '---' or '...' at the start of a line, followed by a blank or the line end (they
// cannot occur there inside a scalar). One leading '---' opens the document; a '---' after content, or
// content after '...', starts a second document. Returns its 1-based line, 0 when there is none.
int second_document_line(const std::string& text) {
  bool content = false, ended = false;
  int line = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const auto eol = text.find('\n', pos);
    const std::string_view l(text.data() + pos, (eol == std::string::npos ? text.size() : eol) - pos);
    ++line;
    const auto marker = [&](std::string_view m) {
      return l.substr(0, 3) == m && (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    };
    const auto first = l.find_first_not_of(" \t\r");
    const bool blank = first == std::string_view::npos || l[first] == '#';
    if (marker("---")) {
      if (content || ended) return line;
      const auto rest = l.substr(3).find_first_not_of(" \t\r");
      if (rest != std::string_view::npos && l[3 + rest] != '#') content = true;  // "--- value"
    } else if (marker("...")) {
      ended = content || ended;
    } else if (!blank && !(l[0] == '%' && !content)) {  // a directive may precede the document
      if (ended) return line;
      content = true;
    }
    if (eol == std::string::npos) break;
    pos = eol + 1;
  }
  return 0;
}

YAML::Node parse_document(const std::string& text, const std::string& label) {
  if (text.size() > load_policy().max_file_bytes)
    throw UnreadableFile(label, {},
                         fmt::format("{} bytes is above the size limit of {} bytes for a YAML input (--max-yaml-bytes)",
                                     text.size(), load_policy().max_file_bytes));
  if (const int line = second_document_line(text); line > 0)
    throw ConfigError(label, {},
                      fmt::format("a second YAML document starts on line {} (one document per file; remove the '---' "
                                  "or '...' marker)",
                                  line));
  YAML::Node root;
  try {
    root = YAML::Load(text);  // not LoadAll: yaml-cpp 0.7 loops forever on a stray ',' there (its issue #1040)
  } catch (const YAML::Exception& e) {
    throw ConfigError(label, {}, syntax_error(e.mark, e.msg));
  }
  std::size_t nodes = 0;
  check_tree(root, text, label, {}, 0, nodes);
  return root;
}

// Reads a whole file without handing the path to yaml-cpp (whose stream reader throws a bare
// basic_filebuf error on a directory and leaks on that path).
std::string read_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw UnreadableFile(path, {}, "no such file");
  if (fs::is_directory(st)) throw UnreadableFile(path, {}, "is a directory, expected a YAML file");
  if (!fs::is_regular_file(st)) throw UnreadableFile(path, {}, "is not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw UnreadableFile(path, {}, "cannot read its size (" + ec.message() + ")");
  if (size > load_policy().max_file_bytes)
    throw UnreadableFile(path, {},
                         fmt::format("{} bytes is above the size limit of {} bytes for a YAML file (--max-yaml-bytes)",
                                     size, load_policy().max_file_bytes));
  std::ifstream f(path, std::ios::binary);
  if (!f) throw UnreadableFile(path, {}, "cannot open file (permission denied?)");
  std::string text(static_cast<std::size_t>(size), '\0');
  f.read(text.data(), static_cast<std::streamsize>(size));
  if (f.bad() || static_cast<std::uintmax_t>(f.gcount()) != size) throw UnreadableFile(path, {}, "cannot read file");
  return text;
}
}  // namespace

struct YamlReader::Impl {
  std::string label;
  std::vector<Level> stack;
  schema::PathStack path;
  std::set<std::string> root_allowed;
  std::vector<schema::Warning> warnings;
  bool reported = false;  // a document read before (cached): its warnings were passed on already
  std::string cache_identity;  // see YamlReader::cache_identity()

  void plausible(double v, const std::string& p, const schema::Spec& spec) {
    auto why = schema::plausibility_violation(v, spec);
    if (why.empty()) return;
    if (strict_loading()) throw ConfigError({}, p, why + strict_error_suffix());
    schema::Warning w{label, p, why};
    report_warning(w, !reported);
    warnings.push_back(std::move(w));
  }
  double number(const YAML::Node& n, const std::string& p, const schema::Spec& spec) {
    const double v = to_double(n, p, spec);
    plausible(v, p, spec);
    return v;
  }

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
  // The sequence under `name` (at most 100 000 `what`), or nullopt when absent (and not required).
  std::optional<YAML::Node> list(std::string_view name, const schema::Spec& spec, std::string_view what, std::string& p) {
    const auto n = get(name);
    p = path.at(name);
    if (!present(n)) {
      if (spec.required) throw ConfigError({}, p, "missing required field");
      return std::nullopt;
    }
    if (!n.IsSequence()) throw ConfigError({}, p, fmt::format("expected a list of {}, got {}", what, scalar_text(n)));
    if (n.size() > 100000) throw ConfigError({}, p, fmt::format("expected at most 100000 {}, got {}", what, n.size()));
    return n;
  }
  void check_unknown(const Level& l) {
    if (!l.node || !l.node.IsMap()) return;
    for (const auto& kv : l.node) {
      const std::string key = kv.first.as<std::string>();
      if (l.used.count(key) || (stack.size() == 1 && root_allowed.count(key))) continue;
      std::string hint;
      std::size_t best = 3;
      for (const auto& k : l.used)
        if (auto d = schema::edit_distance(key, k); d < best) best = d, hint = k;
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

namespace {
// Documents parsed by this thread while io::CacheScope is alive (per thread: yaml-cpp nodes are not
// shared between threads). Keyed by path; an entry holds the file's size and modification time.
struct ParsedFile {
  std::uintmax_t size = 0;
  std::filesystem::file_time_type mtime;
  YAML::Node root;
};
struct ParsedFiles {
  unsigned long generation = 0;
  std::map<std::string, ParsedFile> files;
};
ParsedFiles& parsed_files() {
  thread_local ParsedFiles cache;
  return cache;
}
}  // namespace

YamlReader YamlReader::from_file(const std::string& path) {
  if (!cache_active()) return YamlReader(make_impl(parse_document(read_file(path), path), path));
  auto& cache = parsed_files();
  if (const auto g = cache_generation(); cache.generation != g) {  // kept in an earlier scope: stale
    cache.files.clear();
    cache.generation = g;
  }
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  const auto mtime = ec ? std::filesystem::file_time_type() : std::filesystem::last_write_time(path, ec);
  const auto identity = [&] {
    return fmt::format("{}\n{}\n{}\n{}{}", path, size, mtime.time_since_epoch().count(), strict_loading() ? 's' : '-',
                       load_policy().max_file_bytes);
  };
  if (const auto it = cache.files.find(path); !ec && it != cache.files.end() && it->second.size == size &&
                                                it->second.mtime == mtime) {
    auto impl = make_impl(it->second.root, path);
    impl->reported = true;
    impl->cache_identity = identity();
    return YamlReader(std::move(impl));
  }
  auto root = parse_document(read_file(path), path);
  auto impl = make_impl(root, path);  // checks the root before it is kept
  if (!ec) {
    cache.files.insert_or_assign(path, ParsedFile{size, mtime, root});
    impl->cache_identity = identity();
  }
  return YamlReader(std::move(impl));
}

YamlReader YamlReader::from_string(const std::string& text, const std::string& label) {
  return YamlReader(make_impl(parse_document(text, label), label));
}

YamlReader YamlReader::open(const Document& doc) {
  return doc.is_file() ? from_file(doc.path) : from_string(doc.text, doc.label);
}

std::optional<YamlReader> YamlReader::inline_mapping(const std::string& key) const {
  const YAML::Node& root = impl_->stack.front().node;
  const auto n = root[key];
  if (!n.IsDefined() || !n.IsMap()) return std::nullopt;
  auto impl = std::make_unique<Impl>();
  impl->label = impl_->label;
  impl->reported = impl_->reported;
  impl->stack.push_back({n, {}});
  impl->path.push(key);
  return YamlReader(std::move(impl));
}

const std::string& YamlReader::label() const { return impl_->label; }
const std::string& YamlReader::cache_identity() const { return impl_->cache_identity; }
const std::vector<schema::Warning>& YamlReader::warnings() const { return impl_->warnings; }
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
void YamlReader::allow_root_key(const std::string& key) {
  impl_->root_allowed.insert(key);
  impl_->cache_identity.clear();  // what reading the root gives now depends on this reader
}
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
  v = impl_->number(n, p, spec);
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
  impl_->plausible(d, p, spec);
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
  if (spec.or_mapping && n.IsMap()) return;  // the fields inline: read by the loader (inline_mapping)
  if (!n.IsScalar()) throw ConfigError({}, p, "expected text, got " + scalar_text(n));
  v = n.Scalar();
}

void YamlReader::field(std::string_view name, std::vector<double>& v, const schema::Spec& spec) {
  std::string p;
  const auto n = impl_->list(name, spec, "numbers", p);
  if (!n) return;
  std::vector<double> out;
  for (std::size_t i = 0; i < n->size(); ++i) out.push_back(impl_->number((*n)[i], fmt::format("{}[{}]", p, i), spec));
  v = std::move(out);
}

void YamlReader::field(std::string_view name, std::vector<std::string>& v, const schema::Spec& spec) {
  std::string p;
  const auto n = impl_->list(name, spec, "values", p);
  if (!n) return;
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n->size(); ++i) {
    const YAML::Node e = (*n)[i];
    if (!e.IsScalar()) throw ConfigError({}, fmt::format("{}[{}]", p, i), "expected a value, got " + scalar_text(e));
    out.push_back(e.Scalar());
  }
  v = std::move(out);
}

void YamlReader::field(std::string_view name, std::optional<double>& v, const schema::Spec& spec) {
  const auto n = impl_->get(name);
  if (!impl_->present(n)) return;
  v = impl_->number(n, impl_->path.at(name), spec);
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

std::size_t YamlReader::begin_list(std::string_view name, std::size_t, std::string_view) {
  const auto n = impl_->get(name);
  const std::string p = impl_->path.at(name);
  if (impl_->present(n) && !n.IsSequence())
    throw ConfigError({}, p, "expected a list (items starting with '- '), got " + scalar_text(n));
  const std::size_t size = impl_->present(n) ? n.size() : 0;
  if (size > 100000) throw ConfigError({}, p, fmt::format("expected at most 100000 items, got {}", size));
  impl_->path.push(name);
  impl_->stack.push_back({impl_->present(n) ? n : YAML::Node(YAML::NodeType::Undefined), {}});
  return size;
}

void YamlReader::enter_item(std::size_t i) {
  const YAML::Node& seq = impl_->top().node;
  const YAML::Node item = seq[i];
  const std::string index = fmt::format("[{}]", i);
  if (!item.IsMap()) throw ConfigError({}, impl_->path.at(index), "expected a mapping of fields, got " + scalar_text(item));
  impl_->path.push(index);
  impl_->stack.push_back({item, {}});
}

void YamlReader::leave_item() { leave(); }
void YamlReader::end_list() { leave(); }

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

void report_override_warning(const std::string& label, const std::string& path, const std::string& why,
                             std::vector<schema::Warning>* warnings) {
  const std::string file = label + " (--set)";
  schema::Warning w{file, path, why};
  report_warning(w, false);
  if (load_policy().on_warning)
    cached<bool>("override warning\n" + file + "\n" + path, [&] {
      load_policy().on_warning(w);
      return true;
    });
  if (warnings) warnings->push_back(std::move(w));
}

}  // namespace trackdyn::io
