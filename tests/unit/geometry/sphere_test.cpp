#include "millsim/geometry/sphere.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "millsim/core/constants.hpp"

namespace millsim::geometry {
namespace {

TEST(Icosphere, ClosedOutwardMeshOnTheSphere) {
  const double R = 0.01;
  for (int k = 0; k <= 3; ++k) {
    const TriangleMesh m = icosphere(R, k, "ball");
    const std::size_t faces = 20u << (2 * k);
    ASSERT_EQ(m.triangles.size(), faces);
    EXPECT_EQ(m.nodes_m.size(), 10u * (1u << (2 * k)) + 2u);
    for (const Vec3& p : m.nodes_m) EXPECT_NEAR(p.norm(), R, 1e-15);
    // Every edge is shared by exactly two faces, once in each direction (closed, consistently
    // oriented), and every normal points away from the centre.
    std::map<std::pair<Index, Index>, int> edges;
    double area = 0.0;
    for (const Triangle& t : m.triangles) {
      for (int e = 0; e < 3; ++e) ++edges[{t[e], t[(e + 1) % 3]}];
      const Vec3 n = (m.nodes_m[t[1]] - m.nodes_m[t[0]]).cross(m.nodes_m[t[2]] - m.nodes_m[t[0]]);
      EXPECT_GT(n.dot(m.nodes_m[t[0]]), 0.0);
      area += 0.5 * n.norm();
    }
    for (const auto& [e, count] : edges) {
      EXPECT_EQ(count, 1);
      EXPECT_EQ(edges.count({e.second, e.first}), 1u);
    }
    // The inscribed polyhedron's area approaches 4πR² from below as the faces shrink.
    EXPECT_LT(area, 4.0 * kPi * R * R);
    if (k == 3) {
      EXPECT_GT(area / (4.0 * kPi * R * R), 0.995);
    }
  }
}

TEST(FibonacciDirections, UnitVectorsWithZeroMean) {
  for (int n : {1, 2, 7, 50, 333}) {
    const auto d = fibonacci_directions(n);
    ASSERT_EQ(d.size(), static_cast<std::size_t>(n));
    Vec3 mean = Vec3::Zero();
    for (const Vec3& v : d) {
      EXPECT_NEAR(v.norm(), 1.0, 1e-14);
      mean += v;
    }
    mean /= n;
    // Equal-area bands in z: the mean z is exactly 0; the golden-angle turns spread x and y.
    if (n > 1) {
      EXPECT_NEAR(mean.z(), 0.0, 1e-14);
    }
    if (n >= 50) {
      EXPECT_LT(mean.norm(), 0.05);
    }
  }
}

}  // namespace
}  // namespace millsim::geometry
