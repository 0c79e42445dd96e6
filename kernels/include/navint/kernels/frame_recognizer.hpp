#pragma once
// Recognition frame by frame for every ordered pair of ships: samples each ship's state on the
// model's symbol period of *simulation* time (so a dropped frame never corrupts a sequence), turns
// every pair's change over a period into a symbol, steps the backend and selects an intention.
// Used in-process by training and evaluation and by the recognizer service alike.

#include "navint/common/model.hpp"
#include "navint/kernels/recognizer.hpp"
#include "navint/kernels/symbolizer.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace navint::kernels {

struct AgentSample {
    std::uint32_t id = 0;
    Kinematics kinematics;
};

struct Recognition {
    std::uint32_t actor = 0;
    std::uint32_t target = 0;
    PairResult result;
};

class FrameRecognizer {
public:
    FrameRecognizer(ModelSet models, BackendKind backend);
    FrameRecognizer(ModelSet models, std::unique_ptr<RecognizerBackend> backend);

    /// Feeds one frame; returns true when a symbol step happened (recognitions() updated).
    /// `pair_filter(actor, target)`, when given, limits recognition to the pairs it accepts (e.g. pairs
    /// in view); a pair outside it gets no symbol that step. Pairs farther apart than the model set's
    /// max_range_m get none either, and forget their history; an actor slower than min_actor_speed_mps
    /// gets no symbol (a ship lying still intends nothing toward anyone).
    bool observe(double sim_time_s, std::span<const AgentSample> agents,
                 const std::function<bool(std::uint32_t, std::uint32_t)>& pair_filter = {});

    /// One entry per ordered pair, after the latest symbol step.
    const std::vector<Recognition>& recognitions() const { return recognitions_; }
    /// The latest result for one pair, if it is tracked.
    std::optional<PairResult> result(std::uint32_t actor, std::uint32_t target) const;
    /// Log-likelihoods per model of a tracked pair (empty when not tracked).
    std::span<const double> log_likelihoods(std::uint32_t actor, std::uint32_t target) const;
    /// The latest symbol of every pair (-1: none), in recognitions() order.
    std::span<const int> last_symbols() const { return symbols_; }
    const ModelSet& models() const { return models_; }
    std::uint64_t symbol_steps() const { return steps_; }
    /// Symbol steps that spanned more than one period because frames were missing.
    std::uint64_t stretched_steps() const { return stretched_; }
    std::string_view backend_name() const { return backend_->name(); }

private:
    /// Rebuilds the pair slots when the set of ships changed; returns true when it did.
    bool rebuild_pairs(std::span<const AgentSample> agents);
    /// Copies the frame's states into `now_` in the order of ids_ (no allocation once warm).
    void gather(std::span<const AgentSample> agents);

    ModelSet models_;
    std::unique_ptr<RecognizerBackend> backend_;
    std::optional<double> next_symbol_s_;
    std::vector<std::uint32_t> ids_;                                // agents of the current pair layout, sorted
    std::vector<Kinematics> previous_;                              // per ids_ entry: state at the previous symbol step
    std::vector<Kinematics> now_;                                   // per ids_ entry: state now
    bool have_previous_ = false;                                    // previous_ belongs to the current layout
    std::vector<Recognition> recognitions_;                         // pair slots
    std::vector<std::pair<std::size_t, std::size_t>> slot_agents_;  // per slot: actor, target index in ids_
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> slot_of_;
    std::vector<int> symbols_;
    std::uint64_t steps_ = 0;
    std::uint64_t stretched_ = 0;
};

}  // namespace navint::kernels
