#include "millsim/sim/observers/observers.hpp"

namespace millsim::sim {

namespace {
analysis::ChargeShapeSettings shape_settings(const RunParts& p) {
  analysis::ChargeShapeSettings s;
  s.mill_radius_m = p.scenario.mill_radius_m();
  s.rotation_sign = p.drive.omega_rad_s >= 0 ? 1 : -1;
  return s;
}
}  // namespace

ShapeRecord::ShapeRecord(const RunParts& parts) : p_(parts), shape_(shape_settings(parts)) {}

void ShapeRecord::observe(double t_s, double /*angle_rad*/, bool /*outer_stepped*/) {
  if (!p_.balls || t_s < next_snapshot_s_) return;
  const dem::DemSystem& dem = p_.balls->dem();
  const bool gather = !dem.balls_in_number_order();
  const dem::Balls gathered = gather ? dem.gather_balls() : dem::Balls{};
  const dem::Balls& b = gather ? gathered : dem.balls();  // all balls on rank 0, global order
  shape_.add_snapshot(b.position_m, b.radius_m);
  pair_contacts_sum_ += static_cast<double>(dem.pair_contacts());
  ++contact_samples_;
  next_snapshot_s_ += p_.scenario.charge_shape_interval_s;
}

void ShapeRecord::save(io::ArchiveWriter& a) const {
  a.field("occupancy", shape_.occupancy());
  a.field("snapshots", shape_.snapshots());
  a.field("next_snapshot_s", next_snapshot_s_);
  a.field("pair_contacts_sum", pair_contacts_sum_);
  a.field("contact_samples", contact_samples_);
}

void ShapeRecord::load(io::ArchiveReader& a) {
  std::vector<double> occupancy;
  int snapshots = 0;
  a.field("occupancy", occupancy);
  a.field("snapshots", snapshots);
  shape_.restore(std::move(occupancy), snapshots);
  a.field("next_snapshot_s", next_snapshot_s_);
  a.field("pair_contacts_sum", pair_contacts_sum_);
  a.field("contact_samples", contact_samples_);
}

void ShapeRecord::summarise(nlohmann::json& j) const {
  const analysis::ChargeShapeResult cs = shape_.result();
  j["toe_angle_deg"] = cs.toe_deg;
  j["shoulder_angle_deg"] = cs.shoulder_deg;
  j["charge_shape_valid"] = cs.valid;
  j["pair_contacts_mean"] =
      contact_samples_ > 0 ? pair_contacts_sum_ / static_cast<double>(contact_samples_) : 0.0;
}

}  // namespace millsim::sim
