// millsim_export_liggghts: the millsim side of the LIGGGHTS comparison (bench/liggghts/).
//
// `export`: builds a scenario, steps it along its drive to the export time (the charge settled,
// the mill in steady rotation) and writes what the LIGGGHTS 3.8 deck mill.in needs to continue
// from that very state: the wall meshes as ASCII STL in metres, turned to the mill angle of the
// export time; the balls (positions, diameters, density, velocities, spins) as a read_data file for
// atom_style granular; the scenario's parameters as a LIGGGHTS variable include.
//
// `run`: restarts millsim from that same data file (so both codes start from one state, without
// contact history) and runs it for the same number of steps at a given thread count, recording
// block means of the drive torque exactly as the deck's fix ave/time does and timing the steps.
// compare.sh runs the two codes back to back; report.py post-processes both identically.
// `run --set key=value` (repeatable) applies on top of the export's scenario and overrides; for
// the wear comparison (wear_compare.sh) --set wear.model=finnie --set wear.finnie_form=liggghts
// --set wear.finnie_coefficient_per_Pa=K. With a wear law on, every step's wall wear is booked
// per triangle (analysis::LinerWear) and wear_map.csv and wear.csv are written to --out;
// --wear-series-steps N also writes wear_series.csv, the cumulative worn volume per surface and
// lifter bar every N steps; --wear-edges-as-liggghts books contacts on a shared edge or corner of
// a faceted wall on the triangle LIGGGHTS 3.8 gives it (liggghts_edge_owner.hpp), so that the
// per-triangle maps compare face by face. Without a wear law the timed loop does no wear work.
#include <CLI/CLI.hpp>

#include <sys/resource.h>

#include <fmt/format.h>
#include <fmt/os.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../driven_mill.hpp"
#include "liggghts_edge_owner.hpp"
#include "millsim/analysis/liner_wear.hpp"
#include "millsim/config/config.hpp"
#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/core/rotation.hpp"
#include "millsim/dem/contact_law.hpp"
#include "millsim/geometry/stl.hpp"
#include "millsim/io/files.hpp"
#include "millsim/io/json_file.hpp"
#include "millsim/sim/scenario.hpp"
#include "millsim/sim/simulation.hpp"

