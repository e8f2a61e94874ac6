#include "millsim/analysis/structure_probes.hpp"

#include <cmath>

#include "millsim/core/rotation.hpp"

namespace millsim::analysis {

std::array<double, 6> read_probe(const fem::FeSystem& fe, const StructureProbe& p,
                                 double angle_rad) {
  const Mat3 to_mill = rotation_z(-angle_rad);
  std::array<double, 6> v{};
  if (fe.owns_element(p.element)) {
    const Mat3 E = fe.green_strain(p.element);
    const Mat3 dev = E - E.trace() / 3.0 * Mat3::Identity();
    v[0] = fe.von_mises_Pa(p.element);
    v[1] = std::sqrt(2.0 / 3.0 * (dev.array() * dev.array()).sum());
  }
  if (fe.owns_node(static_cast<std::size_t>(p.node))) {
    const Vec3 a = to_mill * fe.accelerations_m_s2()[p.node];
    v[2] = a.x();
    v[3] = a.y();
    v[4] = a.z();
    v[5] = (to_mill * fe.positions_m()[p.node] - fe.mesh().nodes_m[p.node]).norm();
  }
  return v;
}

}  // namespace millsim::analysis
