#include <cstdio>

#include "millsim/core/error.hpp"
#include "millsim/sim/couplings/couplings.hpp"

namespace millsim::sim {

PulpOnBalls::PulpOnBalls(BallsSystem& balls, System& fluid, sph::SphSystem& sph,
                         coupling::SphDemCoupling& coupling, double sph_dt_s, const Comm& comm,
                         const PulpModel* pulp)
    : balls_(balls),
      fluid_(fluid),
      sph_(sph),
      pulp_(pulp),
      coupling_(coupling),
      sph_dt_s_(sph_dt_s),
      comm_(comm.size() > 1 ? &comm : nullptr) {
  if (comm_ && !(balls_.dem().distributed() && sph_.distributed()))
    throw Error("pulp on the balls over ranks: the balls and the pulp must both be spread");
}

const dem::Balls& PulpOnBalls::all_balls() {
  if (!comm_) return balls_.dem().balls();
  all_ = balls_.dem().gather_balls(-1);
  return all_;
}

void PulpOnBalls::place_balls() {
  coupling_.move_surfaces(all_balls(), sph_);
}

// With the balls where the last placement put them (the fluid's evaluation saw them there).
void PulpOnBalls::gather_loads() {
  coupling_.gather(sph_, comm_ ? all_ : balls_.dem().balls());
  if (comm_) coupling_.sum_loads(*comm_);
}

void PulpOnBalls::kick(double pair_dt_s, double correction_dt_s) {
  dem::DemSystem& dem = balls_.dem();
  if (!comm_) {
    coupling_.kick(dem.mutable_balls(), pair_dt_s, correction_dt_s);
    return;
  }
  const std::size_t n = dem.balls().size();
  held_id_.resize(n);
  held_owned_.resize(n);
  for (std::size_t b = 0; b < n; ++b) {
    held_id_[b] = dem.global_id(b);
    held_owned_[b] = dem.is_owned(b) ? 1 : 0;
  }
  coupling_.kick_held(dem.mutable_balls(), held_id_, held_owned_, *comm_, pair_dt_s,
                      correction_dt_s);
}

void PulpOnBalls::exchange_initial(const System& system, double /*t0_s*/) {
  if (&system == &fluid_) place_balls();
}

void PulpOnBalls::after_initialise(const System& system) {
  if (&system == &fluid_) gather_loads();
}

void PulpOnBalls::after_restore() {
  if (comm_) all_balls();
  gather_loads();
}

void PulpOnBalls::open_period(const System& slower, long long /*step*/) {
  if (&slower == &fluid_) kick(0.5 * sph_dt_s_, 0.0);
}

void PulpOnBalls::exchange(const System& system, const StepTime& /*step*/, int /*substep*/) {
  if (&system == &fluid_) place_balls();
}

void PulpOnBalls::after_step(const System& system, const StepTime& /*step*/, int /*substep*/) {
  if (&system != &fluid_) return;
  gather_loads();
  kick(0.5 * sph_dt_s_, sph_dt_s_);
}

// The pulp's work on the balls (its forces' kicks), booked as work supplied to the charge.
void PulpOnBalls::add_to_ledgers(analysis::Ledgers& l) const {
  l.charge.drive_work_J += coupling_.work_on_balls_J();
}

void PulpOnBalls::save(io::ArchiveWriter& a) const {
  a.field("work_on_balls_J", coupling_.work_on_balls_J());
}

void PulpOnBalls::load(io::ArchiveReader& a) {
  double w = 0.0;
  a.field("work_on_balls_J", w);
  coupling_.set_work_on_balls_J(w);
}

void PulpOnBalls::summarise(nlohmann::json& j) const {
  j["pulp_work_on_balls_J"] = coupling_.work_on_balls_J();
  if (!pulp_) return;
  const dem::DemSystem& dem = balls_.dem();
  const dem::Balls gathered = comm_ ? dem.gather_balls(-1) : dem::Balls{};
  const std::size_t inside = pulp_->inside_balls(comm_ ? gathered : dem.balls());
  j["pulp_inside_balls"] = inside;
  if (inside > 0 && (!comm_ || comm_->rank() == 0))
    std::fprintf(stderr,
                 "millsim: warning: %zu pulp particles ended more than dp/2 inside a ball "
                 "(pulp_inside_balls); the balls' walls do not hold them at this resolution\n",
                 inside);
}

}  // namespace millsim::sim
