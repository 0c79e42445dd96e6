// What the integration tests share: the DDS domain a test process runs on, and waiting for a
// condition (tests wait for matching and data, never sleep and hope).
#pragma once

#include "navint/dds/participant.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

namespace navint::test {

/// One of 10–89, from the process id, so tests that ctest runs side by side meet no one else. Fixed
/// domains elsewhere stay out of this range: the system tests use 180–199, one each (tests/CMakeLists.txt),
/// `navint bench pipeline` 100–149, the user's own 0.
inline int private_domain() { return 10 + static_cast<int>(::getpid() % 80); }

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
