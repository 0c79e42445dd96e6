#pragma once
// Training and evaluation of the low-level recognizer, in-process (no DDS): scenarios run through
// the Runner (World + behaviours), frames through the same FrameRecognizer the service uses.

#include "generators.hpp"
#include "navint/common/model.hpp"
#include "navint/common/scenario.hpp"
#include "navint/kernels/frame_recognizer.hpp"
#include "navint/kernels/hmm.hpp"
#include "navint/kernels/recognizer.hpp"
#include "navint/perception/perception.hpp"
#include "navint/simulator/world.hpp"

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <vector>

namespace navint::tools {

/// What the recognizer perceives of the ships: a sensor profile (a shore station's: one track per
/// vessel) or the legacy per-frame noise flags (a `periodic` sensor every frame, through the
/// tracker), and frames lost whole.
struct Noise {
    double position_m = 0.0;
    double heading_deg = 0.0;
    double speed_mps = 0.0;
    double drop_frames = 0.0;  // fraction of frames the recognizer never sees
    std::uint64_t seed = 1;
    std::optional<perception::SensorProfile> sensor;  // --sensor; exclusive with the noise flags
    bool any() const { return position_m > 0 || heading_deg > 0 || speed_mps > 0 || drop_frames > 0 || sensor; }
    /// The sensor in effect: --sensor's, or the noise flags' periodic one, or perfect.
    perception::SensorProfile profile() const;
};

/// A scenario's ships each frame as the recognizer takes them: the truth through a shore station's
/// sensor and tracker (perfect: the truth itself). Ships without a confirmed track are left out.
/// The station has watched the waters before the scenario's first frame: its sensor sees the ships
/// for kPerceptionPrerollS before it, each on its start course at its start speed, so that the
/// tracks exist at the start as a traffic service's do (and a run is not judged on how soon a
/// sensor first reports a ship it has never seen, which the simulator's tracks are spared).
inline constexpr double kPerceptionPrerollS = 30.0;

class PerceivedShips {
public:
    PerceivedShips(const Scenario& scenario, const perception::SensorProfile& profile, std::uint64_t seed);
    void frame(const sim::World& world, std::vector<kernels::AgentSample>& out);
    const perception::Perception& perception() const { return perception_; }

private:
    const Scenario& scenario_;
    perception::Perception perception_;
    std::vector<perception::TrueState> truth_;
    std::vector<perception::TrackEstimate> estimates_;
};

/// The symbols of the scenario's labelled pair (its first truth label), sampled exactly as the
/// recognizer samples them.
kernels::Sequence labelled_symbols(const Scenario& scenario, const ModelSet& features_and_period,
                                   const Noise& perceived = {});
/// The symbols of ship 2 toward ship 1 over the whole scenario (background pairs).
kernels::Sequence pair_symbols(const Scenario& scenario, std::uint32_t actor, std::uint32_t target, double start_s,
                               double end_s, const ModelSet& features_and_period, const Noise& perceived = {});

/// A range of seeds given as FIRST:COUNT (`option` names the option in the error).
std::pair<std::uint64_t, std::uint64_t> parse_seed_range(const std::string& text, const std::string& option);

/// Scenarios with exactly one low-level truth label, from a directory (sorted by file name).
std::vector<Scenario> load_labelled_scenarios(const std::filesystem::path& dir);

/// Random restarts of Baum-Welch that `navint train` makes unless told (the best of ten: at three,
/// the models' figures owe more to the seed; README, "How much the figures owe to the training seed").
inline constexpr int kTrainRestarts = 10;

struct TrainOptions {
    std::vector<FeatureSpec> features = thesis_features();
    double symbol_period_s = 2.0;
    FilterConfig filter;
    std::vector<int> state_candidates{2, 3, 4, 5, 6};
    int folds = 4;
    kernels::BaumWelchOptions baum_welch;
    double threshold_per_symbol = -6.0;
    int min_symbols = 3;
    std::uint64_t background_runs = kBackgroundSeeds.count;  // pairs for the "none" model (0: no background model)
    // Every training run's symbols drawn once under each (perfect alone: the simulator's tracks), so
    // that one model set serves every sensor.
    std::vector<perception::SensorProfile> sensors;
};

struct TrainReport {
    ModelSet models;
    // per intention: the cross-validation curve
    std::vector<std::pair<Intention, kernels::CrossValidation>> cross_validation;
    std::optional<kernels::CrossValidation> background_cross_validation;
};

TrainReport train(const std::vector<Scenario>& scenarios, const TrainOptions& options,
                  const std::function<void(const std::string&, double)>& progress = {});

/// The options a model set was trained with, read back from it: evidence variables, symbol period,
/// filter and thresholds from the models, restarts, folds, state counts and background pairs from
/// its training record (`navint train`'s defaults where the record lacks one). Training these at
/// the record's seed gives the same models; at other seeds, what the figures owe to the seed.
TrainOptions train_options_of(const ModelSet& models);

struct RunTrace {
    std::string scenario;
    Intention truth = Intention::approach;
    double duration_s = 0.0;
    std::vector<double> time_s;                        // per frame
    std::vector<std::optional<Intention>> recognized;  // per frame (held between symbol steps)
};

/// One symbol step of the labelled pair, for `navint eval trace`: what the recognizer saw and thought.
struct SymbolStep {
    double time_s = 0.0;
    double distance_m = 0.0;
    std::optional<double> closest_approach_m;  // at present course and speed (none: opening)
    double speed_difference_mps = 0.0;         // the actor's speed less the target's
    int symbol = -1;                           // -1: no symbol this step (out of range, actor still…)
    std::vector<double> log_likelihoods;       // per model
    kernels::PairResult result;                // what was selected
    bool manoeuvre = false;                    // the manoeuvre margin held the scores (FilterConfig)
};

/// Runs one scenario through the recognizer and judges its labelled pair; `steps`, when given,
/// receives every symbol step of that pair.
RunTrace evaluate_scenario(const Scenario& scenario, const ModelSet& models, const Noise& noise,
                           std::vector<SymbolStep>* steps = nullptr, double symbol_phase_s = 0.0);

/// Every scenario through the recognizer (evaluate_scenario), its trace filed under its truth;
/// `progress`, when given, after each (the scenario, how many are done).
std::map<Intention, std::vector<RunTrace>> evaluate_scenarios(
    const std::vector<Scenario>& scenarios, const ModelSet& models, const Noise& noise,
    const std::function<void(const Scenario&, std::size_t)>& progress = {});

/// An evaluation's --symbol-phase (already checked ≥ 0) against the models' period: ConfigError
/// unless less than it.
void check_symbol_phase(double symbol_phase_s, const ModelSet& models);

struct IntentionScore {
    double accuracy = 0.0;          // % of runs whose final recognition is right
    double early_detection = 0.0;   // mean t*/T, %
    double correct_duration = 0.0;  // mean C/T, %
    int runs = 0;
    std::vector<double> correct_at_percent;  // 101 values: share of runs right at each 1% of time
};

IntentionScore score(const std::vector<RunTrace>& traces);

/// The thesis's measures of one run (DESIGN.md), from right or wrong at each judged step at
/// `time_s` (from the start of the judged interval, which lasts `duration_s`).
struct Judged {
    bool final_right = false;
    double early_detection = 100.0;  // t*/T, %: t* the earliest time from which it is right to the end
    double correct_duration = 0.0;   // C/T, %
};
Judged judge(const std::vector<double>& time_s, const std::vector<bool>& right, double duration_s);

}  // namespace navint::tools
