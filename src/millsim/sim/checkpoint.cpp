#include "millsim/sim/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <system_error>
#include <type_traits>

#include "millsim/core/error.hpp"
#include "millsim/io/binary.hpp"

namespace millsim::sim {

namespace {

// One list of members per type, used both to write and to read, so the two cannot disagree.
// Inside arrays the member names are not repeated for every element.
class Writer {
 public:
  explicit Writer(io::ByteWriter& w) : w_(w) {}
  static constexpr bool reading = false;
  template <class T>
  void field(const char* name, const T& value) {
    if (in_array_ == 0) w_.name(name);
    put(value);
  }

 private:
  void put(double v) { w_.f64(v); }
  void put(bool v) { w_.boolean(v); }
  void put(int v) { w_.i64(v); }
  void put(long long v) { w_.i64(v); }
  void put(long v) { w_.i64(v); }
  void put(unsigned long v) { w_.u64(v); }
  void put(unsigned long long v) { w_.u64(v); }
  void put(std::uint8_t v) { w_.u8(v); }
  void put(const std::string& v) { w_.text(v); }
  void put(const Vec3& v) { w_.vec3(v); }
  template <class T, std::size_t N>
  void put(const std::array<T, N>& a) {
    for (const T& v : a) put(v);
  }
  template <class T>
  void put(const std::vector<T>& values) {
    w_.u64(values.size());
    ++in_array_;
    for (const T& v : values) put(v);
    --in_array_;
  }
  template <class T>
  requires std::is_class_v<T>
  void put(const T& s) { members(*this, s); }

  io::ByteWriter& w_;
  int in_array_ = 0;
};

class Reader {
 public:
  explicit Reader(io::ByteReader& r) : r_(r) {}
  static constexpr bool reading = true;
  template <class T>
  void field(const char* name, T& value) {
    if (in_array_ == 0) r_.name(name);
    get(value);
  }

 private:
  void get(double& v) { v = r_.f64(); }
  void get(bool& v) { v = r_.boolean(); }
  void get(int& v) {
    const std::int64_t x = r_.i64();
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
      r_.fail("int", "a value out of range");
    v = static_cast<int>(x);
  }
  void get(long long& v) { v = r_.i64(); }
  void get(long& v) { v = r_.i64(); }
  void get(unsigned long& v) { v = r_.u64(); }
  void get(unsigned long long& v) { v = r_.u64(); }
  void get(std::uint8_t& v) { v = r_.u8(); }
  void get(std::string& v) { v = r_.text(); }
  void get(Vec3& v) { v = r_.vec3(); }
  template <class T, std::size_t N>
  void get(std::array<T, N>& a) {
    for (T& v : a) get(v);
  }
  template <class T>
  void get(std::vector<T>& values) {
    const std::uint64_t n = r_.u64();
    // Every element takes at least one byte: a longer count is damage, not a request.
    if (n > r_.remaining()) r_.fail("array", "an element count beyond the end of the data");
    values.clear();
    values.resize(static_cast<std::size_t>(n));
    ++in_array_;
    for (T& v : values) get(v);
    --in_array_;
  }
  template <class T>
  requires std::is_class_v<T>
  void get(T& s) { members(*this, s); }

