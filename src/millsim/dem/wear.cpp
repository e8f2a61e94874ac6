#include "millsim/dem/wear.hpp"

#include <array>
#include <cmath>

namespace millsim::dem {

namespace {

constexpr std::array<WearModelSpec, 3> kWearModels{{
    {"none", "no wear", WearModel::none},
    {"archard", "Archard (1953) sliding wear, k F_n s / H from each contact's slip",
     WearModel::archard},
    {"finnie", "Finnie (1960) erosion, (c/p) m v² f(α) from the impact's speed and angle",
     WearModel::finnie},
}};

// Archard (1953): the volume worn by sliding a distance |v_t| Δt under the load F_n.
double archard_m3(const WearSettings& w, const WearContact& c, double dt_s) {
  const Vec3 v_t = c.velocity_rel_m_s - c.velocity_rel_m_s.dot(c.normal) * c.normal;
  return w.archard_k * c.normal_force_N * v_t.norm() * dt_s / w.hardness_Pa;
}

// Finnie (1960) once per impact, from the contact point's velocity at first touch.
double finnie_impact_m3(const WearSettings& w, const WearContact& c) {
  const Vec3& v = c.velocity_rel_m_s;
  const double v_n = -v.dot(c.normal);  // towards the wall
  if (!c.first_touch || v_n <= 0.0) return 0.0;
  const double v_t = (v + v_n * c.normal).norm();
  return w.finnie_k_per_Pa * c.mass_kg * v.squaredNorm() *
         finnie_angle_function(std::atan2(v_n, v_t));
}

// Below this centre speed LIGGGHTS 3.8 books no wear (mesh_module_stress.cpp).
constexpr double kLiggghtsMinSpeed_m_s = 1e-7;

// LIGGGHTS 3.8's per-step form: Finnie's angle function of the centre's velocity, at every step
// the centre approaches the wall, weighted by the whole contact force.
double finnie_liggghts_m3(const WearSettings& w, const WearContact& c, double dt_s) {
  const Vec3& v = c.centre_velocity_rel_m_s;
  const double v_n = -v.dot(c.normal);
  const double speed = v.norm();
  if (v_n < 0.0 || speed < kLiggghtsMinSpeed_m_s) return 0.0;  // moving away, or at rest
  const double v_t = (v + v_n * c.normal).norm();
  return 2.0 * w.finnie_k_per_Pa * speed * c.force_N * finnie_angle_function(std::atan2(v_n, v_t)) *
         dt_s;
}

}  // namespace

std::span<const WearModelSpec> wear_models() {
  return kWearModels;
}

double finnie_angle_function(double alpha_rad) {
  const double s = std::sin(alpha_rad), c = std::cos(alpha_rad);
  if (3.0 * s <= c) return 2.0 * s * c - 3.0 * s * s;  // tan α ≤ 1/3
  return c * c / 3.0;
}

double contact_wear_m3(const WearSettings& w, const WearContact& c, double dt_s) {
  switch (w.model) {
    case WearModel::none:
      return 0.0;
    case WearModel::archard:
      return archard_m3(w, c, dt_s);
    case WearModel::finnie:
      return w.finnie_form == FinnieForm::impact ? finnie_impact_m3(w, c)
                                                 : finnie_liggghts_m3(w, c, dt_s);
  }
  return 0.0;
}

}  // namespace millsim::dem
