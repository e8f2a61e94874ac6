// The ball-surface contact of the DEM-FEM coupling on hand-made surfaces: one physical contact on
// a faceted flat surface with the Hertz force of the pair, reactions that balance force and
// moment exactly, friction history that survives the crossing of a triangle edge, the contact
// law chosen per triangle, and the wall velocity taken from the nodes.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "millsim/core/constants.hpp"
#include "millsim/coupling/dem_fem.hpp"
#include "millsim/dem/contact_law.hpp"

namespace millsim {
namespace {

constexpr double kRadius_m = 0.01;
constexpr double kOverlap_m = 1e-5;

dem::Material material(double E) {
  dem::Material m;
  m.name = "m";
  m.youngs_modulus_Pa = E;
  m.poisson_ratio = 0.3;
  m.density_kg_m3 = 7800.0;
  return m;
}

dem::PairLaw law(double E_surface, double friction = 0.3) {
  dem::PairProperties p;
  p.restitution = 1.0;  // no damping: the force is the elastic Hertz force
  p.sliding_friction = friction;
  return dem::make_pair_law(dem::NormalLaw::hertz, dem::RollingLaw::none, material(200e9),
                            material(E_surface), p);
}

// Hertz force of a sphere R on a flat surface (Johnson 1985, eq. 4.22 with R2 -> infinity).
double hertz_N(double E_surface, double overlap_m) {
  const double nu2 = 0.09;
  const double E_star = 1.0 / ((1.0 - nu2) / 200e9 + (1.0 - nu2) / E_surface);
  return 4.0 / 3.0 * E_star * std::sqrt(kRadius_m) * std::pow(overlap_m, 1.5);
}

// A square 0.1 m x 0.1 m in the plane z = 0, normal +z, cut into 2 n^2 triangles.
geometry::Surface flat_surface(int n) {
  geometry::Surface s;
  s.name = "flat";
  const double L = 0.1;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      s.nodes_m.emplace_back(-0.5 * L + L * i / n, -0.5 * L + L * j / n, 0.0);
  auto id = [&](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  s.velocities_m_s.assign(s.nodes_m.size(), Vec3::Zero());
  s.clear_forces();
  return s;
}

dem::Balls one_ball(const Vec3& x, const Vec3& v = Vec3::Zero()) {
  dem::Balls b;
  b.add(x, kRadius_m, 7800.0, v);
  return b;
}

TEST(DemFemContact, OneContactWithTheHertzForceOnAnyFeature) {
  // Over a face, on the shared diagonal of two triangles, and on a node shared by six.
  const geometry::Surface base = flat_surface(4);
  for (const Vec3& xy : {Vec3(0.013, 0.004, 0.0), Vec3(0.0125, 0.0125, 0.0), Vec3(0.0, 0.0, 0.0)}) {
    geometry::Surface s = base;
    coupling::DemFemContact contact(law(200e9), s, 1, kRadius_m);
    const dem::Balls balls = one_ball(xy + Vec3(0, 0, kRadius_m - kOverlap_m));
    std::vector<Vec3> f, t;
    contact.evaluate(balls, s, 0.0, 0.0, 1e-7, f, t);
    EXPECT_EQ(contact.contacts(), 1u) << xy.transpose();
    EXPECT_NEAR(f[0].z(), hertz_N(200e9, kOverlap_m), 1e-9 * hertz_N(200e9, kOverlap_m));
    EXPECT_NEAR(f[0].head<2>().norm(), 0.0, 1e-9 * f[0].norm());
  }
}

TEST(DemFemContact, ReactionsBalanceForceAndMoment) {
  geometry::Surface s = flat_surface(4);
  coupling::DemFemContact contact(law(200e9), s, 1, kRadius_m);
  // An oblique, sliding, spinning ball: normal, friction and the resulting moments.
  dem::Balls balls = one_ball(Vec3(0.007, -0.011, kRadius_m - kOverlap_m), Vec3(0.3, -0.2, 0.0));
  balls.omega_rad_s[0] = Vec3(1.0, 2.0, 3.0);
  std::vector<Vec3> f, t;
  contact.evaluate(balls, s, 0.0, 0.0, 1e-6, f, t);
  ASSERT_EQ(contact.contacts(), 1u);
  Vec3 sum = Vec3::Zero(), moment = Vec3::Zero();
  for (std::size_t i = 0; i < s.node_count(); ++i) {
    sum += s.forces_N[i];
    moment += s.nodes_m[i].cross(s.forces_N[i]);
  }
  const Vec3 ball_moment = balls.position_m[0].cross(f[0]) + t[0];
  const double scale = f[0].norm();
  EXPECT_LT((sum + f[0]).norm(), 1e-12 * scale);
  EXPECT_LT((moment + ball_moment).norm(), 1e-12 * scale);
  EXPECT_GT(f[0].head<2>().norm(), 0.0) << "no friction: nothing tested";
}

TEST(DemFemContact, CoupleToNodesIsExact) {
  const std::array<Vec3, 3> p = {Vec3(0.1, 0.0, 0.02), Vec3(0.12, 0.03, 0.0),
                                 Vec3(0.09, 0.02, 0.05)};
  const Vec3 M(0.3, -1.2, 0.7);
  const auto f = coupling::couple_to_nodes(p, M);
  Vec3 sum = Vec3::Zero(), moment = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    sum += f[i];
    moment += p[i].cross(f[i]);
  }
  EXPECT_LT(sum.norm(), 1e-12 * M.norm() / 0.01);
  EXPECT_LT((moment - M).norm(), 1e-12 * M.norm());
}

TEST(DemFemContact, FrictionHistorySurvivesTriangleEdges) {
  // A ball pressed into the surface slides slowly across many triangle edges without slipping
  // (μ large): the tangential spring keeps growing as ξ = ∫ v_t dt, so the friction force at the
  // end is k_t ξ for the whole path. A reset at an edge would leave only the last triangle's part.
  geometry::Surface s = flat_surface(8);  // triangles of 12.5 mm
  coupling::DemFemContact contact(law(200e9, 10.0), s, 1, kRadius_m);
  const double v = 0.05, dt = 1e-6;
  dem::Balls balls = one_ball(Vec3(-0.03, 0.0011, kRadius_m - kOverlap_m), Vec3(v, 0.0, 0.0));
  std::vector<Vec3> f, t;
  const int steps = 1000;  // 50 mm: several edges
  for (int k = 0; k < steps; ++k) {
    balls.position_m[0].x() += v * dt;
    s.clear_forces();
    contact.evaluate(balls, s, 0.0, 0.0, dt, f, t);
    ASSERT_EQ(contact.contacts(), 1u) << "step " << k;
  }
  // Mindlin no-slip stiffness k_t = 8 G* a, a = √(R δ), G* = G / (2 (2 − ν)) per body pair.
  const double G = 200e9 / (2.0 * 1.3);
  const double G_star = 1.0 / (2.0 * (2.0 - 0.3) / G);
  const double k_t = 8.0 * G_star * std::sqrt(kRadius_m * kOverlap_m);
  const double expected = k_t * v * dt * steps;
  EXPECT_NEAR(-f[0].x(), expected, 0.01 * expected);
}

TEST(DemFemContact, LawPerTriangleMaterial) {
  // The left half of the square is "rubber" (law 1), the right half steel (law 0).
  geometry::Surface s = flat_surface(4);
  std::vector<std::uint8_t> which;
  for (const auto& tri : s.triangles) {
    const double xc = (s.nodes_m[tri[0]].x() + s.nodes_m[tri[1]].x() + s.nodes_m[tri[2]].x()) / 3;
    which.push_back(xc < 0.0 ? 1 : 0);
  }
  coupling::DemFemContact contact({law(200e9), law(10e6)}, which, s, 2, kRadius_m);
  dem::Balls balls = one_ball(Vec3(-0.02, 0.003, kRadius_m - kOverlap_m));
  balls.add(Vec3(0.02, 0.003, kRadius_m - kOverlap_m), kRadius_m, 7800.0);
  std::vector<Vec3> f, t;
  contact.evaluate(balls, s, 0.0, 0.0, 1e-7, f, t);
  EXPECT_NEAR(f[0].z(), hertz_N(10e6, kOverlap_m), 1e-9 * hertz_N(10e6, kOverlap_m));
  EXPECT_NEAR(f[1].z(), hertz_N(200e9, kOverlap_m), 1e-9 * hertz_N(200e9, kOverlap_m));
}

TEST(DemFemContact, WallVelocityFromTheNodes) {
  // The surface slides under a ball at rest: the friction on the ball points along the surface's
  // motion, as for a ball moving the other way over a surface at rest.
  geometry::Surface s = flat_surface(4);
  coupling::DemFemContact contact(law(200e9), s, 1, kRadius_m);
  s.velocities_m_s.assign(s.node_count(), Vec3(0.0, 0.2, 0.0));
  const dem::Balls balls = one_ball(Vec3(0.004, 0.006, kRadius_m - kOverlap_m));
  std::vector<Vec3> f, t;
  contact.evaluate(balls, s, 0.0, 0.0, 1e-6, f, t);
  EXPECT_GT(f[0].y(), 0.0);
  EXPECT_NEAR(f[0].x(), 0.0, 1e-12);
}

}  // namespace
}  // namespace millsim
