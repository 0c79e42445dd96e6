#include "ais_truth.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace navint::tools {

namespace {
constexpr double kKnot = 1852.0 / 3600.0;
constexpr double kCloseM = 0.25 * 1852.0;
constexpr double kUnderWayMps = 1.0 * kKnot;
}  // namespace

std::optional<Intention> geometric_truth(const ais::Sample& a, const ais::Sample& b, Vec2 a_before, Vec2 b_before,
                                         double b_heading_before) {
    const double apart = std::abs(wrap_pi(a.heading_rad - b.heading_rad));
    if (apart >= deg_to_rad(45.0)) return Intention::pass;
    // Astern by more than a hull's length along B's course (abeam is neither).
    const bool astern = dot(a_before - b_before, heading_vector(b_heading_before)) < -50.0;
    if (!astern) return std::nullopt;
    const double faster = a.speed_mps - b.speed_mps;
    if (faster > kKnot) return Intention::overtake;
    if (std::abs(faster) <= kKnot) return Intention::follow;
    return std::nullopt;
}

std::vector<ClosePass> find_close_passes(const ais::Tracks& tracks, double start_s, double end_s) {
    std::vector<ClosePass> out;
    struct Open {
        ClosePass best;
        double last_close_s = 0.0;
    };
    std::map<std::pair<std::uint32_t, std::uint32_t>, Open> open;
    std::vector<ais::Sample> now;
    auto close_out = [&](std::map<std::pair<std::uint32_t, std::uint32_t>, Open>::iterator it) {
        out.push_back(it->second.best);
        return open.erase(it);
    };
    for (double t = start_s; t <= end_s; t += 1.0) {
        tracks.sample(t, now);
        for (std::size_t i = 0; i < now.size(); ++i) {
            for (std::size_t j = i + 1; j < now.size(); ++j) {
                const ais::Sample &a = now[i], &b = now[j];
                if (a.speed_mps <= kUnderWayMps || b.speed_mps <= kUnderWayMps) continue;
                const double d = distance(a.position, b.position);
                if (d > kCloseM) continue;
                auto [it, fresh] = open.try_emplace(std::pair(a.mmsi, b.mmsi));
                if (fresh || d < it->second.best.distance_m) it->second.best = {a.mmsi, b.mmsi, t - start_s, d, a, b};
                it->second.last_close_s = t;
            }
        }
        // One encounter, unless apart (or one of them stopped) for more than two minutes.
        for (auto it = open.begin(); it != open.end();)
            it = t - it->second.last_close_s <= 120.0 ? std::next(it) : close_out(it);
    }
    for (auto it = open.begin(); it != open.end();) it = close_out(it);
    std::sort(out.begin(), out.end(), [](const ClosePass& x, const ClosePass& y) { return x.time_s < y.time_s; });
    return out;
}

const char* name_of(std::optional<Intention> intention) { return intention ? to_string(*intention).data() : "none"; }

EncounterJudgement judge_encounters(const ais::Tracks& tracks, double start_s, double duration_s,
                                    const PairCalls& calls) {
    // The call of (actor, target) in the minute before the CPA: the one made most often.
    const auto call_before = [&](std::uint32_t actor, std::uint32_t target, double cpa_s) -> std::optional<Intention> {
        const auto it = calls.find({actor, target});
        if (it == calls.end()) return std::nullopt;
        std::map<Intention, int> votes;
        for (const auto& [t, i] : it->second) {
            if (t >= cpa_s - 60.0 && t <= cpa_s) ++votes[i];
        }
        if (votes.empty()) return std::nullopt;
        return std::max_element(votes.begin(), votes.end(), [](auto& x, auto& y) { return x.second < y.second; })
            ->first;
    };
    EncounterJudgement out;
    std::vector<ais::Sample> before;
    for (const ClosePass& p : find_close_passes(tracks, start_s, start_s + duration_s)) {
        tracks.sample(start_s + p.time_s - 60.0, before);
        const auto find = [&](std::uint32_t id) -> const ais::Sample* {
            for (const auto& s : before)
                if (s.mmsi == id) return &s;
            return nullptr;
        };
        const ais::Sample* a_before = find(p.a);
        const ais::Sample* b_before = find(p.b);
        const auto judge = [&](std::uint32_t actor, std::uint32_t target, const ais::Sample& sa, const ais::Sample& sb,
                               const ais::Sample* pa, const ais::Sample* pb) {
            JudgedDirection d{actor, target, std::nullopt, call_before(actor, target, p.time_s)};
            if (pa != nullptr && pb != nullptr)
                d.truth = geometric_truth(sa, sb, pa->position, pb->position, pb->heading_rad);
            if (d.truth) {
                ++out.judged;
                if (d.recognized == d.truth) ++out.agreed;
                ++out.confusion[name_of(d.truth)][name_of(d.recognized)];
            }
            return d;
        };
        out.passes.push_back({p, judge(p.a, p.b, p.state_a, p.state_b, a_before, b_before),
                              judge(p.b, p.a, p.state_b, p.state_a, b_before, a_before)});
    }
    return out;
}

}  // namespace navint::tools
