#include "navint/common/logging.hpp"

#include "navint/common/error.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdlib>
#include <string>

namespace navint::logging {

spdlog::level::level_enum parse_level(std::string_view name) {
    static constexpr std::pair<std::string_view, spdlog::level::level_enum> kLevels[] = {
        {"trace", spdlog::level::trace}, {"debug", spdlog::level::debug}, {"info", spdlog::level::info},
        {"warn", spdlog::level::warn},   {"error", spdlog::level::err},   {"off", spdlog::level::off},
    };
    for (const auto& [level_name, level] : kLevels) {
        if (name == level_name) return level;
    }
    throw ConfigError("unknown log level '" + std::string(name) +
                      "' (expected trace, debug, info, warn, error or off)");
}

void setup(std::string_view level) {
    std::string chosen(level);
    if (chosen.empty()) {
        const char* env = std::getenv("NAVINT_LOG_LEVEL");
        chosen = env != nullptr && *env != '\0' ? env : "info";
    }
    const auto parsed = parse_level(chosen);
    auto logger = spdlog::get("navint");
    if (!logger) {
        logger = spdlog::stderr_color_mt("navint");
        logger->set_pattern("%^[%H:%M:%S.%e %L]%$ %v");
        spdlog::set_default_logger(logger);
    }
    logger->set_level(parsed);
}

}  // namespace navint::logging
