#include "millsim/analysis/state_fields.hpp"
#include "millsim/io/impact_csv.hpp"
#include "millsim/sim/observers/observers.hpp"

namespace millsim::sim {

void ImpactRecord::observe(double t_s, double /*angle_rad*/, bool /*outer_stepped*/) {
  if (!p_.balls || t_s <= p_.scenario.torque.settling_time_s) return;
  const dem::DemSystem& dem = p_.balls->dem();
  for (double e : dem.pair_impacts_J()) impacts_.add(0, e);
  for (double e : dem.wall_impacts_J()) impacts_.add(1, e);
  if (p_.balls_on_structure)
    for (double e : p_.balls_on_structure->contact().impacts_J()) impacts_.add(1, e);
}

void ImpactRecord::finish(double /*t_s*/) {
  if (p_.comm.size() > 1) {  // each rank binned the impacts of its own balls and pairs
    analysis::ImpactHistogram::State st = impacts_.state();
    const auto sum_counts = [&](std::vector<std::uint64_t>& v) {
      std::vector<long long> x(v.begin(), v.end());
      p_.comm.sum(x);
      v.assign(x.begin(), x.end());
    };
    sum_counts(st.counts);
    sum_counts(st.below);
    sum_counts(st.above);
    sum_counts(st.rejected);
    p_.comm.sum(st.energy_sums_J);
    p_.comm.sum(st.below_energy_sums_J);
    p_.comm.sum(st.above_energy_sums_J);
    impacts_.restore(std::move(st));
  }
  io::write_impact_csv(p_.folder / "collisions.csv", impacts_);
}

void ImpactRecord::save(io::ArchiveWriter& a) const {
  a.field("histogram", impacts_.state());
}

void ImpactRecord::load(io::ArchiveReader& a) {
  analysis::ImpactHistogram::State s;
  a.field("histogram", s);
  impacts_.restore(std::move(s));
}

}  // namespace millsim::sim
