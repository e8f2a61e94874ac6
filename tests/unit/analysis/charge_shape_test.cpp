// ChargeShape on synthetic charges with known ends: balls spread uniformly over a sector or a
// circular segment of the SALA mill's cross-section, turned to a known angle.
#include "millsim/analysis/charge_shape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"

namespace {

using millsim::kPi;
using millsim::kRadPerDeg;
using millsim::Vec3;
using millsim::analysis::ChargeShape;
using millsim::analysis::ChargeShapeResult;
using millsim::analysis::ChargeShapeSettings;

constexpr double kMillRadius_m = 0.15;  // SALA mill, inner Ø 300 mm
constexpr double kBallRadius_m = 0.01;  // 20 mm balls
// Linear interpolation between 5° bin centres finds a sharp end to within 0.1 bin; sampling noise
// and a sloping charge surface add to that. Half a bin is the bound a user can rely on.
constexpr double kEndTolerance_deg = 2.5;

struct Snapshot {
  std::vector<Vec3> positions_m;
  std::vector<double> radii_m;
};

// A point at charge angle phi (from -y, positive in the rotation direction) and radius rho.
Vec3 at_charge_angle(double phi_deg, double rho_m, int rotation_sign) {
  const double phi = phi_deg * kRadPerDeg;
  return {rotation_sign * rho_m * std::sin(phi), -rho_m * std::cos(phi), 0.0};
}

class Uniform {
 public:
  explicit Uniform(std::uint32_t seed) : engine_(seed) {}
  double operator()() { return (static_cast<double>(engine_()) + 0.5) / 4294967296.0; }

