#pragma once
// navint-controller as a component: runs the behaviour orders of a scenario against the world state
// it receives, publishes navint/control/commands (the simulator then only integrates physics) and
// the ground truth on navint/truth/labels.

#include "navint/common/scenario.hpp"
#include "navint/controller/policy.hpp"

#include <chrono>
#include <cstdint>
#include <memory>

namespace navint::dds {
class Participant;
}

namespace navint::controller {

struct ControllerStats {
    std::uint64_t frames_seen = 0;
    std::uint64_t commands_sent = 0;
    std::uint64_t labels = 0;
    std::uint64_t stale_frames = 0;  // frames older than one already handled (dropped)
    std::uint64_t reactions = 0;     // reactions started by the policy
    std::uint64_t bad_reports = 0;   // recognizer samples naming unknown agents (dropped)
};

struct ControllerOptions {
    Policy policy;  // no rules: the controller only runs the scenario's behaviours
};

class ControllerService {
public:
    ControllerService(dds::Participant& participant, Scenario scenario, ControllerOptions options = {});
    ControllerService(const ControllerService&) = delete;
    ControllerService& operator=(const ControllerService&) = delete;
    ~ControllerService();

    /// Publishes the (empty) ground truth and starts reacting to world state.
    void start();
    void stop();
    /// Waits until the simulator's world state reaches this controller and its commands reach the
    /// simulator (both directions matched); false on timeout. Call after start().
    bool wait_for_simulator(std::chrono::milliseconds timeout) const;
    ControllerStats stats() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace navint::controller
