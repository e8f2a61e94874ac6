#include "millsim/spatial/closest_point.hpp"

#include <algorithm>
#include <cmath>

namespace millsim::spatial {

ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, Feature::vertex, 0, 0};

  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, Feature::vertex, 1, 0};

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, Feature::edge, 0, 1};
  }

  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, Feature::vertex, 2, 0};

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, Feature::edge, 0, 2};
  }

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), Feature::edge, 1, 2};
  }

  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {a + ab * v + ac * w, Feature::face, 0, 0};
}

void SignedDistance::add(const Vec3& p, Index t, const Vec3& a, const Vec3& b, const Vec3& c,
                         double tie) {
  const Vec3 n = (b - a).cross(c - a).normalized();
  const Vec3 q = closest_point_on_triangle(p, a, b, c).point;
  const double dist = (p - q).norm();
  const double cos = dist > tie ? (p - q).dot(n) / dist : 0.0;
  if (dist < distance - tie || (dist <= distance + tie && std::abs(cos) > std::abs(cosine))) {
    distance = std::min(dist, distance);
    cosine = cos;
    triangle = t;
    point = q;  // ties share the closest point (an edge or vertex) to within `tie`
    normal = n;
  }
}

}  // namespace millsim::spatial
