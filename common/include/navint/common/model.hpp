#pragma once
// The model file format (JSON) of the low-level recognizer: which evidence variables make a symbol,
// the symbol period, how the forward filter runs (sliding window or forgetting), the threshold below
// which nothing is recognized, and one discrete HMM per intention (states, π, A, B).

#include "navint/common/intention.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace navint {

/// Evidence variables of one ordered pair (actor → target) between two symbol steps.
enum class Feature : std::uint8_t {
    distance_trend,      // 3: increasing, decreasing, constant (|Δd| ≤ threshold_m per step)
    bearing_trend,       // 3: bearing actor→target increasing, decreasing, constant (threshold in degrees)
    actor_faces_target,  // 2: the target within ±threshold degrees of the actor's heading
    target_faces_actor,  // 2: the actor within ±threshold degrees of the target's heading
    headings_alike,      // 2: headings within threshold degrees
    relative_speed,      // 3: actor faster, slower, same (threshold in m/s)
    target_aspect,       // 4: where the actor is seen from the target: ahead, starboard, astern, port
    closest_approach,    // 3: predicted closest point of approach (CPA) from the relative velocity:
                         //    collision (< threshold_m), near (< 10 × threshold), clear (farther, or opening)
    actor_speed_trend,   // 3: the actor speeding up, slowing down, holding its speed (threshold in m/s per step)
    range_rate,          // 3: opening, closing, steady (|ṙ| ≤ threshold m/s), from the ships' velocities now
    bearing_rate,        // 3: bearing actor→target drawing right, left, steady (threshold in degrees/s), from
                         //    the relative velocity now
};

std::string_view to_string(Feature feature);
/// Four letters at most, one per feature: the column headings of `navint eval trace`.
std::string_view abbreviation(Feature feature);
std::optional<Feature> feature_from_string(std::string_view name);
std::string feature_names();
/// Number of values the feature takes.
int alphabet_size(Feature feature);

struct FeatureSpec {
    Feature kind = Feature::distance_trend;
    double threshold = 0.0;  // unit per kind (see Feature); 0: the default of default_threshold()
    // The threshold widened by this many σ of the ships' track uncertainty (their velocity's σ):
    // a cone, a trend or a rate called only where the track's error could not have made it. 0: the
    // threshold alone, as for the simulator's exact tracks (whose σ is 0 anyway).
    double margin_sigmas = 0.0;

    friend bool operator==(const FeatureSpec&, const FeatureSpec&) = default;
};

double default_threshold(Feature feature);
/// The thesis's five evidence variables: 3·3·2·2·2 = 72 symbols.
std::vector<FeatureSpec> thesis_features();

/// How the forward algorithm scores the recent past.
struct FilterConfig {
    enum class Mode : std::uint8_t {
        window,      // forward algorithm over the last `window_symbols` symbols, from π, every step
        forgetting,  // online filter: α carried forward, log-likelihood decayed by `forgetting` per step
    };
    Mode mode = Mode::window;
    int window_symbols = 30;
    double forgetting = 0.95;
    // Forgetting mode: no model's score falls more than this many nats below the best one's (0: no
    // limit). The intention may switch at any step, with prior e^−margin: a boat that loitered for
    // ten minutes and now runs at a ship is not held back by how badly "intercept" explained the
    // loitering.
    double switch_margin = 0.0;
    // Forgetting mode: the margin instead of switch_margin at a step where the actor manoeuvred
    // (turned more than manoeuvre_turn_deg or changed speed by more than manoeuvre_speed_mps since
    // the step before; 0: no such margin). An intention changes far more often at a manoeuvre than
    // in steady steaming (the switching prior of an interacting-multiple-model tracker): a trawler
    // that loitered for minutes and turns at a warship is judged on what it does from the turn on.
    // It binds only on a pair with at least manoeuvre_min_symbols symbols before the step: a younger
    // pair has no past lead to cut, and lifting the models that explain its first symbols badly only
    // delays the one that explains them well (a passing boat that accelerates from the start).
    double manoeuvre_margin = 0.0;
    double manoeuvre_turn_deg = 20.0;
    double manoeuvre_speed_mps = 1.0;
    int manoeuvre_min_symbols = 3;

    friend bool operator==(const FilterConfig&, const FilterConfig&) = default;
};

struct HmmModel {
    Intention intention = Intention::approach;
    bool background = false;  // the "none" model (ships with no intention toward each other); intention = transit
    int states = 0;
    std::vector<double> pi;  // states
    std::vector<double> a;   // states × states, row-major: a[i*states + j] = P(j | i)
    std::vector<double> b;   // states × symbols, row-major: b[i*symbols + k] = P(k | i)

    friend bool operator==(const HmmModel&, const HmmModel&) = default;
};

struct ModelSet {
    std::vector<FeatureSpec> features;
    double symbol_period_s = 2.0;
    FilterConfig filter;
    double threshold_per_symbol = -6.0;  // mean log-likelihood per symbol below which: no intention
    int min_symbols = 3;                 // no intention before this many symbols of a pair
    double min_actor_speed_mps = 0.5;    // a ship slower than this intends nothing toward anyone (no symbol)
    double max_range_m = 12000.0;        // pairs farther apart are not recognized (their history resets); 0: no limit
    std::vector<HmmModel> models;        // at most one per low-level intention, and at most one background
    std::string training_info;           // JSON text: how the models were trained (kept verbatim)

    int symbols() const;

    friend bool operator==(const ModelSet& x, const ModelSet& y) {
        return x.features == y.features && x.symbol_period_s == y.symbol_period_s && x.filter == y.filter &&
               x.threshold_per_symbol == y.threshold_per_symbol && x.min_symbols == y.min_symbols &&
               x.max_range_m == y.max_range_m && x.min_actor_speed_mps == y.min_actor_speed_mps && x.models == y.models;
    }
};

/// Reads and validates a model file; throws FileError naming the file, the field and the problem
/// (rows not summing to 1, wrong sizes, negative or non-finite values, unknown feature...).
ModelSet load_model_set(const std::filesystem::path& path);
ModelSet model_set_from_json(const nlohmann::json& document, const std::string& source);
nlohmann::json model_set_to_json(const ModelSet& models);
void save_model_set(const ModelSet& models, const std::filesystem::path& path);

}  // namespace navint
