// The dry mill on an FE lining (issue 5), on slices of the SALA mill (cases/sala/dry-elastic.toml
// with the full physics and fewer balls):
// - energy: the work of the drives equals what balls, contacts and structure store and dissipate,
//   within 1 % (each term is measured independently; the residual is the integration and
//   multi-rate exchange error);
// - torque: the torque the structure's driven surface takes equals the moment of the contact
//   forces the charge puts on the structure, averaged over the window, within 1 % (their
//   difference is the structure's change of angular momentum, which averages out);
// - the stiff steel lining gives the rigid mill's mean torque within 2 %: the lining deflects by
//   micrometres against overlaps of tens of micrometres, so the charge motion is the same up to
//   the chaotic divergence of two nearly equal runs, whose effect on the mean we estimate.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>

#include "millsim/config/config.hpp"
#include "millsim/sim/scenario.hpp"
#include "millsim/sim/simulation.hpp"

namespace {

nlohmann::json run_case(const std::string& file, const std::string& name,
                        const std::vector<std::string>& sets) {
  const auto cfg = millsim::config::load_config(
      std::filesystem::path(MILLSIM_SOURCE_DIR) / "cases/sala" / file, sets);
  millsim::sim::Simulation sim(millsim::sim::build_scenario(cfg));
  millsim::sim::RunOptions options;
  options.out_dir = std::filesystem::temp_directory_path() /
                    ("millsim_elastic_" + name + "_" + std::to_string(::getpid()));
  options.progress = false;
  std::filesystem::remove_all(options.out_dir);
  auto summary = sim.run(options);
  std::filesystem::remove_all(options.out_dir);
  return summary;
}

const std::vector<std::string> kShortSlice = {
    "mill.length_m=0.06",     "run.end_time_s=0.9",           "drive.start_time_s=0.25",
    "drive.ramp_time_s=0.1",  "analysis.settling_time_s=0.4", "output.vtk_interval_s=0",
    "contact.dt_fraction=0.1"};

}  // namespace

TEST(MillElastic, EnergyAndTorqueOfTheCoupledMillClose) {
  const auto s = run_case("dry-elastic.toml", "energy", kShortSlice);
  const auto& fe = s["structure_energy_J"];
  std::printf("energy balance: coupled %.3g, charge %.3g; strain %.3g J, damping %.3g J\n",
              s["energy_balance_error"].get<double>(),
              s["charge_energy_balance_error"].get<double>(), fe["strain"].get<double>(),
              fe["damping"].get<double>());
  ASSERT_GT(s["energy_J"]["drive_work"].get<double>(), 1.0) << "no work: nothing was tested";
  EXPECT_GT(fe["strain"].get<double>(), 0.0);
  EXPECT_GT(fe["damping"].get<double>(), 0.0);
  EXPECT_LT(s["energy_balance_error"].get<double>(), 0.01);
  EXPECT_LT(s["charge_energy_balance_error"].get<double>(), 0.01);
  const double drive = s["torque_structure_drive_mean_Nm"].get<double>();
  const double contact = s["torque_structure_contact_mean_Nm"].get<double>();
  std::printf("structure torque: driven surface %.5g N m, contact forces %.5g N m\n", drive,
              contact);
  ASSERT_GT(contact, 0.5) << "the charge put no torque on the structure";
  EXPECT_LT(std::abs(drive / contact - 1.0), 0.01);
}

TEST(MillElastic, StiffLiningGivesTheRigidMillsMeanTorque) {
  const std::vector<std::string> sets = {"mill.length_m=0.1",
                                         "run.end_time_s=2.0",
                                         "drive.start_time_s=0.25",
                                         "drive.ramp_time_s=0.1",
                                         "analysis.settling_time_s=0.8",
                                         "output.vtk_interval_s=0",
                                         "output.torque_full_rate=false",
                                         "contact.dt_fraction=0.1"};
  const auto rigid = run_case("dry.toml", "rigid", sets);
  const auto fe = run_case("dry-elastic.toml", "fe", sets);
  const double t_rigid = rigid["torque_mean_Nm"].get<double>();
  const double t_fe = fe["torque_mean_Nm"].get<double>();
  std::printf("mean torque: rigid %.4f N m (std %.3f), FE lining %.4f N m (std %.3f): %+.2f %%\n",
              t_rigid, rigid["torque_std_Nm"].get<double>(), t_fe,
              fe["torque_std_Nm"].get<double>(), 100.0 * (t_fe / t_rigid - 1.0));
  ASSERT_TRUE(rigid["torque_valid"].get<bool>());
  ASSERT_TRUE(fe["torque_valid"].get<bool>());
  EXPECT_LT(std::abs(t_fe / t_rigid - 1.0), 0.02);
}
