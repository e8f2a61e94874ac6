// The wear map of analysis/liner_wear.hpp on the parametric SALA drum: contacts booked on the
// triangle they lie on (exact-surface points on the facet under them), sums per surface and per
// lifter bar, depths per triangle and node, rates, and the checkpoint state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "millsim/analysis/liner_wear.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/geometry/mill_geometry.hpp"

namespace millsim::analysis {
namespace {

geometry::MillMeshes sala() {
  geometry::DrumSpec spec;
  spec.inner_diameter_m = 0.3;
  spec.length_m = 0.45;
  spec.max_facet_angle_deg = 1.0;
  spec.lifters = {4, geometry::LifterProfile::rectangular, 0.012, 0.012, 0.0, 0.0};
  return geometry::build_drum(spec);
}

// One liner mesh of the shell and the lifter bars, as an STL holds it.
geometry::TriangleMesh one_liner(const geometry::MillMeshes& m) {
  geometry::TriangleMesh liner{"liner", m.shell.nodes_m, m.shell.triangles};
  const Index base = static_cast<Index>(liner.nodes_m.size());
  liner.nodes_m.insert(liner.nodes_m.end(), m.lifters.nodes_m.begin(), m.lifters.nodes_m.end());
  for (const auto& t : m.lifters.triangles)
    liner.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return liner;
}

LinerWear sala_wear() {
  const geometry::MillMeshes m = sala();
  return LinerWear({m.shell, m.lifters, m.end_walls}, {}, 7800.0);
}

TEST(LinerWear, ExactShellPointIsBookedOnTheFacetUnderIt) {
  LinerWear w = sala_wear();
  // A point on the circle r = R at 100.3°, mid-length: the facet spanning 100°..101°.
  const double a = 100.3 * kPi / 180.0;
  const dem::WallWear c{0, -1, Vec3(0.15 * std::cos(a), 0.15 * std::sin(a), 0.2), 1e-12};
  w.add(std::span<const dem::WallWear>(&c, 1));
  const auto& v = w.triangle_volume_m3(0);
  std::size_t hit = 0;
  for (std::size_t t = 0; t < v.size(); ++t)
    if (v[t] > 0.0) hit = t;
  const auto& mesh = w.meshes()[0];
  const auto& tri = mesh.triangles[hit];
  const Vec3 centre = (mesh.nodes_m[tri[0]] + mesh.nodes_m[tri[1]] + mesh.nodes_m[tri[2]]) / 3.0;
  const double centre_deg = std::atan2(centre.y(), centre.x()) * 180.0 / kPi;
  EXPECT_GT(centre_deg, 100.0);
  EXPECT_LT(centre_deg, 101.0);
  EXPECT_DOUBLE_EQ(w.total_volume_m3(), 1e-12);
}

TEST(LinerWear, RegionsSumPerSurfaceAndLifterWithRates) {
  LinerWear w = sala_wear();
  // Lifter bars are numbered by their angle from +x: bar 1 stands at 90°.
  const auto& lifter = w.triangle_lifter(1);
  std::size_t t90 = 0;
  while (lifter[t90] != 1) ++t90;
  const std::vector<dem::WallWear> contacts{{1, static_cast<Index>(t90), Vec3::Zero(), 3e-12},
                                            {1, static_cast<Index>(t90), Vec3::Zero(), 1e-12},
                                            {2, 0, Vec3::Zero(), 5e-12}};
  w.add(contacts);
  w.add_time(0.5);
  const std::vector<WearRegion> regions = w.regions();
  // shell, lifters and its 4 bars, end walls
  ASSERT_EQ(regions.size(), 7U);
  EXPECT_EQ(regions[1].surface, "lifters");
  EXPECT_EQ(regions[1].lifter, -1);
  EXPECT_DOUBLE_EQ(regions[1].volume_m3, 4e-12);
  EXPECT_DOUBLE_EQ(regions[3].volume_m3, 4e-12);  // bar 1
  EXPECT_EQ(regions[2].volume_m3, 0.0);
  const double area = w.triangle_area_m2(1, t90);
  EXPECT_DOUBLE_EQ(regions[3].max_depth_m, 4e-12 / area);
  EXPECT_DOUBLE_EQ(regions[3].max_depth_rate_mm_per_1000h, 4e-12 / area / 0.5 * 3.6e6 * 1e3);
  EXPECT_DOUBLE_EQ(regions[3].mass_kg, 4e-12 * 7800.0);
  EXPECT_DOUBLE_EQ(regions[6].volume_rate_m3_s, 1e-11);
  // The node depths carry the volume: Σ node depth × node area share = Σ volume.
  const std::vector<double> depth = w.triangle_depth_m(1);
  EXPECT_DOUBLE_EQ(depth[t90], 4e-12 / area);
  const std::vector<double> nodes = w.node_depth_m(1);
  for (Index n : w.meshes()[1].triangles[t90]) EXPECT_GT(nodes[n], 0.0);
}

TEST(LinerWear, LiftersOfAnStlLinerAreItsPartsOffTheShell) {
  const geometry::MillMeshes m = sala();
  const geometry::TriangleMesh liner = one_liner(m);
  const std::vector<int> part = lifter_of_triangles(liner, false);
  for (std::size_t t = 0; t < m.shell.triangles.size(); ++t) EXPECT_EQ(part[t], -1) << t;
  const std::vector<int> bars = lifter_of_triangles(m.lifters, true);
  for (std::size_t t = 0; t < m.lifters.triangles.size(); ++t)
    EXPECT_EQ(part[m.shell.triangles.size() + t], bars[t]) << t;
}

TEST(LinerWear, WornShellFacetsStayShell) {
  const geometry::MillMeshes m = sala();
  geometry::TriangleMesh liner = one_liner(m);
  // One shell node worn 1 mm outwards tilts its facets by some 20°: they are still shell.
  liner.nodes_m[5] *= 1.0 + 1e-3 / 0.15;
  const std::vector<int> part = lifter_of_triangles(liner, false);
  for (std::size_t t = 0; t < m.shell.triangles.size(); ++t) EXPECT_EQ(part[t], -1) << t;
  EXPECT_EQ(*std::max_element(part.begin(), part.end()), 3);
}

TEST(LinerWear, RestoreRefusesAStateOfAnotherMill) {
  LinerWear w = sala_wear();
  LinerWear::State s = w.state();
  s.volume_m3[0].pop_back();
  EXPECT_THROW(w.restore(s), Error);
  s.volume_m3.pop_back();
  EXPECT_THROW(w.restore(s), Error);
}

}  // namespace
}  // namespace millsim::analysis
