#pragma once
// The two kinds of failure in trackdyn: bad configuration / API misuse throws ConfigError (with the
// field path); numerical or physical events are returned as status in results, never thrown.
#include <stdexcept>
#include <string>

namespace trackdyn {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string field, std::string problem);
  const std::string& file() const noexcept { return file_; }
  const std::string& field() const noexcept { return field_; }
  const std::string& problem() const noexcept { return problem_; }
  // Returns a copy that names `file` (used when a struct validated in memory came from a file).
  ConfigError with_file(std::string file) const { return {std::move(file), field_, problem_}; }

 private:
  std::string file_, field_, problem_;
};

}  // namespace trackdyn
