#include "trackdyn/core/error.hpp"

namespace trackdyn {
namespace {
std::string compose(const std::string& file, const std::string& field, const std::string& problem) {
  std::string msg;
  if (!file.empty()) msg += file + ": ";
  if (!field.empty()) msg += "field '" + field + "': ";
  return msg + problem;
}
}  // namespace

ConfigError::ConfigError(std::string file, std::string field, std::string problem)
    : std::runtime_error(compose(file, field, problem)),
      file_(std::move(file)),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

}  // namespace trackdyn
