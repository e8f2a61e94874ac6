#include "millsim/analysis/state_fields.hpp"
#include "millsim/core/error.hpp"
#include "millsim/io/torque_csv.hpp"
#include "millsim/sim/observers/observers.hpp"
#include "millsim/sim/summary_keys.hpp"

namespace millsim::sim {

void TorqueRecord::open() {
  const auto& columns = io::torque_csv_columns();
  samples_csv_ = p_.folder.open_csv("torque.csv", columns, samples_mark_);
  if (p_.scenario.output.torque_full_rate) {
    if (p_.folder.continues() && full_mark_.bytes == 0)
      throw InputError("output.torque_full_rate", "true",
                       "false when resuming a run that did not write torque_full.csv");
    full_csv_ = p_.folder.open_csv("torque_full.csv", columns, full_mark_);
  }
}

void TorqueRecord::observe(double t_s, double angle_rad, bool /*outer_stepped*/) {
  const double torque = p_.scheduler.drive_torque_Nm();
  meter_.add(t_s, p_.scheduler.dt_s(), angle_rad, torque);
  if (full_csv_) full_csv_->write_row(io::torque_csv_row(t_s, angle_rad, torque));
  const auto& samples = meter_.samples();
  for (; written_samples_ < samples.size(); ++written_samples_) {
    const auto& s = samples[written_samples_];
    samples_csv_->write_row(io::torque_csv_row(s.time_s, s.angle_rad, s.torque_Nm));
  }
}

void TorqueRecord::finish(double /*t_s*/) {
  samples_csv_->flush();
  if (full_csv_) full_csv_->flush();
  io::write_torque_by_angle(p_.folder / "torque_by_angle.csv", meter_.result());
}

void TorqueRecord::save(io::ArchiveWriter& a) const {
  a.field("meter", meter_.state());
  a.field("written_samples", written_samples_);
  a.field("samples_csv", samples_csv_ ? io::mark_of(*samples_csv_) : samples_mark_);
  a.field("full_csv", full_csv_ ? io::mark_of(*full_csv_) : full_mark_);
}

void TorqueRecord::load(io::ArchiveReader& a) {
  analysis::TorqueMeterState s;
  a.field("meter", s);
  meter_.restore(std::move(s));
  a.field("written_samples", written_samples_);
  a.field("samples_csv", samples_mark_);
  a.field("full_csv", full_mark_);
}

void TorqueRecord::summarise(nlohmann::json& j) const {
  put_torque_result(j, meter_.result(), p_.scenario.drum.length_m);
}

}  // namespace millsim::sim
