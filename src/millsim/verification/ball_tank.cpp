// The tank of liquid with balls in it that the pulp-ball verification cases share.
#include "millsim/verification/ball_tank.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include "millsim/core/constants.hpp"
#include "millsim/geometry/box.hpp"
#include "millsim/sph/lattice.hpp"

namespace millsim::verification {

BallTank ball_tank(const Vec3& lo, const Vec3& hi, double level, const dem::Balls& balls,
                   sph::SphSettings st, bool periodic) {
  BallTank t;
  const double dp = st.dp_m;
  sph::LatticeSpec ls;
  ls.dp_m = dp;
  ls.dimension = 3;
  ls.wall_depth_m = st.support_m();
  sph::Lattice lattice;
  if (periodic) {
    ls.lower_m = lo;
    ls.upper_m = hi;
    ls.periodic = {true, true, true};
    ls.seed_m = lo + Vec3::Constant(0.5 * dp);
    lattice = sph::build_lattice({}, ls);
  } else {
    t.tank = geometry::surface_at_rest(geometry::closed_box(lo, hi, "tank"));
    ls.seed_m = lo + Vec3::Constant(1.5 * dp);
    lattice = sph::build_lattice({&t.tank}, ls);
  }
  coupling::SphDemSettings cs;
  cs.dp_m = dp;
  cs.wall_depth_m = st.support_m();
  const Index first = periodic ? 0 : 1;
  t.coupling = std::make_unique<coupling::SphDemCoupling>(balls, cs, first);
  std::vector<Vec3> points = t.coupling->outside_balls(lattice.fluid_points_m, balls);
  if (level < hi[1]) points = sph::points_in_box(points, lo, Vec3(hi[0], level, hi[2]));
  sph::WallParticles walls = std::move(lattice.walls);
  walls.append(t.coupling->wall_particles());
  std::vector<const geometry::Surface*> surfaces;
  if (!periodic) surfaces.push_back(&t.tank);
  for (const auto& s : t.coupling->surfaces()) surfaces.push_back(&s);
  if (periodic) {
    st.domain_lower_m = lo;
    st.domain_upper_m = hi;
    st.periodic = {true, true, true};
  } else {
    const Vec3 margin = Vec3::Constant(st.support_m() + 2.0 * dp);
    st.domain_lower_m = lo - margin;
    st.domain_upper_m = hi + margin;
  }
  sph::Fluid fluid =
      st.gravity_m_s2.squaredNorm() > 0.0
          ? sph::fluid_at_rest(points, lattice.cell_volume, st.eos, st.gravity_m_s2, dp)
          : sph::fluid_uniform(points, lattice.cell_volume, st.eos.rho0_kg_m3);
  t.sph = std::make_unique<sph::SphSystem>(std::move(fluid), std::move(walls), surfaces, st);
  t.coupling->configure(*t.sph, balls);
  return t;
}

sph::SphSettings liquid_settings(double dp, double depth_m, double viscosity_Pa_s) {
  sph::SphSettings st;
  st.dimension = 3;
  st.dp_m = dp;
  st.viscosity_Pa_s = viscosity_Pa_s;
  st.diffusion = sph::DensityDiffusion::fourtakas;
  // Mach 0.1 at the free-fall speed over the depth: density varies by about 1 %.
  st.eos.c0_m_s = 10.0 * std::sqrt(kStandardGravity_m_s2 * depth_m);
  return st;
}

dem::DemSystem free_balls(dem::Balls balls, double dt_s, const Vec3& gravity, const Vec3& lo,
                          const Vec3& hi, double period_z_m) {
  dem::DemSettings ds;
  ds.period_z_m = period_z_m;
  ds.gravity_m_s2 = gravity;
  ds.dt_s = dt_s;
  ds.domain_lower_m = lo;
  ds.domain_upper_m = hi;
  return dem::DemSystem(std::move(balls), dem::PairLaw{}, dem::PairLaw{}, {}, ds);
}

}  // namespace millsim::verification
