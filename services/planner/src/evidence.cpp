#include "navint/planner/evidence.hpp"

#include <algorithm>
#include <cmath>

namespace navint::planner {

Aspect aspect_of(const Pose& target, const Pose& actor) {
    const Vec2 d = actor.position - target.position;
    const Vec2 h = heading_vector(target.heading_rad);
    const double ahead = dot(d, h);
    const double across = std::abs(d.x_m * h.y_m - d.y_m * h.x_m);
    if (ahead > across) return Aspect::ahead;
    if (-ahead > across) return Aspect::astern;
    return Aspect::abeam;
}

std::vector<double> origin_inputs(const NetworkSpec& spec, std::uint32_t target, std::span<const Recognized> recognized,
                                  std::span<const Abnormal> abnormal, const Poses& poses,
                                  std::vector<std::vector<std::uint32_t>>* actors_out) {
    std::vector<double> out(spec.nodes.size(), 0.0);
    if (actors_out != nullptr) actors_out->resize(spec.nodes.size());  // each list emptied below, its storage kept
    std::vector<std::uint32_t> own;
    const auto target_pose = poses.find(target);
    for (std::size_t n = 0; n < spec.nodes.size(); ++n) {
        const auto& input = spec.nodes[n].input;
        std::vector<std::uint32_t>& actors = actors_out != nullptr ? (*actors_out)[n] : own;  // sorted, distinct below
        actors.clear();
        if (!input) continue;
        const auto intention = intention_from_string(input->evidence);
        const bool low_level = intention && is_low_level(*intention);
        auto from_where_asked = [&](std::uint32_t actor) {
            if (input->aspect == Aspect::any) return true;
            const auto a = poses.find(actor);
            if (a == poses.end() || target_pose == poses.end()) return false;
            return aspect_of(target_pose->second, a->second) == input->aspect;
        };
        if (low_level) {
            const bool still = target_pose != poses.end() && target_pose->second.speed_mps < kLyingStillMps;
            for (const Recognized& r : recognized) {
                const Intention seen = still && r.intention == Intention::intercept ? Intention::approach : r.intention;
                if (r.target == target && seen == *intention && r.actor != target && r.held_steps >= input->min_steps &&
                    from_where_asked(r.actor)) {
                    actors.push_back(r.actor);
                }
            }
        } else {
            for (const Abnormal& a : abnormal) {
                if (a.target == target && a.kind == input->evidence && from_where_asked(a.actor))
                    actors.push_back(a.actor);
            }
        }
        std::sort(actors.begin(), actors.end());
        actors.erase(std::unique(actors.begin(), actors.end()), actors.end());
        const auto count = static_cast<int>(actors.size());
        if (count >= input->min_actors) out[n] = input->per_actor ? input->gain * count : input->gain;
    }
    return out;
}

}  // namespace navint::planner
