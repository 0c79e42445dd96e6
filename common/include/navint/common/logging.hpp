#pragma once
// One logging facade for all of navint (spdlog). Level from --log-level or NAVINT_LOG_LEVEL
// (trace, debug, info, warn, error, off); services never write to std::cout.

#include <spdlog/spdlog.h>

#include <string_view>

namespace navint::logging {

/// Configures the default logger: stderr, coloured when a terminal, level from `level` or, when it is
/// empty, from NAVINT_LOG_LEVEL (default "info"). Throws ConfigError on an unknown level name.
void setup(std::string_view level = {});

/// Parses a level name; throws ConfigError naming the accepted values.
spdlog::level::level_enum parse_level(std::string_view name);

}  // namespace navint::logging
