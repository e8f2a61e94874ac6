// TorqueMeter against analytic references: a synthetic torque τ(θ) = a + b·sin θ + c·cos 4θ fed at
// a known rotation, whose interval, bin and revolution averages are known in closed form.
#include "millsim/analysis/torque_meter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"

namespace {

using millsim::kPi;
using millsim::kRadPerDeg;
using millsim::analysis::SamplingMode;
using millsim::analysis::TorqueMeter;
using millsim::analysis::TorqueMeterSettings;
using millsim::analysis::TorqueResult;

constexpr double kA_Nm = 50.0;
constexpr double kB_Nm = 10.0;
constexpr double kC_Nm = 5.0;
constexpr double kTight = 1e-9;  // relative: the references are exact, only round-off remains

double torque_at(double angle_rad) {
  return kA_Nm + kB_Nm * std::sin(angle_rad) + kC_Nm * std::cos(4.0 * angle_rad);
}

double sinc(double x) {
  return x == 0.0 ? 1.0 : std::sin(x) / x;
}

// (1/(θ2-θ1)) ∫ τ dθ over [θ1, θ2], written around the midpoint m and half-width h so that short
// intervals lose no digits: mean of sin θ = sin m · sin h / h, of cos 4θ = cos 4m · sin 4h / 4h.
double mean_torque_over(double angle1_rad, double angle2_rad) {
  const double m = 0.5 * (angle1_rad + angle2_rad);
  const double h = 0.5 * (angle2_rad - angle1_rad);
  return kA_Nm + kB_Nm * std::sin(m) * sinc(h) + kC_Nm * std::cos(4.0 * m) * sinc(4.0 * h);
}

// A mill turning at constant speed, from angle angle0_rad at t = 0.
struct UniformRotation {
  double omega_rad_s;
  double angle0_rad = 0.0;
  double angle_at(double t_s) const { return angle0_rad + omega_rad_s * t_s; }
};

// Torque of the step (t_a, t_b] that makes the meter's input exact for the mode under test: the
// step's time average (interval_mean integrates steps as constants), or the value at the step end.
double exact_step_torque(const UniformRotation& rot, SamplingMode mode, double t_a, double t_b) {
  return mode == SamplingMode::interval_mean
             ? mean_torque_over(rot.angle_at(t_a), rot.angle_at(t_b))
             : torque_at(rot.angle_at(t_b));
}

using StepTorque = std::function<double(double t_a_s, double t_b_s)>;

// Feeds steps i = first..last, step i being ((i-1)·dt, i·dt].
void feed(TorqueMeter& meter, const UniformRotation& rot, double dt_s, long first, long last,
          const StepTorque& step_torque) {
  for (long i = first; i <= last; ++i) {
    const double t_a = static_cast<double>(i - 1) * dt_s;
    const double t_b = static_cast<double>(i) * dt_s;
    meter.add(t_b, dt_s, rot.angle_at(t_b), step_torque(t_a, t_b));
  }
}

void feed_exact(TorqueMeter& meter, const UniformRotation& rot, double dt_s, long first,
                long last) {
  const SamplingMode mode = meter.settings().mode;
  feed(meter, rot, dt_s, first, last,
       [&](double t_a, double t_b) { return exact_step_torque(rot, mode, t_a, t_b); });
}

TorqueMeter started_meter(const TorqueMeterSettings& settings, const UniformRotation& rot) {
  TorqueMeter meter(settings);
  meter.start(0.0, rot.angle0_rad);
  return meter;
}

constexpr double kDt_s = 1e-4;  // 100 steps per 100 Hz sample
constexpr long kStepsPerSecond = 10000;
// 100°/s turns the mill exactly 1° per 100 Hz sample: 2 samples per 2° bin, 360 per revolution.
const UniformRotation kAligned{100.0 * kRadPerDeg, 0.5 * kRadPerDeg};
// The reference case: 75 % of the SALA critical speed N_c = 42.3/√D rpm, D = 0.3 m (the SALA
// reference case, docs/validation.md).
const UniformRotation kSala{0.75 * 42.3 / std::sqrt(0.3) * 2.0 * kPi / 60.0, 0.0};

TEST(TorqueMeter, SamplesAt100HzWithTheMillAngleAtTheSampleInstant) {
  TorqueMeter meter = started_meter({}, kSala);
  feed_exact(meter, kSala, kDt_s, 1, kStepsPerSecond);
  const auto& samples = meter.samples();
  ASSERT_EQ(samples.size(), 100u);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double t_s = 0.01 * static_cast<double>(k + 1);
    EXPECT_NEAR(samples[k].time_s, t_s, 1e-12);
    EXPECT_NEAR(samples[k].angle_rad, kSala.angle_at(t_s), 1e-12);
    EXPECT_NEAR(samples[k].omega_rad_s, kSala.omega_rad_s, 1e-9 * kSala.omega_rad_s);
  }
}

