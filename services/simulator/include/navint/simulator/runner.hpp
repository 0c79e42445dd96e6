#pragma once
// A whole scenario in one thread without DDS: the World plus the behaviours' Director, wired the
// way the simulator and controller services are wired over DDS (commands computed from frame k
// apply at step k+1). Generators, evaluation and tests use it.

#include "navint/behaviours/behaviours.hpp"
#include "navint/simulator/world.hpp"

#include <vector>

namespace navint::sim {

/// The states of a world as behaviours see them.
void ship_states(const World& world, std::vector<behaviours::ShipState>& out);

/// Converts a behaviour's steering into a simulator command.
Command to_command(const behaviours::Steer& steer);

class Runner {
public:
    explicit Runner(Scenario scenario);

    /// One step: physics, then behaviours on the new states (their commands apply next step).
    void step();
    /// Steps for this many simulated seconds.
    void run_for(double seconds);

    World& world() { return world_; }
    const World& world() const { return world_; }
    const behaviours::Director& director() const { return director_; }

private:
    void direct();

    World world_;
    behaviours::Director director_;
    std::vector<behaviours::ShipState> ships_;
};

}  // namespace navint::sim
