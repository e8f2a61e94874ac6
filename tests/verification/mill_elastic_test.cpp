// The dry mill on an FE lining (DEM–FEM coupling), on slices of the SALA mill
// (cases/sala/dry-elastic.toml with the full physics and fewer balls):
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

#include "../support/record_check.hpp"
#include "millsim/config/config.hpp"
#include "millsim/io/csv.hpp"
#include "millsim/sim/scenario.hpp"
#include "millsim/sim/simulation.hpp"

namespace {

using millsim::test::Bound;
using millsim::test::expect_at_least;
using millsim::test::expect_at_most;
using millsim::test::expect_near;
using millsim::test::expect_relative;

nlohmann::json run_case(const std::string& file, const std::string& name,
                        const std::vector<std::string>& sets,
                        std::vector<double>* torque_samples = nullptr) {
  const auto cfg = millsim::config::load_config(
      std::filesystem::path(MILLSIM_SOURCE_DIR) / "cases/sala" / file, sets);
  millsim::sim::Simulation sim(millsim::sim::build_scenario(cfg));
  millsim::sim::RunOptions options;
  options.out_dir = std::filesystem::temp_directory_path() /
                    ("millsim_elastic_" + name + "_" + std::to_string(::getpid()));
  options.progress = false;
  std::filesystem::remove_all(options.out_dir);
  auto summary = sim.run(options);
  if (torque_samples) {
    // The 100 Hz torque samples of the averaging window.
    const millsim::io::CsvTable t = millsim::io::read_csv(options.out_dir / "torque.csv");
    const double from = summary["averaging_window_s"][0].get<double>();
    const double to = summary["averaging_window_s"][1].get<double>();
    for (const auto& row : t.rows)
      if (row[0] > from && row[0] <= to) torque_samples->push_back(row[2]);
  }
  std::filesystem::remove_all(options.out_dir);
  return summary;
}

const std::vector<std::string> kShortSlice = {
    "mill.length_m=0.06", "run.end_time_s=0.9", "drive.start_time_s=0.25", "drive.ramp_time_s=0.1",
    "analysis.settling_time_s=0.4", "output.vtk_interval_s=0", "contact.dt_fraction=0.1",
    // A coarse structure (elements of 50 mm, a 20 mm lining) keeps the test quick.
    "structure.element_size_m=0.05", "structure.lining_thickness_m=0.02"};

// Standard error of the mean of a correlated series by batch means (batches of `batch` samples,
// longer than the torque's correlation time).
double standard_error(const std::vector<double>& x, std::size_t batch) {
  std::vector<double> means;
  for (std::size_t i = 0; i + batch <= x.size(); i += batch) {
    double m = 0.0;
    for (std::size_t k = i; k < i + batch; ++k) m += x[k];
    means.push_back(m / static_cast<double>(batch));
  }
  double mean = 0.0, var = 0.0;
  for (double m : means) mean += m / static_cast<double>(means.size());
  for (double m : means) var += (m - mean) * (m - mean) / static_cast<double>(means.size() - 1);
  return std::sqrt(var / static_cast<double>(means.size()));
}

}  // namespace

TEST(MillElastic, EnergyAndTorqueOfTheCoupledMillClose) {
  const auto s = run_case("dry-elastic.toml", "energy", kShortSlice);
  const auto& fe = s["structure_energy_J"];
  std::printf("energy balance: coupled %.3g, charge %.3g; strain %.3g J, damping %.3g J\n",
              s["energy_balance_error"].get<double>(),
              s["charge_energy_balance_error"].get<double>(), fe["strain"].get<double>(),
              fe["damping"].get<double>());
  ASSERT_GT(s["energy_J"]["drive_work"].get<double>(), 1.0) << "no work: nothing was tested";
  expect_at_least({"structure strain energy (active)", "J", "sanity"}, fe["strain"].get<double>(),
                  0.0, Bound::below);
  expect_at_least({"structure damping dissipation (active)", "J", "sanity"},
                  fe["damping"].get<double>(), 0.0, Bound::below);
  const std::string balance = "energy balance: drive work = stored + dissipated (docs/theory.md)";
  expect_at_most({"coupled energy balance residual / drive work", "", balance},
                 s["energy_balance_error"].get<double>(), 0.01, Bound::below);
  expect_at_most({"charge energy balance residual / drive work", "", balance},
                 s["charge_energy_balance_error"].get<double>(), 0.01, Bound::below);
  const double drive = s["torque_structure_drive_mean_Nm"].get<double>();
  const double contact = s["torque_structure_contact_mean_Nm"].get<double>();
  std::printf("structure torque: driven surface %.5g N m, contact forces %.5g N m\n", drive,
              contact);
  ASSERT_GT(contact, 0.5) << "the charge put no torque on the structure";
  expect_relative({"structure driven-surface torque", "N m",
                   "moment of the contact forces on the structure (angular momentum)"},
                  drive, contact, 0.01, Bound::below);
}

TEST(MillElastic, StiffLiningGivesTheRigidMillsMeanTorque) {
  // A 100 mm slice (300 balls) over one revolution. Its mean torque carries a statistical error
  // of a few per cent (the torque fluctuates by ~25 % with a correlation time below 0.1 s), so
  // this test checks that the two means agree within three standard errors of their difference;
  // the 2 % asked of the DEM–FEM coupling is met on the full mill over the same revolution
  // (cases/sala/dry.toml against dry-elastic.toml, 3 s: +0.28 %, docs/theory.md sec. 12), where the
  // error is smaller and the two runs stay correlated longer.
  const std::vector<std::string> sets = {"mill.length_m=0.1",
                                         "run.end_time_s=2.0",
                                         "drive.start_time_s=0.25",
                                         "drive.ramp_time_s=0.1",
                                         "analysis.settling_time_s=0.8",
                                         "output.vtk_interval_s=0",
                                         "output.torque_full_rate=false",
                                         "contact.dt_fraction=0.1",
                                         "structure.element_size_m=0.05",
                                         "structure.lining_thickness_m=0.02"};
  std::vector<double> x_rigid, x_fe;
  const auto rigid = run_case("dry.toml", "rigid", sets, &x_rigid);
  const auto fe = run_case("dry-elastic.toml", "fe", sets, &x_fe);
  ASSERT_TRUE(rigid["torque_valid"].get<bool>());
  ASSERT_TRUE(fe["torque_valid"].get<bool>());
  const double t_rigid = rigid["torque_mean_Nm"].get<double>();
  const double t_fe = fe["torque_mean_Nm"].get<double>();
  const std::size_t batch = 10;  // 0.1 s
  const double se = std::hypot(standard_error(x_rigid, batch), standard_error(x_fe, batch));
  std::printf(
      "mean torque: rigid %.4f N m, FE lining %.4f N m: %+.2f %% (standard error of the "
      "difference %.2f %%)\n",
      t_rigid, t_fe, 100.0 * (t_fe / t_rigid - 1.0), 100.0 * se / t_rigid);
  ASSERT_GT(x_rigid.size(), 50u);
  expect_near({"mean torque on the stiff FE lining", "N m",
               "rigid mill's mean torque, within 3 standard errors of the difference"},
              t_fe, t_rigid, 3.0 * se, Bound::below);
}
