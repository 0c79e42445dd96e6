#include "navint/common/geometry.hpp"

#include <algorithm>
#include <numeric>

namespace navint {

double wrap_two_pi(double angle_rad) {
    double wrapped = std::fmod(angle_rad, kTwoPi);
    if (wrapped < 0.0) wrapped += kTwoPi;
    // fmod of a value just below 0 can round up to exactly 2π.
    return wrapped >= kTwoPi ? 0.0 : wrapped;
}

double wrap_pi(double angle_rad) {
    double wrapped = wrap_two_pi(angle_rad);
    return wrapped > std::numbers::pi ? wrapped - kTwoPi : wrapped;
}

double bearing_rad(Vec2 from, Vec2 to) {
    const Vec2 d = to - from;
    return wrap_two_pi(std::atan2(d.x_m, d.y_m));
}

bool contains(const Polygon& polygon, Vec2 point) {
    bool inside = false;
    const std::size_t n = polygon.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const Vec2 a = polygon[i];
        const Vec2 b = polygon[j];
        if ((a.y_m > point.y_m) != (b.y_m > point.y_m)) {
            const double x_cross = (b.x_m - a.x_m) * (point.y_m - a.y_m) / (b.y_m - a.y_m) + a.x_m;
            if (point.x_m < x_cross) inside = !inside;
        }
    }
    return inside;
}

double signed_area(const Polygon& polygon) {
    double twice_area = 0.0;
    const std::size_t n = polygon.size();
    for (std::size_t i = 0; i < n; ++i) twice_area += cross(polygon[i], polygon[(i + 1) % n]);
    return 0.5 * twice_area;
}

namespace {

int orientation(Vec2 a, Vec2 b, Vec2 c) {
    const double v = cross(b - a, c - a);
    return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0);
}

bool on_segment(Vec2 a, Vec2 b, Vec2 p) {
    return std::min(a.x_m, b.x_m) <= p.x_m && p.x_m <= std::max(a.x_m, b.x_m) && std::min(a.y_m, b.y_m) <= p.y_m &&
           p.y_m <= std::max(a.y_m, b.y_m);
}

}  // namespace

bool segments_intersect(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1) {
    const int o1 = orientation(a0, a1, b0);
    const int o2 = orientation(a0, a1, b1);
    const int o3 = orientation(b0, b1, a0);
    const int o4 = orientation(b0, b1, a1);
    if (o1 != o2 && o3 != o4) return true;
    if (o1 == 0 && on_segment(a0, a1, b0)) return true;
    if (o2 == 0 && on_segment(a0, a1, b1)) return true;
    if (o3 == 0 && on_segment(b0, b1, a0)) return true;
    if (o4 == 0 && on_segment(b0, b1, a1)) return true;
    return false;
}

std::optional<std::pair<std::size_t, std::size_t>> find_self_intersection(const Polygon& polygon) {
    const std::size_t n = polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = i + 1; j < n; ++j) {
            const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if (adjacent) {
                // Adjacent edges share a vertex; they only intersect improperly when they fold back.
                const std::size_t shared = j == i + 1 ? j : i;
                const Vec2 p = polygon[shared];
                const Vec2 a = polygon[(shared + n - 1) % n];
                const Vec2 b = polygon[(shared + 1) % n];
                if (orientation(a, p, b) == 0 && dot(a - p, b - p) > 0.0) return std::pair{i, j};
                continue;
            }
            if (segments_intersect(polygon[i], polygon[(i + 1) % n], polygon[j], polygon[(j + 1) % n])) {
                return std::pair{i, j};
            }
        }
    }
    return std::nullopt;
}

std::vector<std::size_t> triangulate(const Polygon& polygon) {
    std::vector<std::size_t> result;
    const std::size_t n = polygon.size();
    if (n < 3) return result;
    std::vector<std::size_t> ring(n);
    std::iota(ring.begin(), ring.end(), std::size_t{0});
    if (signed_area(polygon) < 0.0) std::reverse(ring.begin(), ring.end());

    auto is_ear = [&](std::size_t prev, std::size_t cur, std::size_t next) {
        const Vec2 a = polygon[ring[prev]];
        const Vec2 b = polygon[ring[cur]];
        const Vec2 c = polygon[ring[next]];
        if (cross(b - a, c - b) <= 0.0) return false;  // reflex or degenerate corner
        for (std::size_t k = 0; k < ring.size(); ++k) {
            if (k == prev || k == cur || k == next) continue;
            const Vec2 p = polygon[ring[k]];
            if (cross(b - a, p - a) >= 0.0 && cross(c - b, p - b) >= 0.0 && cross(a - c, p - c) >= 0.0) return false;
        }
        return true;
    };

    std::size_t guard = 0;
    while (ring.size() > 3 && guard < n * n) {
        bool clipped = false;
        for (std::size_t i = 0; i < ring.size(); ++i) {
            const std::size_t prev = (i + ring.size() - 1) % ring.size();
            const std::size_t next = (i + 1) % ring.size();
            if (is_ear(prev, i, next)) {
                result.insert(result.end(), {ring[prev], ring[i], ring[next]});
                ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
                clipped = true;
                break;
            }
        }
        if (!clipped) {
            // Collinear leftovers: drop the flattest corner so the loop always ends.
            ring.erase(ring.begin());
        }
        ++guard;
    }
    if (ring.size() == 3) result.insert(result.end(), {ring[0], ring[1], ring[2]});
    return result;
}

}  // namespace navint
