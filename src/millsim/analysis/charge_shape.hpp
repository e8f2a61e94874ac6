// ChargeShape: toe and shoulder angles of the ball charge, from ball centres in the layer next to
// the shell, accumulated over snapshots.
//
// Angles are in the lab frame, from the downward vertical (-y, 6 o'clock), positive in the
// direction of rotation. For ω > 0 about +z the shell moves towards +x at the bottom, so the
// shoulder (where the charge leaves the shell on the rising side) is at a positive angle, typically
// +100…+150°, and the toe (where it lands) at a negative one, typically -30…-70°.
//
// Method. The toe and shoulder are where the charge meets the shell, so only the balls in the outer
// annulus r > R - k·d_mean (k = 2: the first layer and part of the second) are counted; inner balls
// and those in flight over the charge would blur the ends. Their mass (∝ r³) is accumulated over
// several snapshots in an angular histogram (5° bins), which averages out the packing of the layer
// and the fluctuation of the flow. The charge occupies one contiguous sector around the bottom; its
// ends are where the occupancy falls below half the sector's median occupancy (the median is robust
// to the denser packing at the toe and to a thin, sparse shoulder), located by linear interpolation
// between the centres of the last bin above and the first bin below that level. A sharp end is then
// found to within a small fraction of a bin. A free surface that meets the shell at a shallow angle
// γ is reported where it crosses the middle of the annulus, i.e. about 1.25·d_mean / (R·tan γ) rad
// inside the point where it reaches the shell itself. The sector is not followed across the top
// (±180°): if the layer stays occupied up to there, balls are carried over (centrifuging) and that
// side has no end.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "millsim/core/types.hpp"

namespace millsim::analysis {

struct ChargeShapeSettings {
  double mill_radius_m = 0.0;          // inner radius R of the shell (the lining surface), m
  int rotation_sign = +1;              // sign of ω about +z: +1 counter-clockwise seen from +z
  double bin_width_deg = 5.0;          // must divide 360°
  double layer_depth_diameters = 2.0;  // k: balls with centre radius > R - k·d_mean are counted
  double threshold_fraction = 0.5;     // of the sector's median occupancy
};

struct ChargeShapeResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // true when both ends were found. false without snapshots, without a charge at the bottom, or
  // when the occupied sector reaches the top (±180°) on either side: a layer carried over the top
  // (a partly or wholly centrifuging charge) has no end there. The end that was found is kept.
  bool valid = false;
  double toe_deg = kNaN;       // NaN when the occupied layer runs over the top on the falling side
  double shoulder_deg = kNaN;  // NaN when the occupied layer runs over the top on the rising side
  int snapshots = 0;
};

class ChargeShape {
 public:
  explicit ChargeShape(ChargeShapeSettings settings);

  // One snapshot of the charge: ball centres (the mill axis is the z axis; z is ignored) and radii.
  void add_snapshot(std::span<const Vec3> positions_m, std::span<const double> radii_m);

  ChargeShapeResult result() const;

  // The angle of a point (x, y) in this convention, in (-180°, 180°].
  static double charge_angle_deg(double x_m, double y_m, int rotation_sign);

  // The accumulated histogram: mass-proportional weight (Σ r³, m³) per bin; bin i covers
  // [-180° + i·w, -180° + (i+1)·w).
  const std::vector<double>& occupancy() const { return occupancy_; }
  double bin_centre_deg(std::size_t i) const;
  int snapshots() const { return snapshots_; }

  // Continues an accumulation saved from occupancy() and snapshots() (checkpoints). Throws
  // millsim::Error when the histogram has another number of bins.
  void restore(std::vector<double> occupancy, int snapshots);

 private:
  ChargeShapeSettings settings_;
  std::vector<double> occupancy_;
  int snapshots_ = 0;
};

}  // namespace millsim::analysis
