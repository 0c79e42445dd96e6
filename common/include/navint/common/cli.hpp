#pragma once
// Command-line helpers every navint program shares (CLI11 is header-only): number checks whose
// messages say what was wrong in words, and parsing that exits 2 on a usage error (0 for --help and
// --version) as command-line tools do, instead of CLI11's own codes.

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

namespace navint::cli {

namespace detail {
inline CLI::Validator number_check(bool allow_zero) {
    return CLI::Validator(
        [allow_zero](std::string& text) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
                return "'" + text + "' is not a number";
            if (allow_zero ? v < 0.0 : v <= 0.0)
                return "must be " + std::string(allow_zero ? "zero or more" : "more than zero") + ", got " + text;
            return {};
        },
        allow_zero ? "NUMBER >= 0" : "NUMBER > 0", allow_zero ? "non-negative" : "positive");
}
}  // namespace detail

/// A finite number above zero.
inline const CLI::Validator positive = detail::number_check(false);
/// A finite number, zero or above.
inline const CLI::Validator non_negative = detail::number_check(true);
/// A fleet size of the benchmarks' generated worlds: two ships (one pair) to 100,000.
inline const CLI::Validator fleet_size = CLI::Range(2, 100000);

/// --profiles: a Fast DDS XML profiles file (QoS overrides by topic name), which must exist. Every
/// program that joins DDS takes it.
inline void add_profiles_option(CLI::App& app, std::string& profiles) {
    app.add_option("--profiles", profiles, "Fast DDS XML profiles file (QoS overrides by topic name)")
        ->check(CLI::ExistingFile);
}

/// --log-level, as logging::setup reads it (empty: $NAVINT_LOG_LEVEL, else info).
inline void add_log_level_option(CLI::App& app, std::string& log_level) {
    app.add_option("--log-level", log_level,
                   "trace, debug, info, warn, error, off (default: $NAVINT_LOG_LEVEL or info)");
}

/// The options every DDS service takes: --profiles and the log level.
inline void add_service_options(CLI::App& app, std::string& profiles, std::string& log_level) {
    add_profiles_option(app, profiles);
    add_log_level_option(app, log_level);
}

}  // namespace navint::cli

/// In main(): parses the command line; on a usage error prints CLI11's message and returns 2 (0 for
/// --help and --version).
#define NAVINT_PARSE(app, argc, argv)                    \
    do {                                                 \
        try {                                            \
            (app).parse((argc), (argv));                 \
        } catch (const CLI::ParseError& parse_error) {   \
            return (app).exit(parse_error) == 0 ? 0 : 2; \
        }                                                \
    } while (false)