namespace {

namespace fs = std::filesystem;
using millsim::Vec3;
using millsim::bench::DrivenMill;

// Clearance between the mill's bounding box and the LIGGGHTS simulation box (fixed boundaries:
// an atom leaving the box is lost, so the box holds the mill at any rotation with room to spare).
constexpr double kBoxMargin_m = 0.01;
// LIGGGHTS' damping prefactor: γ = −2 √(5/6) β √(S m*) (normal_model_hertz.h).
const double kLiggghtsDampingFactor = 2.0 * std::sqrt(5.0 / 6.0);

// The restitution to give LIGGGHTS so that its Hertz damping equals millsim's. Both write the
// damping as η = c √(m* S) with S = 2 E* √(R* δ) (normal) or 8 G* √(R* δ) (tangential): millsim
// c = α from the exact inversion of e(α), LIGGGHTS c = 2 √(5/6) |β| with
// β = ln e / √(ln² e + π²). Equal c gives β = −α / (2 √(5/6)) and e = exp(π β / √(1 − β²)).
double liggghts_restitution_for_alpha(double alpha) {
  const double beta = -alpha / kLiggghtsDampingFactor;
  return std::exp(millsim::kPi * beta / std::sqrt(1.0 - beta * beta));
}

// LIGGGHTS' α for a given input restitution (its own formula, no inversion).
double liggghts_alpha_for_restitution(double e) {
  const double ln_e = std::log(e);
  const double beta = ln_e / std::sqrt(ln_e * ln_e + millsim::kPi * millsim::kPi);
  return -kLiggghtsDampingFactor * beta;
}

// Shortest round-trip decimal form, so that LIGGGHTS reads exactly millsim's doubles.
std::string num(double v) {
  return fmt::format("{}", v);
}

// The flat end walls as a LIGGGHTS user would mesh them: at z = 0 and z = L, each a fan of
// `count` triangles from the axis to a rim circumscribing the mill's circle (so the fan covers
// every point a ball can touch), normals into the mill.
millsim::geometry::TriangleMesh end_wall_fans(double radius_m, double length_m, int count) {
  millsim::geometry::TriangleMesh m;
  m.name = "end_walls_fan";
  const double rim = radius_m / std::cos(millsim::kPi / count);
  for (const double z : {0.0, length_m}) {
    const auto centre = static_cast<millsim::Index>(m.nodes_m.size());
    m.nodes_m.emplace_back(0.0, 0.0, z);
    for (int k = 0; k < count; ++k) {
      const double phi = 2.0 * millsim::kPi * k / count;
      m.nodes_m.emplace_back(rim * std::cos(phi), rim * std::sin(phi), z);
    }
    for (int k = 0; k < count; ++k) {
      const millsim::Index a = centre + 1 + k, b = centre + 1 + (k + 1) % count;
      // (b − a) × (c − a) along +z at z = 0 and along −z at z = L.
      if (z == 0.0)
        m.triangles.push_back({centre, a, b});
      else
        m.triangles.push_back({centre, b, a});
    }
  }
  return m;
}

void write_meshes(const millsim::dem::DemSystem& dem, const millsim::sim::Scenario& scenario,
                  double angle_rad, int fan_triangles, const fs::path& dir,
                  std::vector<std::string>& names) {
  const millsim::Mat3 rot = millsim::rotation_z(angle_rad);
  auto write = [&](millsim::geometry::TriangleMesh lab) {
    for (Vec3& p : lab.nodes_m) p = rot * p;
    millsim::geometry::write_stl_ascii(lab, dir / (lab.name + ".stl"));
    names.push_back(lab.name);
  };
  for (const auto& body : dem.walls_body_frame()) write(body);
  if (scenario.drum.end_walls)
    write(end_wall_fans(scenario.mill_radius_m(), scenario.drum.length_m, fan_triangles));
}

void write_data_file(const millsim::dem::DemSystem& dem, const fs::path& path, double time_s) {
  const millsim::dem::Balls b = dem.gather_balls();  // in global order, as the scenario builds them
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& w : dem.walls_body_frame())
    for (const Vec3& p : w.nodes_m) {
      const double r = std::hypot(p.x(), p.y());  // any rotation about z
      lo = lo.cwiseMin(Vec3(-r, -r, p.z()));
      hi = hi.cwiseMax(Vec3(r, r, p.z()));
    }
  lo -= Vec3::Constant(kBoxMargin_m);
  hi += Vec3::Constant(kBoxMargin_m);

  auto out = fmt::output_file(path.string());
  out.print(
      "LIGGGHTS data file (atom_style granular) written by millsim_export_liggghts: the "
      "millsim state at t = {} s\n\n",
      num(time_s));
  out.print("{} atoms\n2 atom types\n\n", b.size());
  out.print("{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n\n", num(lo.x()), num(hi.x()),
            num(lo.y()), num(hi.y()), num(lo.z()), num(hi.z()));
  // atom_style granular (= sphere): atom-ID atom-type diameter density x y z
  out.print("Atoms\n\n");
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double r = b.radius_m[i];
    const double density = b.mass_kg[i] / (4.0 / 3.0 * millsim::kPi * r * r * r);
    const Vec3& x = b.position_m[i];
    out.print("{} 1 {} {} {} {} {}\n", i + 1, num(2.0 * r), num(density), num(x.x()), num(x.y()),
              num(x.z()));
  }
  // atom-ID vx vy vz wx wy wz
  out.print("\nVelocities\n\n");
  for (std::size_t i = 0; i < b.size(); ++i) {
    const Vec3& v = b.velocity_m_s[i];
    const Vec3& w = b.omega_rad_s[i];
    out.print("{} {} {} {} {} {} {}\n", i + 1, num(v.x()), num(v.y()), num(v.z()), num(w.x()),
              num(w.y()), num(w.z()));
  }
}

