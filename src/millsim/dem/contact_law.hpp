// Pair contact laws of the DEM, composed from a normal part (Hertz or linear spring, with viscous
// damping set from a coefficient of restitution), a tangential part (Mindlin no-slip spring with
// history and a Coulomb limit) and a rolling part (elastic-plastic spring-dashpot, EPSD).
// The same laws serve ball-ball and ball-wall contacts; each law knows its own contact time.
// The laws of each slot are registered by name in contact_law_registry.hpp.
#pragma once

#include <cmath>
#include <string>

#include "millsim/core/types.hpp"
#include "millsim/dem/material.hpp"

namespace millsim::dem {

// Name lookups of the registry (contact_law_registry.hpp); InputError naming the key, the value
// and the registered names.
NormalLaw normal_law_from_name(const std::string& name);
RollingLaw rolling_law_from_name(const std::string& name);
std::string to_string(NormalLaw law);
std::string to_string(TangentialLaw law);
std::string to_string(RollingLaw law);

// The damping of every normal law is written as F_d = α √(m* k_n) δ̇ with k_n = dF_e/dδ. In
// dimensionless form the collision is x'' = −x^p − α β x^q x' (Hertz: p = 3/2, q = 1/4, β = √1.5;
// linear: p = 1, q = 0, β = 1), so the restitution depends on α alone and not on the impact speed
// (Tsuji et al. 1992 for Hertz). Instead of a fitted polynomial the `hertz` and `linear` laws
// integrate that equation once, with the total force clipped at zero (no attraction) exactly as
// the contact law does, and invert e(α) by bisection, so the realised restitution equals the
// input at any speed. restitution_for_damping integrates the law's own force (clipped or not).
double restitution_for_damping(NormalLaw law, double alpha);
// α of the law for a restitution; InputError outside the law's range [min_restitution, 1].
double damping_for_restitution(NormalLaw law, double restitution);

// The bisection above for a spring, with the force clipped at zero or not (the laws' builders).
double exact_damping_for_restitution(NormalSpring spring, bool attractive, double restitution);

// The lowest restitution damping_for_restitution accepts. The damping needed grows as α ~ 1/√e
// (α ≈ 90 at 1e-4) and the heavily overdamped collisions take ever longer to integrate: e = 1e-8
// did not finish in a minute (a fuzz-test finding). No ball-mill contact is that plastic
// (measured restitutions are 0.1 to 0.9).
inline constexpr double kMinRestitution = 1e-4;

// Everything a law needs to know about one material pair; built once per pair at set-up.
struct PairLaw {
  NormalLaw normal = NormalLaw::hertz;
  TangentialLaw tangential = TangentialLaw::mindlin;
  RollingLaw rolling = RollingLaw::epsd;
  NormalSpring spring = NormalSpring::hertz;  // the normal law's elastic force (per contact)
  bool attractive_damping = false;  // total normal force may turn negative (tsuji), else clipped
  EffectiveElastic elastic{};
  PairProperties props{};
  double damping_alpha = 0.0;         // α of the normal (and tangential) damping
  bool tangential_damping = true;     // η_t = α √(m* k_t), as in LIGGGHTS' Hertz-Mindlin
  double linear_stiffness_N_m = 0.0;  // normal spring k_n of the linear law
  double linear_tangential_ratio = 2.0 / 7.0;  // k_t / k_n of the linear law
};

PairLaw make_pair_law(NormalLaw normal, RollingLaw rolling, const Material& a, const Material& b,
                      const PairProperties& props, double linear_stiffness_N_m = 0.0,
                      bool tangential_damping = true);

// Duration of an undamped elastic collision of effective radius R* and mass m* at normal speed v.
// Hertz: t_c = 2.868 (m*² / (R* E*² v))^(1/5) (Johnson 1985, eq. 11.24); linear: π √(m*/k).
double contact_time_s(const PairLaw& law, double R_eff_m, double m_eff_kg, double speed_m_s);

// ω t_c of a normal spring at its peak overlap, t_c its contact_time_s: π for the linear spring;
// for Hertz, with the tangent stiffness 2E*√(R*δ_max), δ_max = (15 m* v² / (16 E* √R*))^(2/5)
// and t_c = 2.868 (m*²/(R* E*² v))^(1/5) (Johnson 1985, eq. 11.24), every dependence on m*, R*,
// E* and v cancels.
double peak_omega_times_contact_time(NormalSpring spring);

// A solid sphere's contact point moves under a tangential force as a mass (2/7) m* (translation
// plus rotation with I = (2/5) m R²).
inline constexpr double kTangentialMassRatio = 2.0 / 7.0;

// Stability limit ω Δt < 2(√(1+ζ²) − ζ) of one spring-dashpot mode x'' + 2ζω x' + ω² x = 0 under
// velocity Verlet with the damping taken at the half-step velocity (docs/theory.md §4): the
// amplification matrix of (x, v_{n+1/2}) has determinant 1 − 2ζωΔt and trace 2 − (ωΔt)² −
// 2ζωΔt, and the Jury conditions give the bound, which is the central-difference limit with
// damping (Belytschko, Liu & Moran 2000, Nonlinear Finite Elements, §6.2). ζ = 0 gives 2/ω.
inline double stable_omega_dt(double zeta) {
  return 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta);
}
// The same as the weight (2 / limit)² on ω²: the mode is stable while Δt² w ω² < 4.
inline double stability_weight(double zeta) {
  const double limit = stable_omega_dt(zeta);
  return (2.0 / limit) * (2.0 / limit);
}

