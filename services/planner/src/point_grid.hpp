#pragma once
// Points in square cells as large as a radius (the planner's own, inside services/planner/src): the
// points within the radius of a place are in the 3 × 3 cells around its cell.

#include "navint/common/geometry.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace navint::planner {

class PointGrid {
public:
    explicit PointGrid(double radius_m) : radius_m_(radius_m) {}

    /// Files point k (the k-th added) at p.
    void add(Vec2 p) {
        cells_[key(cell(p.x_m), cell(p.y_m))].push_back(at_.size());
        at_.push_back(p);
    }

    /// Calls visit(k) for every point k within the radius of p.
    template <class Visit>
    void near(Vec2 p, Visit&& visit) const {
        const std::int64_t cx = cell(p.x_m), cy = cell(p.y_m);
        for (std::int64_t y = cy - 1; y <= cy + 1; ++y) {
            for (std::int64_t x = cx - 1; x <= cx + 1; ++x) {
                const auto c = cells_.find(key(x, y));
                if (c == cells_.end()) continue;
                for (const std::size_t k : c->second) {
                    if (distance(at_[k], p) <= radius_m_) visit(k);
                }
            }
        }
    }

private:
    static std::uint64_t key(std::int64_t cx, std::int64_t cy) {
        return (static_cast<std::uint64_t>(cx) << 32) ^ (static_cast<std::uint64_t>(cy) & 0xffffffffULL);
    }
    std::int64_t cell(double v) const { return static_cast<std::int64_t>(std::floor(v / radius_m_)); }

    double radius_m_;
    std::vector<Vec2> at_;
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

}  // namespace navint::planner
