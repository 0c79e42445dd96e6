// The signal handling every navint program installs (navint/common/app.hpp).
#include "navint/common/app.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

namespace navint {
namespace {

// Ctrl-C asks for a clean stop (the flag); Ctrl-C again ends the process, stuck or not.
TEST(App, TheFirstSignalAsksToStopTheSecondEndsTheProcess) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {  // only async-signal-safe calls from here
        app::install_signal_handlers();
        ::raise(SIGINT);
        if (!app::shutdown_requested()) ::_exit(3);  // the first did not set the flag
        ::raise(SIGINT);
        ::_exit(4);  // the second did not end the process
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "exit code " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1)
                                     << " (3: the first signal set no flag; 4: the second did not end it)";
    EXPECT_EQ(WTERMSIG(status), SIGINT);
}

}  // namespace
}  // namespace navint
