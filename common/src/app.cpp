#include "navint/common/app.hpp"

#include "navint/common/error.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <thread>

namespace navint::app {

namespace {
std::atomic<bool> g_shutdown{false};

extern "C" void on_signal(int /*signal*/) { g_shutdown.store(true); }
}  // namespace

void install_signal_handlers() {
    struct sigaction action {};
    action.sa_handler = on_signal;
    // The first SIGINT or SIGTERM asks for a clean stop; the same signal again ends the process at
    // once (the handler is gone), so a process stuck where the flag is never read can be stopped.
    action.sa_flags = SA_RESETHAND;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

bool shutdown_requested() { return g_shutdown.load(); }
void request_shutdown() { g_shutdown.store(true); }

bool wait_for_shutdown(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!shutdown_requested()) {
        const auto now = std::chrono::steady_clock::now();
        if (now >= deadline) return false;
        std::this_thread::sleep_for(
            std::min<std::chrono::steady_clock::duration>(deadline - now, std::chrono::milliseconds(20)));
    }
    return true;
}

std::filesystem::path scenarios_dir(const std::filesystem::path& built_in) {
    if (const char* env = std::getenv("NAVINT_SCENARIOS"); env != nullptr && *env != '\0') return env;
    return built_in;
}

int guarded_main(std::string_view program, const std::function<int()>& body) {
    try {
        return body();
    } catch (const ConfigError& e) {
        std::fprintf(stderr, "%.*s: error: %s\n", static_cast<int>(program.size()), program.data(), e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%.*s: error: %s\n", static_cast<int>(program.size()), program.data(), e.what());
        return 1;
    }
}

std::string progress_bar(double fraction, int width) {
    const double f = std::clamp(fraction, 0.0, 1.0);
    const int filled = static_cast<int>(f * width + 0.5);
    std::string bar = "[";
    bar.append(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(width - filled), '.');
    bar += "] ";
    char pct[8];
    std::snprintf(pct, sizeof pct, "%3d%%", static_cast<int>(f * 100.0 + 0.5));
    return bar + pct;
}

StatusLine::StatusLine(std::FILE* out, std::chrono::milliseconds plain_interval)
    : out_(out), interactive_(isatty(fileno(out)) != 0), plain_interval_(plain_interval) {}

StatusLine::~StatusLine() { finish(); }

void StatusLine::update(const std::string& text, std::optional<double> fraction) {
    last_ = fraction ? progress_bar(*fraction) + "  " + text : text;
    if (interactive_) {
        std::fprintf(out_, "\r\033[2K%s", last_.c_str());
        std::fflush(out_);
        drawn_ = true;
        return;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_plain_ >= plain_interval_) {
        last_plain_ = now;
        std::fprintf(out_, "%s\n", last_.c_str());
        std::fflush(out_);
    }
}

void StatusLine::print_above(const std::string& line) {
    if (interactive_ && drawn_) {
        std::fprintf(out_, "\r\033[2K%s\n%s", line.c_str(), last_.c_str());
    } else {
        std::fprintf(out_, "%s\n", line.c_str());
    }
    std::fflush(out_);
}

void StatusLine::finish() {
    if (interactive_ && drawn_) {
        std::fprintf(out_, "\n");
    } else if (!interactive_ && !last_.empty()) {
        std::fprintf(out_, "%s\n", last_.c_str());
    }
    std::fflush(out_);
    drawn_ = false;
    last_.clear();
}

}  // namespace navint::app
