// Shared set-up of the DEM verification tests: the materials of the published benchmarks, Hertz
// theory written out independently of the code under test, a flat wall of two triangles, and a
// recorder that runs one impact and returns its peak force, contact duration and rebound.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "millsim/core/constants.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/core/types.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/material.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/geometry/surface.hpp"

namespace millsim::dem::testing {

// Runs the enclosing scope on a given number of threads and restores the previous count. The
// benchmarks hold one or two balls, for which a thread team only adds fork and join overhead.
class ScopedThreadCount {
 public:
  explicit ScopedThreadCount(int threads) : previous_(thread_count()) { set_thread_count(threads); }
  ~ScopedThreadCount() { set_thread_count(previous_); }
  ScopedThreadCount(const ScopedThreadCount&) = delete;
  ScopedThreadCount& operator=(const ScopedThreadCount&) = delete;

 private:
  int previous_;
};

inline Material material(std::string name, double youngs_modulus_Pa, double poisson_ratio,
                         double density_kg_m3) {
  Material m;
  m.name = std::move(name);
  m.youngs_modulus_Pa = youngs_modulus_Pa;
  m.poisson_ratio = poisson_ratio;
  m.density_kg_m3 = density_kg_m3;
  return m;
}

// Chung & Ooi (2011), Granular Matter 13:643, table of test materials (benchmarks.md, DEM).
inline Material glass() {
  return material("glass", 4.8e10, 0.20, 2800.0);
}
inline Material limestone() {
  return material("limestone", 2.0e10, 0.25, 2500.0);
}
inline Material aluminium_alloy() {
  return material("Al alloy", 7.0e10, 0.30, 2699.0);
}
inline Material magnesium_alloy() {
  return material("Mg alloy", 4.0e10, 0.35, 1800.0);
}
inline Material aluminium_oxide() {
  return material("Al oxide", 3.8e11, 0.23, 4000.0);
}
inline Material cast_iron() {
  return material("cast iron", 1.0e11, 0.25, 7000.0);
}
inline Material aluminium_alloy_test4() {
  return material("Al alloy", 7.0e10, 0.33, 2700.0);
}

// The "rigid" plane of the benchmark: the same material made this much stiffer, as in the derived
// reference values of benchmarks.md ("plane 1000x stiffer").
constexpr double kRigidWallStiffening = 1000.0;
inline Material rigid_wall_of(const Material& m) {
  Material w = m;
  w.name = m.name + " (rigid wall)";
  w.youngs_modulus_Pa *= kRigidWallStiffening;
  return w;
}

inline double sphere_mass_kg(const Material& m, double radius_m) {
  return m.density_kg_m3 * 4.0 / 3.0 * kPi * radius_m * radius_m * radius_m;
}

// 1/E* = (1-ν1²)/E1 + (1-ν2²)/E2 (Johnson 1985, Contact Mechanics, eq. 4.22), written here again
// so that the reference does not borrow the code under test.
inline double hertz_modulus_Pa(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_Pa);
}

// Elastic Hertz impact at relative normal speed v (benchmarks.md; Johnson 1985, §11.4):
// δ_max = (15 m* v² / (16 E* √R*))^(2/5), F_max = (4/3) E* √R* δ_max^(3/2),
// t_c = 2.868 (m*² / (R* E*² v))^(1/5).
struct HertzImpact {
  double max_overlap_m;
  double peak_force_N;
  double contact_time_s;
};

inline HertzImpact hertz_impact(double E_star_Pa, double R_star_m, double m_star_kg,
                                double speed_m_s) {
  HertzImpact h{};
  h.max_overlap_m = std::pow(
      15.0 * m_star_kg * speed_m_s * speed_m_s / (16.0 * E_star_Pa * std::sqrt(R_star_m)), 0.4);
  h.peak_force_N = 4.0 / 3.0 * E_star_Pa * std::sqrt(R_star_m) * std::pow(h.max_overlap_m, 1.5);
  h.contact_time_s =
      2.868 * std::pow(m_star_kg * m_star_kg / (R_star_m * E_star_Pa * E_star_Pa * speed_m_s), 0.2);
  return h;
}

