#include "millsim/sim/scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "millsim/core/error.hpp"
#include "millsim/core/wall_clock.hpp"

namespace millsim::sim {

int substeps_within(double run_dt_s, double fast_dt_s) {
  return std::max(1, static_cast<int>(std::ceil(run_dt_s / fast_dt_s - 1e-9)));
}

int run_steps_per_step(double slow_dt_s, double run_dt_s) {
  return std::max(1, static_cast<int>(std::floor(slow_dt_s / run_dt_s * (1.0 + 1e-12))));
}

Scheduler::Scheduler(std::vector<System*> systems) : systems_(std::move(systems)) {
  if (systems_.empty()) throw Error("a run needs at least one system");
  dt_s_ = std::numeric_limits<double>::infinity();
  for (System* s : systems_) {
    if (s->sets_clock()) {
      if (clock_) throw Error("two systems set the run's clock");
      clock_ = s;
    }
    dt_s_ = std::min(dt_s_, s->stable_dt_s());
  }
  if (clock_) dt_s_ = clock_->stable_dt_s();
  for (System* s : systems_) {
    if (s == clock_) continue;
    if (s->sub_steps())
      inner_.push_back({s, substeps_within(dt_s_, s->stable_dt_s())});
    else
      outer_.push_back({s, run_steps_per_step(s->stable_dt_s(), dt_s_)});
  }
  for (System* s : systems_) system_seconds_.push_back(&(seconds_[s->name()] = 0.0));
}

double& Scheduler::seconds_of(const System& s) {
  for (std::size_t k = 0; k < systems_.size(); ++k)
    if (systems_[k] == &s) return *system_seconds_[k];
  throw Error("a system the scheduler does not step");
}

void Scheduler::couple(std::vector<Coupling*> couplings) {
  couplings_ = std::move(couplings);
  coupling_seconds_.clear();
  for (Coupling* c : couplings_) coupling_seconds_.push_back(&(seconds_[c->name()] = 0.0));
}

int Scheduler::rate(const System& system) const {
  for (const auto& group : {inner_, outer_})
    for (const Member& m : group)
      if (m.system == &system) return m.rate;
  return 1;
}

double Scheduler::step_of_s(const System& system) const {
  for (const Member& m : inner_)
    if (m.system == &system) return dt_s_ / m.rate;
  for (const Member& m : outer_)
    if (m.system == &system) return m.rate * dt_s_;
  return dt_s_;
}

void Scheduler::initialise(double t0_s) {
  std::vector<System*> order;
  for (const Member& m : inner_) order.push_back(m.system);
  if (clock_) order.push_back(clock_);
  for (const Member& m : outer_) order.push_back(m.system);
  for (System* s : order) {
    s->begin_initialise(t0_s);
    for (Coupling* c : couplings_) c->exchange_initial(*s, t0_s);
    s->end_initialise(t0_s);
    for (Coupling* c : couplings_) c->after_initialise(*s);
  }
}

void Scheduler::after_restore() {
  for (Coupling* c : couplings_) c->after_restore();
}

// A system's step in two halves around the couplings' exchange, each part timed.
void Scheduler::step_system(System& s, const StepTime& st, int substep) {
  double& own = seconds_of(s);
  auto t0 = WallClock::now();
  s.begin_step(st);
  own += seconds_since(t0);
  for (std::size_t k = 0; k < couplings_.size(); ++k) {
    t0 = WallClock::now();
    couplings_[k]->exchange(s, st, substep);
    *coupling_seconds_[k] += seconds_since(t0);
  }
  t0 = WallClock::now();
  s.end_step(st);
  own += seconds_since(t0);
  for (std::size_t k = 0; k < couplings_.size(); ++k) {
    t0 = WallClock::now();
    couplings_[k]->after_step(s, st, substep);
    *coupling_seconds_[k] += seconds_since(t0);
  }
}

bool Scheduler::step(long long step, const std::vector<Observer*>& observers) {
  const double t = static_cast<double>(step) * dt_s_;
  const double t0 = t - dt_s_;
  const long long done = step - 1;  // run steps completed before this one
  for (const Member& m : outer_)
    if (done % m.rate == 0)
      for (std::size_t k = 0; k < couplings_.size(); ++k) {
        const auto w = WallClock::now();
        couplings_[k]->open_period(*m.system, done);
        *coupling_seconds_[k] += seconds_since(w);
      }
  // Sub-steps tile the run step from its start.
  for (const Member& m : inner_) {
    const double h = dt_s_ / m.rate;
    for (int k = 0; k < m.rate; ++k) {
      const StepTime st{t0 + k * h, t0 + (k + 1) * h, h};
      step_system(*m.system, st, k);
      for (Observer* o : observers) o->after_substep(st.start_s);
    }
    m.system->end_substeps(m.rate);
    for (Coupling* c : couplings_) c->end_substeps(*m.system);
  }
  // With sub-steps inside, the clock's step is counted from its start, as they are.
  if (clock_) step_system(*clock_, {t0, inner_.empty() ? t : t0 + dt_s_, dt_s_}, 0);
  bool outer_stepped = false;
  for (const Member& m : outer_)
    if (done % m.rate == m.rate - 1) {
      step_system(*m.system, {t - m.rate * dt_s_, t, m.rate * dt_s_}, 0);
      outer_stepped = true;
    }
  return outer_stepped;
}

// The clock's torque first, then the others' in their order (a fixed order of the sum).
double Scheduler::drive_torque_Nm() const {
  double torque = clock_ ? clock_->drive_torque_Nm() : 0.0;
  for (const System* s : systems_)
    if (s != clock_) torque += s->drive_torque_Nm();
  return torque;
}

}  // namespace millsim::sim
