// TorqueMeter: turns the simulated drive torque into what the SALA laboratory mill's load cell
// reports (the SALA reference case, docs/validation.md): fixed-rate samples, averaged over time and
// over the mill's angular position.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "millsim/analysis/angle_bins.hpp"

namespace millsim::analysis {

// How one sample is formed from the full-rate (time-step) torque.
enum class SamplingMode {
  // Each sample is the time average of the torque over the sampling interval that ends at the
  // sample instant: the low-pass that a load cell on a torque arm gives. Its angle is the angle at
  // the end of the interval, so per-angle averages lag the instantaneous signal by half an
  // interval, ω·Δt/2 (1.7° at 57.9 rpm and 100 Hz), exactly as in the experiment.
  interval_mean,
  // Each sample is the torque at the sample instant (linear between the two time steps around it).
  instantaneous,
};

struct TorqueMeterSettings {
  double sample_rate_hz = 100.0;  // SALA data acquisition rate
  int angle_bins = 180;           // 2° bins over one turn
  double settling_time_s = 0.0;   // samples before this time are not averaged
  // The window opens where the torque becomes stationary (steady_state_from_s), if that is later
  // than settling_time_s.
  bool settling_auto = false;
  SamplingMode mode = SamplingMode::interval_mean;
  // The batches of the mean's standard error: this much mill rotation each (a lifter passage);
  // 0: one revolution.
  double batch_angle_rad = 0.0;
  // The search for the end of the transient (MSER-5) starts here: the mill at full speed.
  double transient_search_from_s = 0.0;
};

struct TorqueSample {
  double time_s;       // sample instant
  double angle_rad;    // unwrapped mill angle at the sample instant
  double omega_rad_s;  // interval_mean: mean over the interval; instantaneous: in the current step
  double torque_Nm;
  double power_W;  // interval_mean: drive work over the interval / interval; instantaneous: τ·ω
};

struct TorqueResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  // True when at least one whole revolution followed the settling time. When false, the means below
  // are over every sample taken after settling (and NaN when there is none): usable, but flagged.
  bool valid = false;
  int revolutions = 0;           // whole revolutions in the averaging window
  double window_start_s = kNaN;  // the window's first sample (the reference, not itself averaged)
  double window_end_s = kNaN;    // the window's last sample
  std::size_t sample_count = 0;  // samples averaged
  double mean_torque_Nm = kNaN;
  double torque_std_Nm = kNaN;  // standard deviation of the samples about the mean
  double mean_omega_rad_s = kNaN;
  double power_W = kNaN;       // P = mean(τ)·mean(ω): the laboratory's net power
  double mean_power_W = kNaN;  // mean of the samples' power: the drive work rate
  // Standard error of mean_torque_Nm by batch means over batch_angle_rad of rotation (NaN with
  // fewer than two whole batches in the window).
  double mean_torque_se_Nm = kNaN;
  // Where the sampled torque becomes stationary (MSER-5 from transient_search_from_s).
  double steady_state_from_s = kNaN;
  double bin_width_deg = kNaN;
  std::vector<double> bin_torque_Nm;     // mean torque per angle bin, NaN where no sample fell
  std::vector<std::size_t> bin_samples;  // samples per angle bin

  double bin_centre_deg(std::size_t i) const {
    return (static_cast<double>(i) + 0.5) * bin_width_deg;
  }
};

// Everything the meter accumulates, as plain values, so a checkpoint can store and restore it.
struct TorqueMeterState {
  bool started = false;
  double origin_s = 0.0;              // sample k is taken at origin_s + k / sample_rate_hz, k >= 1
  std::int64_t next_sample = 1;       // k of the next sample
  double last_time_s = 0.0;           // end of the last step seen
  double last_angle_rad = 0.0;        // mill angle there
  double last_torque_Nm = 0.0;        // torque of the last step (for instantaneous interpolation)
  bool has_last_torque = false;       // false until the first step arrived
  double interval_angle_rad = 0.0;    // mill angle at the start of the current sampling interval
  double interval_duration_s = 0.0;   // time covered so far in the current sampling interval
  double interval_impulse_Nms = 0.0;  // ∫ τ dt over the current sampling interval
  double interval_work_J = 0.0;       // ∫ τ dθ over the current sampling interval
  std::vector<TorqueSample> samples;
};

// Usage: optionally start(t, θ) at the initial state, then add() after every time step; read
// samples() for torque.csv and result() for the averages at any time.
//
// Averaging window ("whole revolutions after settling"): it starts at the first sample at or after
// settling_time_s, taken as the reference angle θ0, and ends at the last sample whose angle is
// within θ0 + 2π·n, n = floor(Δθ/2π) whole revolutions. The samples after the reference up to the
// end are averaged: in interval_mean mode their intervals tile the window exactly, so the mean is
// the true time average of the torque over n revolutions (up to one sampling interval when n
// revolutions are not a whole number of intervals).
class TorqueMeter {
 public:
  explicit TorqueMeter(TorqueMeterSettings settings = {});

  // Initial time and mill angle. Optional: without it, the first add() starts the meter at the
  // start of its step (time_s - dt_s) with the mill angle 0.
  void start(double time_s, double mill_angle_rad);

  // One time step (time_s - dt_s, time_s]: its end time, length, the mill's unwrapped rotation
  // angle at its end (cumulative, rad) and the drive torque of the step (taken as constant over the
  // step in interval_mean mode). Steps must be contiguous and may have any length.
  void add(double time_s, double dt_s, double mill_angle_rad, double torque_Nm);

  const std::vector<TorqueSample>& samples() const { return state_.samples; }
  TorqueResult result() const;
  // Where the sampled torque becomes stationary: MSER-5 over the samples from
  // transient_search_from_s (NaN before the first of them).
  double steady_state_from_s() const;

  const TorqueMeterSettings& settings() const { return settings_; }
  const TorqueMeterState& state() const { return state_; }
  void restore(TorqueMeterState state) { state_ = std::move(state); }

 private:
  double sample_time_s(std::int64_t k) const;
  // Adds a piece of the current step, of length duration_s, over which the mill turned dangle_rad.
  void accumulate(double duration_s, double dangle_rad, double torque_Nm);
  void emit_interval_mean(double time_s, double angle_rad);

  TorqueMeterSettings settings_;
  AngleBins bins_;
  TorqueMeterState state_;
};

}  // namespace millsim::analysis
