#include "millsim/sim/observers/observers.hpp"

namespace millsim::sim {

void BedRecord::observe(double t_s, double /*angle_rad*/, bool /*outer_stepped*/) {
  const double start_s = p_.scenario.drive.start_time_s;
  if (measured_ || !p_.balls || !(start_s > 0.0) || t_s < start_s) return;
  const dem::DemSystem& dem = p_.balls->dem();
  const bool gather = !dem.balls_in_number_order();
  const dem::Balls gathered = gather ? dem.gather_balls() : dem::Balls{};
  const dem::Balls& b = gather ? gathered : dem.balls();  // all balls on rank 0
  const auto& drum = p_.scenario.drum;
  analysis::BedGeometry g;
  g.mill_radius_m = p_.scenario.mill_radius_m();
  g.free_radius_m = g.mill_radius_m - (drum.lifters.count > 0 ? drum.lifters.height_m : 0.0);
  g.length_m = drum.length_m;
  g.end_walls = drum.end_walls;
  if (p_.comm.rank() == 0) bed_ = analysis::measure_bed(b.position_m, b.radius_m, g);
  measured_ = true;
  measured_at_s_ = t_s;
}

// The same fields to a checkpoint and back (Self const for the writer).
template <class Archive, class Self>
void BedRecord::fields(Archive& a, Self& self) {
  a.field("measured", self.measured_);
  a.field("valid", self.bed_.valid);
  a.field("surface_height_m", self.bed_.surface_height_m);
  a.field("porosity", self.bed_.porosity);
  a.field("core_valid", self.bed_.core_valid);
  a.field("core_porosity", self.bed_.core_porosity);
  a.field("filling_fraction", self.bed_.filling_fraction);
  a.field("measured_at_s", self.measured_at_s_);
}

void BedRecord::save(io::ArchiveWriter& a) const {
  fields(a, *this);
}

void BedRecord::load(io::ArchiveReader& a) {
  fields(a, *this);
}

void BedRecord::summarise(nlohmann::json& j) const {
  const bool known = measured_ && bed_.valid;
  const auto known_if = [](bool k, double v) { return k ? nlohmann::json(v) : nullptr; };
  j["bed_filling_measured"] = known_if(known, bed_.filling_fraction);
  j["bed_porosity_measured"] = known_if(known, bed_.porosity);
  j["bed_core_porosity_measured"] = known_if(known && bed_.core_valid, bed_.core_porosity);
  j["bed_measured_at_s"] = known_if(known, measured_at_s_);
}

}  // namespace millsim::sim
