// The tank of liquid with balls in it that the pulp-ball verification cases (sph_dem_*) share:
// the liquid's settings, the tank and its coupling to the balls, and the balls as a DEM system.
#pragma once

#include <memory>

#include "millsim/core/types.hpp"
#include "millsim/coupling/sph_dem.hpp"
#include "millsim/dem/system.hpp"
#include "millsim/geometry/surface.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::verification {

constexpr double kBallDiameter_m = 0.02;  // the SALA mill's balls

// Liquid in a closed tank with balls in it: the tank's walls first, then one surface per ball.
struct BallTank {
  geometry::Surface tank;
  std::unique_ptr<coupling::SphDemCoupling> coupling;
  std::unique_ptr<sph::SphSystem> sph;
};

// Fills [lo, hi] with liquid below `level` (gravity along −y; level > hi.y: full) outside the
// balls, at rest in hydrostatic equilibrium, or at uniform density without gravity.
BallTank ball_tank(const Vec3& lo, const Vec3& hi, double level, const dem::Balls& balls,
                   sph::SphSettings st, bool periodic);

// 3-D liquid of the given viscosity at spacing dp, sound speed for Mach 0.1 over `depth_m`.
sph::SphSettings liquid_settings(double dp, double depth_m, double viscosity_Pa_s);

// The balls moving freely under `gravity` in the box [lo, hi], with DEM step dt_s; period_z_m > 0:
// periodic along z with that period (lo.z = 0, hi.z = the period).
dem::DemSystem free_balls(dem::Balls balls, double dt_s, const Vec3& gravity, const Vec3& lo,
                          const Vec3& hi, double period_z_m = 0.0);

}  // namespace millsim::verification
