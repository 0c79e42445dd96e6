#pragma once
// Planar geometry in the scenario frame: x east, y north, metres. Headings are nautical: radians
// clockwise from north, in [0, 2π).

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

namespace navint {

struct Vec2 {
    double x_m = 0.0;
    double y_m = 0.0;

    friend Vec2 operator+(Vec2 a, Vec2 b) { return {a.x_m + b.x_m, a.y_m + b.y_m}; }
    friend Vec2 operator-(Vec2 a, Vec2 b) { return {a.x_m - b.x_m, a.y_m - b.y_m}; }
    friend Vec2 operator*(Vec2 a, double s) { return {a.x_m * s, a.y_m * s}; }
    friend bool operator==(Vec2 a, Vec2 b) = default;
};

inline double dot(Vec2 a, Vec2 b) { return a.x_m * b.x_m + a.y_m * b.y_m; }
inline double cross(Vec2 a, Vec2 b) { return a.x_m * b.y_m - a.y_m * b.x_m; }
// sqrt, not hypot: hypot guards against overflow we cannot have here and is several times slower.
inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }
inline double distance(Vec2 a, Vec2 b) { return norm(a - b); }

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / std::numbers::pi; }
constexpr double knots_to_mps(double kn) { return kn * 1852.0 / 3600.0; }

/// Wraps an angle to [0, 2π).
double wrap_two_pi(double angle_rad);
/// Wraps an angle difference to (-π, π].
double wrap_pi(double angle_rad);
/// Unit vector of a nautical heading (0 = north = +y, π/2 = east = +x).
inline Vec2 heading_vector(double heading_rad) { return {std::sin(heading_rad), std::cos(heading_rad)}; }
/// Nautical bearing from `from` to `to`, in [0, 2π).
double bearing_rad(Vec2 from, Vec2 to);

using Polygon = std::vector<Vec2>;

/// Point-in-polygon by crossings (a point on the boundary may go either way).
bool contains(const Polygon& polygon, Vec2 point);
/// Signed area: positive when counter-clockwise.
double signed_area(const Polygon& polygon);
/// Whether two closed segments [a0,a1] and [b0,b1] intersect (touching counts).
bool segments_intersect(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1);
/// The first pair of non-adjacent edges that intersect, as edge indices, if any (O(n²)).
std::optional<std::pair<std::size_t, std::size_t>> find_self_intersection(const Polygon& polygon);
/// Ear-clipping triangulation of a simple polygon; indices into `polygon`, three per triangle.
std::vector<std::size_t> triangulate(const Polygon& polygon);

}  // namespace navint
