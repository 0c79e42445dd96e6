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

}  // namespace navint::tools