  io::ByteReader& r_;
  int in_array_ = 0;
};

// Member lists. S is T or const T.
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, dem::ContactHistory>
void members(A& a, S& h) {
  a.field("tangential_spring_m", h.tangential_spring_m);
  a.field("rolling_moment_Nm", h.rolling_moment_Nm);
  a.field("tangential_energy_J", h.tangential_energy_J);
  a.field("rolling_energy_J", h.rolling_energy_J);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, dem::ContactWork>
void members(A& a, S& w) {
  a.field("normal", w.normal);
  a.field("normal_damping_N", w.normal_damping_N);
  a.field("tangential_N", w.tangential_N);
  a.field("rolling_Nm", w.rolling_Nm);
  a.field("tangential_energy_change_J", w.tangential_energy_change_J);
  a.field("rolling_energy_change_J", w.rolling_energy_change_J);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, dem::WallSlot>
void members(A& a, S& s) {
  a.field("surface", s.surface);
  a.field("point_body", s.point_body);
  a.field("history", s.history);
  a.field("work", s.work);
  a.field("point_lab", s.point_lab);
  a.field("impact_J", s.impact_J);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, dem::WallLoad>
void members(A& a, S& l) {
  a.field("force_N", l.force_N);
  a.field("torque_z_Nm", l.torque_z_Nm);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, dem::Balls>
void members(A& a, S& b) {
  a.field("position_m", b.position_m);
  a.field("velocity_m_s", b.velocity_m_s);
  a.field("omega_rad_s", b.omega_rad_s);
  a.field("force_N", b.force_N);
  a.field("torque_Nm", b.torque_Nm);
  a.field("radius_m", b.radius_m);
  a.field("mass_kg", b.mass_kg);
  a.field("inertia_kg_m2", b.inertia_kg_m2);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, dem::DemState>
void members(A& a, S& s) {
  a.field("balls", s.balls);
  a.field("wall_angle_rad", s.wall_angle_rad);
  a.field("wall_omega_rad_s", s.wall_omega_rad_s);
  a.field("steps", s.steps);
  a.field("rebuilds", s.rebuilds);
  a.field("drive_torque_Nm", s.drive_torque_Nm);
  a.field("drive_work_J", s.drive_work_J);
  a.field("pair_contacts", s.pair_contacts);
  a.field("wall_contacts", s.wall_contacts);
  a.field("start", s.start);
  a.field("partner", s.partner);
  a.field("pair_history", s.pair_history);
  a.field("position_at_build", s.position_at_build);
  a.field("pair_force", s.pair_force);
  a.field("pair_torque_i", s.pair_torque_i);
  a.field("pair_torque_j", s.pair_torque_j);
  a.field("pair_elastic", s.pair_elastic);
  a.field("pair_active", s.pair_active);
  a.field("pair_work", s.pair_work);
  a.field("pair_arm", s.pair_arm);
  a.field("wall_slots", s.wall_slots);
  a.field("wall_slot_count", s.wall_slot_count);
  a.field("wall_force", s.wall_force);
  a.field("wall_torque", s.wall_torque);
  a.field("wall_drive_torque", s.wall_drive_torque);
  a.field("wall_power", s.wall_power);
  a.field("wall_elastic", s.wall_elastic);
  a.field("wall_surface_torque", s.wall_surface_torque);
  a.field("wall_surface_force", s.wall_surface_force);
  a.field("wall_loads", s.wall_loads);
  a.field("dissipated_normal", s.dissipated_normal);
  a.field("dissipated_tangential", s.dissipated_tangential);
  a.field("dissipated_rolling", s.dissipated_rolling);
  a.field("overlap_ratio", s.overlap_ratio);
  a.field("ranks", s.ranks);
  a.field("slab_cuts_m", s.slab_cuts_m);
  a.field("gid", s.gid);
  a.field("owned", s.owned);
  a.field("ghost_send", s.ghost_send);
  a.field("ghost_recv", s.ghost_recv);
  a.field("list_gid", s.list_gid);
  a.field("global_balls", s.global_balls);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, analysis::TorqueSample>
void members(A& a, S& s) {
  a.field("time_s", s.time_s);
  a.field("angle_rad", s.angle_rad);
  a.field("omega_rad_s", s.omega_rad_s);
  a.field("torque_Nm", s.torque_Nm);
  a.field("power_W", s.power_W);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, analysis::TorqueMeterState>
void members(A& a, S& s) {
  a.field("started", s.started);
  a.field("origin_s", s.origin_s);
  a.field("next_sample", s.next_sample);
  a.field("last_time_s", s.last_time_s);
  a.field("last_angle_rad", s.last_angle_rad);
  a.field("last_torque_Nm", s.last_torque_Nm);
  a.field("has_last_torque", s.has_last_torque);
  a.field("interval_angle_rad", s.interval_angle_rad);
  a.field("interval_duration_s", s.interval_duration_s);
  a.field("interval_impulse_Nms", s.interval_impulse_Nms);
  a.field("interval_work_J", s.interval_work_J);
  a.field("samples", s.samples);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, dem::EnergyBudget>
void members(A& a, S& e) {
  a.field("kinetic_J", e.kinetic_J);
  a.field("potential_J", e.potential_J);
  a.field("elastic_J", e.elastic_J);
  a.field("drive_work_J", e.drive_work_J);
  a.field("dissipated_normal_J", e.dissipated_normal_J);
  a.field("dissipated_tangential_J", e.dissipated_tangential_J);
  a.field("dissipated_rolling_J", e.dissipated_rolling_J);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, io::PvdEntry>
void members(A& a, S& e) {
  a.field("time_s", e.time_s);
  a.field("file", e.file);
  a.field("part", e.part);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, FileMark>
void members(A& a, S& m) {
  a.field("bytes", m.bytes);
  a.field("rows", m.rows);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, RunState>
void members(A& a, S& r) {
  a.field("step", r.step);
  a.field("frame", r.frame);
  a.field("next_energy_s", r.next_energy_s);
  a.field("next_frame_s", r.next_frame_s);
  a.field("next_shape_s", r.next_shape_s);
  a.field("next_checkpoint_s", r.next_checkpoint_s);
  a.field("written_samples", r.written_samples);
  a.field("pair_contacts_sum", r.pair_contacts_sum);
  a.field("contact_samples", r.contact_samples);
  a.field("e0", r.e0);
  a.field("e_drive_start", r.e_drive_start);
  a.field("drive_started", r.drive_started);
  a.field("wall_time_s", r.wall_time_s);
  a.field("restarts", r.restarts);
  a.field("series", r.series);
  a.field("torque_csv", r.torque_csv);
  a.field("torque_full_csv", r.torque_full_csv);
  a.field("energy_csv", r.energy_csv);
  a.field("probes_csv", r.probes_csv);
  a.field("next_probe_s", r.next_probe_s);
  a.field("fe_kinetic0_J", r.fe_kinetic0_J);
  a.field("peaks_reset", r.peaks_reset);
  a.field("total_supplied_start_J", r.total_supplied_start_J);
  a.field("total_residual_start_J", r.total_residual_start_J);
  a.field("structure_torque_integral_Nms", r.structure_torque_integral_Nms);
  a.field("contact_torque_integral_Nms", r.contact_torque_integral_Nms);
  a.field("coupled_torque_window_s", r.coupled_torque_window_s);
  a.field("probe_deflection_max_m", r.probe_deflection_max_m);
  a.field("pulp_potential0_J", r.pulp_potential0_J);
  a.field("pulp_pressure_max_Pa", r.pulp_pressure_max_Pa);
  a.field("pulp_probe_sum_Pa", r.pulp_probe_sum_Pa);
  a.field("pulp_probe_samples", r.pulp_probe_samples);
  a.field("pulp_torque_integral_Nms", r.pulp_torque_integral_Nms);
  a.field("pulp_torque_window_s", r.pulp_torque_window_s);
  a.field("pulp_work_on_balls_J", r.pulp_work_on_balls_J);
  a.field("pulp_structure_wall_m", r.pulp_structure_wall_m);
  a.field("pulp_structure_wall_velocity_m_s", r.pulp_structure_wall_velocity_m_s);
  a.field("pulp_structure_body_m", r.pulp_structure_body_m);
  a.field("pulp_structure_omega_rad_s", r.pulp_structure_omega_rad_s);
  a.field("pulp_work_on_structure_J", r.pulp_work_on_structure_J);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, sph::Fluid>
void members(A& a, S& f) {
  a.field("position_m", f.position_m);
  a.field("velocity_m_s", f.velocity_m_s);
  a.field("acceleration_m_s2", f.acceleration_m_s2);
  a.field("density_kg_m3", f.density_kg_m3);
  a.field("density_rate", f.density_rate);
  a.field("mass_kg", f.mass_kg);
  a.field("pressure_Pa", f.pressure_Pa);
  a.field("id", f.id);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, sph::WallGuardLoad>
void members(A& a, S& g) {
  a.field("surface", g.surface);
  a.field("triangle", g.triangle);
  a.field("weight", g.weight);
  a.field("point_m", g.point_m);
  a.field("wall_velocity_m_s", g.wall_velocity_m_s);
  a.field("force_N", g.force_N);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, sph::SphState>
void members(A& a, S& s) {
  a.field("fluid", s.fluid);
  a.field("wall_position", s.wall_position);
  a.field("wall_velocity", s.wall_velocity);
  a.field("wall_acceleration", s.wall_acceleration);
  a.field("wall_no_slip", s.wall_no_slip);
  a.field("wall_force", s.wall_force);
  a.field("wall_pressure", s.wall_pressure);
  a.field("wall_density", s.wall_density);
  a.field("ff_start", s.ff_start);
  a.field("ff", s.ff);
  a.field("fw_start", s.fw_start);
  a.field("fw", s.fw);
  a.field("wf_start", s.wf_start);
  a.field("wf", s.wf);
  a.field("fluid_at_build", s.fluid_at_build);
  a.field("wall_at_build", s.wall_at_build);
  a.field("shift", s.shift);
  a.field("guard", s.guard);
  a.field("wall_corrections", s.wall_corrections);
  a.field("density_holds", s.density_holds);
  a.field("steps", s.steps);
  a.field("rebuilds", s.rebuilds);
  a.field("wall_work_J", s.wall_work_J);
  a.field("wall_power_W", s.wall_power_W);
  a.field("initial_mechanical_J", s.initial_mechanical_J);
  a.field("ranks", s.ranks);
  a.field("axis", s.axis);
  a.field("slab_cuts_m", s.slab_cuts_m);
  a.field("owned", s.owned);
  a.field("ghost_send", s.ghost_send);
  a.field("ghost_recv", s.ghost_recv);
  a.field("global_particles", s.global_particles);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, coupling::DemFemSlot>
void members(A& a, S& s) {
  a.field("wall", s.wall);
  a.field("nodes", s.nodes);
  a.field("weights", s.weights);
  a.field("force_N", s.force_N);
  a.field("rolling_torque_Nm", s.rolling_torque_Nm);
  a.field("wall_velocity_m_s", s.wall_velocity_m_s);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, coupling::DemFemState>
void members(A& a, S& s) {
  a.field("slots", s.slots);
  a.field("count", s.count);
  a.field("elastic", s.elastic);
  a.field("dissipated_normal", s.dissipated_normal);
  a.field("dissipated_tangential", s.dissipated_tangential);
  a.field("dissipated_rolling", s.dissipated_rolling);
  a.field("work_on_balls_J", s.work_on_balls_J);
  a.field("gid", s.gid);
  a.field("owned", s.owned);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, analysis::ImpactHistogram::State>
void members(A& a, S& s) {
  a.field("counts", s.counts);
  a.field("energy_sums_J", s.energy_sums_J);
  a.field("below", s.below);
  a.field("above", s.above);
  a.field("rejected", s.rejected);
  a.field("below_energy_sums_J", s.below_energy_sums_J);
  a.field("above_energy_sums_J", s.above_energy_sums_J);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, fem::FeEnergy>
void members(A& a, S& e) {
  a.field("kinetic_J", e.kinetic_J);
  a.field("strain_J", e.strain_J);
  a.field("hourglass_J", e.hourglass_J);
  a.field("damping_J", e.damping_J);
  a.field("external_work_J", e.external_work_J);
  a.field("coupling_work_J", e.coupling_work_J);
  a.field("drive_work_J", e.drive_work_J);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, fem::FeState>
void members(A& a, S& f) {
  a.field("steps", f.steps);
  a.field("time_s", f.time_s);
  a.field("position_m", f.position_m);
  a.field("velocity_m_s", f.velocity_m_s);
  a.field("acceleration_m_s2", f.acceleration_m_s2);
  a.field("von_mises_peak_Pa", f.von_mises_peak_Pa);
  a.field("energy", f.energy);
}
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, Checkpoint>
void members(A& a, S& c) {
  a.field("millsim_version", c.millsim_version);
  if constexpr (A::reading) {
    std::string source;
    a.field("scenario_source", source);
    c.scenario_source = source;
  } else {
    a.field("scenario_source", c.scenario_source.string());
  }
  a.field("scenario_text", c.scenario_text);
  a.field("time_s", c.time_s);
  a.field("run", c.run);
  a.field("dem", c.dem);
  a.field("has_structure", c.has_structure);
  if (c.has_structure) a.field("structure", c.structure);
  a.field("has_contact", c.has_contact);
  if (c.has_contact) a.field("contact", c.contact);
  a.field("has_pulp", c.has_pulp);
  if (c.has_pulp) a.field("pulp", c.pulp);
  a.field("impacts", c.impacts);
  a.field("torque_meter", c.torque);
  a.field("shape_occupancy", c.shape_occupancy);
  a.field("shape_snapshots", c.shape_snapshots);
}

}  // namespace

std::string checkpoint_file_name(int rank, bool previous) {
  if (rank == 0) return previous ? kPreviousCheckpointFile : kCheckpointFile;
  return fmt::format("checkpoint.rank{}{}.bin", rank, previous ? ".prev" : "");
}

void write_checkpoint(const std::filesystem::path& dir, const Checkpoint& checkpoint, int rank) {
  io::ByteWriter bytes;
  Writer writer(bytes);
  writer.field("checkpoint", checkpoint);
  const std::filesystem::path latest = dir / checkpoint_file_name(rank);
  const std::filesystem::path previous = dir / checkpoint_file_name(rank, true);
  // Keep the current latest as the previous one (a hard link: checkpoint.bin never disappears).
  std::error_code ec;
  if (std::filesystem::exists(latest, ec)) {
    std::filesystem::remove(previous, ec);
    std::filesystem::create_hard_link(latest, previous, ec);
    if (ec) std::filesystem::copy_file(latest, previous, ec);  // file systems without links
  }
  io::write_container_file(latest, kCheckpointFormatVersion, bytes.bytes());
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  const std::string payload = io::read_container_file(file, kCheckpointFormatVersion);
  io::ByteReader bytes(payload, file.string());
  Reader reader(bytes);
  Checkpoint c;
  reader.field("checkpoint", c);
  if (!bytes.at_end()) bytes.fail("checkpoint", "data after the last field");
  return c;
}

Checkpoint read_latest_checkpoint(const std::filesystem::path& dir, int rank, bool previous_only) {
  const std::filesystem::path latest = dir / checkpoint_file_name(rank);
  const std::filesystem::path previous = dir / checkpoint_file_name(rank, true);
  std::string why = "the ranks' latest checkpoints are of different steps";
  if (!previous_only) {
    try {
      return read_checkpoint(latest);
    } catch (const Error& e) {
      why = e.what();
    }
  }
  if (!std::filesystem::exists(previous))
    throw Error(fmt::format("cannot resume from {}: {}", dir.string(), why));
  std::cerr << "millsim: warning: " << why << "; resuming from the previous checkpoint "
            << previous.string() << "\n";
  try {
    return read_checkpoint(previous);
  } catch (const Error& e) {
    throw Error(fmt::format("cannot resume from {}: {}; and {}", dir.string(), why, e.what()));
  }
}

const std::vector<std::string>& resumable_keys() {
  static const std::vector<std::string> keys = {"run.end_time_s",
                                                "run.threads",
                                                "output.progress_interval_s",
                                                "checkpoint.interval_s",
                                                "checkpoint.wall_interval_s",
                                                "checkpoint.at_end"};
  return keys;
}

config::Config resume_config(const Checkpoint& checkpoint,
                             const std::vector<std::string>& overrides) {
  const auto& allowed = resumable_keys();
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    std::string key = o.substr(0, eq);
    key.erase(0, key.find_first_not_of(" \t"));
    key.erase(key.find_last_not_of(" \t") + 1);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
      throw InputError(
          key, eq == std::string::npos ? "" : o.substr(eq + 1),
          "unchanged when resuming a run (a resumed run may change only " + list + ")");
    }
  }
  return config::parse_config(checkpoint.scenario_text, checkpoint.scenario_source, overrides);
}

}  // namespace millsim::sim
