#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "millsim/analysis/state_fields.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/io/files.hpp"
#include "millsim/sim/observers/observers.hpp"

namespace millsim::sim {

namespace {

// The worn surfaces: the rigid walls in their body frame, then the FE lining's contact surface in
// its reference configuration.
std::vector<geometry::TriangleMesh> wear_meshes(const RunParts& p) {
  std::vector<geometry::TriangleMesh> meshes = p.balls->dem().walls_body_frame();
  if (p.balls_on_structure) {
    const geometry::Surface ref = p.structure->fe().reference_contact_surface();
    meshes.push_back({"fe_lining", ref.nodes_m, ref.triangles});
  }
  return meshes;
}

}  // namespace

WearRecord::WearRecord(const RunParts& parts)
    : p_(parts),
      wear_(wear_meshes(parts), {"liner", "fe_lining"},
            parts.scenario.liner_material.density_kg_m3),
      rigid_surfaces_(parts.balls->dem().walls_body_frame().size()) {}

void WearRecord::observe(double t_s, double /*angle_rad*/, bool /*outer_stepped*/) {
  if (t_s <= p_.scenario.torque.settling_time_s) return;
  const dem::DemSystem& dem = p_.balls->dem();
  wear_.add(dem.wall_wear());
  if (p_.balls_on_structure)
    wear_.add(p_.balls_on_structure->contact().wear(), static_cast<Index>(rigid_surfaces_));
  wear_.add_time(p_.scheduler.dt_s());
}

analysis::LinerWear WearRecord::summed() const {
  analysis::LinerWear w = wear_;
  if (p_.comm.size() <= 1) return w;
  analysis::LinerWear::State st = w.state();
  for (auto& v : st.volume_m3) p_.comm.sum(v);
  w.restore(std::move(st));
  return w;
}

void WearRecord::finish(double /*t_s*/) {
  const analysis::LinerWear w = summed();
  io::write_file_atomic(p_.folder / "wear.csv", analysis::wear_regions_csv(w));
  io::write_file_atomic(p_.folder / "wear_map.csv", analysis::wear_map_csv(w));
}

void WearRecord::summarise(nlohmann::json& j) const {
  const analysis::LinerWear w = summed();
  double lifter_depth_max = 0.0, rate_max = 0.0;
  nlohmann::json lifter_rates = nlohmann::json::array();
  nlohmann::json surfaces = nlohmann::json::object();
  for (const analysis::WearRegion& r : w.regions()) {
    if (r.lifter < 0) {
      surfaces[r.surface] = r.volume_m3;
      continue;
    }
    lifter_depth_max = std::max(lifter_depth_max, r.max_depth_m);
    rate_max = std::max(rate_max, r.max_depth_rate_mm_per_1000h);
    lifter_rates.push_back(r.max_depth_rate_mm_per_1000h);
  }
  for (const dem::WearModelSpec& m : dem::wear_models())
    if (m.model == p_.scenario.wear.model) j["wear_model"] = std::string(m.name);
  j["wear_window_s"] = w.window_s();
  j["wear_volume_m3"] = w.total_volume_m3();
  j["wear_mass_kg"] = w.total_volume_m3() * p_.scenario.liner_material.density_kg_m3;
  j["wear_volume_by_surface_m3"] = surfaces;
  j["lifter_wear_depth_max_m"] = lifter_depth_max;
  j["liner_wear_rate_mm_per_1000h"] = lifter_rates;
  j["liner_wear_rate_max_mm_per_1000h"] = rate_max;
}

void WearRecord::save(io::ArchiveWriter& a) const {
  a.field("wear", wear_.state());
}

void WearRecord::load(io::ArchiveReader& a) {
  analysis::LinerWear::State s;
  a.field("wear", s);
  wear_.restore(std::move(s));
}

}  // namespace millsim::sim