 private:
  std::mt19937 engine_;
};

// Ball centres spread uniformly (by area) over the part of the disk of centres, rho <= R - r,
// that `inside(phi_deg, rho_m)` accepts.
Snapshot uniform_charge(int count, std::uint32_t seed, int rotation_sign,
                        const std::function<bool(double, double)>& inside) {
  Uniform u(seed);
  Snapshot s;
  const double reach_m = kMillRadius_m - kBallRadius_m;
  while (static_cast<int>(s.positions_m.size()) < count) {
    const double rho = reach_m * std::sqrt(u());
    const double phi_deg = 360.0 * u() - 180.0;
    if (!inside(phi_deg, rho)) continue;
    s.positions_m.push_back(at_charge_angle(phi_deg, rho, rotation_sign));
    s.radii_m.push_back(kBallRadius_m);
  }
  return s;
}

// A charge filling the sector toe_deg..shoulder_deg (radial ends).
Snapshot sector_charge(double toe_deg, double shoulder_deg, int rotation_sign, std::uint32_t seed,
                       int count = 20000) {
  return uniform_charge(count, seed, rotation_sign, [=](double phi_deg, double) {
    return phi_deg >= toe_deg && phi_deg <= shoulder_deg;
  });
}

// A charge with a flat free surface: the circular segment of half-angle alpha around the direction
// beta, whose chord meets the shell at beta ± alpha.
Snapshot segment_charge(double alpha_deg, double beta_deg, int rotation_sign, std::uint32_t seed,
                        int count = 20000) {
  const double chord_distance_m = kMillRadius_m * std::cos(alpha_deg * kRadPerDeg);
  return uniform_charge(count, seed, rotation_sign, [=](double phi_deg, double rho_m) {
    return rho_m * std::cos((phi_deg - beta_deg) * kRadPerDeg) >= chord_distance_m;
  });
}

ChargeShapeSettings settings_for(int rotation_sign) {
  ChargeShapeSettings s;
  s.mill_radius_m = kMillRadius_m;
  s.rotation_sign = rotation_sign;
  return s;
}

ChargeShapeResult shape_of(const std::vector<Snapshot>& snapshots, int rotation_sign) {
  ChargeShape shape(settings_for(rotation_sign));
  for (const auto& s : snapshots) shape.add_snapshot(s.positions_m, s.radii_m);
  return shape.result();
}

TEST(ChargeShape, AngleConventionFollowsTheRotation) {
  const double r = kMillRadius_m;
  EXPECT_NEAR(ChargeShape::charge_angle_deg(0.0, -r, +1), 0.0, 1e-12);  // 6 o'clock
  EXPECT_NEAR(ChargeShape::charge_angle_deg(r, 0.0, +1), 90.0, 1e-12);  // rising side for ω > 0
  EXPECT_NEAR(ChargeShape::charge_angle_deg(-r, 0.0, +1), -90.0, 1e-12);
  EXPECT_NEAR(ChargeShape::charge_angle_deg(r, 0.0, -1), -90.0, 1e-12);  // ω < 0 rises on -x
  EXPECT_NEAR(std::abs(ChargeShape::charge_angle_deg(0.0, r, +1)), 180.0, 1e-12);
}

TEST(ChargeShape, SectorEndsAreFoundWithinABinsInterpolationError) {
  struct Case {
    double toe_deg, shoulder_deg;
    int sign;
  };
  std::uint32_t seed = 1;
  for (const Case c : {Case{-47.3, 131.8, +1}, Case{-33.0, 102.6, +1}, Case{-61.7, 143.1, -1},
                       Case{-45.0, 125.0, +1}, Case{-38.9, 111.2, -1}}) {
    std::vector<Snapshot> snapshots;
    for (int k = 0; k < 4; ++k)
      snapshots.push_back(sector_charge(c.toe_deg, c.shoulder_deg, c.sign, seed++));
    const ChargeShapeResult r = shape_of(snapshots, c.sign);
    ASSERT_TRUE(r.valid);
    EXPECT_EQ(r.snapshots, 4);
    EXPECT_NEAR(r.toe_deg, c.toe_deg, kEndTolerance_deg);
    EXPECT_NEAR(r.shoulder_deg, c.shoulder_deg, kEndTolerance_deg);
  }
}

// A flat surface meeting the shell steeply (half-angle 85°): ends at β ± α.
TEST(ChargeShape, SegmentEndsAreWhereTheSurfaceMeetsTheShell) {
  for (const int sign : {+1, -1}) {
    std::vector<Snapshot> snapshots;
    for (std::uint32_t k = 0; k < 4; ++k)
      snapshots.push_back(segment_charge(85.0, 40.0, sign, 10 + k));
    const ChargeShapeResult r = shape_of(snapshots, sign);
    ASSERT_TRUE(r.valid);
    EXPECT_NEAR(r.toe_deg, 40.0 - 85.0, kEndTolerance_deg);
    EXPECT_NEAR(r.shoulder_deg, 40.0 + 85.0, kEndTolerance_deg);
  }
}

// A shallow flat surface (30 % filling: α = 71°) is found where it crosses the middle of the
// counted layer, r = R - 1.25·d, i.e. at β ± acos(R cos α / (R - 1.25 d)): the documented bias.
TEST(ChargeShape, ShallowSurfaceIsFoundWhereItCrossesTheLayerMiddle) {
  const double alpha_deg = 71.0;
  const double layer_middle_m = kMillRadius_m - 1.25 * 2.0 * kBallRadius_m;
  const double half_angle_deg =
      std::acos(kMillRadius_m * std::cos(alpha_deg * kRadPerDeg) / layer_middle_m) / kRadPerDeg;
  std::vector<Snapshot> snapshots;
  for (std::uint32_t k = 0; k < 4; ++k)
    snapshots.push_back(segment_charge(alpha_deg, 35.0, +1, 20 + k));
  const ChargeShapeResult r = shape_of(snapshots, +1);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.toe_deg, 35.0 - half_angle_deg, kEndTolerance_deg);
  EXPECT_NEAR(r.shoulder_deg, 35.0 + half_angle_deg, kEndTolerance_deg);
}

TEST(ChargeShape, SnapshotsAccumulate) {
  const Snapshot all = sector_charge(-40.0, 120.0, +1, 7, 20000);
  ChargeShape whole(settings_for(+1));
  whole.add_snapshot(all.positions_m, all.radii_m);
  ChargeShape split(settings_for(+1));
  const std::size_t half = all.positions_m.size() / 2;
  split.add_snapshot(std::span(all.positions_m).first(half), std::span(all.radii_m).first(half));
  split.add_snapshot(std::span(all.positions_m).subspan(half),
                     std::span(all.radii_m).subspan(half));
  ASSERT_EQ(whole.occupancy().size(), 72u);
  for (std::size_t i = 0; i < 72; ++i)
    EXPECT_NEAR(split.occupancy()[i], whole.occupancy()[i], 1e-18);
  EXPECT_EQ(split.snapshots(), 2);
  EXPECT_NEAR(split.result().toe_deg, whole.result().toe_deg, 1e-9);
  EXPECT_NEAR(split.result().shoulder_deg, whole.result().shoulder_deg, 1e-9);
}