// Largest stable Δt / t_c of a pair law: the smallest of the limits of its damped normal spring,
// its tangential law's spring and its rolling law's spring (each slot's registry entry).
double stable_dt_fraction(const PairLaw& law);

// Stability of velocity Verlet for the contact springs of a law. One spring-dashpot mode of angular
// frequency ω and damping ratio ζ is stable while Δt ω < stable_omega_dt(ζ) (docs/theory.md §10). A
// contact's normal mode has ω² = k_n/m*, ζ = α/2; its tangential mode without slip has
// ω² = k_t/((2/7) m*) (the contact point of a solid sphere, translation plus rotation) and
// ζ = α√(7/8) with tangential damping. The weights turn both into one figure: the run is stable
// while Δt² · max(w_n k_n, w_t k_t)/m* < 4, with w = (2 / limit)² (w_t includes the 7/2).
struct StabilityWeights {
  double normal = 1.0;
  double tangential = 3.5;
};
StabilityWeights stability_weights(const PairLaw& law);

// Contact history carried from step to step (per ball pair, per ball-wall contact).
struct ContactHistory {
  Vec3 tangential_spring_m = Vec3::Zero();  // ξ, elastic tangential displacement
  Vec3 rolling_moment_Nm = Vec3::Zero();    // elastic part of the EPSD rolling moment
  double tangential_energy_J = 0.0;         // ½ k_t |ξ|² at the end of the last step
  double rolling_energy_J = 0.0;            // ½ |M_r|² / k_r at the end of the last step
};

// Relative kinematics of one contact, all in the lab frame, seen from ball i.
struct ContactKinematics {
  Vec3 normal;            // unit normal from the partner towards ball i
  double overlap_m;       // δ > 0
  Vec3 velocity_rel_m_s;  // velocity of i's material at the contact point minus the partner's
  Vec3 omega_rel_rad_s;   // ω_i − ω_partner (for rolling)
  double R_eff_m;         // R* = R_i R_j / (R_i + R_j), or R_i against a wall
  double m_eff_kg;        // m* = m_i m_j / (m_i + m_j), or m_i against a wall
};

// The parts of a contact force that do non-conservative work, and how the springs' stored energy
// changed in this step: enough to book the dissipation once the step's velocities are known.
struct ContactWork {
  Vec3 normal = Vec3::Zero();
  double normal_damping_N = 0.0;     // F_n − F_e along the normal (clipping included)
  Vec3 tangential_N = Vec3::Zero();  // whole tangential force (spring + damping)
  Vec3 rolling_Nm = Vec3::Zero();    // whole rolling moment
  double tangential_energy_change_J = 0.0;
  double rolling_energy_change_J = 0.0;
};

struct ContactDissipation {
  double normal_J = 0.0, tangential_J = 0.0, rolling_J = 0.0;
};

// Energy dissipated by a contact over one step of length dt, given the relative velocity of the
// contact point and the relative angular velocity at the END of the step. With velocity Verlet the
// work of a force evaluated at step k is exactly F_k · v_k Δt (v_k the full-step velocity), so
// booking with the end-of-step velocities makes the energy balance close to second order.
ContactDissipation contact_dissipation(const ContactWork& work, const Vec3& velocity_rel_m_s,
                                       const Vec3& omega_rel_rad_s, double dt_s);

// Force and rolling moment on ball i (the partner gets the opposite), and the energy the contact
// stored and dissipated during this step.
struct ContactResult {
  Vec3 force_N = Vec3::Zero();
  Vec3 rolling_torque_Nm = Vec3::Zero();
  ContactWork work;
  double normal_force_N = 0.0;  // the normal part along the normal: ≥ 0 unless attractive_damping
  double normal_stiffness_N_m = 0.0;      // k_n = dF_e/dδ at this overlap (stability check)
  double tangential_stiffness_N_m = 0.0;  // k_t of the no-slip spring at this overlap
  double elastic_energy_J = 0.0;          // normal + tangential + rolling springs, end of step
  // The same dissipation booked with the velocities passed in (those at the force evaluation):
  // first-order accurate in Δt; DemSystem books contact_dissipation() after the final kick.
  double dissipated_normal_J = 0.0;      // normal viscous damping during this step
  double dissipated_tangential_J = 0.0;  // sliding friction and tangential damping
  double dissipated_rolling_J = 0.0;     // rolling friction and rolling damping
};

ContactResult evaluate_contact(const PairLaw& law, const ContactKinematics& kin,
                               ContactHistory& history, double dt_s);

}  // namespace millsim::dem
