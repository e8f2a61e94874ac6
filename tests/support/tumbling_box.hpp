// A random polydisperse charge tumbling in a turning closed box, long along z: the test case of
// the DEM over slabs (tests/mpi, tests/unit/dem/distributed_threads_test.cpp). Balls cross the
// middle of the box many times in 6 000 steps. expect_one_rank_trajectories() is the test: the
// slabs must give one rank's trajectories bit for bit (docs/parallel.md). Periodic: the box is
// open at its two ends and periodic along z over its length, and balls cross the seam too, from
// the last slab into the first and back.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "millsim/core/comm.hpp"
#include "millsim/core/slabs.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/geometry/box.hpp"

namespace millsim::test {

struct TumblingBox {
  static constexpr double kHalfWidth_m = 0.03;
  static constexpr double kLength_m = 0.12;
  static constexpr double kOmega_rad_s = 4.0;
  static constexpr int kSteps = 6000;

  static dem::Balls charge() {
    std::mt19937 rng(2026);
    std::uniform_real_distribution<double> radius(0.0035, 0.0045), unit(-1.0, 1.0);
    dem::Balls balls;
    constexpr double spacing = 0.0095;  // > the largest diameter: no initial overlaps
    for (int iz = 0; iz < 12; ++iz)
      for (int iy = 0; iy < 4; ++iy)
        for (int ix = 0; ix < 5; ++ix) {
          const Vec3 p(-0.024 + ix * 0.012, -0.025 + iy * 0.012, 0.006 + iz * spacing);
          balls.add(p, radius(rng), 7800.0, 2.0 * Vec3(unit(rng), unit(rng), unit(rng)),
                    50.0 * Vec3(unit(rng), unit(rng), unit(rng)));
        }
    return balls;
  }

  static dem::DemSystem system(bool periodic = false) {
    dem::Material soft;  // soft enough for a 4 µs step at these speeds
    soft.youngs_modulus_Pa = 5e8;
    soft.poisson_ratio = 0.3;
    soft.density_kg_m3 = 7800.0;
    const dem::PairLaw law = dem::make_pair_law(dem::NormalLaw::hertz, dem::RollingLaw::epsd, soft,
                                                soft, dem::PairProperties{0.5, 0.4, 0.05, 0.3});
    dem::DemSettings settings;
    settings.dt_s = 4e-6;
    settings.domain_lower_m = Vec3(-0.1, -0.1, -0.05);
    settings.domain_upper_m = Vec3(0.1, 0.1, 0.2);
    geometry::TriangleMesh box =
        geometry::closed_box(Vec3(-kHalfWidth_m, -kHalfWidth_m, 0.0),
                             Vec3(kHalfWidth_m, kHalfWidth_m, kLength_m), "box");
    if (periodic) {
      settings.period_z_m = kLength_m;
      settings.domain_lower_m.z() = 0.0;
      settings.domain_upper_m.z() = kLength_m;
      // The ends open: only the four sides along z.
      std::vector<std::array<Index, 3>> sides;
      for (const auto& t : box.triangles) {
        bool end = true;
        for (const Index n : t) {
          const double z = box.nodes_m[static_cast<std::size_t>(n)].z();
          end = end && std::abs(z - box.nodes_m[static_cast<std::size_t>(t[0])].z()) < 1e-12;
        }
        if (!end) sides.push_back(t);
      }
      box.triangles = std::move(sides);
    }
    std::vector<geometry::TriangleMesh> walls = {std::move(box)};
    return dem::DemSystem(charge(), law, law, std::move(walls), settings);
  }