// The ball state of a data file written by write_data_file (same charge, ball order).
struct BallState {
  std::vector<Vec3> position_m, velocity_m_s, omega_rad_s;
  std::vector<double> diameter_m;
};

BallState read_data_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw millsim::Error("cannot read " + path.string());
  BallState s;
  std::string line;
  long long atoms = -1;
  int section = 0;  // 1: Atoms, 2: Velocities
  long long line_no = 0;
  auto bad = [&](const std::string& what) {
    return millsim::Error(fmt::format("{}:{}: {}", path.string(), line_no, what));
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (line_no == 1 || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ls(line);
    if (line.find("atoms") != std::string::npos && section == 0) {
      ls >> atoms;
      s.position_m.resize(static_cast<std::size_t>(atoms));
      s.velocity_m_s.resize(static_cast<std::size_t>(atoms));
      s.omega_rad_s.resize(static_cast<std::size_t>(atoms));
      s.diameter_m.resize(static_cast<std::size_t>(atoms));
      continue;
    }
    if (line.rfind("Atoms", 0) == 0) {
      section = 1;
      continue;
    }
    if (line.rfind("Velocities", 0) == 0) {
      section = 2;
      continue;
    }
    if (section == 0) continue;
    long long id = 0;
    ls >> id;
    if (!ls || id < 1 || id > atoms) throw bad("bad atom id");
    const auto i = static_cast<std::size_t>(id - 1);
    if (section == 1) {
      int type = 0;
      double density = 0.0;
      Vec3& x = s.position_m[i];
      ls >> type >> s.diameter_m[i] >> density >> x.x() >> x.y() >> x.z();
    } else {
      Vec3& v = s.velocity_m_s[i];
      Vec3& w = s.omega_rad_s[i];
      ls >> v.x() >> v.y() >> v.z() >> w.x() >> w.y() >> w.z();
    }
    if (!ls) throw bad("expected 7 numbers");
  }
  if (atoms < 0) throw millsim::Error(path.string() + ": no atom count");
  return s;
}

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct ExportOptions {
  fs::path scenario_file;
  std::vector<std::string> sets;
  fs::path out_dir;
  double export_time_s = -1.0;  // < 0: the scenario's analysis.settling_time_s
  double run_time_s = 2.0;
  int sample_steps = 100;
  int threads = 0;
  int fan_triangles = 24;  // per end wall in end_walls_fan.stl
};

