#include "millsim/geometry/box.hpp"

#include <utility>

namespace millsim::geometry {

TriangleMesh closed_box(const Vec3& lo, const Vec3& hi, const std::string& name) {
  TriangleMesh s;
  s.name = name;
  for (int k = 0; k < 8; ++k)
    s.nodes_m.emplace_back((k & 1) ? hi[0] : lo[0], (k & 2) ? hi[1] : lo[1],
                           (k & 4) ? hi[2] : lo[2]);
  const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& q : quads) {
    s.triangles.push_back({q[0], q[1], q[2]});
    s.triangles.push_back({q[0], q[2], q[3]});
  }
  // Orient each triangle so that its normal points to the box centre.
  const Vec3 centre = 0.5 * (lo + hi);
  for (auto& t : s.triangles) {
    const Vec3 &a = s.nodes_m[t[0]], &b = s.nodes_m[t[1]], &c = s.nodes_m[t[2]];
    if ((b - a).cross(c - a).dot(centre - a) < 0.0) std::swap(t[1], t[2]);
  }
  return s;
}

Surface surface_at_rest(const TriangleMesh& mesh) {
  Surface s;
  s.name = mesh.name;
  s.nodes_m = mesh.nodes_m;
  s.triangles = mesh.triangles;
  s.velocities_m_s.assign(s.nodes_m.size(), Vec3::Zero());
  s.clear_forces();
  return s;
}

TriangleMesh rectangle(const Vec3& origin_m, const Vec3& u_m, const Vec3& v_m,
                       const std::string& name) {
  TriangleMesh m;
  m.name = name;
  m.nodes_m = {origin_m, origin_m + u_m, origin_m + u_m + v_m, origin_m + v_m};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

}  // namespace millsim::geometry
