#pragma once
// What every executable's main() shares: SIGINT/SIGTERM handling, turning typed errors into one
// clear line on stderr with a non-zero exit, and a status line that redraws in place on a terminal.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace navint::app {

/// Installs SIGINT/SIGTERM handlers that set the flag read by shutdown_requested(); the same signal
/// a second time ends the process at once (Ctrl-C twice).
void install_signal_handlers();
bool shutdown_requested();
/// Sets the flag as a signal would (tests, tools that end on their own).
void request_shutdown();
/// Sleeps up to `timeout`, returning early (true) when shutdown was requested.
bool wait_for_shutdown(std::chrono::milliseconds timeout);

/// Runs `body`; a navint::Error or other exception becomes "<program>: error: <what>" on stderr and
/// exit code 1 (2 for configuration errors, as for bad command-line values).
int guarded_main(std::string_view program, const std::function<int()>& body);

/// Where the scenarios, models and networks are: $NAVINT_SCENARIOS when set, else `built_in` (the
/// source tree's, which each program knows from its build).
std::filesystem::path scenarios_dir(const std::filesystem::path& built_in);

/// A one-line status display: redrawn in place on a terminal, printed every `plain_interval`
/// otherwise (logs, CI). With a total, it draws a progress bar.
class StatusLine {
public:
    explicit StatusLine(std::FILE* out = stderr, std::chrono::milliseconds plain_interval = std::chrono::seconds(5));
    ~StatusLine();
    StatusLine(const StatusLine&) = delete;
    StatusLine& operator=(const StatusLine&) = delete;

    /// Shows `text`, with a bar when `fraction` (0..1) is given.
    void update(const std::string& text, std::optional<double> fraction = std::nullopt);
    /// Prints a line above the status line (alerts, warnings) without garbling it.
    void print_above(const std::string& line);
    /// Leaves the last status on its own line.
    void finish();
    bool interactive() const { return interactive_; }

private:
    std::FILE* out_;
    bool interactive_;
    std::chrono::milliseconds plain_interval_;
    std::chrono::steady_clock::time_point last_plain_{};
    std::string last_;
    bool drawn_ = false;
};

/// "[#######.............]  35%" of the given width.
std::string progress_bar(double fraction, int width = 24);

}  // namespace navint::app