void write_params(const ExportOptions& o, const millsim::sim::Simulation& sim,
                  const DrivenMill& mill, long long run_steps,
                  const std::vector<std::string>& meshes, const fs::path& path) {
  const auto& s = sim.scenario();
  const double dt = mill.dem().dt_s();
  const double omega = mill.drive().omega_rad_s;
  using millsim::dem::NormalLaw;
  const double alpha_bb =
      millsim::dem::damping_for_restitution(NormalLaw::hertz, s.ball_ball.restitution);
  const double alpha_bw =
      millsim::dem::damping_for_restitution(NormalLaw::hertz, s.ball_liner.restitution);
  const double e_bb = liggghts_restitution_for_alpha(alpha_bb);
  const double e_bw = liggghts_restitution_for_alpha(alpha_bw);
  // What LIGGGHTS would realise if it were given the nominal restitution.
  const double e_bb_real = millsim::dem::restitution_for_damping(
      NormalLaw::hertz, liggghts_alpha_for_restitution(s.ball_ball.restitution));
  const double e_bw_real = millsim::dem::restitution_for_damping(
      NormalLaw::hertz, liggghts_alpha_for_restitution(s.ball_liner.restitution));
  double r_max = 0.0;
  for (double r : mill.dem().balls().radius_m) r_max = std::max(r_max, r);

  auto out = fmt::output_file(path.string());
  out.print("# LIGGGHTS variables written by millsim_export_liggghts for {}\n", s.source.string());
  out.print("# (include from mill.in). SI units. Type 1: balls, type 2: mill walls.\n");
  out.print("variable millsim_time_s equal {}  # export time; LIGGGHTS step 0 is this instant\n",
            num(mill.time_s()));
  out.print("variable millsim_angle_rad equal {}  # mill angle of the exported STL files\n",
            num(mill.angle_rad()));
  out.print("variable dt equal {}\n", num(dt));
  out.print("variable omega equal {}  # rad/s about +z\n", num(omega));
  out.print("variable period equal {}  # 2 pi / omega\n", num(2.0 * millsim::kPi / omega));
  out.print("variable run_steps equal {}  # --run-time of the export\n", run_steps);
  out.print("variable sample_steps equal {}  # torque block means over this many steps\n",
            o.sample_steps);
  out.print("variable n_balls equal {}\n", mill.dem().balls().size());
  out.print("variable skin equal {}  # millsim's Verlet skin: 10 % of the largest radius\n",
            num(0.1 * r_max));
  out.print("variable E_ball equal {}\nvariable nu_ball equal {}\n",
            num(s.ball_material.youngs_modulus_Pa), num(s.ball_material.poisson_ratio));
  out.print("variable E_wall equal {}\nvariable nu_wall equal {}\n",
            num(s.liner_material.youngs_modulus_Pa), num(s.liner_material.poisson_ratio));
  out.print("variable density equal {}  # balls (also in the data file)\n",
            num(s.ball_material.density_kg_m3));
  out.print(
      "# Restitution: millsim realises the nominal value at any speed (alpha from an exact\n"
      "# inversion of e(alpha)); LIGGGHTS' beta formula, given the same value, realises another.\n"
      "# e_*_matched are the LIGGGHTS inputs that reproduce millsim's damping coefficient\n"
      "# alpha (the same physics); e_*_nominal are the scenario's values.\n");
  out.print("variable e_bb_nominal equal {}\nvariable e_bw_nominal equal {}\n",
            num(s.ball_ball.restitution), num(s.ball_liner.restitution));
  out.print("variable e_bb_matched equal {}  # alpha = {:.6f}\n", num(e_bb), alpha_bb);
  out.print("variable e_bw_matched equal {}  # alpha = {:.6f}\n", num(e_bw), alpha_bw);
  out.print("# LIGGGHTS given e_*_nominal realises e = {:.4f} (ball-ball), {:.4f} (ball-wall)\n",
            e_bb_real, e_bw_real);
  out.print("variable mu_bb equal {}\nvariable mu_bw equal {}\n", num(s.ball_ball.sliding_friction),
            num(s.ball_liner.sliding_friction));
  out.print("variable mur_bb equal {}\nvariable mur_bw equal {}\n",
            num(s.ball_ball.rolling_friction), num(s.ball_liner.rolling_friction));
  out.print("variable rdamp_bb equal {}\nvariable rdamp_bw equal {}\n",
            num(s.ball_ball.rolling_damping), num(s.ball_liner.rolling_damping));
  out.print("variable meshes string \"");
  for (std::size_t i = 0; i < meshes.size(); ++i) out.print("{}{}", i ? " " : "", meshes[i]);
  out.print("\"\n");
}

millsim::sim::Scenario load_scenario(const fs::path& file, const std::vector<std::string>& sets) {
  return millsim::sim::build_scenario(millsim::config::load_config(file, sets));
}

