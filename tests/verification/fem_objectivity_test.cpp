// Objectivity: a ring turned rigidly through 360 degrees stays stress-free (von Mises below 1e-6
// E, the bound asked of the FE verification). A small-strain element that is not objective would
// show stresses of order E times the rotation angle. The ring is the lining mesh of a drum without
// lifters.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/record_check.hpp"

#include "millsim/core/constants.hpp"
#include "millsim/fem/lining_mesh.hpp"
#include "millsim/fem/system.hpp"

namespace millsim {
namespace {

using test::Bound;
using test::expect_at_most;

fem::Mesh ring_mesh() {
  geometry::DrumSpec drum;
  drum.inner_diameter_m = 0.3;
  drum.length_m = 0.03;
  drum.end_walls = false;
  drum.lifters.count = 0;
  fem::LiningMeshSpec spec;
  spec.thickness_m = 0.03;  // thick and coarse: fewer steps per turn
  spec.element_size_m = 0.03;
  return fem::build_lining_mesh(drum, spec);
}

fem::Material steel() {
  fem::Material m;
  m.youngs_modulus_Pa = 200e9;
  m.poisson_ratio = 0.3;
  m.density_kg_m3 = 7800.0;
  return m;
}

double max_von_mises(const fem::FeSystem& fe) {
  double vm = 0.0;
  for (std::size_t e = 0; e < fe.element_count(); ++e) vm = std::max(vm, fe.von_mises_Pa(e));
  return vm;
}

// A free ring (no driven nodes) spinning at a speed whose centrifugal hoop stress rho omega^2 r^2
// is 1e-7 E, ten times below the limit: after a full turn it must still be stress-free.
void spin_free_ring(fem::HexFormulation formulation) {
  fem::Mesh mesh = ring_mesh();
  mesh.face_sets.erase(fem::kDrivenSet);
  const fem::Material m = steel();
  fem::FeSettings settings;
  settings.hex = formulation;
  settings.gravity_m_s2 = Vec3::Zero();
  fem::FeSystem fe(mesh, m, m, settings);
  const double r = 0.165;  // mid-radius
  const double omega = std::sqrt(1e-7 * m.youngs_modulus_Pa / m.density_kg_m3) / r;
  fe.initialise(0.0, omega);
  const double dt = fe.stable_dt_s();
  const long long steps = static_cast<long long>(std::ceil(2.0 * kPi / omega / dt));
  double vm = 0.0;
  for (long long s = 0; s < steps; ++s) {
    fe.step(dt, 0.0, 0.0);
    if (s % 1000 == 0) vm = std::max(vm, max_von_mises(fe));
  }
  vm = std::max(vm, max_von_mises(fe));
  // The ring has turned a full revolution: its nodes are back where they started.
  double drift = 0.0;
  for (std::size_t n = 0; n < fe.node_count(); ++n)
    drift = std::max(drift, (fe.positions_m()[n] - mesh.nodes_m[n]).norm());
  std::printf(
      "free ring, %s: %lld steps, max von Mises %.3g E, position error after 360 deg %.3g m\n",
      formulation == fem::HexFormulation::reduced ? "one-point" : "2x2x2", steps,
      vm / m.youngs_modulus_Pa, drift);
  const std::string name = formulation == fem::HexFormulation::reduced
                               ? "free ring, one-point hex: "
                               : "free ring, 2x2x2 hex: ";
  expect_at_most({name + "max von Mises after a rigid turn", "Pa",
                  "objectivity: stress-free rigid rotation (bound 1e-6 E)"},
                 vm, 1e-6 * m.youngs_modulus_Pa, Bound::below);
  expect_at_most({name + "node position error after 360 deg", "m", "1 % of the path"}, drift,
                 0.01 * omega * r * dt * static_cast<double>(steps), Bound::below);
}

TEST(FemObjectivity, FreeRingSpunThroughOneTurnOnePointHex) {
  spin_free_ring(fem::HexFormulation::reduced);
}

TEST(FemObjectivity, FreeRingSpunThroughOneTurnFullyIntegratedHex) {
  spin_free_ring(fem::HexFormulation::full);
}

// The driven ring: the outer nodes follow a prescribed turn (ramped up over a quarter turn), the
// rest follows through the elements. The inertial stresses of the ramp are far below 1e-6 E.
TEST(FemObjectivity, DrivenRingTurnedThroughOneTurn) {
  const fem::Mesh mesh = ring_mesh();
  const fem::Material m = steel();
  fem::FeSettings settings;
  settings.gravity_m_s2 = Vec3::Zero();
  fem::FeSystem fe(mesh, m, m, settings);
  const double omega = 20.0;  // rad/s
  const double dt = fe.stable_dt_s();
  const double ramp_s = 0.5 * kPi / omega;  // reaches full speed after 1/8 turn
  auto angle = [&](double t) {
    return t < ramp_s ? 0.5 * omega * t * t / ramp_s : omega * (t - 0.5 * ramp_s);
  };
  double vm = 0.0;
  long long s = 0;
  for (double t = 0.0; angle(t) < 2.0 * kPi; t += dt, ++s) {
    fe.step(dt, angle(t + dt), t < ramp_s ? omega * t / ramp_s : omega);
    if (s % 1000 == 0) vm = std::max(vm, max_von_mises(fe));
  }
  vm = std::max(vm, max_von_mises(fe));
  std::printf("driven ring: %lld steps, max von Mises %.3g E\n", s, vm / m.youngs_modulus_Pa);
  expect_at_most({"driven ring: max von Mises after a turn", "Pa",
                  "objectivity: stress-free rigid rotation (bound 1e-6 E)"},
                 vm, 1e-6 * m.youngs_modulus_Pa, Bound::below);
}

}  // namespace
}  // namespace millsim
