#include "millsim/dem/contact_law.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/dem/contact_law_registry.hpp"

namespace millsim::dem {

namespace {

// Exponents of the dimensionless collision x'' = −x^p − α β x^q x' (see header).
struct Exponents {
  double p, q, beta;
};

Exponents exponents(NormalSpring spring) {
  if (spring == NormalSpring::hertz) return {1.5, 0.25, std::sqrt(1.5)};
  return {1.0, 0.0, 1.0};
}

// Rotates a history vector onto the plane normal to n, keeping its length (the contact frame
// turned with the bodies since the last step).
Vec3 project_keep_length(const Vec3& v, const Vec3& n) {
  const double len = v.norm();
  if (len == 0.0) return v;
  Vec3 t = v - v.dot(n) * n;
  const double tl = t.norm();
  return tl > 0.0 ? Vec3(t * (len / tl)) : Vec3(Vec3::Zero());
}

// e(α) of the dimensionless collision of a spring, its total force clipped at zero or not.
double spring_restitution(NormalSpring spring, bool attractive, double alpha) {
  // RK4 on y = (x, x') from x = 0, x' = 1 until the overlap closes; the force is clipped at zero
  // like the contact law, after which the speed no longer changes.
  const Exponents ex = exponents(spring);
  auto accel = [&](double x, double v) {
    // x = 0 is in contact: the linear law's damping force is already −α x' there (its first RK4
    // stage must see it, or e(α) comes out ~1e-5 too high).
    if (x < 0.0) return 0.0;
    const double f = -std::pow(x, ex.p) - alpha * ex.beta * std::pow(x, ex.q) * v;
    return f < 0.0 || attractive ? f : 0.0;
  };
  const double dtau = 2e-4;
  double x = 0.0, v = 1.0;
  for (int step = 0; step < 1000000; ++step) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * dtau * k1v, k2v = accel(x + 0.5 * dtau * k1x, k2x);
    const double k3x = v + 0.5 * dtau * k2v, k3v = accel(x + 0.5 * dtau * k2x, k3x);
    const double k4x = v + dtau * k3v, k4v = accel(x + dtau * k3x, k4x);
    const double xn = x + dtau / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + dtau / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (vn < 0.0 && accel(xn, vn) == 0.0) return -vn;  // force released: free flight from here
    if (xn <= 0.0) return -vn;
    x = xn;
    v = vn;
  }
  return 0.0;  // never separates: fully plastic
}

}  // namespace

NormalLaw normal_law_from_name(const std::string& name) {
  return normal_law(name).id;
}

RollingLaw rolling_law_from_name(const std::string& name) {
  return rolling_law(name).id;
}

std::string to_string(NormalLaw law) {
  return normal_law(law).name;
}
std::string to_string(TangentialLaw law) {
  return tangential_law(law).name;
}
std::string to_string(RollingLaw law) {
  return rolling_law(law).name;
}

double restitution_for_damping(NormalLaw law, double alpha) {
  const NormalLawSpec& spec = normal_law(law);
  return spring_restitution(spec.spring, spec.attractive_damping, alpha);
}

