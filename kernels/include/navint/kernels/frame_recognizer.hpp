#pragma once
// Recognition frame by frame for every ordered pair of ships: samples each ship's state on the
// model's symbol period of *simulation* time (so a dropped frame never corrupts a sequence) and
// hands every symbol step to a recognition core (recognizer.hpp), which symbolizes, filters and
// selects. Used in-process by training and evaluation and by the recognizer service alike.

#include "navint/common/model.hpp"
#include "navint/kernels/recognizer.hpp"
#include "navint/kernels/symbolizer.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

namespace navint::kernels {

/// Ship id → its place among a layout's sorted ids, in constant time: a table where the ids are
/// small (a simulator's 1…N), a hash otherwise (AIS's nine-digit MMSIs). Two binary searches per
/// listed pair took 17 ms of a step with 2,000 ships seeing 150 each (the 2-core build machine); the
/// table, under 1 ms.
class IdIndex {
public:
    void assign(std::span<const std::uint32_t> ids);
    std::optional<std::size_t> find(std::uint32_t id) const {
        if (!table_.empty() || hash_.empty()) {
            if (id >= table_.size() || table_[id] < 0) return std::nullopt;
            return static_cast<std::size_t>(table_[id]);
        }
        const auto it = hash_.find(id);
        if (it == hash_.end()) return std::nullopt;
        return it->second;
    }
    void clear();

private:
    std::vector<std::int32_t> table_;  // by id, -1: not in the layout
    std::unordered_map<std::uint32_t, std::size_t> hash_;
};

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
    FrameRecognizer(ModelSet models, CoreKind core);
    FrameRecognizer(ModelSet models, std::unique_ptr<RecognitionCore> core);

    /// Feeds one frame; returns true when a symbol step happened (recognitions() updated).
    /// `pair_filter(actor, target)`, when given, limits recognition to the pairs it accepts (e.g. pairs
    /// in view); a pair outside it gets no symbol that step. Pairs farther apart than the model set's
    /// max_range_m get none either, and forget their history; an actor slower than min_actor_speed_mps
    /// gets no symbol (a ship lying still intends nothing toward anyone).
    bool observe(double sim_time_s, std::span<const AgentSample> agents,
                 const std::function<bool(std::uint32_t, std::uint32_t)>& pair_filter = {});
    /// As above, recognizing only the listed (actor, target) pairs (e.g. those in the target's view):
    /// the same as a pair_filter accepting exactly them, in time linear in the list.
    bool observe(double sim_time_s, std::span<const AgentSample> agents,
                 std::span<const std::pair<std::uint32_t, std::uint32_t>> observed);
    /// Whether a frame at this time makes a symbol step (so the caller can gather what the step's
    /// pair_filter needs only then).
    bool steps_at(double sim_time_s) const;

    /// Recognize only the pairs whose actor's id ≡ index (mod count): one shard of N, so that N
    /// recognizers (processes, GPUs, hosts) together recognize every pair exactly once, each as the
    /// unsharded recognizer would. (The core still holds every pair's state; the other shards'
    /// actors are never observed: RecognitionCore::set_actors, once per layout.) Throws
    /// std::invalid_argument unless index < count.
    void set_shard(std::uint32_t index, std::uint32_t count);

    /// Symbol steps fall at phase + k × the symbol period in simulation time (default phase 0), so
    /// that every recognizer of a system steps together. Another phase shows how much a figure owes
    /// to where the steps fall against the scenario's events (`navint eval complex --symbol-phase`).
    /// Before the first frame only; throws std::invalid_argument unless 0 ≤ phase < the period.
    void set_symbol_phase(double phase_s);
    double symbol_phase() const { return phase_s_; }
    std::pair<std::uint32_t, std::uint32_t> shard() const { return {shard_index_, shard_count_}; }

    /// The pairs with an intention after the latest symbol step (actor-major order).
    const std::vector<Recognition>& recognitions() const { return recognitions_; }
    /// Every ordered pair of the shard with its result (none included). Copies from the device for CUDA.
    std::vector<Recognition> all_pairs() const;
    /// The latest result for one pair, if both ships are known.
    std::optional<PairResult> result(std::uint32_t actor, std::uint32_t target) const;
    /// Scores per model of a pair (empty when not tracked).
    std::vector<double> log_likelihoods(std::uint32_t actor, std::uint32_t target) const;
    /// The pair's symbol at the latest step (-1: none, or not tracked).
    int last_symbol(std::uint32_t actor, std::uint32_t target) const;
    /// Whether the filter's manoeuvre margin (FilterConfig) held the pair's scores at the latest
    /// step: the pair had a symbol, its actor manoeuvred since the step before, and it had
    /// manoeuvre_min_symbols symbols before the step (what every core decides; for `eval trace`).
    bool manoeuvre_margin_bound(std::uint32_t actor, std::uint32_t target) const;
    const ModelSet& models() const { return models_; }
    std::uint64_t symbol_steps() const { return steps_; }
    /// Symbol steps that spanned more than one period because frames were missing.
    std::uint64_t stretched_steps() const { return stretched_; }
    std::string_view core_name() const { return core_->name(); }

private:
    /// Rebuilds the layout when the set of ships changed; returns true when it did.
    bool rebuild(std::span<const AgentSample> agents);
    /// Copies the frame's states into `now_` in the order of ids_ (no allocation once warm), through
    /// the places rebuild() found for this frame's agents.
    void gather(std::span<const AgentSample> agents);
    /// A ship's place in ids_ (nullopt: not in the layout).
    std::optional<std::size_t> index_of(std::uint32_t id) const;
    std::optional<std::size_t> pair_of(std::uint32_t actor, std::uint32_t target) const;
    /// The timing of observe: whether this frame makes no step, one that only starts a new layout
    /// (this frame becomes the previous state), or one that recognizes.
    enum class Due { no, new_layout, recognize };
    Due begin_step(double sim_time_s, std::span<const AgentSample> agents);
    /// A due step's end: its intentions as recognitions, this step's state kept as the previous.
    bool finish(std::span<const RecognizedPair> intents);
    /// The shard's actors to the core (none to set while unsharded).
    void apply_shard();

    ModelSet models_;
    std::unique_ptr<RecognitionCore> core_;
    std::optional<double> next_symbol_s_;
    double phase_s_ = 0.0;
    std::vector<std::uint32_t> ids_;  // agents of the current layout, sorted
    IdIndex index_;                   // of ids_
    // The latest frame's agents in the order given, and each one's place in ids_: a frame that lists
    // the same ships in the same order (a simulator's every frame) needs no lookup at all.
    std::vector<std::uint32_t> order_;
    std::vector<std::uint32_t> place_;
    // Per ids_ entry. During a step: the state at the step before and now; after a step (recognize()
    // swaps them), the state at that step and at the one before it.
    std::vector<pair_math::Ship> previous_;
    std::vector<pair_math::Ship> now_;
    bool have_previous_ = false;         // previous_ belongs to the current layout
    std::vector<std::uint8_t> fresh_;    // per ids_ entry, until the next step: new to the layout (empty: none)
    std::vector<std::uint8_t> mask_;     // per pair, when a pair filter is given
    std::vector<std::uint32_t> listed_;  // the pairs a list of pairs in view gives (pair indices)
    std::vector<Recognition> recognitions_;
    std::uint32_t shard_index_ = 0;
    std::uint32_t shard_count_ = 1;
    std::uint64_t steps_ = 0;
    std::uint64_t stretched_ = 0;
};

}  // namespace navint::kernels