int export_state(const ExportOptions& o) {
  millsim::sim::Scenario scenario = load_scenario(o.scenario_file, o.sets);
  const double t_export =
      o.export_time_s >= 0.0 ? o.export_time_s : scenario.torque.settling_time_s;
  const double t_steady = scenario.drive.start_time_s + scenario.drive.ramp_time_s;
  if (t_export < t_steady)
    throw millsim::Error(fmt::format(
        "--export-time {} s is before the end of the drive ramp ({} s): LIGGGHTS continues at "
        "constant speed, so export a steadily rotating mill",
        t_export, t_steady));
  if (o.sample_steps < 1) throw millsim::Error("--sample-steps must be at least 1");
  const millsim::sim::Simulation sim(std::move(scenario));

  fs::create_directories(o.out_dir);
  millsim::set_thread_count(o.threads);
  DrivenMill mill(sim);
  const auto start = std::chrono::steady_clock::now();
  mill.advance_to(t_export);
  const double settle_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << fmt::format("settled to t = {:.4f} s ({} steps, {:.1f} s wall, {} threads)\n",
                           mill.time_s(), mill.step(), settle_wall_s, millsim::thread_count());

  const double dt = mill.dem().dt_s();
  const long long run_steps = std::llround(o.run_time_s / dt);
  std::vector<std::string> meshes;
  write_meshes(mill.dem(), sim.scenario(), mill.angle_rad(), o.fan_triangles, o.out_dir, meshes);
  write_data_file(mill.dem(), o.out_dir / "balls.data", mill.time_s());
  write_params(o, sim, mill, run_steps, meshes, o.out_dir / "params.liggghts");

  nlohmann::json info;
  info["scenario"] = fs::absolute(o.scenario_file).string();
  info["overrides"] = o.sets;
  info["export_time_s"] = mill.time_s();
  info["export_step"] = mill.step();
  info["export_angle_rad"] = mill.angle_rad();
  info["dt_s"] = dt;
  info["omega_rad_s"] = mill.drive().omega_rad_s;
  info["speed_rpm"] = sim.scenario().drive.speed_rpm;
  info["balls"] = mill.dem().balls().size();
  info["run_steps"] = run_steps;
  info["sample_steps"] = o.sample_steps;
  info["pair_contacts_at_export"] = mill.dem().pair_contacts();
  info["wall_contacts_at_export"] = mill.dem().wall_contacts();
  info["drive_torque_at_export_Nm"] = mill.dem().drive_torque_Nm();
  info["meshes"] = meshes;
  info["settle_wall_time_s"] = settle_wall_s;
  info["settle_threads"] = millsim::thread_count();
  millsim::io::write_json_atomic(o.out_dir / "export.json", info);
  return millsim::kExitOk;
}

struct RunOptions {
  fs::path export_dir;
  fs::path out_dir;  // empty: export_dir
  int threads = 1;
  long long steps = 0;              // 0: run_steps of the export
  std::vector<std::string> sets;    // on top of the export's overrides
  long long wear_series_steps = 0;  // > 0: wear_series.csv every this many steps
  bool wear_edges_as_liggghts = false;
};

// wear_series.csv rows: the cumulative worn volume of every surface and lifter bar at one step.
void append_wear_series(const millsim::analysis::LinerWear& wear, long long step, double time_s,
                        std::string& csv) {
  for (const millsim::analysis::WearRegion& r : wear.regions())
    csv +=
        fmt::format("{},{},{},{},{}\n", step, num(time_s), r.surface, r.lifter, num(r.volume_m3));
}

