#include "navint/common/error.hpp"

namespace navint {

namespace {
std::string describe(const std::string& file, const std::string& field, const std::string& problem) {
    std::string text = file;
    if (!field.empty()) text += ": " + field;
    return text + ": " + problem;
}
}  // namespace

FileError::FileError(std::string file, std::string field, std::string problem)
    : Error(describe(file, field, problem)),
      file_(std::move(file)),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

}  // namespace navint
