#include "millsim/geometry/sphere.hpp"

#include <cmath>
#include <map>
#include <utility>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"

namespace millsim::geometry {

TriangleMesh icosphere(double radius_m, int subdivisions, const std::string& name) {
  if (!(radius_m > 0.0)) throw Error("icosphere: the radius must be positive");
  if (subdivisions < 0 || subdivisions > 6) throw Error("icosphere: 0 to 6 subdivisions");
  const double phi = 0.5 * (1.0 + std::sqrt(5.0));
  std::vector<Vec3> u = {{-1, phi, 0}, {1, phi, 0},  {-1, -phi, 0}, {1, -phi, 0},
                         {0, -1, phi}, {0, 1, phi},  {0, -1, -phi}, {0, 1, -phi},
                         {phi, 0, -1}, {phi, 0, 1},  {-phi, 0, -1}, {-phi, 0, 1}};
  for (Vec3& p : u) p.normalize();
  std::vector<Triangle> t = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                             {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                             {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                             {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<Index, Index>, Index> midpoint;
    auto mid = [&](Index a, Index b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      u.push_back((u[a] + u[b]).normalized());
      const Index m = static_cast<Index>(u.size() - 1);
      midpoint.emplace(key, m);
      return m;
    };
    std::vector<Triangle> finer;
    finer.reserve(4 * t.size());
    for (const Triangle& f : t) {
      const Index ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      finer.push_back({f[0], ab, ca});
      finer.push_back({f[1], bc, ab});
      finer.push_back({f[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    t = std::move(finer);
  }
  TriangleMesh m;
  m.name = name;
  for (const Vec3& p : u) m.nodes_m.push_back(radius_m * p);
  for (Triangle& f : t) {
    const Vec3 &a = m.nodes_m[f[0]], &b = m.nodes_m[f[1]], &c = m.nodes_m[f[2]];
    if ((b - a).cross(c - a).dot(a + b + c) < 0.0) std::swap(f[1], f[2]);
  }
  m.triangles = std::move(t);
  return m;
}

std::vector<Vec3> fibonacci_directions(int n) {
  if (n < 1) throw Error("fibonacci_directions: at least one point");
  if (n == 1) return {Vec3(0.0, 0.0, 1.0)};
  const double golden_angle = kPi * (3.0 - std::sqrt(5.0));
  std::vector<Vec3> d;
  d.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double a = golden_angle * i;
    d.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
  return d;
}

}  // namespace millsim::geometry
