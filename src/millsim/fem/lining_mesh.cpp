#include "millsim/fem/lining_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"

namespace millsim::fem {

namespace {

// Limits that keep a generated mesh within what a run can hold (a typo of 1e-6 m for the element
// size would ask for 10^14 elements).
constexpr double kMaxElements = 2.0e7;
constexpr int kMinSegmentsRound = 8;  // fewest elements round a drum without lifters

int segments(double length_m, double size_m, int at_least = 1) {
  return std::max(at_least, static_cast<int>(std::ceil(length_m / size_m - 1e-9)));
}

Vec3 radial(double angle_rad) {
  return Vec3(std::cos(angle_rad), std::sin(angle_rad), 0.0);
}

}  // namespace

Mesh build_lining_mesh(const geometry::DrumSpec& drum, const LiningMeshSpec& spec) {
  // The rigid mesher checks the drum and the lifters (sizes, overlap, top inside the drum).
  (void)geometry::build_drum(drum);
  const double R = 0.5 * drum.inner_diameter_m;
  const double h = spec.element_size_m;
  if (!std::isfinite(spec.thickness_m) || spec.thickness_m <= 0.0 || spec.thickness_m > R)
    throw InputError("thickness_m", fmt::format("{}", spec.thickness_m),
                     fmt::format("a lining thickness in (0, {}] m (the drum radius)", R));
  if (spec.min_lifter_segments < 1)
    throw InputError("min_lifter_segments", fmt::format("{}", spec.min_lifter_segments),
                     "at least 1 element across a lifter");
  if (!std::isfinite(h) || h <= 0.0)
    throw InputError("element_size_m", fmt::format("{}", h), "a finite element size > 0");
  const geometry::LifterSpec& lf = drum.lifters;

  // Angular grid of the lining's nodes: every lifter's base edges are grid angles, so the lifter
  // blocks share the lining's nodes.
  std::vector<double> theta;  // node angles, increasing, one turn, the first not repeated
  std::vector<std::pair<int, int>> lifter_span;  // first node and segment count per lifter
  const double pitch = lf.count > 0 ? 2.0 * kPi / lf.count : 2.0 * kPi;
  const double half_base = lf.count > 0 ? std::asin(std::min(1.0, 0.5 * lf.width_m / R)) : 0.0;
  // Arc lengths at the outer radius, the longest.
  const double r_out = R + spec.thickness_m;
  const int base_segments =
      lf.count > 0 ? segments(2.0 * half_base * r_out, h, spec.min_lifter_segments) : 0;
  const int gap_segments = lf.count > 0 ? segments((pitch - 2.0 * half_base) * r_out, h)
                                        : segments(2.0 * kPi * r_out, h, kMinSegmentsRound);
  const int layers = std::max(spec.min_layers, segments(spec.thickness_m, h));
  const int nz = segments(drum.length_m, h);
  const int lifter_rows = lf.count > 0 ? segments(lf.height_m, h) : 0;
  const double n_round =
      static_cast<double>(lf.count > 0 ? lf.count * (base_segments + gap_segments) : gap_segments);
  const double elements =
      n_round * nz * layers + static_cast<double>(lf.count) * base_segments * lifter_rows * nz;
  if (elements > kMaxElements)
    throw InputError(
        "element_size_m", fmt::format("{}", h),
        fmt::format("a larger element size: {:.3g} elements exceed the limit of {:.3g}", elements,
                    kMaxElements));
  if (lf.count == 0) {
    for (int i = 0; i < gap_segments; ++i) theta.push_back(2.0 * kPi * i / gap_segments);
  } else {
    const double first = lf.first_angle_deg * kRadPerDeg;
    for (int bar = 0; bar < lf.count; ++bar) {
      const double centre = first + pitch * bar;
      lifter_span.emplace_back(static_cast<int>(theta.size()), base_segments);
      for (int i = 0; i < base_segments; ++i)
        theta.push_back(centre - half_base + 2.0 * half_base * i / base_segments);
      const double gap_start = centre + half_base;
      const double gap = pitch - 2.0 * half_base;
      for (int i = 0; i < gap_segments; ++i) theta.push_back(gap_start + gap * i / gap_segments);
    }
  }
  const int nt = static_cast<int>(theta.size());

  Mesh mesh;
  // Lining nodes: (k, i, j) -> (k nt + i)(layers + 1) + j, j = 0 at the inner radius R.
  auto lining_node = [&](int k, int i, int j) {
    return static_cast<Index>((k * nt + ((i % nt) + nt) % nt) * (layers + 1) + j);
  };
  for (int k = 0; k <= nz; ++k) {
    const double z = drum.length_m * k / nz;
    for (int i = 0; i < nt; ++i)
      for (int j = 0; j <= layers; ++j) {
        const double r = R + spec.thickness_m * j / layers;
        mesh.nodes_m.push_back(r * radial(theta[i]) + Vec3(0, 0, z));
      }
  }
  std::vector<Face>& driven = mesh.face_sets[kDrivenSet];
  std::vector<Face>& contact = mesh.face_sets[kContactSet];
  std::vector<char> under_lifter(nt, 0);
  for (const auto& [first, count] : lifter_span)
    for (int i = 0; i < count; ++i) under_lifter[(first + i) % nt] = 1;
  // Lining hexahedra: xi radial (outwards), eta angular, zeta axial: a right-handed frame.
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nt; ++i)
      for (int j = 0; j < layers; ++j) {
        const Hex8 hex = {lining_node(k, i, j),
                          lining_node(k, i, j + 1),
                          lining_node(k, i + 1, j + 1),
                          lining_node(k, i + 1, j),
                          lining_node(k + 1, i, j),
                          lining_node(k + 1, i, j + 1),
                          lining_node(k + 1, i + 1, j + 1),
                          lining_node(k + 1, i + 1, j)};
        mesh.hexes.push_back(hex);
        mesh.hex_region.push_back(Region::lining);
        mesh.hex_lifter.push_back(-1);
        if (j == layers - 1) driven.push_back(Face{{hex[1], hex[2], hex[6], hex[5]}});  // xi = +1
        if (j == 0 && !under_lifter[i])
          contact.push_back(Face{{hex[3], hex[0], hex[4], hex[7]}});  // xi = -1, facing the axis
      }

