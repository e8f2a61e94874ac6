// The ball charge as structure-of-arrays state: one contiguous array per quantity.
#pragma once

#include <vector>

#include "millsim/core/constants.hpp"
#include "millsim/core/types.hpp"

namespace millsim::dem {

struct Balls {
  std::vector<Vec3> position_m;
  std::vector<Vec3> velocity_m_s;
  std::vector<Vec3> omega_rad_s;
  std::vector<Vec3> force_N;    // total force of the last evaluation (contacts + gravity)
  std::vector<Vec3> torque_Nm;  // total torque about the ball centre
  std::vector<double> radius_m;
  std::vector<double> mass_kg;
  std::vector<double> inertia_kg_m2;  // solid sphere: 2/5 m R²

  std::size_t size() const { return position_m.size(); }

  void add(const Vec3& position, double radius, double density_kg_m3,
           const Vec3& velocity = Vec3::Zero(), const Vec3& omega = Vec3::Zero()) {
    const double mass = density_kg_m3 * 4.0 / 3.0 * kPi * radius * radius * radius;
    position_m.push_back(position);
    velocity_m_s.push_back(velocity);
    omega_rad_s.push_back(omega);
    force_N.push_back(Vec3::Zero());
    torque_Nm.push_back(Vec3::Zero());
    radius_m.push_back(radius);
    mass_kg.push_back(mass);
    inertia_kg_m2.push_back(0.4 * mass * radius * radius);
  }
};

}  // namespace millsim::dem