// The expected bin averages, rebuilt from the analytic value of every sample in the window.
void expect_bins_average_samples(const TorqueResult& r, const UniformRotation& rot,
                                 const std::function<double(double t_s)>& expected_sample) {
  std::vector<double> sum(180, 0.0);
  std::vector<std::size_t> count(180, 0);
  const double t0 = r.window_start_s;
  for (long k = 1;; ++k) {
    const double t_s = 0.01 * static_cast<double>(k);
    if (t_s > r.window_end_s + 1e-9) break;
    if (t_s <= t0 + 1e-9) continue;
    const double deg = std::fmod(rot.angle_at(t_s) / kRadPerDeg, 360.0);
    const double in_bin = deg / 2.0 - std::floor(deg / 2.0);
    ASSERT_GT(std::min(in_bin, 1.0 - in_bin), 1e-6)
        << "sample too close to a bin edge for this test";
    const auto bin = static_cast<std::size_t>(deg / 2.0);
    sum[bin] += expected_sample(t_s);
    ++count[bin];
  }
  for (std::size_t b = 0; b < 180; ++b) {
    ASSERT_EQ(r.bin_samples[b], count[b]) << "bin " << b;
    if (count[b] == 0) {
      EXPECT_TRUE(std::isnan(r.bin_torque_Nm[b]));
    } else {
      const double expected = sum[b] / static_cast<double>(count[b]);
      EXPECT_NEAR(r.bin_torque_Nm[b], expected, kTight * expected) << "bin " << b;
    }
  }
}

// The window holds n whole revolutions: the next sample would exceed them.
void expect_whole_revolution_window(const TorqueResult& r, const UniformRotation& rot) {
  ASSERT_TRUE(r.valid);
  const double turn = 2.0 * kPi;
  const double covered = rot.angle_at(r.window_end_s) - rot.angle_at(r.window_start_s);
  EXPECT_LE(covered, turn * r.revolutions * (1.0 + 1e-12));
  EXPECT_GT(rot.angle_at(r.window_end_s + 0.01) - rot.angle_at(r.window_start_s),
            turn * r.revolutions);
}

TEST(TorqueMeter, IntervalMeanSamplesAreIntervalAveragesAndBinsAverageThem) {
  TorqueMeter meter = started_meter({}, kSala);
  feed_exact(meter, kSala, kDt_s, 1, 5 * kStepsPerSecond);  // 4.8 revolutions
  const auto& samples = meter.samples();
  ASSERT_EQ(samples.size(), 500u);
  for (const auto& s : samples) {
    const double expected = mean_torque_over(kSala.angle_at(s.time_s - 0.01), s.angle_rad);
    EXPECT_NEAR(s.torque_Nm, expected, kTight * expected);
  }
  const TorqueResult r = meter.result();
  EXPECT_EQ(r.revolutions, 4);
  expect_whole_revolution_window(r, kSala);
  expect_bins_average_samples(r, kSala, [](double t_s) {
    return mean_torque_over(kSala.angle_at(t_s - 0.01), kSala.angle_at(t_s));
  });
}

TEST(TorqueMeter, InstantaneousSamplesArePointValues) {
  TorqueMeterSettings settings;
  settings.mode = SamplingMode::instantaneous;
  TorqueMeter meter = started_meter(settings, kSala);
  feed_exact(meter, kSala, kDt_s, 1, 5 * kStepsPerSecond);
  for (const auto& s : meter.samples()) {
    EXPECT_NEAR(s.torque_Nm, torque_at(s.angle_rad), kTight * kA_Nm);
  }
  const TorqueResult r = meter.result();
  EXPECT_EQ(r.revolutions, 4);
  expect_whole_revolution_window(r, kSala);
  expect_bins_average_samples(r, kSala, [](double t_s) { return torque_at(kSala.angle_at(t_s)); });
}

