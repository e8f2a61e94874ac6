// The FE structure over ranks, for tests/mpi (mpirun) and the in-process ranks of the unit tests
// (tests/support/thread_comm.hpp, under the sanitizers): a steel cantilever clamped at x = 0
// (its face there driven at angle 0: held), under gravity and a pulse pushed into its free end,
// cut into slabs along its length, against one rank. A node sums its corner forces in the
// one-rank order over ranks too, so the motion must be one rank's bit for bit.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "fem_box.hpp"
#include "millsim/core/comm.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/core/slabs.hpp"
#include "millsim/fem/system.hpp"

namespace millsim::test {

struct FeBeam {
  static constexpr double kLength_m = 0.4;
  Box box;
  std::unique_ptr<fem::FeSystem> fe;
  std::vector<Index> tip;

  explicit FeBeam(fem::HexFormulation formulation) {
    box = box_mesh(40, 2, 3, Vec3(kLength_m, 0.02, 0.03));
    box.mesh.face_sets[fem::kDrivenSet] = box.mesh.face_sets.at("x0");
    fem::Material steel;
    steel.youngs_modulus_Pa = 210e9;
    steel.poisson_ratio = 0.3;
    steel.density_kg_m3 = 7850.0;
    fem::FeSettings settings;
    settings.hex = formulation;
    settings.check_interval_steps = 50;  // the deformed mesh's step check runs over the ranks too
    fe = std::make_unique<fem::FeSystem>(box.mesh, steel, steel, settings);
    tip = nodes_on_plane(box.mesh, 0, kLength_m);
  }

  // Steps with a sin² pulse pushed into the free end (and sideways, to bend the beam).
  void run(long steps) {
    fe->initialise(0.0, 0.0);
    const double dt = fe->stable_dt_s(), pulse_s = 200.0 * dt;
    for (long s = 0; s < steps; ++s) {
      const double t = static_cast<double>(s) * dt;
      const double load = t < pulse_s ? 500.0 * std::pow(std::sin(kPi * t / pulse_s), 2) : 0.0;
      for (Index i : tip)
        fe->applied_load_N[i] = Vec3(-load, 0.3 * load, 0.0) / static_cast<double>(tip.size());
      fe->step(dt, 0.0, 0.0);
    }
  }
};

struct FeRun {
  std::vector<Vec3> x, v;
  fem::FeEnergy energy;
  Vec3 drive_force_N = Vec3::Zero();
};

inline FeRun run_beam(FeBeam& b, long steps) {
  b.run(steps);
  return FeRun{b.fe->gather_positions(), b.fe->gather_velocities(), b.fe->energy(),
               b.fe->drive_force_N()};
}

// Over the ranks of comm, in slabs along the beam (each a few elements long at 3 ranks): the
// positions and velocities of every node equal one rank's to the last bit, every node and element
// has one owner, and the sums over the structure (energies, the clamp's reaction) agree to
// round-off (they add the ranks' shares in another order).
inline void expect_one_rank_structure(const Comm& comm, const FeRun& reference,
                                      fem::HexFormulation formulation, long steps) {
  FeBeam b(formulation);
  b.fe->distribute(comm, Slabs::uniform(0.0, FeBeam::kLength_m, comm.size()), /*axis=*/0);
  std::size_t owned_nodes = 0, owned_elements = 0;
  for (std::size_t n = 0; n < b.fe->node_count(); ++n) owned_nodes += b.fe->owns_node(n);
  for (std::size_t e = 0; e < b.fe->element_count(); ++e) owned_elements += b.fe->owns_element(e);
  EXPECT_GT(owned_nodes, 0u);
  if (comm.size() > 1) {
    EXPECT_LT(owned_nodes, b.fe->node_count());
  }
  EXPECT_EQ(comm.sum(static_cast<long long>(owned_nodes)),
            static_cast<long long>(b.fe->node_count()));
  EXPECT_EQ(comm.sum(static_cast<long long>(owned_elements)),
            static_cast<long long>(b.fe->element_count()));
  const FeRun got = run_beam(b, steps);
  ASSERT_EQ(got.x.size(), reference.x.size());
  std::size_t differ = 0;
  for (std::size_t n = 0; n < got.x.size(); ++n)
    differ += got.x[n] != reference.x[n] || got.v[n] != reference.v[n];
  EXPECT_EQ(differ, 0u) << "nodes whose state is not one rank's bit for bit";
  auto near = [](double x, double ref) {
    return std::abs(x - ref) <= 1e-10 * (std::abs(ref) + 1e-12);
  };
  EXPECT_TRUE(near(got.energy.kinetic_J, reference.energy.kinetic_J));
  EXPECT_TRUE(near(got.energy.strain_J, reference.energy.strain_J));
  EXPECT_TRUE(near(got.energy.external_work_J, reference.energy.external_work_J));
  EXPECT_TRUE(near(got.energy.drive_work_J, reference.energy.drive_work_J));
  EXPECT_LT((got.drive_force_N - reference.drive_force_N).norm(),
            1e-10 * reference.drive_force_N.norm());
  EXPECT_GT(reference.energy.strain_J, 0.0);
}

}  // namespace millsim::test