// Balls away from the shell (the inner charge) and sparse balls in flight over the top (cataract)
// do not move the ends.
TEST(ChargeShape, InnerAndFlyingBallsDoNotMoveTheEnds) {
  const int sign = +1;
  Snapshot charge = sector_charge(-42.0, 128.0, sign, 3);
  const ChargeShapeResult bare = shape_of({charge}, sign);

  const double inner_m = kMillRadius_m - 2.0 * 2.0 * kBallRadius_m;
  Snapshot inner = uniform_charge(5000, 4, sign, [=](double, double rho) { return rho < inner_m; });
  // 10 % of the charge's density over the free part of the shell.
  Snapshot flying =
      uniform_charge(1200, 5, sign, [](double phi, double) { return phi > 128.0 || phi < -42.0; });
  for (const Snapshot* extra : {&inner, &flying}) {
    charge.positions_m.insert(charge.positions_m.end(), extra->positions_m.begin(),
                              extra->positions_m.end());
    charge.radii_m.insert(charge.radii_m.end(), extra->radii_m.begin(), extra->radii_m.end());
  }
  const ChargeShapeResult busy = shape_of({charge}, sign);
  ASSERT_TRUE(busy.valid);
  EXPECT_NEAR(busy.toe_deg, -42.0, kEndTolerance_deg);
  EXPECT_NEAR(busy.shoulder_deg, 128.0, kEndTolerance_deg);
  EXPECT_NEAR(busy.toe_deg, bare.toe_deg, 1.0);
  EXPECT_NEAR(busy.shoulder_deg, bare.shoulder_deg, 1.0);
}

TEST(ChargeShape, NoChargeOrACentrifugedRingHasNoEnds) {
  EXPECT_FALSE(shape_of({}, +1).valid);
  EXPECT_FALSE(shape_of({Snapshot{}}, +1).valid);
  const Snapshot ring = uniform_charge(20000, 9, +1, [](double, double) { return true; });
  EXPECT_FALSE(shape_of({ring}, +1).valid);
}

// A charge with a layer carried over the top on the rising side (balls held against the shell past
// the shoulder, as 12 mm lifters do at J = 0.2): above half the charge's occupancy up to 180°. The
// layer has no shoulder; the toe is still found. Followed across the top, the sector would end on
// the falling side and give a "shoulder" near -150°.
TEST(ChargeShape, ALayerCarriedOverTheTopHasNoShoulder) {
  const int sign = +1;
  Snapshot charge = sector_charge(-42.0, 128.0, sign, 11);
  const double layer_m = kMillRadius_m - 2.0 * kBallRadius_m;
  // 70 % of the charge's density in the outer annulus from the shoulder over the top to -150°
  // (the charge: 20 000 balls over 170°, about 225 a bin in the counted annulus; the layer: 2 600
  // over 82° of the outermost ring of centres, about 160 a bin).
  const Snapshot carried = uniform_charge(2600, 12, sign, [=](double phi, double rho) {
    return rho > layer_m && (phi > 128.0 || phi < -150.0);
  });
  charge.positions_m.insert(charge.positions_m.end(), carried.positions_m.begin(),
                            carried.positions_m.end());
  charge.radii_m.insert(charge.radii_m.end(), carried.radii_m.begin(), carried.radii_m.end());
  const ChargeShapeResult r = shape_of({charge}, sign);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(std::isnan(r.shoulder_deg));
  EXPECT_NEAR(r.toe_deg, -42.0, kEndTolerance_deg);
}

TEST(ChargeShape, RejectsBadInput) {
  EXPECT_THROW(ChargeShape{ChargeShapeSettings{}}, millsim::InputError);  // no mill radius
  ChargeShapeSettings sign = settings_for(+1);
  sign.rotation_sign = 0;
  EXPECT_THROW(ChargeShape{sign}, millsim::InputError);
  ChargeShapeSettings bins = settings_for(+1);
  bins.bin_width_deg = 7.0;
  EXPECT_THROW(ChargeShape{bins}, millsim::InputError);
  ChargeShape shape(settings_for(+1));
  const std::vector<Vec3> positions(3, Vec3::Zero());
  const std::vector<double> radii(2, kBallRadius_m);
  EXPECT_THROW(shape.add_snapshot(positions, radii), millsim::Error);
}

}  // namespace
