// TorqueMeter: sampling of the full-rate drive torque and its time and angle averages.
#include "millsim/analysis/torque_meter.hpp"

#include "millsim/analysis/steady_state.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace millsim::analysis {

namespace {

// Two instants closer than this fraction of a sampling period are the same instant: absorbs the
// round-off of a simulation clock that accumulates t += dt.
constexpr double kSameInstantFraction = 1e-9;
// Relative slack on "a whole number of revolutions", for the same reason.
constexpr double kWholeTurnSlack = 1e-9;

void require_finite(double value, const char* what, double time_s) {
  if (!std::isfinite(value)) {
    throw InstabilityError(fmt::format("TorqueMeter: {} is {} at t = {} s", what, value, time_s));
  }
}

}  // namespace

TorqueMeter::TorqueMeter(TorqueMeterSettings settings)
    : settings_(settings), bins_(settings.angle_bins) {
  if (!(settings_.sample_rate_hz > 0.0) || !std::isfinite(settings_.sample_rate_hz)) {
    throw InputError("sample_rate_hz", fmt::format("{}", settings_.sample_rate_hz),
                     "a positive sampling rate in Hz");
  }
  if (!(settings_.settling_time_s >= 0.0) || !std::isfinite(settings_.settling_time_s)) {
    throw InputError("settling_time_s", fmt::format("{}", settings_.settling_time_s),
                     "a settling time >= 0 s");
  }
}

double TorqueMeter::sample_time_s(std::int64_t k) const {
  return state_.origin_s + static_cast<double>(k) / settings_.sample_rate_hz;
}

void TorqueMeter::start(double time_s, double mill_angle_rad) {
  require_finite(time_s, "the start time", time_s);
  require_finite(mill_angle_rad, "the start angle", time_s);
  state_ = TorqueMeterState{};
  state_.started = true;
  state_.origin_s = time_s;
  state_.last_time_s = time_s;
  state_.last_angle_rad = mill_angle_rad;
  state_.interval_angle_rad = mill_angle_rad;
}

void TorqueMeter::accumulate(double duration_s, double dangle_rad, double torque_Nm) {
  state_.interval_duration_s += duration_s;
  state_.interval_impulse_Nms += torque_Nm * duration_s;
  state_.interval_work_J += torque_Nm * dangle_rad;
}

void TorqueMeter::emit_interval_mean(double time_s, double angle_rad) {
  const double duration_s = state_.interval_duration_s;
  TorqueSample sample{};
  sample.time_s = time_s;
  sample.angle_rad = angle_rad;
  sample.omega_rad_s = (angle_rad - state_.interval_angle_rad) / duration_s;
  sample.torque_Nm = state_.interval_impulse_Nms / duration_s;
  sample.power_W = state_.interval_work_J / duration_s;
  state_.samples.push_back(sample);
}

void TorqueMeter::add(double time_s, double dt_s, double mill_angle_rad, double torque_Nm) {
  require_finite(time_s, "the time", time_s);
  require_finite(mill_angle_rad, "the mill angle", time_s);
  require_finite(torque_Nm, "the drive torque", time_s);
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw Error(
        fmt::format("TorqueMeter: time step {} s at t = {} s must be positive", dt_s, time_s));
  }
  if (!state_.started) start(time_s - dt_s, 0.0);

  const double period_s = 1.0 / settings_.sample_rate_hz;
  const double same_instant_s = kSameInstantFraction * period_s;
  const double t_a = state_.last_time_s;  // the step is (t_a, t_b]
  const double t_b = time_s;
  const double step_tolerance_s = 1e-6 * dt_s + same_instant_s;
  if (std::abs((t_b - dt_s) - t_a) > step_tolerance_s || !(t_b > t_a)) {
    throw Error(
        fmt::format("TorqueMeter: step ({} s, {} s] does not continue from the previous step, "
                    "which ended at {} s",
                    t_b - dt_s, t_b, t_a));
  }
  const double angle_a = state_.last_angle_rad;
  const double angle_b = mill_angle_rad;
  const double torque_a = state_.has_last_torque ? state_.last_torque_Nm : torque_Nm;
  const double step_omega = (angle_b - angle_a) / (t_b - t_a);

  // Piece of the step not yet assigned to a sampling interval starts here.
  double piece_t = t_a;
  double piece_angle = angle_a;
  for (double t_k = sample_time_s(state_.next_sample); t_k <= t_b + same_instant_s;
       t_k = sample_time_s(state_.next_sample)) {
    const bool at_step_end = t_k >= t_b - same_instant_s;
    const double weight = at_step_end ? 1.0 : (t_k - t_a) / (t_b - t_a);
    const double t_s = at_step_end ? t_b : t_k;
    const double angle_s = at_step_end ? angle_b : angle_a + weight * (angle_b - angle_a);
    accumulate(t_s - piece_t, angle_s - piece_angle, torque_Nm);

    if (settings_.mode == SamplingMode::interval_mean) {
      emit_interval_mean(t_k, angle_s);
    } else {
      TorqueSample sample{};
      sample.time_s = t_k;
      sample.angle_rad = angle_s;
      sample.omega_rad_s = step_omega;
      sample.torque_Nm = torque_a + weight * (torque_Nm - torque_a);
      sample.power_W = sample.torque_Nm * sample.omega_rad_s;
      state_.samples.push_back(sample);
    }
    state_.interval_angle_rad = angle_s;
    state_.interval_duration_s = 0.0;
    state_.interval_impulse_Nms = 0.0;
    state_.interval_work_J = 0.0;
    ++state_.next_sample;
    piece_t = t_s;
    piece_angle = angle_s;
  }
  accumulate(t_b - piece_t, angle_b - piece_angle, torque_Nm);

  state_.last_time_s = t_b;
  state_.last_angle_rad = angle_b;
  state_.last_torque_Nm = torque_Nm;
  state_.has_last_torque = true;
}

