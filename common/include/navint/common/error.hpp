#pragma once
// Typed errors for set-up time (loading files, parsing arguments, creating DDS entities).
// Hot loops never throw; tools turn these into one clear line on stderr and a non-zero exit.

#include <stdexcept>
#include <string>

namespace navint {

/// Base of every error navint throws on purpose.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A file (scenario, model, network, profile) that cannot be used: names the file, the field and what
/// was wrong, e.g. "scenarios/x.json: /agents/3/max_speed_mps: must be > 0, got -1".
class FileError : public Error {
public:
    FileError(std::string file, std::string field, std::string problem);
    const std::string& file() const { return file_; }
    const std::string& field() const { return field_; }
    const std::string& problem() const { return problem_; }

private:
    std::string file_;
    std::string field_;
    std::string problem_;
};

/// A bad configuration value (command-line option, environment variable).
class ConfigError : public Error {
public:
    using Error::Error;
};

}  // namespace navint