  // Lifter blocks: columns c across the base (the lining's inner nodes), rows r up to the top
  // face, laid out (u along increasing angle, v towards the axis, z): right-handed.
  const double half_top = 0.5 * geometry::lifter_top_width_m(lf);
  for (int bar = 0; bar < lf.count; ++bar) {
    const int first = lifter_span[bar].first, count = lifter_span[bar].second;
    const double centre = lf.first_angle_deg * kRadPerDeg + pitch * bar;
    const Vec3 e_r = radial(centre);
    const Vec3 e_t = Vec3::UnitZ().cross(e_r);
    // node(k, c, r): r = 0 is the lining node; r >= 1 new nodes.
    const Index base = static_cast<Index>(mesh.nodes_m.size());
    auto node = [&](int k, int c, int r) {
      if (r == 0) return lining_node(k, first + c, 0);
      return static_cast<Index>(base + (k * (count + 1) + c) * lifter_rows + (r - 1));
    };
    for (int k = 0; k <= nz; ++k) {
      const double z = drum.length_m * k / nz;
      for (int c = 0; c <= count; ++c) {
        const Vec3 bottom = mesh.nodes_m[lining_node(k, first + c, 0)];
        const double u = -half_top + 2.0 * half_top * c / count;
        const Vec3 top = (R - lf.height_m) * e_r + u * e_t + Vec3(0, 0, z);
        for (int r = 1; r <= lifter_rows; ++r)
          mesh.nodes_m.push_back(bottom + (top - bottom) * (static_cast<double>(r) / lifter_rows));
      }
    }
    for (int k = 0; k < nz; ++k)
      for (int c = 0; c < count; ++c)
        for (int r = 0; r < lifter_rows; ++r) {
          const Hex8 hex = {node(k, c, r),
                            node(k, c + 1, r),
                            node(k, c + 1, r + 1),
                            node(k, c, r + 1),
                            node(k + 1, c, r),
                            node(k + 1, c + 1, r),
                            node(k + 1, c + 1, r + 1),
                            node(k + 1, c, r + 1)};
          mesh.hexes.push_back(hex);
          mesh.hex_region.push_back(Region::lifter);
          mesh.hex_lifter.push_back(bar);
          if (c == 0) contact.push_back(Face{{hex[3], hex[0], hex[4], hex[7]}});  // trailing side
          if (c == count - 1) contact.push_back(Face{{hex[1], hex[2], hex[6], hex[5]}});  // leading
          if (r == lifter_rows - 1)
            contact.push_back(Face{{hex[2], hex[3], hex[7], hex[6]}});  // top
        }
  }
  return mesh;
}

}  // namespace millsim::fem
