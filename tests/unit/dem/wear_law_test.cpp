// The wear laws of dem/wear.hpp against their formulas (Archard 1953; Finnie 1960; the per-step
// form of LIGGGHTS 3.8), and the table the scenario's names come from.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "millsim/core/constants.hpp"
#include "millsim/dem/wear.hpp"

namespace millsim::dem {
namespace {

constexpr double kDeg = kPi / 180.0;

TEST(WearLaw, FinnieBranchesMeetAtTanOneThird) {
  const double alpha = std::atan(1.0 / 3.0);
  // Both branches give 0.3 there: sin 2α = 0.6, sin²α = 0.1, cos²α / 3 = 0.3.
  EXPECT_NEAR(finnie_angle_function(alpha), 0.3, 1e-15);
  EXPECT_NEAR(finnie_angle_function(alpha * (1.0 - 1e-9)), 0.3, 1e-9);
  EXPECT_NEAR(finnie_angle_function(alpha * (1.0 + 1e-9)), 0.3, 1e-9);
}

TEST(WearLaw, FinnieLargestAtHalfAtanTwoThirds) {
  const double peak = 0.5 * std::atan(2.0 / 3.0);
  EXPECT_NEAR(finnie_angle_function(peak), 0.5 * (std::sqrt(13.0) - 3.0), 1e-15);
  for (double a = 1.0; a < 90.0; a += 0.5)
    EXPECT_LE(finnie_angle_function(a * kDeg), finnie_angle_function(peak) + 1e-15) << a;
  EXPECT_NEAR(finnie_angle_function(90.0 * kDeg), 0.0, 1e-16);
  EXPECT_NEAR(finnie_angle_function(45.0 * kDeg), 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(finnie_angle_function(10.0 * kDeg),
              std::sin(20.0 * kDeg) - 3.0 * std::pow(std::sin(10.0 * kDeg), 2), 1e-15);
}

WearContact sliding(double v_n, double v_t, double F_n) {
  // Normal +y (wall to ball); the ball's material moves along x and, with v_n > 0, into the wall.
  return {Vec3::UnitY(), Vec3(v_t, -v_n, 0.0), Vec3(v_t, -v_n, 0.0), F_n, F_n, 0.03, false};
}

TEST(WearLaw, ArchardIsLoadTimesSlidingDistanceOverHardness) {
  const WearSettings w{WearModel::archard, 2e-4, 4e9, 0.0, FinnieForm::impact};
  // Only the tangential slip slides: the normal part of the velocity does not count.
  EXPECT_DOUBLE_EQ(contact_wear_m3(w, sliding(0.3, 0.5, 12.0), 1e-5),
                   2e-4 * 12.0 * 0.5 * 1e-5 / 4e9);
  EXPECT_EQ(contact_wear_m3(w, sliding(0.3, 0.0, 12.0), 1e-5), 0.0);
}

TEST(WearLaw, FinnieImpactOnlyAtFirstTouchOfAnApproachingBall) {
  const WearSettings w{WearModel::finnie, 0.0, 0.0, 6e-11, FinnieForm::impact};
  WearContact c = sliding(1.0, 2.0, 50.0);
  EXPECT_EQ(contact_wear_m3(w, c, 1e-6), 0.0);  // not the first touch
  c.first_touch = true;
  const double alpha = std::atan2(1.0, 2.0);
  EXPECT_DOUBLE_EQ(contact_wear_m3(w, c, 1e-6), 6e-11 * 0.03 * 5.0 * finnie_angle_function(alpha));
  c.velocity_rel_m_s.y() = 1.0;  // leaving the wall
  EXPECT_EQ(contact_wear_m3(w, c, 1e-6), 0.0);
}

TEST(WearLaw, FinnieLiggghtsFormIsPerStepWhileApproaching) {
  const WearSettings w{WearModel::finnie, 0.0, 0.0, 6e-11, FinnieForm::liggghts};
  WearContact c = sliding(0.1, 1.0, 40.0);
  c.force_N = 41.0;
  const double speed = std::hypot(0.1, 1.0);
  EXPECT_DOUBLE_EQ(contact_wear_m3(w, c, 1e-6),
                   2.0 * 6e-11 * speed * 41.0 * finnie_angle_function(std::atan2(0.1, 1.0)) * 1e-6);
  c.centre_velocity_rel_m_s.y() = 0.1;  // the centre moves away: nothing
  EXPECT_EQ(contact_wear_m3(w, c, 1e-6), 0.0);
}

TEST(WearLaw, TableNamesEveryModelOnce) {
  std::string names;
  for (const WearModelSpec& m : wear_models()) names += std::string(m.name) + " ";
  EXPECT_EQ(names, "none archard finnie ");
  const WearSettings none{};
  EXPECT_FALSE(none.on());
  EXPECT_EQ(contact_wear_m3(none, sliding(1.0, 1.0, 1.0), 1.0), 0.0);
}

}  // namespace
}  // namespace millsim::dem
