#include "navint/common/geometry.hpp"

#include <gtest/gtest.h>

using namespace navint;

TEST(Geometry, WrapsAngles) {
    EXPECT_DOUBLE_EQ(wrap_two_pi(-std::numbers::pi / 2), 1.5 * std::numbers::pi);
    EXPECT_DOUBLE_EQ(wrap_two_pi(5 * std::numbers::pi), std::numbers::pi);
    EXPECT_DOUBLE_EQ(wrap_pi(1.5 * std::numbers::pi), -std::numbers::pi / 2);
    EXPECT_DOUBLE_EQ(wrap_pi(std::numbers::pi), std::numbers::pi);
    EXPECT_GE(wrap_two_pi(-1e-18), 0.0);
    EXPECT_LT(wrap_two_pi(-1e-18), kTwoPi);
}

TEST(Geometry, NauticalBearings) {
    EXPECT_NEAR(bearing_rad({0, 0}, {0, 10}), 0.0, 1e-12);                   // north
    EXPECT_NEAR(bearing_rad({0, 0}, {10, 0}), std::numbers::pi / 2, 1e-12);  // east
    EXPECT_NEAR(bearing_rad({0, 0}, {0, -10}), std::numbers::pi, 1e-12);     // south
    EXPECT_NEAR(bearing_rad({0, 0}, {-10, 0}), 1.5 * std::numbers::pi, 1e-12);
    const Vec2 east = heading_vector(std::numbers::pi / 2);
    EXPECT_NEAR(east.x_m, 1.0, 1e-12);
    EXPECT_NEAR(east.y_m, 0.0, 1e-12);
}

TEST(Geometry, PointInPolygon) {
    const Polygon square{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    EXPECT_TRUE(contains(square, {5, 5}));
    EXPECT_FALSE(contains(square, {15, 5}));
    EXPECT_FALSE(contains(square, {-0.1, 5}));
    const Polygon u_shape{{0, 0}, {30, 0}, {30, 30}, {20, 30}, {20, 10}, {10, 10}, {10, 30}, {0, 30}};
    EXPECT_FALSE(contains(u_shape, {15, 20}));  // inside the notch
    EXPECT_TRUE(contains(u_shape, {5, 20}));
}

TEST(Geometry, FindsSelfIntersections) {
    const Polygon square{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    EXPECT_FALSE(find_self_intersection(square).has_value());
    const Polygon bowtie{{0, 0}, {10, 10}, {10, 0}, {0, 10}};
    ASSERT_TRUE(find_self_intersection(bowtie).has_value());
    const Polygon folded{{0, 0}, {10, 0}, {5, 0}, {5, 5}};  // an edge doubles back on the previous one
    EXPECT_TRUE(find_self_intersection(folded).has_value());
}

TEST(Geometry, TriangulationCoversThePolygon) {
    const Polygon u_shape{{0, 0}, {30, 0}, {30, 30}, {20, 30}, {20, 10}, {10, 10}, {10, 30}, {0, 30}};
    for (const Polygon& polygon : {u_shape, Polygon(u_shape.rbegin(), u_shape.rend())}) {
        const auto triangles = triangulate(polygon);
        ASSERT_EQ(triangles.size(), 3 * (polygon.size() - 2));
        double area = 0.0;
        for (std::size_t t = 0; t < triangles.size(); t += 3) {
            area +=
                std::abs(signed_area({polygon[triangles[t]], polygon[triangles[t + 1]], polygon[triangles[t + 2]]}));
        }
        EXPECT_NEAR(area, std::abs(signed_area(polygon)), 1e-9);
        EXPECT_NEAR(area, 30 * 30 - 10 * 20, 1e-9);
    }
}
