// Probes on the FE structure: what a strain gauge and an accelerometer fixed to the lining read.
#pragma once

#include <array>
#include <string>

#include "millsim/core/types.hpp"
#include "millsim/fem/system.hpp"

namespace millsim::analysis {

// The element (stress, strain) and node (acceleration) nearest a point of the structure.
struct StructureProbe {
  std::string name;
  Vec3 point_m = Vec3::Zero();  // mill frame at t = 0
  std::size_t element = 0;
  Index node = 0;
};

// The quantities of one probe, in probes.csv's order.
inline constexpr std::array<const char*, 6> kStructureProbeQuantities = {
    "von_mises_Pa", "strain_eq", "acc_x_m_s2", "acc_y_m_s2", "acc_z_m_s2", "deflection_m"};

// One probe's reading with the mill at angle_rad: the von Mises stress and equivalent strain of
// its element, its node's acceleration in the mill frame (gravity excluded) and the node's
// displacement from the reference turned rigidly to the angle. Over ranks each rank gives what
// it owns and zero otherwise, so the sum over the ranks is the owner's reading.
std::array<double, 6> read_probe(const fem::FeSystem& fe, const StructureProbe& probe,
                                 double angle_rad);

}  // namespace millsim::analysis