// With 1° per sample and sample angles at bin_start + 0.5° and + 1.5°, the two interval-mean
// samples of a 2° bin cover [bin_start - 0.5°, bin_end - 0.5°]: the bin's exact integral average,
// delayed by half a sampling interval. Instantaneous samples give the two point values.
TEST(TorqueMeter, AlignedRotationGivesBinIntegralAveragesLaggedByHalfAnInterval) {
  const double half_interval_rad = 0.5 * kRadPerDeg;
  for (const SamplingMode mode : {SamplingMode::interval_mean, SamplingMode::instantaneous}) {
    TorqueMeterSettings settings;
    settings.mode = mode;
    TorqueMeter meter = started_meter(settings, kAligned);
    feed_exact(meter, kAligned, kDt_s, 1, 8 * kStepsPerSecond);  // 2.2 revolutions
    const TorqueResult r = meter.result();
    ASSERT_TRUE(r.valid);
    EXPECT_EQ(r.revolutions, 2);
    EXPECT_EQ(r.sample_count, 720u);
    EXPECT_DOUBLE_EQ(r.bin_width_deg, 2.0);
    for (std::size_t b = 0; b < 180; ++b) {
      const double lo = 2.0 * static_cast<double>(b) * kRadPerDeg;
      const double hi = lo + 2.0 * kRadPerDeg;
      EXPECT_EQ(r.bin_samples[b], 4u) << "bin " << b;
      const double expected =
          mode == SamplingMode::interval_mean
              ? mean_torque_over(lo - half_interval_rad, hi - half_interval_rad)
              : 0.5 * (torque_at(lo + half_interval_rad) + torque_at(hi - half_interval_rad));
      EXPECT_NEAR(r.bin_torque_Nm[b], expected, kTight * expected) << "bin " << b;
      EXPECT_DOUBLE_EQ(r.bin_centre_deg(b), 2.0 * static_cast<double>(b) + 1.0);
    }
    EXPECT_NEAR(r.mean_torque_Nm, kA_Nm, kTight * kA_Nm);
  }
}

TEST(TorqueMeter, PartialLastRevolutionDoesNotChangeTheMean) {
  // Window: reference sample at t = 0.01 s, then exactly 2 revolutions (7.2 s) to t = 7.21 s.
  const long whole_end = 72100;
  TorqueMeter reference = started_meter({}, kAligned);
  feed_exact(reference, kAligned, kDt_s, 1, whole_end);
  TorqueMeter meter = started_meter({}, kAligned);
  feed_exact(meter, kAligned, kDt_s, 1, whole_end);
  feed(meter, kAligned, kDt_s, whole_end + 1, whole_end + 2 * kStepsPerSecond,
       [](double, double) { return 1e4; });  // a very different 0.56 revolution

  const TorqueResult r = meter.result();
  const TorqueResult r_ref = reference.result();
  EXPECT_EQ(r.revolutions, 2);
  EXPECT_NEAR(r.window_end_s, 7.21, 1e-12);
  EXPECT_NEAR(r.mean_torque_Nm, kA_Nm, kTight * kA_Nm);
  EXPECT_EQ(r.mean_torque_Nm, r_ref.mean_torque_Nm);
  EXPECT_EQ(r.bin_torque_Nm, r_ref.bin_torque_Nm);
  EXPECT_EQ(r.bin_samples, r_ref.bin_samples);
}

TEST(TorqueMeter, SettlingTimeIsExcluded) {
  TorqueMeterSettings settings;
  settings.settling_time_s = 2.0;
  TorqueMeter meter = started_meter(settings, kAligned);
  feed(meter, kAligned, kDt_s, 1, 2 * kStepsPerSecond, [](double, double) { return -1e4; });
  feed_exact(meter, kAligned, kDt_s, 2 * kStepsPerSecond + 1, 10 * kStepsPerSecond);
  const TorqueResult r = meter.result();
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.window_start_s, 2.0, 1e-12);
  EXPECT_EQ(r.revolutions, 2);
  EXPECT_EQ(r.sample_count, 720u);
  EXPECT_NEAR(r.mean_torque_Nm, kA_Nm, kTight * kA_Nm);
  for (std::size_t b = 0; b < 180; ++b) EXPECT_GT(r.bin_torque_Nm[b], 0.0);
}