// A square plane y = 0 of half-width half_size_m in the body frame, two triangles sharing the
// diagonal x = z, both with (b-a)x(c-a) along +y (towards the balls above it).
inline geometry::TriangleMesh floor_plane(double half_size_m) {
  const double L = half_size_m;
  geometry::TriangleMesh mesh;
  mesh.name = "floor";
  mesh.nodes_m = {Vec3(-L, 0.0, -L), Vec3(-L, 0.0, L), Vec3(L, 0.0, L), Vec3(L, 0.0, -L)};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

// Settings for a benchmark without gravity in a box of half-width half_box_m around the origin.
inline DemSettings settings_without_gravity(double dt_s, double half_box_m) {
  DemSettings s;
  s.gravity_m_s2 = Vec3::Zero();
  s.dt_s = dt_s;
  s.domain_lower_m = Vec3::Constant(-half_box_m);
  s.domain_upper_m = Vec3::Constant(half_box_m);
  return s;
}

// What one impact produced. Times count from the state passed to initialise().
struct ImpactRecord {
  double peak_force_N = 0.0;      // largest |force on ball 0| seen at the end of a step
  double contact_start_s = -1.0;  // overlap crossing zero upwards, interpolated between steps
  double contact_end_s = -1.0;    // overlap crossing zero downwards, interpolated between steps
  bool separated = false;
  double duration_s() const { return contact_end_s - contact_start_s; }
};

// Steps the system until the overlap given by overlap_m(system) has risen above zero and fallen
// below it again (then the bodies fly freely), or max_steps. The zero crossings are interpolated
// linearly: near them the force vanishes and the relative speed is constant to first order.
inline ImpactRecord run_impact(DemSystem& system,
                               const std::function<double(const DemSystem&)>& overlap_m,
                               long max_steps) {
  ImpactRecord rec;
  const double dt = system.dt_s();
  double previous = overlap_m(system);
  for (long step = 1; step <= max_steps; ++step) {
    system.step(0.0, 0.0);
    const double now = overlap_m(system);
    const double t = static_cast<double>(step) * dt;
    rec.peak_force_N = std::max(rec.peak_force_N, system.balls().force_N[0].norm());
    if (previous <= 0.0 && now > 0.0 && rec.contact_start_s < 0.0)
      rec.contact_start_s = t - dt * now / (now - previous);
    if (rec.contact_start_s >= 0.0 && previous > 0.0 && now <= 0.0) {
      rec.contact_end_s = t - dt * now / (now - previous);
      rec.separated = true;
      break;
    }
    previous = now;
  }
  return rec;
}

// Overlap of ball 0 with the plane y = 0, and of balls 0 and 1 with each other.
inline double floor_overlap_m(const DemSystem& s) {
  return s.balls().radius_m[0] - s.balls().position_m[0].y();
}
inline double pair_overlap_m(const DemSystem& s) {
  const Balls& b = s.balls();
  return b.radius_m[0] + b.radius_m[1] - (b.position_m[0] - b.position_m[1]).norm();
}

// The restitution of a head-on impact of two equal balls of `m` and radius r meeting at relative
// speed v: relative normal velocity after / before. The step is the contact time at v over
// steps_per_contact; they start five steps apart.
inline double head_on_restitution(const PairLaw& law, const Material& m, double radius_m,
                                  double speed_m_s, double steps_per_contact) {
  constexpr double kApproachSteps = 5.0;
  const double mass = sphere_mass_kg(m, radius_m);
  const double dt = contact_time_s(law, 0.5 * radius_m, 0.5 * mass, speed_m_s) / steps_per_contact;
  const double gap = speed_m_s * kApproachSteps * dt;
  Balls balls;
  balls.add(Vec3(-radius_m - 0.5 * gap, 0.0, 0.0), radius_m, m.density_kg_m3,
            Vec3(0.5 * speed_m_s, 0.0, 0.0));
  balls.add(Vec3(radius_m + 0.5 * gap, 0.0, 0.0), radius_m, m.density_kg_m3,
            Vec3(-0.5 * speed_m_s, 0.0, 0.0));
  DemSystem system(balls, law, law, {}, settings_without_gravity(dt, 0.1));
  system.initialise();
  const ImpactRecord rec =
      run_impact(system, pair_overlap_m, 50 * static_cast<long>(steps_per_contact));
  EXPECT_TRUE(rec.separated);
  const Balls& b = system.balls();
  return (b.velocity_m_s[1].x() - b.velocity_m_s[0].x()) / speed_m_s;
}

}  // namespace millsim::dem::testing
