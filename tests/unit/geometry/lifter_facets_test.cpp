// Lifter bars with divided faces (LifterSpec::facet_size_m) against the undivided bars: the same
// surface (area, face directions, profile), triangles no wider than asked across the section.
#include <gtest/gtest.h>

#include <cmath>

#include "millsim/core/constants.hpp"
#include "millsim/geometry/lifter_shape.hpp"
#include "millsim/geometry/mill_geometry.hpp"

namespace millsim::geometry {
namespace {

DrumSpec sala(double facet_size_m, LifterProfile profile) {
  DrumSpec spec;
  spec.inner_diameter_m = 0.3;
  spec.length_m = 0.45;
  spec.lifters = {4, profile, 0.012, 0.016, 15.0, 10.0, facet_size_m};
  return spec;
}

double area(const TriangleMesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles)
    a += 0.5 * (m.nodes_m[t[1]] - m.nodes_m[t[0]]).cross(m.nodes_m[t[2]] - m.nodes_m[t[0]]).norm();
  return a;
}

TEST(LifterFacets, DividedBarsAreTheSameSurface) {
  for (LifterProfile profile : {LifterProfile::rectangular, LifterProfile::trapezoidal}) {
    const TriangleMesh coarse = build_drum(sala(0.0, profile)).lifters;
    const TriangleMesh fine = build_drum(sala(0.002, profile)).lifters;
    EXPECT_GT(fine.triangles.size(), 10 * coarse.triangles.size());
    EXPECT_NEAR(area(fine), area(coarse), 1e-12 * area(coarse));
    const auto a = lifter_shapes(coarse, 0.15), b = lifter_shapes(fine, 0.15);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_NEAR(b[k].height_m, a[k].height_m, 1e-12);
      EXPECT_NEAR(b[k].leading_face_angle_deg, a[k].leading_face_angle_deg, 1e-9);
      EXPECT_NEAR(b[k].trailing_face_angle_deg, a[k].trailing_face_angle_deg, 1e-9);
      EXPECT_NEAR(b[k].top_width_m, a[k].top_width_m, 1e-12);
    }
  }
}

TEST(LifterFacets, TrianglesAreNoWiderThanAskedAcrossTheSection) {
  const double facet = 0.002;
  const TriangleMesh fine = build_drum(sala(facet, LifterProfile::rectangular)).lifters;
  for (const auto& t : fine.triangles) {
    const Vec3 n =
        (fine.nodes_m[t[1]] - fine.nodes_m[t[0]]).cross(fine.nodes_m[t[2]] - fine.nodes_m[t[0]]);
    if (std::abs(n.normalized().z()) > 0.5) continue;  // end caps
    // Across the section: the extent of the triangle in the plane z = const.
    double span = 0.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        Vec3 d = fine.nodes_m[t[i]] - fine.nodes_m[t[j]];
        d.z() = 0.0;
        span = std::max(span, d.norm());
      }
    EXPECT_LE(span, facet + 1e-12);
  }
}

}  // namespace
}  // namespace millsim::geometry
