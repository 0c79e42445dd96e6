// What the integration tests share: the DDS domain a test process runs on, and waiting for a
// condition (tests wait for matching and data, never sleep and hope).
#pragma once

#include "navint/dds/participant.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

namespace navint::test {

/// One of 10–89 that no other test process holds, so tests that ctest runs side by side meet no one
/// else (their ports, and what one test's killed processes leave there, stay their own): from
/// 10 + pid % 80 on, the first whose lock file (/tmp/navint_test_domain_N.lock) this process can
/// lock, held until it exits (not inherited by the services it spawns). Fixed domains elsewhere stay
/// out of this range: the system tests use 180–199, one each (tests/CMakeLists.txt), `navint bench
/// pipeline` 100–149, the user's own 0.
inline int private_domain() {
    static const int domain = [] {
        const int first = static_cast<int>(::getpid() % 80);
        for (int k = 0; k < 80; ++k) {
            const int d = 10 + (first + k) % 80;
            const std::string lock = "/tmp/navint_test_domain_" + std::to_string(d) + ".lock";
            const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
            if (fd < 0) continue;
            if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // fd left open: the lock lives with the process
            ::close(fd);
        }
        return 10 + first;  // every one held: share, as before
    }();
    return domain;
}

/// A loopback participant on the private domain, with topics of the running test's own.
inline dds::ParticipantOptions participant_options(const std::string& name) {
    dds::ParticipantOptions o;
    o.domain_id = private_domain();
    o.loopback_only = true;
    o.name = name;
    o.topic_prefix =
        std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "/";
    return o;
}

/// Polls `pred` until it holds (true) or `timeout` passes (false).
template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!pred()) {
        if (std::chrono::steady_clock::now() > deadline) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
}

}  // namespace navint::test