// Restarts from the exported data file and runs `steps` steps at `threads` threads, recording
// block means of the drive torque (the blocks of the deck's fix ave/time) and timing the steps.
int run_from_export(const RunOptions& o) {
  const nlohmann::json info = millsim::io::read_json(o.export_dir / "export.json");
  std::vector<std::string> sets = info.at("overrides").get<std::vector<std::string>>();
  sets.insert(sets.end(), o.sets.begin(), o.sets.end());
  const millsim::sim::Simulation sim(load_scenario(info.at("scenario").get<std::string>(), sets));
  const BallState state = read_data_file(o.export_dir / "balls.data");
  const auto& radii = sim.dem().balls().radius_m;
  if (state.position_m.size() != radii.size())
    throw millsim::Error(fmt::format("{} holds {} balls, the scenario builds {}",
                                     (o.export_dir / "balls.data").string(),
                                     state.position_m.size(), radii.size()));
  for (std::size_t i = 0; i < radii.size(); ++i)
    if (std::abs(state.diameter_m[i] - 2.0 * radii[i]) > 1e-12 * radii[i])
      throw millsim::Error(
          fmt::format("ball {} of the data file has another size than the "
                      "scenario's: not the same charge",
                      i + 1));
  const long long steps = o.steps > 0 ? o.steps : info.at("run_steps").get<long long>();
  const int sample_steps = info.at("sample_steps").get<int>();
  const fs::path out_dir = o.out_dir.empty() ? o.export_dir : o.out_dir;
  fs::create_directories(out_dir);

  millsim::set_thread_count(o.threads);
  DrivenMill mill(sim, info.at("export_step").get<long long>(), state.position_m,
                  state.velocity_m_s, state.omega_rad_s);
  // Steps 1..steps are booked, as LIGGGHTS books its wear at steps 1..N of its run.
  std::optional<millsim::analysis::LinerWear> wear;
  std::optional<millsim::bench::LiggghtsEdgeOwner> edge_owner;
  std::vector<millsim::dem::WallWear> rebooked;
  std::string wear_series = "step,time_s,surface,lifter,volume_m3\n";
  if (sim.scenario().wear.on()) {
    wear.emplace(mill.dem().walls_body_frame(), std::vector<std::string>{"liner"},
                 sim.scenario().liner_material.density_kg_m3);
    if (o.wear_edges_as_liggghts) edge_owner.emplace(mill.dem().walls_body_frame());
  }
  const double dt = mill.dem().dt_s();
  std::vector<std::pair<double, double>> blocks;
  blocks.reserve(static_cast<std::size_t>(steps / sample_steps + 1));
  double block_sum = 0.0, contacts = 0.0;
  int in_block = 0;
  const double cpu0 = process_cpu_s();
  const auto start = std::chrono::steady_clock::now();
  for (long long k = 0; k < steps; ++k) {
    mill.advance(1);
    block_sum += mill.dem().drive_torque_Nm();
    contacts += static_cast<double>(mill.dem().pair_contacts() + mill.dem().wall_contacts());
    if (wear) {
      if (edge_owner) {
        rebooked = mill.dem().wall_wear();
        edge_owner->rebook(rebooked);
        wear->add(rebooked);
      } else {
        wear->add(mill.dem().wall_wear());
      }
      wear->add_time(dt);
      if (o.wear_series_steps > 0 && (k + 1) % o.wear_series_steps == 0)
        append_wear_series(*wear, k + 1, mill.time_s(), wear_series);
    }
    if (++in_block == sample_steps) {
      blocks.emplace_back(mill.time_s(), block_sum / sample_steps);
      block_sum = 0.0;
      in_block = 0;
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu_s = process_cpu_s() - cpu0;

  const std::string torque_name = fmt::format("millsim_torque_t{}.txt", o.threads);
  {
    auto out = fmt::output_file((out_dir / torque_name).string());
    out.print(
        "# millsim drive torque, block means over {} steps; time at the block end\n"
        "# time_s torque_Nm\n",
        sample_steps);
    for (const auto& [t, tq] : blocks) out.print("{} {}\n", num(t), num(tq));
  }
  const double balls = static_cast<double>(radii.size());
  const double n_steps = static_cast<double>(steps);
  nlohmann::json j;
  j["code"] = "millsim";
  j["threads"] = millsim::thread_count();
  j["steps"] = steps;
  j["balls"] = radii.size();
  j["wall_time_s"] = wall_s;
  j["cpu_time_s"] = cpu_s;
  j["ball_steps_per_s"] = n_steps * balls / wall_s;
  j["contacts_per_step_mean"] = contacts / n_steps;
  j["contacts_per_s"] = contacts / wall_s;
  j["start_time_s"] = info.at("export_time_s");
  j["end_time_s"] = mill.time_s();
  j["torque_file"] = torque_name;
  j["overrides"] = sets;
  if (wear) {
    millsim::io::write_file_atomic(out_dir / "wear_map.csv",
                                   millsim::analysis::wear_map_csv(*wear));
    millsim::io::write_file_atomic(out_dir / "wear.csv",
                                   millsim::analysis::wear_regions_csv(*wear));
    if (o.wear_series_steps > 0)
      millsim::io::write_file_atomic(out_dir / "wear_series.csv", wear_series);
    j["wear_volume_m3"] = wear->total_volume_m3();
    j["wear_window_s"] = wear->window_s();
    if (edge_owner) {
      j["wear_on_edges_m3"] = edge_owner->on_edges_m3();
      j["wear_on_corners_m3"] = edge_owner->on_corners_m3();
      j["wear_moved_to_liggghts_owner_m3"] = edge_owner->moved_m3();
    }
  }
  millsim::io::write_json_atomic(out_dir / fmt::format("millsim_run_t{}.json", o.threads), j);
  std::cerr << fmt::format(
      "millsim at {} thread(s): {} steps in {:.1f} s ({:.1f} s CPU), {:.3g} "
      "ball-steps/s, {:.0f} contacts per step\n",
      millsim::thread_count(), steps, wall_s, cpu_s, n_steps * balls / wall_s, contacts / n_steps);
  return millsim::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The millsim side of the LIGGGHTS 3.8 comparison: export a settled scenario "
      "(meshes, balls, parameters) and rerun millsim from the exported state, timed"};
  app.require_subcommand(1);

  ExportOptions e;
  CLI::App* exp = app.add_subcommand("export", "Settle a scenario and write the LIGGGHTS inputs");
  exp->add_option("case", e.scenario_file, "Scenario file (TOML)")->required();
  exp->add_option("--out", e.out_dir, "Folder for the exported files")->required();
  exp->add_option("--set", e.sets, "Override a scenario key: --set key=value (repeatable)");
  exp->add_option("--export-time", e.export_time_s,
                  "Simulated time of the exported state in s (default: analysis.settling_time_s)");
  exp->add_option("--run-time", e.run_time_s,
                  "Simulated time both codes run from the exported state, in s")
      ->capture_default_str();
  exp->add_option("--sample-steps", e.sample_steps, "Steps per torque block mean")
      ->capture_default_str();
  exp->add_option("--fan-triangles", e.fan_triangles,
                  "Triangles per end wall in end_walls_fan.stl (the coarse mesh for LIGGGHTS)")
      ->capture_default_str()
      ->check(CLI::Range(3, 100000));
  exp->add_option("--threads", e.threads,
                  "Threads for the run up to the export time (0: OpenMP default)");

  RunOptions r;
  CLI::App* run = app.add_subcommand("run", "Run millsim from an exported state, timed");
  run->add_option("export_dir", r.export_dir, "Folder written by `export`")->required();
  run->add_option("--threads", r.threads, "OpenMP threads")->capture_default_str();
  run->add_option("--steps", r.steps, "Steps to run (default: the export's run_steps)");
  run->add_option("--out", r.out_dir,
                  "Folder for the torque, timing and wear files (default: export_dir)");
  run->add_option("--set", r.sets,
                  "Override a scenario key on top of the export's: --set key=value (repeatable), "
                  "e.g. wear.model=finnie");
  run->add_option("--wear-series-steps", r.wear_series_steps,
                  "With a wear law: write wear_series.csv, the cumulative worn volume per surface "
                  "and lifter bar, every this many steps (0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--wear-edges-as-liggghts", r.wear_edges_as_liggghts,
                "Book wear on a shared edge or corner of a faceted wall on the triangle LIGGGHTS "
                "3.8 makes it active on (the higher-numbered), not millsim's");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*exp) return export_state(e);
    return run_from_export(r);
  } catch (const millsim::InputError& ex) {
    std::cerr << "millsim_export_liggghts: input error: " << ex.what() << "\n";
    return millsim::kExitInputError;
  } catch (const std::exception& ex) {
    std::cerr << "millsim_export_liggghts: error: " << ex.what() << "\n";
    return millsim::kExitRuntimeError;
  }
}