TEST(TorqueMeter, AutomaticSettlingOpensTheWindowAfterAKnownTransient) {
  // τ(θ) plus a start-up transient T·exp(−t/t0), T = 500 N·m, t0 = 0.3 s: ten times the
  // stationary torque at first. Averaged from t = 0, the transient biases the 9-s mean by
  // T·t0/9 s ≈ 17 N·m. The automatic window must open after the transient has decayed below the
  // stationary part's own swing (b + c = 15 N·m, at t = 1.05 s) and recover the level a to 1 %
  // (what is left of the transient after 1.05 s biases an 8-s window by at most 0.56 N·m).
  constexpr double kT_Nm = 500.0, kT0_s = 0.3;
  TorqueMeterSettings settings;
  settings.settling_auto = true;
  TorqueMeter meter = started_meter(settings, kAligned);
  TorqueMeter fixed = started_meter({}, kAligned);
  const StepTorque with_transient = [&](double t_a, double t_b) {
    return exact_step_torque(kAligned, SamplingMode::interval_mean, t_a, t_b) +
           kT_Nm * std::exp(-t_b / kT0_s);
  };
  feed(meter, kAligned, kDt_s, 1, 10 * kStepsPerSecond, with_transient);
  feed(fixed, kAligned, kDt_s, 1, 10 * kStepsPerSecond, with_transient);
  const TorqueResult r = meter.result();
  ASSERT_TRUE(r.valid);
  EXPECT_GE(r.steady_state_from_s, kT0_s * std::log(kT_Nm / (kB_Nm + kC_Nm)));
  EXPECT_NEAR(r.window_start_s, r.steady_state_from_s, 0.01 + 1e-12);
  EXPECT_NEAR(r.mean_torque_Nm, kA_Nm, 0.01 * kA_Nm);
  EXPECT_GT(fixed.result().mean_torque_Nm - kA_Nm, 10.0);
}

TEST(TorqueMeter, PowerIsTorqueTimesOmega) {
  const double torque_Nm = 42.0;
  TorqueMeter constant = started_meter({}, kSala);
  feed(constant, kSala, kDt_s, 1, 3 * kStepsPerSecond, [&](double, double) { return torque_Nm; });
  const TorqueResult rc = constant.result();
  const double expected_W = torque_Nm * kSala.omega_rad_s;
  EXPECT_NEAR(rc.mean_omega_rad_s, kSala.omega_rad_s, kTight * kSala.omega_rad_s);
  EXPECT_NEAR(rc.power_W, expected_W, kTight * expected_W);
  EXPECT_NEAR(rc.mean_power_W, expected_W, kTight * expected_W);

  // Over whole revolutions the fluctuating parts do no net work: P = a·ω.
  TorqueMeter varying = started_meter({}, kAligned);
  feed_exact(varying, kAligned, kDt_s, 1, 8 * kStepsPerSecond);
  const TorqueResult rv = varying.result();
  const double expected_varying_W = kA_Nm * kAligned.omega_rad_s;
  EXPECT_NEAR(rv.power_W, expected_varying_W, kTight * expected_varying_W);
  EXPECT_NEAR(rv.mean_power_W, expected_varying_W, kTight * expected_varying_W);
}

TEST(TorqueMeter, LessThanOneRevolutionIsFlaggedButStillAveraged) {
  TorqueMeter meter = started_meter({}, kSala);
  feed_exact(meter, kSala, kDt_s, 1, kStepsPerSecond / 2);  // 0.48 revolution
  const TorqueResult r = meter.result();
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.revolutions, 0);
  ASSERT_EQ(r.sample_count, meter.samples().size());
  double sum = 0.0;
  for (const auto& s : meter.samples()) sum += s.torque_Nm;
  EXPECT_NEAR(r.mean_torque_Nm, sum / static_cast<double>(r.sample_count), 1e-12 * kA_Nm);

  TorqueMeterSettings late;
  late.settling_time_s = 10.0;  // after the last sample: nothing to average
  TorqueMeter empty = started_meter(late, kSala);
  feed_exact(empty, kSala, kDt_s, 1, kStepsPerSecond);
  const TorqueResult re = empty.result();
  EXPECT_FALSE(re.valid);
  EXPECT_EQ(re.sample_count, 0u);
  EXPECT_TRUE(std::isnan(re.mean_torque_Nm));
  EXPECT_EQ(re.bin_torque_Nm.size(), 180u);
}

