#include "navint/simulator/runner.hpp"

#include <cmath>

namespace navint::sim {

void ship_states(const World& world, std::vector<behaviours::ShipState>& out) {
    const auto states = world.states();
    const auto& agents = world.scenario().agents;
    out.resize(states.size());
    for (std::size_t i = 0; i < states.size(); ++i) {
        out[i] = {agents[i].id, states[i].position, states[i].heading_rad, states[i].speed_mps};
    }
}

Command to_command(const behaviours::Steer& steer) {
    Command c;
    c.waypoints = steer.waypoints;
    c.loop = steer.loop;
    c.heading_rad = steer.heading_rad;
    c.speed_mps = steer.speed_mps;
    return c;
}

Runner::Runner(Scenario scenario) : world_(scenario), director_(std::move(scenario)) { direct(); }

void Runner::direct() {
    ship_states(world_, ships_);
    for (const auto& command : director_.update(world_.sim_time_s(), ships_)) {
        world_.command(command.agent, to_command(command.steer));
    }
}

void Runner::step() {
    world_.step();
    direct();
}

void Runner::run_for(double seconds) {
    const auto frames = static_cast<std::uint64_t>(std::llround(seconds / world_.time_step_s()));
    for (std::uint64_t i = 0; i < frames; ++i) step();
}

}  // namespace navint::sim
