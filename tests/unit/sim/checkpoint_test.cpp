// Checkpoint and restart: a run stopped at a checkpoint and resumed gives bit for bit the same
// results and output files as the same run done in one go, with the same thread count and with
// another one (forces are gathered in a fixed order, so the thread count does not change a bit).
#include "millsim/sim/checkpoint.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "millsim/config/config.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/dem/state_fields.hpp"
#include "millsim/io/archive.hpp"
#include "millsim/io/binary.hpp"
#include "millsim/io/files.hpp"
#include "millsim/sim/scenario.hpp"
#include "millsim/sim/simulation.hpp"

namespace {

namespace fs = std::filesystem;
using millsim::sim::Checkpoint;
using millsim::sim::Simulation;

// A small, quick charge in the SALA mill: 45 balls, turning, the averaging window after 0.2 s.
std::vector<std::string> small_mill(double end_time_s) {
  return {"charge.filling_fraction=0.01",
          "contact.dt_fraction=0.1",
          "analysis.settling_time_s=0.01",
          "output.vtk_interval_s=0.05",
          "drive.start_time_s=0",
          "drive.ramp_time_s=0.01",
          "checkpoint.wall_interval_s=0",
          "run.end_time_s=" + std::to_string(end_time_s),
          "analysis.charge_shape_interval_s=0.01"};
}

millsim::config::Config config(const std::vector<std::string>& sets) {
  return millsim::config::parse_config("", "small.toml", sets);
}

// Unique per process: ctest runs the test cases of this file in parallel.
fs::path fresh_folder(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("millsim_checkpoint_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

nlohmann::json run(Simulation& sim, const fs::path& dir) {
  millsim::sim::RunOptions options;
  options.out_dir = dir;
  options.progress = false;
  return sim.run(options);
}

// The summary without what measures the machine rather than the physics.
nlohmann::json physics(nlohmann::json j) {
  for (const char* k :
       {"wall_time_s", "ball_steps_per_s", "threads", "restarts", "charge_placement_wall_s"})
    j.erase(k);
  return j;
}

void expect_same_files(const fs::path& a, const fs::path& b) {
  for (const char* f : {"torque.csv", "torque_full.csv", "energy.csv", "torque_by_angle.csv",
                        "series.pvd", "vtk/balls_000003.vtp"})
    EXPECT_EQ(millsim::io::read_file(a / f), millsim::io::read_file(b / f)) << f;
}

void expect_same_balls(const millsim::dem::Balls& a, const millsim::dem::Balls& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.position_m[i], b.position_m[i]) << i;
    EXPECT_EQ(a.velocity_m_s[i], b.velocity_m_s[i]) << i;
    EXPECT_EQ(a.omega_rad_s[i], b.omega_rad_s[i]) << i;
  }
}

class Restart : public ::testing::TestWithParam<int> {};

TEST_P(Restart, ResumedRunEqualsUninterruptedRunBitForBit) {
  const double t_end = 0.4, t_stop = 0.17;  // t_stop: not on any output interval
  millsim::set_thread_count(1);
  Simulation whole(millsim::sim::build_scenario(config(small_mill(t_end))));
  const fs::path dir_whole = fresh_folder("whole");
  const nlohmann::json s_whole = run(whole, dir_whole);
  ASSERT_TRUE(s_whole["completed"].get<bool>());

  // The first part stops at t_stop and leaves its closing checkpoint.
  const fs::path dir = fresh_folder("parts");
  {
    Simulation first(millsim::sim::build_scenario(config(small_mill(t_stop))));
    run(first, dir);
  }
  Checkpoint c = millsim::sim::read_latest_checkpoint(dir);
  EXPECT_NEAR(c.time_s, t_stop, 1e-3);
  // The second part continues to t_end, on the thread count of this test case.
  millsim::set_thread_count(GetParam());
  const std::vector<std::string> longer = {"run.end_time_s=" + std::to_string(t_end)};
  Simulation second(millsim::sim::build_scenario(millsim::sim::resume_config(c, longer)));
  second.resume_from(std::move(c));
  const nlohmann::json s_parts = run(second, dir);
  millsim::set_thread_count(1);

  EXPECT_EQ(s_parts["restarts"], 1);
  EXPECT_EQ(physics(s_parts), physics(s_whole));
  expect_same_balls(second.dem().balls(), whole.dem().balls());
  expect_same_files(dir_whole, dir);
  // The comparison covers the torque average (over part of a turn: whole turns would take long).
  EXPECT_GT(s_whole["torque_samples"].get<int>(), 30);
  fs::remove_all(dir_whole);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Threads, Restart, ::testing::Values(1, 2));

// The same with the balls on an FE lining (DEM-FEM coupling, multi-rate): the structure, the
// contact histories on it, the held loads and the collision histogram continue exactly.
class CoupledRestart : public ::testing::TestWithParam<int> {};

std::vector<std::string> coupled_mill(double end_time_s) {
  std::vector<std::string> sets = small_mill(end_time_s);
  sets.insert(sets.end(),
              {"mill.length_m=0.1", "charge.filling_fraction=0.05", "structure.model=\"fe\"",
               "structure.element_size_m=0.05", "structure.lining_thickness_m=0.02",
               "structure.lifter_elements_min=1", "structure.probe_interval_s=1e-4",
               "mill.lifters.width_m=0.03", "mill.lifters.height_m=0.03"});
  return sets;
}

TEST_P(CoupledRestart, ResumedRunEqualsUninterruptedRunBitForBit) {
  const double t_end = 0.08, t_stop = 0.037;
  millsim::set_thread_count(1);
  Simulation whole(millsim::sim::build_scenario(config(coupled_mill(t_end))));
  ASSERT_TRUE(whole.coupled());
  const fs::path dir_whole = fresh_folder("coupled_whole");
  const nlohmann::json s_whole = run(whole, dir_whole);
  const fs::path dir = fresh_folder("coupled_parts");
  {
    Simulation first(millsim::sim::build_scenario(config(coupled_mill(t_stop))));
    run(first, dir);
  }
  Checkpoint c = millsim::sim::read_latest_checkpoint(dir);
  ASSERT_TRUE(c.has("balls_on_structure"));
  millsim::set_thread_count(GetParam());
  Simulation second(millsim::sim::build_scenario(
      millsim::sim::resume_config(c, {"run.end_time_s=" + std::to_string(t_end)})));
  second.resume_from(std::move(c));
  const nlohmann::json s_parts = run(second, dir);
  millsim::set_thread_count(1);
  nlohmann::json a = physics(s_parts), b = physics(s_whole);
  for (const char* k : {"element_steps_per_s", "time_split_s"}) {
    a.erase(k);
    b.erase(k);
  }
  EXPECT_EQ(a.dump(), b.dump());  // as text: NaN (null) results compare equal
  expect_same_balls(second.dem().balls(), whole.dem().balls());
  EXPECT_EQ(second.structure().positions_m(), whole.structure().positions_m());
  for (const char* f : {"torque.csv", "energy.csv", "probes.csv", "collisions.csv", "spectra.csv"})
    EXPECT_EQ(millsim::io::read_file(dir_whole / f), millsim::io::read_file(dir / f)) << f;
  EXPECT_NE(s_whole["torque_structure_contact_mean_Nm"].get<double>(), 0.0)
      << "no ball touched the structure in the window";
  fs::remove_all(dir_whole);
  fs::remove_all(dir);
}

// The whole run on 1 thread, the resumed part on 2 (the thread count changes no bit).
INSTANTIATE_TEST_SUITE_P(Threads, CoupledRestart, ::testing::Values(2));

TEST(Checkpoint, StateSurvivesTheFileExactly) {
  Simulation sim(millsim::sim::build_scenario(config(small_mill(0.04))));
  const fs::path dir = fresh_folder("file");
  run(sim, dir);
  const Checkpoint c = millsim::sim::read_checkpoint(dir / millsim::sim::kCheckpointFile);
  const millsim::dem::DemState now = sim.dem().state();
  millsim::io::ByteReader bytes(c.bytes_of("balls"), "balls");
  millsim::io::ArchiveReader archive(bytes);
  millsim::dem::DemState saved;
  archive.field("dem", saved);
  expect_same_balls(saved.balls, now.balls);
  EXPECT_EQ(saved.partner, now.partner);
  EXPECT_EQ(saved.steps, now.steps);
  EXPECT_EQ(saved.pair_active, now.pair_active);
  EXPECT_EQ(saved.wall_slot_count, now.wall_slot_count);
  EXPECT_EQ(c.clock.step, now.steps);
  EXPECT_EQ(c.scenario_text, sim.scenario().canonical_text);
  fs::remove_all(dir);
}

TEST(Checkpoint, ADamagedLatestFallsBackToThePreviousOne) {
  const fs::path dir = fresh_folder("fallback");
  {
    std::vector<std::string> sets = small_mill(0.1);
    sets.push_back("checkpoint.interval_s=0.03");
    Simulation sim(millsim::sim::build_scenario(config(sets)));
    run(sim, dir);
  }
  ASSERT_TRUE(fs::exists(dir / millsim::sim::kPreviousCheckpointFile));
  const Checkpoint previous =
      millsim::sim::read_checkpoint(dir / millsim::sim::kPreviousCheckpointFile);
  std::string bytes = millsim::io::read_file(dir / millsim::sim::kCheckpointFile);
  bytes[bytes.size() / 2] ^= 0x01;
  millsim::io::write_file_atomic(dir / millsim::sim::kCheckpointFile, bytes);
  const Checkpoint c = millsim::sim::read_latest_checkpoint(dir);
  EXPECT_EQ(c.clock.step, previous.clock.step);
  EXPECT_LT(c.time_s, 0.1);
  fs::remove_all(dir);
}

TEST(Checkpoint, AResumedRunMayChangeOnlyTheEndTimeThreadsAndIntervals) {
  const fs::path dir = fresh_folder("keys");
  {
    Simulation sim(millsim::sim::build_scenario(config(small_mill(0.03))));
    run(sim, dir);
  }
  const Checkpoint c = millsim::sim::read_latest_checkpoint(dir);
  EXPECT_NO_THROW(millsim::sim::resume_config(c, {"run.end_time_s=1", "run.threads=2"}));
  try {
    millsim::sim::resume_config(c, {"drive.speed_rpm=50"});
    FAIL() << "a resumed run changed the mill speed";
  } catch (const millsim::InputError& e) {
    EXPECT_EQ(e.key(), "drive.speed_rpm");
    EXPECT_NE(std::string(e.what()).find("run.end_time_s"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Checkpoint, ACheckpointOfAnotherScenarioIsRefused) {
  const fs::path dir = fresh_folder("other");
  {
    Simulation sim(millsim::sim::build_scenario(config(small_mill(0.03))));
    run(sim, dir);
  }
  Checkpoint c = millsim::sim::read_latest_checkpoint(dir);
  std::vector<std::string> sets = small_mill(0.05);
  sets.push_back("charge.filling_fraction=0.02");
  Simulation other(millsim::sim::build_scenario(config(sets)));
  other.resume_from(std::move(c));
  const fs::path dir2 = fresh_folder("other2");
  EXPECT_THROW(run(other, dir2), millsim::Error);
  fs::remove_all(dir);
  fs::remove_all(dir2);
}

}  // namespace

// A checkpoint of the format before the run was made of parts (version 11) is refused, naming
// both versions.
TEST(Checkpoint, AnOlderFormatIsRefusedNamingBothVersions) {
  const fs::path dir = fresh_folder("old_format");
  fs::create_directories(dir);
  millsim::io::write_container_file(dir / millsim::sim::kCheckpointFile, 11, "payload");
  try {
    millsim::sim::read_checkpoint(dir / millsim::sim::kCheckpointFile);
    FAIL() << "an old checkpoint was read";
  } catch (const millsim::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("version 11"), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(millsim::sim::kCheckpointFormatVersion)), std::string::npos)
        << what;
  }
  fs::remove_all(dir);
}