double TorqueMeter::steady_state_from_s() const {
  const auto& samples = state_.samples;
  const double same_instant_s = kSameInstantFraction / settings_.sample_rate_hz;
  std::vector<double> series;
  std::size_t j0 = samples.size();
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (samples[i].time_s >= settings_.transient_search_from_s - same_instant_s) {
      if (j0 == samples.size()) j0 = i;
      series.push_back(samples[i].torque_Nm);
    }
  if (series.empty()) return TorqueResult::kNaN;
  return samples[j0 + mser5_truncation(series)].time_s;
}

TorqueResult TorqueMeter::result() const {
  TorqueResult r;
  r.bin_width_deg = bins_.width_deg();
  r.bin_torque_Nm.assign(bins_.count(), TorqueResult::kNaN);
  r.bin_samples.assign(bins_.count(), 0);

  const auto& samples = state_.samples;
  const double same_instant_s = kSameInstantFraction / settings_.sample_rate_hz;
  r.steady_state_from_s = steady_state_from_s();
  double from_s = settings_.settling_time_s;
  if (settings_.settling_auto && r.steady_state_from_s > from_s) from_s = r.steady_state_from_s;
  const auto first = std::find_if(samples.begin(), samples.end(), [&](const TorqueSample& s) {
    return s.time_s >= from_s - same_instant_s;
  });
  if (first == samples.end()) return r;
  const std::size_t i0 = static_cast<std::size_t>(first - samples.begin());

  const double angle0 = samples[i0].angle_rad;
  const double turns = std::abs(samples.back().angle_rad - angle0) / kRadPerTurn;
  const int whole_turns = static_cast<int>(std::floor(turns + kWholeTurnSlack));

  std::size_t begin = i0;  // averaged samples are [begin, end)
  std::size_t end = samples.size();
  if (whole_turns >= 1) {
    const double span_rad = kRadPerTurn * whole_turns * (1.0 + kWholeTurnSlack);
    std::size_t last = i0;
    for (std::size_t i = i0; i < samples.size(); ++i) {
      if (std::abs(samples[i].angle_rad - angle0) <= span_rad) last = i;
    }
    r.valid = true;
    r.revolutions = whole_turns;
    begin = i0 + 1;
    end = last + 1;
  }
  r.window_start_s = samples[i0].time_s;
  r.window_end_s = samples[end - 1].time_s;
  r.sample_count = end - begin;
  if (r.sample_count == 0) return r;

  double sum_torque = 0.0;
  double sum_omega = 0.0;
  double sum_power = 0.0;
  std::vector<double> bin_sum(bins_.count(), 0.0);
  for (std::size_t i = begin; i < end; ++i) {
    const TorqueSample& s = samples[i];
    sum_torque += s.torque_Nm;
    sum_omega += s.omega_rad_s;
    sum_power += s.power_W;
    const std::size_t bin = bins_.index(s.angle_rad);
    bin_sum[bin] += s.torque_Nm;
    ++r.bin_samples[bin];
  }
  const auto n = static_cast<double>(r.sample_count);
  r.mean_torque_Nm = sum_torque / n;
  r.mean_omega_rad_s = sum_omega / n;
  r.mean_power_W = sum_power / n;
  r.power_W = r.mean_torque_Nm * r.mean_omega_rad_s;

  double sum_square = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    const double d = samples[i].torque_Nm - r.mean_torque_Nm;
    sum_square += d * d;
  }
  r.torque_std_Nm = std::sqrt(sum_square / n);

  // The mean's standard error: batches of a lifter passage (or a revolution) of samples.
  std::vector<double> window;
  for (std::size_t i = begin; i < end; ++i) window.push_back(samples[i].torque_Nm);
  const double batch_angle =
      settings_.batch_angle_rad > 0.0 ? settings_.batch_angle_rad : kRadPerTurn;
  if (r.mean_omega_rad_s > 0.0) {
    const auto per_batch = static_cast<std::size_t>(
        std::lround(batch_angle / r.mean_omega_rad_s * settings_.sample_rate_hz));
    r.mean_torque_se_Nm = batch_means_standard_error(window, std::max<std::size_t>(per_batch, 1));
  }
  for (std::size_t b = 0; b < bins_.count(); ++b) {
    if (r.bin_samples[b] > 0)
      r.bin_torque_Nm[b] = bin_sum[b] / static_cast<double>(r.bin_samples[b]);
  }
  return r;
}

}  // namespace millsim::analysis