  // One step of the turning box.
  static void step(dem::DemSystem& s, int k) { s.step(kOmega_rad_s * k * s.dt_s(), kOmega_rad_s); }
};

struct TumblingTrace {
  std::vector<double> torque_Nm;
  std::vector<std::uint8_t> crossed;  // per ball: its centre was in another slab than at the start
  std::vector<std::uint8_t> wrapped;  // per ball: its centre crossed the periodic seam
  std::vector<std::size_t> pair_contacts;
  dem::EnergyBudget energy;
  long long rebuilds = 0;
};

// Steps the box; with check_counts the global ball count is checked at every step, otherwise
// (one rank) the trace records which balls ever were in another slab than at the start.
inline TumblingTrace run_tumbling(dem::DemSystem& system, bool check_counts, const Slabs& slabs) {
  system.set_wall_motion(0.0, TumblingBox::kOmega_rad_s);
  system.initialise();
  TumblingTrace t;
  const dem::Balls start = TumblingBox::charge();
  t.crossed.assign(start.size(), 0);
  t.wrapped.assign(start.size(), 0);
  std::vector<double> z_last;
  for (const Vec3& p : start.position_m) z_last.push_back(p.z());
  const long long first_rebuilds = system.neighbour_rebuilds();
  for (int s = 1; s <= TumblingBox::kSteps; ++s) {
    TumblingBox::step(system, s);
    t.torque_Nm.push_back(system.drive_torque_Nm());
    t.pair_contacts.push_back(system.pair_contacts());
    if (check_counts) {
      EXPECT_EQ(system.global_ball_count(), start.size()) << "step " << s;
    } else {
      for (std::size_t b = 0; b < start.size(); ++b) {
        const double z = system.balls().position_m[b].z();
        t.crossed[b] |= slabs.owner(z) != slabs.owner(start.position_m[b].z());
        t.wrapped[b] |= std::abs(z - z_last[b]) > 0.5 * TumblingBox::kLength_m;
        z_last[b] = z;
      }
    }
  }
  t.energy = system.energy();
  t.rebuilds = system.neighbour_rebuilds() - first_rebuilds;
  return t;
}

// The system spread over the ranks of `comm` against `serial`, the same system stepped on one
// rank (its trace from run(serial, false, slabs)). Call on every rank.
inline void expect_one_rank_trajectories(const Comm& comm, const dem::DemSystem& serial,
                                         const TumblingTrace& reference, bool periodic = false) {
  const Slabs slabs = Slabs::uniform(0.0, TumblingBox::kLength_m, comm.size(), periodic);

  dem::DemSystem spread = TumblingBox::system(periodic);
  spread.distribute(comm, slabs);
  const TumblingTrace trace = run_tumbling(spread, true, slabs);
  EXPECT_GT(trace.rebuilds, 10) << "the balls must move enough to migrate";
  EXPECT_EQ(trace.rebuilds, reference.rebuilds);

  // Each rank held a share, and ghosts whenever there is more than one rank.
  if (comm.size() > 1) {
    EXPECT_LT(spread.owned_count(), serial.balls().size());
    EXPECT_GT(spread.balls().size(), spread.owned_count());
  }

  const dem::Balls all = spread.gather_balls(0);
  if (comm.rank() == 0) {
    const dem::Balls& ref = serial.balls();
    ASSERT_EQ(all.size(), ref.size());  // (after the last collective: returning is safe)
    double mass = 0.0, ref_mass = 0.0;
    int crossed = 0, wrapped = 0;
    for (std::size_t b = 0; b < ref.size(); ++b) {
      ASSERT_EQ(all.position_m[b], ref.position_m[b]) << "ball " << b;
      ASSERT_EQ(all.velocity_m_s[b], ref.velocity_m_s[b]) << "ball " << b;
      ASSERT_EQ(all.omega_rad_s[b], ref.omega_rad_s[b]) << "ball " << b;
      mass += all.mass_kg[b];
      ref_mass += ref.mass_kg[b];
      crossed += reference.crossed[b];
      wrapped += reference.wrapped[b];
    }
    EXPECT_EQ(mass, ref_mass);
    if (comm.size() > 1) {
      EXPECT_GE(crossed, 10) << "balls must have changed slab";
    }
    if (periodic) {
      EXPECT_GE(wrapped, 5) << "balls must have crossed the seam";
    }
  }
  // Sums over balls in another order: equal to round-off.
  for (std::size_t s = 0; s < reference.torque_Nm.size(); ++s) {
    EXPECT_NEAR(trace.torque_Nm[s], reference.torque_Nm[s],
                1e-9 * (1e-3 + std::abs(reference.torque_Nm[s])))
        << "step " << s + 1;
    EXPECT_EQ(trace.pair_contacts[s], reference.pair_contacts[s]) << "step " << s + 1;
  }
  const auto near = [](double a, double b) {
    return std::abs(a - b) <= 1e-9 * (1e-9 + std::abs(b));
  };
  EXPECT_TRUE(near(trace.energy.kinetic_J, reference.energy.kinetic_J));
  EXPECT_TRUE(near(trace.energy.potential_J, reference.energy.potential_J));
  EXPECT_TRUE(near(trace.energy.elastic_J, reference.energy.elastic_J));
  EXPECT_TRUE(near(trace.energy.drive_work_J, reference.energy.drive_work_J));
  EXPECT_TRUE(near(trace.energy.dissipated_normal_J, reference.energy.dissipated_normal_J));
  EXPECT_TRUE(near(trace.energy.dissipated_tangential_J, reference.energy.dissipated_tangential_J));
  EXPECT_TRUE(near(trace.energy.dissipated_rolling_J, reference.energy.dissipated_rolling_J));
}

}  // namespace millsim::test
