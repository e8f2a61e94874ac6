// The bed measurement against a packing of known solid fraction and surface: a jittered cubic
// lattice of spacing s = 1.1 d, solid fraction (π/6)/1.1³, whose top layer of cells ends at y = 0.
#include "millsim/analysis/bed_packing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "millsim/core/constants.hpp"

namespace millsim::analysis {
namespace {

constexpr double kD = 0.01, kS = 1.1 * kD, kR = 0.15, kL = 0.2;

// Balls in the cells [i s, (i+1) s] × [−(k+1) s, −k s] × [l s, (l+1) s] wholly inside the drum and
// at least `top` below y = 0, each jittered by up to 0.025 d per axis (less than half the gap).
void lattice(double top_m, std::vector<Vec3>& p, std::vector<double>& r) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.025 * kD, 0.025 * kD);
  const int n = static_cast<int>(kR / kS) + 1;
  for (int i = -n; i < n; ++i)
    for (int k = 0; k < n; ++k)
      for (int l = 0; (l + 1) * kS <= kL; ++l) {
        const double x = (i + 0.5) * kS, y = -top_m - (k + 0.5) * kS, z = (l + 0.5) * kS;
        if (std::hypot(std::abs(x) + 0.5 * kS, std::abs(y) + 0.5 * kS) > kR) continue;
        p.emplace_back(x + jitter(rng), y + jitter(rng), z + jitter(rng));
        r.push_back(0.5 * kD);
      }
}

TEST(BedPacking, RecoversTheSolidFractionAndSurfaceOfAKnownPacking) {
  std::vector<Vec3> p;
  std::vector<double> r;
  lattice(0.0, p, r);
  const BedPacking bed = measure_bed(p, r, {kR, kR, kL, true});
  ASSERT_TRUE(bed.valid);
  ASSERT_TRUE(bed.core_valid);
  // Core: 1 − (π/6)/1.331 = 0.6066. Each ball holds ~33 grid points of spacing d/4, ±10 % by
  // where the grid cuts it; over the ~2 000 core balls that averages to 0.3 %: 1 % is 3σ.
  EXPECT_NEAR(bed.core_porosity, 1.0 - kPi / 6.0 / std::pow(1.1, 3), 0.01 * 0.6066);
  // The surface: the smooth surface of the same ball volume is the top of the cells, y = 0; the
  // half-solid level of the top layer lies within a quarter ball of it (0.14 s below, for a
  // layer of spheres: (π/4)(d/s)²(1 − (2u/d)²) falls to half the median at u = 0.4 d).
  EXPECT_NEAR(bed.surface_height_m, 0.0, 0.25 * kD);
  // Half the drum below y = 0: J = 0.5, to the surface's tolerance times dJ/dy = 4/(πR).
  EXPECT_NEAR(bed.filling_fraction, 0.5, 0.25 * kD * 4.0 / (kPi * kR));
  // The whole bed, with the lattice's missing cells along the shell, is looser than its core.
  EXPECT_GT(bed.porosity, bed.core_porosity);
  EXPECT_LT(bed.porosity, 1.0);
}

TEST(BedPacking, AShallowBedHasNoCore) {
  // Only the bottom 20 mm of the drum: less than 1.5 d from the shell everywhere below the
  // surface.
  std::vector<Vec3> p;
  std::vector<double> r;
  lattice(kR - 0.02, p, r);
  ASSERT_FALSE(p.empty());
  const BedPacking bed = measure_bed(p, r, {kR, kR, kL, true});
  EXPECT_TRUE(bed.valid);
  EXPECT_FALSE(bed.core_valid);
  EXPECT_FALSE(measure_bed({}, {}, {kR, kR, kL, true}).valid);
}

}  // namespace
}  // namespace millsim::analysis
