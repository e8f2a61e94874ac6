// Hydrostatic tank (Adami, Hu & Adams 2012, §4.1): water at rest in a closed tank keeps the
// hydrostatic pressure p = ρ g (H − y); the floor carries the weight ρ g H per unit width.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/sph_cases.hpp"
#include "millsim/core/constants.hpp"

namespace millsim {
namespace {

struct TankResult {
  double floor_pressure_Pa, probe_Pa, probe_expected_Pa, rho_g_H, max_speed, sqrt_gH;
  bool all_inside;
};

TankResult run_tank(int dimension, sph::KernelType kernel, double settle_s) {
  const double width = 0.4, depth_z = 0.1, H = 0.2, dp = H / 40.0;
  const Vec3 lo(0.0, 0.0, dimension == 2 ? -0.05 : 0.0), hi(width, 0.3, dimension == 2 ? 0.05 : depth_z);
  geometry::Surface tank = test::box_surface(lo, hi, "tank");
  sph::SphSettings st;
  st.dimension = dimension;
  st.dp_m = dp;
  st.kernel = kernel;
  const double g = kStandardGravity_m_s2;
  st.eos.c0_m_s = 10.0 * std::sqrt(g * H);
  st.viscosity_Pa_s = 1e-3;
  st.diffusion = sph::DensityDiffusion::fourtakas;
  sph::LatticeSpec ls;
  ls.dp_m = dp;
  ls.dimension = dimension;
  ls.wall_depth_m = st.support_m();
  ls.seed_m = Vec3(0.5 * width, 0.5 * H, dimension == 2 ? 0.0 : 0.5 * depth_z);
  const sph::Lattice lattice = sph::build_lattice({&tank}, ls);
  const double area = dimension == 2 ? width : width * depth_z;
  const auto points = sph::fill_to_volume(lattice.fluid_points_m, lattice.cell_volume, area * H,
                                          st.gravity_m_s2);
  st.domain_lower_m = lo - Vec3::Constant(0.05);
  st.domain_upper_m = hi + Vec3::Constant(0.05);
  sph::SphSystem sys(sph::fluid_at_rest(points, lattice.cell_volume, st.eos, st.gravity_m_s2, dp),
                     lattice.walls, {&tank}, st);
  sys.initialise();
  const double dt = sys.stable_dt_s(std::sqrt(2.0 * g * H));
  const long steps = std::lround(settle_s / dt);
  // Time averages over the last quarter: the weakly compressible column rings acoustically.
  double floor_sum = 0.0, probe_sum = 0.0;
  double samples = 0;
  const Vec3 probe(0.5 * width, 0.25 * H, dimension == 2 ? 0.0 : 0.5 * depth_z);
  for (long s = 0; s < steps; ++s) {
    sys.step(dt);
    if (s >= 3 * steps / 4) {
      // The floor's share of the tank load: the wall particles below the floor plane.
      double fy = 0.0;
      const auto& w = sys.walls();
      for (std::size_t k = 0; k < w.size(); ++k)
        if (w.position_m[k][1] < 0.0 && w.position_m[k][0] > 0.0 && w.position_m[k][0] < width &&
            (dimension == 2 || (w.position_m[k][2] > 0.0 && w.position_m[k][2] < depth_z)))
          fy += w.force_N[k][1];
      floor_sum += -fy / area;
      probe_sum += sys.sample_pressure_Pa({probe})[0];
      samples += 1.0;
    }
  }
  TankResult r{};
  r.floor_pressure_Pa = floor_sum / samples;
  r.probe_Pa = probe_sum / samples;
  const double rho = st.eos.rho0_kg_m3;
  r.rho_g_H = rho * g * H;
  r.probe_expected_Pa = rho * g * (H - probe[1]);
  r.max_speed = sys.max_speed_m_s();
  r.sqrt_gH = std::sqrt(g * H);
  r.all_inside = true;
  for (const Vec3& p : sys.fluid().position_m)
    if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) r.all_inside = false;
  return r;
}

void check(const TankResult& r) {
  // Adami et al. (2012), Fig. 4: the settled column holds the hydrostatic pressure to about 1 %.
  EXPECT_NEAR(r.floor_pressure_Pa / r.rho_g_H, 1.0, 0.01);
  EXPECT_NEAR(r.probe_Pa / r.probe_expected_Pa, 1.0, 0.01);
  EXPECT_LT(r.max_speed, 0.01 * r.sqrt_gH);
  EXPECT_TRUE(r.all_inside);
  std::printf("floor %.5g Pa (rho g H %.5g), probe %.5g Pa (expected %.5g), max speed %.3g m/s "
              "(sqrt(gH) %.3g)\n",
              r.floor_pressure_Pa, r.rho_g_H, r.probe_Pa, r.probe_expected_Pa, r.max_speed,
              r.sqrt_gH);
}

TEST(SphHydrostatic, Tank2DWendland) { check(run_tank(2, sph::KernelType::wendland_c2, 2.0)); }
TEST(SphHydrostatic, Tank2DCubicSpline) { check(run_tank(2, sph::KernelType::cubic_spline, 2.0)); }

}  // namespace
}  // namespace millsim
