// Rotations of the mill frame: the drive turns the mill about the +z axis, and every module that
// moves between the lab frame and the mill's own frame uses this one matrix.
#pragma once

#include "millsim/core/types.hpp"

namespace millsim {

// Rotation by angle_rad about +z (right-handed, counter-clockwise seen from +z).
inline Mat3 rotation_z(double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, Vec3::UnitZ()).toRotationMatrix();
}

}  // namespace millsim