// Steps that do not divide the sampling interval, or are longer than it: each interval-mean sample
// is the overlap-weighted mean of the step torques (held constant over each step).
TEST(TorqueMeter, StepsStraddlingSampleInstants) {
  for (const double dt_s : {0.0037, 0.025}) {
    const auto step_torque = [](double, double t_b) { return 10.0 + 3.0 * t_b * t_b; };
    TorqueMeter meter = started_meter({}, kSala);
    feed(meter, kSala, dt_s, 1, static_cast<long>(std::ceil(2.0 / dt_s)), step_torque);
    for (const auto& s : meter.samples()) {
      const double t_lo = s.time_s - 0.01;
      double impulse = 0.0;
      for (long i = 1; static_cast<double>(i - 1) * dt_s < s.time_s; ++i) {
        const double a = static_cast<double>(i - 1) * dt_s;
        const double b = static_cast<double>(i) * dt_s;
        const double overlap = std::min(b, s.time_s) - std::max(a, t_lo);
        if (overlap > 0.0) impulse += overlap * step_torque(a, b);
      }
      EXPECT_NEAR(s.torque_Nm, impulse / 0.01, 1e-9 * s.torque_Nm) << "dt " << dt_s;
      EXPECT_NEAR(s.angle_rad, kSala.angle_at(s.time_s), 1e-12) << "dt " << dt_s;
      EXPECT_NEAR(s.power_W, s.torque_Nm * kSala.omega_rad_s, 1e-9 * s.power_W);
    }
    EXPECT_EQ(meter.samples().size(),
              static_cast<std::size_t>(std::floor(std::ceil(2.0 / dt_s) * dt_s / 0.01 + 1e-9)));
  }
}

TEST(TorqueMeter, RestoredStateContinuesIdentically) {
  TorqueMeter whole = started_meter({}, kSala);
  feed_exact(whole, kSala, kDt_s, 1, 3 * kStepsPerSecond);
  TorqueMeter first = started_meter({}, kSala);
  feed_exact(first, kSala, kDt_s, 1, 12345);
  TorqueMeter second;
  second.restore(first.state());
  feed_exact(second, kSala, kDt_s, 12346, 3 * kStepsPerSecond);
  ASSERT_EQ(second.samples().size(), whole.samples().size());
  for (std::size_t i = 0; i < whole.samples().size(); ++i) {
    EXPECT_EQ(second.samples()[i].torque_Nm, whole.samples()[i].torque_Nm);
    EXPECT_EQ(second.samples()[i].angle_rad, whole.samples()[i].angle_rad);
  }
  EXPECT_EQ(second.result().mean_torque_Nm, whole.result().mean_torque_Nm);
}

TEST(TorqueMeter, WithoutStartTheFirstStepBeginsAtAngleZero) {
  TorqueMeter meter;
  feed_exact(meter, kSala, kDt_s, 1, kStepsPerSecond);
  ASSERT_EQ(meter.samples().size(), 100u);
  EXPECT_NEAR(meter.samples()[0].time_s, 0.01, 1e-12);
  EXPECT_NEAR(meter.samples()[0].omega_rad_s, kSala.omega_rad_s, 1e-9 * kSala.omega_rad_s);
}

TEST(TorqueMeter, RejectsBadInput) {
  TorqueMeterSettings zero_rate;
  zero_rate.sample_rate_hz = 0.0;
  EXPECT_THROW(TorqueMeter{zero_rate}, millsim::InputError);
  TorqueMeterSettings no_bins;
  no_bins.angle_bins = 0;
  EXPECT_THROW(TorqueMeter{no_bins}, millsim::Error);
  TorqueMeterSettings negative_settling;
  negative_settling.settling_time_s = -1.0;
  EXPECT_THROW(TorqueMeter{negative_settling}, millsim::InputError);

  TorqueMeter meter;
  meter.add(1e-3, 1e-3, 0.01, 1.0);
  EXPECT_THROW(meter.add(3e-3, 1e-3, 0.02, 1.0), millsim::Error);  // a gap
  EXPECT_THROW(meter.add(2e-3, 0.0, 0.02, 1.0), millsim::Error);
  EXPECT_THROW(meter.add(2e-3, 1e-3, 0.02, std::nan("")), millsim::InstabilityError);
}

}  // namespace