double exact_damping_for_restitution(NormalSpring spring, bool attractive, double restitution) {
  double lo = 0.0, hi = 1.0;
  // e(α) falls monotonically, so the bracket is found (α < 128 for e >= kMinRestitution).
  while (spring_restitution(spring, attractive, hi) > restitution) hi *= 2.0;
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (spring_restitution(spring, attractive, mid) > restitution)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

double damping_for_restitution(NormalLaw law, double restitution) {
  const NormalLawSpec& spec = normal_law(law);
  if (!(restitution >= spec.min_restitution && restitution <= 1.0))
    throw InputError(
        "restitution", fmt::format("{}", restitution),
        fmt::format("a value in [{}, 1] for the {} normal law", spec.min_restitution, spec.name));
  if (restitution == 1.0) return 0.0;
  return spec.damping_alpha(restitution);
}

PairLaw make_pair_law(NormalLaw normal, RollingLaw rolling, const Material& a, const Material& b,
                      const PairProperties& props, double linear_stiffness_N_m,
                      bool tangential_damping) {
  const NormalLawSpec& spec = normal_law(normal);
  PairLaw law;
  law.normal = normal;
  law.spring = spec.spring;
  law.attractive_damping = spec.attractive_damping;
  law.rolling = props.rolling_friction > 0.0 ? rolling : RollingLaw::none;
  law.elastic = effective_elastic(a, b);
  law.props = props;
  law.damping_alpha = damping_for_restitution(normal, props.restitution);
  law.tangential_damping = tangential_damping;
  law.linear_stiffness_N_m = linear_stiffness_N_m;
  // Mindlin's ratio of tangential to normal stiffness for two like spheres: 2(1−ν)/(2−ν).
  const double nu = 0.5 * (a.poisson_ratio + b.poisson_ratio);
  law.linear_tangential_ratio = 2.0 * (1.0 - nu) / (2.0 - nu);
  if (spec.check) spec.check(law);
  return law;
}

double contact_time_s(const PairLaw& law, double R_eff_m, double m_eff_kg, double speed_m_s) {
  if (law.spring == NormalSpring::linear)
    return kPi * std::sqrt(m_eff_kg / law.linear_stiffness_N_m);
  const double E = law.elastic.E_star_Pa;
  return 2.868 * std::pow(m_eff_kg * m_eff_kg / (R_eff_m * E * E * speed_m_s), 0.2);
}

double peak_omega_times_contact_time(NormalSpring spring) {
  static const double hertz = 2.868 * std::sqrt(2.0) * std::pow(15.0 / 16.0, 0.1);
  return spring == NormalSpring::hertz ? hertz : kPi;
}

double stable_dt_fraction(const PairLaw& law) {
  const double omega_tc = peak_omega_times_contact_time(law.spring);
  // Normal spring: F_d = α √(m* k_n) δ̇, i.e. ζ = α / 2.
  double fraction = stable_omega_dt(0.5 * law.damping_alpha) / omega_tc;
  fraction = std::min(fraction, tangential_law(law.tangential).stable_dt_fraction(law, omega_tc));
  fraction = std::min(fraction, rolling_law(law.rolling).stable_dt_fraction(law, omega_tc));
  return fraction;
}

ContactDissipation contact_dissipation(const ContactWork& w, const Vec3& velocity_rel_m_s,
                                       const Vec3& omega_rel_rad_s, double dt_s) {
  ContactDissipation d;
  const Vec3& n = w.normal;
  const double vn = velocity_rel_m_s.dot(n);
  const Vec3 vt = velocity_rel_m_s - vn * n;
  d.normal_J = w.normal_damping_N * (-vn) * dt_s;
  d.tangential_J = -w.tangential_N.dot(vt) * dt_s - w.tangential_energy_change_J;
  const Vec3 wr = omega_rel_rad_s - omega_rel_rad_s.dot(n) * n;
  d.rolling_J = -w.rolling_Nm.dot(wr) * dt_s - w.rolling_energy_change_J;
  return d;
}

ContactResult evaluate_contact(const PairLaw& law, const ContactKinematics& kin,
                               ContactHistory& history, double dt_s) {
  ContactResult out;
  const Vec3& n = kin.normal;
  const double delta = kin.overlap_m;
  const double vn = kin.velocity_rel_m_s.dot(n);  // < 0 while approaching
  const double delta_rate = -vn;                  // dδ/dt
  const Vec3 vt = kin.velocity_rel_m_s - vn * n;

  // Normal part: elastic force of the law's spring, tangent stiffness, stored energy; the Mindlin
  // stiffness of the tangential law (the slot's one law, laws/tangential_mindlin.cpp) goes with it.
  double f_elastic, k_n, e_normal, k_t;
  if (law.spring == NormalSpring::hertz) {
    const double a = std::sqrt(kin.R_eff_m * delta);  // contact radius
    f_elastic = 4.0 / 3.0 * law.elastic.E_star_Pa * a * delta;
    k_n = 2.0 * law.elastic.E_star_Pa * a;
    e_normal = 0.4 * f_elastic * delta;
    k_t = 8.0 * law.elastic.G_star_Pa * a;  // Mindlin (1949) no-slip tangential stiffness
  } else {
    k_n = law.linear_stiffness_N_m;
    f_elastic = k_n * delta;
    e_normal = 0.5 * f_elastic * delta;
    k_t = law.linear_tangential_ratio * k_n;
  }
  const double eta_n = law.damping_alpha * std::sqrt(kin.m_eff_kg * k_n);
  double f_normal = f_elastic + eta_n * delta_rate;
  if (f_normal < 0.0 && !law.attractive_damping) f_normal = 0.0;  // no attraction
  out.normal_force_N = f_normal;
  out.normal_stiffness_N_m = k_n;
  out.tangential_stiffness_N_m = k_t;
  out.dissipated_normal_J = (f_normal - f_elastic) * delta_rate * dt_s;

  // Tangential part: incremental spring with Coulomb limit (Cundall & Strack 1979) on |F_n| (the
  // normal force is negative only at the end of an attractive_damping contact, as in LAMMPS).
  const double eta_t =
      law.tangential_damping ? law.damping_alpha * std::sqrt(kin.m_eff_kg * k_t) : 0.0;
  Vec3 xi = project_keep_length(history.tangential_spring_m, n) + vt * dt_s;
  Vec3 f_damp_t = -eta_t * vt;
  Vec3 f_t = -k_t * xi + f_damp_t;
  const double f_t_max = law.props.sliding_friction * std::abs(f_normal);
  const double f_t_norm = f_t.norm();
  if (f_t_norm > f_t_max) {
    f_t *= (f_t_norm > 0.0 ? f_t_max / f_t_norm : 0.0);
    // Keep the spring consistent with the limited force: −k_t ξ − η_t v_t = F_t.
    if (k_t > 0.0) xi = -(f_t - f_damp_t) / k_t;
  }
  history.tangential_spring_m = xi;
  const double e_tangential = 0.5 * k_t * xi.squaredNorm();
  out.dissipated_tangential_J = -f_t.dot(vt) * dt_s - (e_tangential - history.tangential_energy_J);
  out.work.tangential_energy_change_J = e_tangential - history.tangential_energy_J;
  history.tangential_energy_J = e_tangential;

  // Rolling part: EPSD, Ai, Chen, Rotter & Ooi (2011), Powder Technol. 206:269, model C.
  double e_rolling = 0.0;
  if (law.rolling == RollingLaw::epsd) {
    const double R = kin.R_eff_m;
    const double mu_r = law.props.rolling_friction;
    const double k_r = 2.25 * k_n * mu_r * mu_r * R * R;  // Ai et al. (2011) eq. 16
    const Vec3 w = kin.omega_rel_rad_s - kin.omega_rel_rad_s.dot(n) * n;
    Vec3 m_spring = project_keep_length(history.rolling_moment_Nm, n) - k_r * w * dt_s;
    const double m_max = mu_r * R * std::abs(f_normal);
    const double m_norm = m_spring.norm();
    const bool full_mobilisation = m_norm > m_max;
    if (full_mobilisation) m_spring *= (m_norm > 0.0 ? m_max / m_norm : 0.0);
    Vec3 m_damp = Vec3::Zero();
    if (!full_mobilisation && law.props.rolling_damping > 0.0) {
      const double inertia =
          1.4 * kin.m_eff_kg * R * R;  // (I + m R²) of a sphere about its contact
      m_damp = -2.0 * law.props.rolling_damping * std::sqrt(inertia * k_r) * w;
    }
    history.rolling_moment_Nm = m_spring;
    out.rolling_torque_Nm = m_spring + m_damp;
    e_rolling = k_r > 0.0 ? 0.5 * m_spring.squaredNorm() / k_r : 0.0;
    out.dissipated_rolling_J =
        -out.rolling_torque_Nm.dot(w) * dt_s - (e_rolling - history.rolling_energy_J);
    out.work.rolling_energy_change_J = e_rolling - history.rolling_energy_J;
    history.rolling_energy_J = e_rolling;
  }

  out.force_N = f_normal * n + f_t;
  out.work.normal = n;
  out.work.normal_damping_N = f_normal - f_elastic;
  out.work.tangential_N = f_t;
  out.work.rolling_Nm = out.rolling_torque_Nm;
  out.elastic_energy_J = e_normal + e_tangential + e_rolling;
  return out;
}

StabilityWeights stability_weights(const PairLaw& law) {
  StabilityWeights w;
  w.normal = stability_weight(0.5 * law.damping_alpha);
  w.tangential = tangential_law(law.tangential).stability_weight(law);
  return w;
}

}  // namespace millsim::dem
