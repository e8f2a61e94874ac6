// Cantilever beam: static tip deflection and first bending frequency against beam theory, and the
// hourglass energy of the one-point hexahedron against the internal energy.
//
// Reference (../shared/reference/benchmarks.md): delta = P L^3 / (3 E I) (Euler–Bernoulli), plus
// Timoshenko's shear term P L / (k G A), k = 5/6 (0.2 % at L/h = 20); f_1 = (beta_1 L)^2 / (2 pi)
// sqrt(E I / (rho A L^4)), beta_1 L = 1.8751. Tolerance 2 %, the accuracy asked of the FE
// verification, at the mesh used here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "../support/fem_box.hpp"
#include "../support/record_check.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/fem/system.hpp"

namespace millsim {
namespace {

using test::Bound;
using test::expect_at_most;
using test::expect_relative;

struct Beam {
  double L = 1.0, h = 0.05;  // length and square section side (L / h = 20)
  double E = 210e9, nu = 0.3, rho = 7850.0;
  double load_N = 1000.0;
  double I() const { return h * h * h * h / 12.0; }
  double A() const { return h * h; }
  // plate: a strip of a plate in cylindrical bending, its bending modulus E / (1 − ν²)
  // (Timoshenko & Woinowsky-Krieger, Theory of Plates and Shells, ch. 1).
  bool plate = false;
  double bending_modulus() const { return plate ? E / (1.0 - nu * nu) : E; }
  double deflection_m() const {
    const double G = E / (2.0 * (1.0 + nu));
    return load_N * L * L * L / (3.0 * bending_modulus() * I()) +
           load_N * L / (5.0 / 6.0 * G * A());
  }
  double frequency_hz() const {
    const double bl = 1.87510407;
    return bl * bl / (2.0 * kPi) * std::sqrt(bending_modulus() * I() / (rho * A() * L * L * L * L));
  }
};

struct CantileverResult {
  double deflection_m = 0.0, frequency_hz = 0.0, hourglass_ratio = 0.0, energy_residual = 1.0;
  double tie_mismatch_m = 0.0;  // largest |x, y| difference of nodes tied across a seam
};

// Clamped at x = 0 (the "driven" face, held still), loaded downwards at x = L; settled with mass
// damping, then released to swing freely. beam.plate: periodic along z over its width, its two
// sides z = 0 and z = h tied (FeSettings::period_z_m), a strip of an endless plate.
CantileverResult run_cantilever(const Beam& beam, int n_long, int n_section,
                                fem::HexFormulation formulation,
                                fem::HourglassForm hourglass = fem::HourglassForm::physical) {
  test::Box box = test::box_mesh(n_long, n_section, n_section, Vec3(beam.L, beam.h, beam.h));
  box.mesh.face_sets[fem::kDrivenSet] = box.mesh.face_sets["x0"];
  fem::Material steel;
  steel.model = fem::MaterialModel::saint_venant_kirchhoff;
  steel.youngs_modulus_Pa = beam.E;
  steel.poisson_ratio = beam.nu;
  steel.density_kg_m3 = beam.rho;
  fem::FeSettings settings;
  settings.hex = formulation;
  settings.hourglass.form = hourglass;
  if (hourglass != fem::HourglassForm::physical) settings.hourglass.coefficient = 0.05;
  settings.gravity_m_s2 = Vec3::Zero();
  const double omega1 = 2.0 * kPi * beam.frequency_hz();
  settings.mass_damping_1_s = 2.0 * omega1;  // critical for the first mode
  if (beam.plate) settings.period_z_m = beam.h;
  fem::FeSystem fe(box.mesh, steel, steel, settings);
  const double dt = fe.stable_dt_s();

  // Tip load as a uniform shear traction: nodal shares by the tributary area of each node.
  const std::vector<Index> tip = test::nodes_on_plane(box.mesh, 0, beam.L);
  const double cell = beam.h / n_section;
  for (Index n : tip) {
    const Vec3& p = box.mesh.nodes_m[n];
    const bool edge_y = std::abs(p.y()) < 1e-9 || std::abs(p.y() - beam.h) < 1e-9;
    const bool edge_z = std::abs(p.z()) < 1e-9 || std::abs(p.z() - beam.h) < 1e-9;
    const double area = (edge_y ? 0.5 : 1.0) * (edge_z ? 0.5 : 1.0) * cell * cell;
    fe.applied_load_N[n] = Vec3(0.0, -beam.load_N * area / beam.A(), 0.0);
  }
  auto tip_deflection = [&] {
    double d = 0.0;
    for (Index n : tip) d += fe.positions_m()[n].y() - box.mesh.nodes_m[n].y();
    return -d / static_cast<double>(tip.size());
  };
  // Damped settling: about ten time constants of the first mode.
  const double settle_s = 12.0 / omega1;
  const long long settle_steps = static_cast<long long>(settle_s / dt);
  for (long long s = 0; s < settle_steps; ++s) fe.step(dt, 0.0, 0.0);
  CantileverResult r;
  r.deflection_m = tip_deflection();
  if (beam.plate) {
    const std::vector<Index> low = test::nodes_on_plane(box.mesh, 2, 0.0);
    const std::vector<Index> high = test::nodes_on_plane(box.mesh, 2, beam.h);
    for (std::size_t k = 0; k < low.size() && k < high.size(); ++k)
      r.tie_mismatch_m =
          std::max(r.tie_mismatch_m,
                   (fe.positions_m()[low[k]] - fe.positions_m()[high[k]]).head<2>().norm());
  }
  const fem::FeEnergy e = fe.energy();
  r.hourglass_ratio = e.hourglass_J / (e.strain_J + e.hourglass_J);
  // Energy: the load's work is what the beam stores plus what the damping took (for a load
  // applied at once, half and half), to the time integration error.
  r.energy_residual = (e.external_work_J - e.strain_J - e.hourglass_J - e.damping_J - e.kinetic_J) /
                      e.external_work_J;

  // Free vibration from the static shape (mostly the first mode): the period from the
  // upward zero crossings of the tip deflection about zero, over three periods.
  fem::FeSettings free = settings;
  free.mass_damping_1_s = 0.0;
  fem::FeSystem swing(box.mesh, steel, steel, free);
  swing.restore(fe.state());
  std::vector<double> crossings;
  double prev = r.deflection_m;
  const long long max_steps = static_cast<long long>(4.0 / beam.frequency_hz() / dt);
  for (long long s = 1; s <= max_steps && crossings.size() < 3; ++s) {
    swing.step(dt, 0.0, 0.0);
    double d = 0.0;
    for (Index n : tip) d += swing.positions_m()[n].y() - box.mesh.nodes_m[n].y();
    d = -d / static_cast<double>(tip.size());
    if (prev > 0.0 && d <= 0.0)
      crossings.push_back((static_cast<double>(s - 1) + prev / (prev - d)) * dt);
    prev = d;
  }
  if (crossings.size() >= 2)
    r.frequency_hz =
        static_cast<double>(crossings.size() - 1) / (crossings.back() - crossings.front());
  return r;
}

TEST(FemCantilever, OnePointHexMatchesBeamTheory) {
  const Beam beam;
  const CantileverResult r = run_cantilever(beam, 25, 5, fem::HexFormulation::reduced);
  std::printf(
      "one-point hex 25x5x5: deflection %.5g m (theory %.5g), f1 %.5g Hz (theory %.5g), "
      "hourglass/internal %.3g\n",
      r.deflection_m, beam.deflection_m(), r.frequency_hz, beam.frequency_hz(), r.hourglass_ratio);
  expect_relative({"static tip deflection", "m",
                   "Euler-Bernoulli P L^3/(3 E I) + Timoshenko shear term (benchmarks.md)"},
                  r.deflection_m, beam.deflection_m(), 0.02);
  expect_relative({"first bending frequency", "Hz",
                   "beam theory (beta_1 L)^2/(2 pi) sqrt(E I/(rho A L^4)) (benchmarks.md)"},
                  r.frequency_hz, beam.frequency_hz(), 0.02);
  expect_at_most({"hourglass / internal energy", "", "sanity bound"}, r.hourglass_ratio, 0.05,
                 Bound::below);
  expect_at_most({"|energy residual| of the free swing", "", "energy conservation"},
                 std::abs(r.energy_residual), 1e-3, Bound::below);
}

// The same beam as one period of an endless plate (its sides tied across the seam): it bends
// and swings as a plate strip in cylindrical bending, 1/(1 − ν²) = 1.099 times as stiff, and the
// tied nodes move as one.
TEST(FemCantilever, PeriodicStripBendsAsAPlate) {
  Beam plate;
  plate.plate = true;
  const CantileverResult r = run_cantilever(plate, 25, 5, fem::HexFormulation::reduced);
  std::printf(
      "periodic strip 25x5x5: deflection %.5g m (plate %.5g, beam %.5g), f1 %.5g Hz "
      "(plate %.5g), tied nodes apart by %.3g m\n",
      r.deflection_m, plate.deflection_m(), Beam{}.deflection_m(), r.frequency_hz,
      plate.frequency_hz(), r.tie_mismatch_m);
  expect_relative({"periodic strip: static tip deflection", "m",
                   "plate strip in cylindrical bending, E / (1 - nu^2) (Timoshenko & "
                   "Woinowsky-Krieger ch. 1) + Timoshenko shear term"},
                  r.deflection_m, plate.deflection_m(), 0.02);
  expect_relative({"periodic strip: first bending frequency", "Hz",
                   "plate strip: beam frequency with E / (1 - nu^2)"},
                  r.frequency_hz, plate.frequency_hz(), 0.02);
  // Tied nodes share every acceleration to the bit: they stay exactly one period apart.
  expect_at_most({"periodic strip: tied nodes' x, y apart", "m", "the tie: one node"},
                 r.tie_mismatch_m, 0.0);
}

// Mesh refinement study (docs/theory.md sec. 11): run with MILLSIM_FEM_STUDY=1; skipped in CI.
// Prints deflection and frequency errors for the one-point element with the physical and the
// Flanagan–Belytschko stiffness hourglass control, and for the fully integrated element.
TEST(FemCantilever, RefinementStudy) {
  if (std::getenv("MILLSIM_FEM_STUDY") == nullptr) GTEST_SKIP() << "set MILLSIM_FEM_STUDY=1";
  const Beam beam;
  struct Resolution {
    int n_long, n_section;
  };
  for (const Resolution m : {Resolution{13, 3}, Resolution{25, 5}, Resolution{40, 8}})
    for (int variant = 0; variant < 3; ++variant) {
      const fem::HexFormulation f =
          variant == 2 ? fem::HexFormulation::full : fem::HexFormulation::reduced;
      const fem::HourglassForm hg =
          variant == 1 ? fem::HourglassForm::stiffness : fem::HourglassForm::physical;
      const CantileverResult r = run_cantilever(beam, m.n_long, m.n_section, f, hg);
      std::printf("%2dx%dx%d %-22s deflection %+6.2f %%  f1 %+6.2f %%  hourglass/internal %.3f\n",
                  m.n_long, m.n_section, m.n_section,
                  variant == 0   ? "one-point, physical"
                  : variant == 1 ? "one-point, F&B 0.05"
                                 : "2x2x2 full",
                  100 * (r.deflection_m / beam.deflection_m() - 1),
                  100 * (r.frequency_hz / beam.frequency_hz() - 1), r.hourglass_ratio);
    }
}

}  // namespace
}  // namespace millsim
