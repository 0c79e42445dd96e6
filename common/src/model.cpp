#include "navint/common/model.hpp"

#include "navint/common/json_reader.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <set>

namespace navint {

namespace {

struct FeatureInfo {
    Feature feature;
    std::string_view name;
    std::string_view abbreviation;  // four letters at most, unique
    int alphabet;
    double default_threshold;
};

constexpr std::array<FeatureInfo, 11> kFeatures{{
    {Feature::distance_trend, "distance_trend", "dist", 3, 5.0},
    {Feature::bearing_trend, "bearing_trend", "bear", 3, 0.5},
    {Feature::actor_faces_target, "actor_faces_target", "afac", 2, 30.0},
    {Feature::target_faces_actor, "target_faces_actor", "tfac", 2, 30.0},
    {Feature::headings_alike, "headings_alike", "head", 2, 45.0},
    {Feature::relative_speed, "relative_speed", "rspd", 3, 0.5},
    {Feature::target_aspect, "target_aspect", "aspc", 4, 0.0},
    {Feature::closest_approach, "closest_approach", "cpa", 3, 60.0},
    {Feature::actor_speed_trend, "actor_speed_trend", "aspd", 3, 0.5},
    {Feature::range_rate, "range_rate", "rrat", 3, 1.0},
    {Feature::bearing_rate, "bearing_rate", "brat", 3, 0.1},
}};

const FeatureInfo& info(Feature f) {
    for (const auto& i : kFeatures) {
        if (i.feature == f) return i;
    }
    return kFeatures[0];
}

std::string num(double v) { return nlohmann::json(v).dump(); }

std::vector<double> read_vector(const nlohmann::json& value, const std::string& ptr, const std::string& file,
                                std::size_t expected) {
    if (!value.is_array()) throw FileError(file, ptr, "expected an array, got " + json_type_name(value));
    if (value.size() != expected) {
        throw FileError(file, ptr,
                        "expected " + std::to_string(expected) + " values, got " + std::to_string(value.size()));
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < value.size(); ++i) {
        const double v = json_number(value[i], ptr + "/" + std::to_string(i), file);
        if (v < 0.0)
            throw FileError(file, ptr + "/" + std::to_string(i), "a probability cannot be negative, got " + num(v));
        out.push_back(v);
    }
    return out;
}

void check_stochastic(const std::vector<double>& values, std::size_t rows, std::size_t cols, const std::string& ptr,
                      const std::string& file) {
    for (std::size_t r = 0; r < rows; ++r) {
        double sum = 0.0;
        for (std::size_t c = 0; c < cols; ++c) sum += values[r * cols + c];
        if (std::abs(sum - 1.0) > 1e-6) {
            throw FileError(
                file, rows == 1 ? ptr : ptr + "/" + std::to_string(r),
                (rows == 1 ? std::string("values") : "row " + std::to_string(r)) + " sum to " + num(sum) + ", not 1");
        }
    }
}

std::vector<double> read_matrix(const nlohmann::json& value, const std::string& ptr, const std::string& file,
                                std::size_t rows, std::size_t cols) {
    if (!value.is_array()) throw FileError(file, ptr, "expected an array of rows, got " + json_type_name(value));
    if (value.size() != rows) {
        throw FileError(file, ptr, "expected " + std::to_string(rows) + " rows, got " + std::to_string(value.size()));
    }
    std::vector<double> out;
    for (std::size_t r = 0; r < rows; ++r) {
        const auto row = read_vector(value[r], ptr + "/" + std::to_string(r), file, cols);
        out.insert(out.end(), row.begin(), row.end());
    }
    return out;
}

}  // namespace

std::string_view to_string(Feature feature) { return info(feature).name; }

std::string_view abbreviation(Feature feature) { return info(feature).abbreviation; }

std::optional<Feature> feature_from_string(std::string_view name) {
    for (const auto& i : kFeatures) {
        if (i.name == name) return i.feature;
    }
    return std::nullopt;
}

std::string feature_names() {
    std::string names;
    for (const auto& i : kFeatures) names += (names.empty() ? "" : ", ") + std::string(i.name);
    return names;
}

int alphabet_size(Feature feature) { return info(feature).alphabet; }
double default_threshold(Feature feature) { return info(feature).default_threshold; }

std::vector<FeatureSpec> thesis_features() {
    return {{Feature::distance_trend, default_threshold(Feature::distance_trend)},
            {Feature::bearing_trend, default_threshold(Feature::bearing_trend)},
            {Feature::actor_faces_target, default_threshold(Feature::actor_faces_target)},
            {Feature::target_faces_actor, default_threshold(Feature::target_faces_actor)},
            {Feature::headings_alike, default_threshold(Feature::headings_alike)}};
}

int ModelSet::symbols() const {
    int n = 1;
    for (const auto& f : features) n *= alphabet_size(f.kind);
    return n;
}

ModelSet model_set_from_json(const nlohmann::json& document, const std::string& source) {
    JsonObject root(document, "", source);
    const auto version = root.unsigned_integer("navint_models");
    if (version != 1) root.fail("navint_models", "unsupported format version " + std::to_string(version));
    ModelSet m;
    const auto& features = root.array("features");
    if (features.empty()) root.fail("features", "at least one feature is needed");
    std::set<Feature> seen;
    for (std::size_t i = 0; i < features.size(); ++i) {
        JsonObject f(features[i], "/features/" + std::to_string(i), source);
        const std::string name = f.string("name");
        const auto kind = feature_from_string(name);
        if (!kind) f.fail("name", "unknown feature '" + name + "' (expected one of " + feature_names() + ")");
        if (!seen.insert(*kind).second) f.fail("name", "feature '" + name + "' appears twice");
        const double threshold = f.number_or("threshold", default_threshold(*kind));
        if (threshold < 0.0) f.fail("threshold", "must be >= 0, got " + num(threshold));
        const double margin = f.number_or("margin_sigmas", 0.0);
        if (margin < 0.0 || margin > 10.0) f.fail("margin_sigmas", "must be within 0 to 10, got " + num(margin));
        f.finish();
        m.features.push_back({*kind, threshold, margin});
    }
    if (m.symbols() > 65535) root.fail("features", "too many symbols (" + std::to_string(m.symbols()) + " > 65535)");
    m.symbol_period_s = root.number("symbol_period_s");
    if (!(m.symbol_period_s > 0.0)) root.fail("symbol_period_s", "must be > 0");
    JsonObject filter = root.object("filter");
    const std::string mode = filter.string("mode");
    if (mode == "window") {
        m.filter.mode = FilterConfig::Mode::window;
        m.filter.window_symbols = static_cast<int>(filter.unsigned_integer("window_symbols", 100000));
        if (m.filter.window_symbols < 1) filter.fail("window_symbols", "must be >= 1");
    } else if (mode == "forgetting") {
        m.filter.mode = FilterConfig::Mode::forgetting;
        m.filter.forgetting = filter.number("forgetting");
        if (!(m.filter.forgetting > 0.0 && m.filter.forgetting <= 1.0))
            filter.fail("forgetting", "must be within (0, 1]");
        m.filter.switch_margin = filter.number_or("switch_margin", 0.0);
        if (!(m.filter.switch_margin >= 0.0) || !std::isfinite(m.filter.switch_margin))
            filter.fail("switch_margin", "must be a finite number >= 0 (0: no limit)");
        m.filter.manoeuvre_margin = filter.number_or("manoeuvre_margin", 0.0);
        if (!(m.filter.manoeuvre_margin >= 0.0) || !std::isfinite(m.filter.manoeuvre_margin))
            filter.fail("manoeuvre_margin", "must be a finite number >= 0 (0: none)");
        m.filter.manoeuvre_turn_deg = filter.number_or("manoeuvre_turn_deg", m.filter.manoeuvre_turn_deg);
        if (!(m.filter.manoeuvre_turn_deg > 0.0 && m.filter.manoeuvre_turn_deg < 180.0))
            filter.fail("manoeuvre_turn_deg", "must be within (0, 180) degrees");
        m.filter.manoeuvre_speed_mps = filter.number_or("manoeuvre_speed_mps", m.filter.manoeuvre_speed_mps);
        if (!(m.filter.manoeuvre_speed_mps > 0.0) || !std::isfinite(m.filter.manoeuvre_speed_mps))
            filter.fail("manoeuvre_speed_mps", "must be a finite number > 0");
        m.filter.manoeuvre_min_symbols = static_cast<int>(
            filter.unsigned_integer_or("manoeuvre_min_symbols", m.filter.manoeuvre_min_symbols, 100000));
    } else {
        filter.fail("mode", "unknown filter mode '" + mode + "' (expected window or forgetting)");
    }
    filter.finish();
    m.threshold_per_symbol = root.number("threshold_per_symbol");
    m.min_symbols = static_cast<int>(root.unsigned_integer_or("min_symbols", 3, 100000));
    m.max_range_m = root.number_or("max_range_m", m.max_range_m);
    m.min_actor_speed_mps = root.number_or("min_actor_speed_mps", m.min_actor_speed_mps);
    if (m.min_actor_speed_mps < 0.0) root.fail("min_actor_speed_mps", "must be >= 0");
    if (m.max_range_m < 0.0) root.fail("max_range_m", "must be >= 0 (0: no limit)");
    if (const nlohmann::json* training = root.find("training")) m.training_info = training->dump();

    const auto symbols = static_cast<std::size_t>(m.symbols());
    const auto& models = root.array("models");
    if (models.empty()) root.fail("models", "at least one model is needed");
    std::set<Intention> intentions;
    bool background_seen = false;
    for (std::size_t i = 0; i < models.size(); ++i) {
        const std::string ptr = "/models/" + std::to_string(i);
        JsonObject o(models[i], ptr, source);
        HmmModel h;
        const std::string name = o.string("intention");
        if (name == "none") {
            if (background_seen) o.fail("intention", "a second background ('none') model");
            background_seen = true;
            h.background = true;
            h.intention = Intention::transit;  // by convention; a background model has no intention
        } else {
            const auto intention = intention_from_string(name);
            if (!intention || !is_low_level(*intention)) {
                o.fail("intention", "unknown intention '" + name +
                                        "' (expected approach, pass, overtake, follow, intercept or none)");
            }
            if (!intentions.insert(*intention).second) o.fail("intention", "a second model for '" + name + "'");
            h.intention = *intention;
        }
        h.states = static_cast<int>(o.unsigned_integer("states", 1000));
        if (h.states < 1) o.fail("states", "must be >= 1");
        const auto n = static_cast<std::size_t>(h.states);
        h.pi = read_vector(o.at("pi"), o.pointer("pi"), source, n);
        check_stochastic(h.pi, 1, n, o.pointer("pi"), source);
        h.a = read_matrix(o.at("a"), o.pointer("a"), source, n, n);
        check_stochastic(h.a, n, n, o.pointer("a"), source);
        h.b = read_matrix(o.at("b"), o.pointer("b"), source, n, symbols);
        check_stochastic(h.b, n, symbols, o.pointer("b"), source);
        o.finish();
        m.models.push_back(std::move(h));
    }
    root.finish();
    return m;
}

ModelSet load_model_set(const std::filesystem::path& path) {
    return model_set_from_json(read_json_file(path), path.string());
}

nlohmann::json model_set_to_json(const ModelSet& m) {
    using nlohmann::json;
    json doc = {{"navint_models", 1}};
    json features = json::array();
    for (const auto& f : m.features) {
        nlohmann::json spec{{"name", std::string(to_string(f.kind))}, {"threshold", f.threshold}};
        if (f.margin_sigmas > 0.0) spec["margin_sigmas"] = f.margin_sigmas;
        features.push_back(std::move(spec));
    }
    doc["features"] = features;
    doc["symbol_period_s"] = m.symbol_period_s;
    if (m.filter.mode == FilterConfig::Mode::window) {
        doc["filter"] = {{"mode", "window"}, {"window_symbols", m.filter.window_symbols}};
    } else {
        doc["filter"] = {{"mode", "forgetting"}, {"forgetting", m.filter.forgetting}};
        if (m.filter.switch_margin > 0.0) doc["filter"]["switch_margin"] = m.filter.switch_margin;
        if (m.filter.manoeuvre_margin > 0.0) {
            doc["filter"]["manoeuvre_margin"] = m.filter.manoeuvre_margin;
            doc["filter"]["manoeuvre_turn_deg"] = m.filter.manoeuvre_turn_deg;
            doc["filter"]["manoeuvre_speed_mps"] = m.filter.manoeuvre_speed_mps;
            doc["filter"]["manoeuvre_min_symbols"] = m.filter.manoeuvre_min_symbols;
        }
    }
    doc["threshold_per_symbol"] = m.threshold_per_symbol;
    doc["min_symbols"] = m.min_symbols;
    doc["max_range_m"] = m.max_range_m;
    doc["min_actor_speed_mps"] = m.min_actor_speed_mps;
    if (!m.training_info.empty()) doc["training"] = json::parse(m.training_info);
    const auto symbols = static_cast<std::size_t>(m.symbols());
    json models = json::array();
    for (const auto& h : m.models) {
        const auto n = static_cast<std::size_t>(h.states);
        json a = json::array();
        json b = json::array();
        for (std::size_t i = 0; i < n; ++i) {
            a.push_back(std::vector<double>(h.a.begin() + static_cast<std::ptrdiff_t>(i * n),
                                            h.a.begin() + static_cast<std::ptrdiff_t>((i + 1) * n)));
            b.push_back(std::vector<double>(h.b.begin() + static_cast<std::ptrdiff_t>(i * symbols),
                                            h.b.begin() + static_cast<std::ptrdiff_t>((i + 1) * symbols)));
        }
        models.push_back({{"intention", h.background ? std::string("none") : std::string(to_string(h.intention))},
                          {"states", h.states},
                          {"pi", h.pi},
                          {"a", a},
                          {"b", b}});
    }
    doc["models"] = models;
    return doc;
}

void save_model_set(const ModelSet& models, const std::filesystem::path& path) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw FileError(path.string(), "", "cannot open for writing");
    out << model_set_to_json(models).dump(1) << '\n';
    if (!out) throw FileError(path.string(), "", "write failed");
}

}  // namespace navint
