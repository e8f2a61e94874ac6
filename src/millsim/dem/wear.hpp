// Wear of the mill surfaces by the balls: the volume one ball-wall contact removes in one step,
// by the law the scenario picks (Archard sliding wear, Finnie erosion). The laws are a table
// (wear_models()), as the contact laws are; the walls' contact loop calls contact_wear_m3 for
// each contact when a law is chosen, and the accumulation onto the triangles is an observer's.
#pragma once

#include <span>
#include <string_view>

#include "millsim/core/types.hpp"

namespace millsim::dem {

enum class WearModel { none, archard, finnie };

// Which Finnie: once per impact from the velocity at first touch, as Finnie (1960) wrote it, or
// at every step of an approaching contact in the form of LIGGGHTS 3.8 (for a side-by-side run).
enum class FinnieForm { impact, liggghts };

struct WearSettings {
  WearModel model = WearModel::none;
  double archard_k = 0.0;        // dimensionless wear coefficient k
  double hardness_Pa = 0.0;      // H of the worn surface
  double finnie_k_per_Pa = 0.0;  // c / p: Finnie's constant over the surface's flow pressure
  FinnieForm finnie_form = FinnieForm::impact;
  bool on() const { return model != WearModel::none; }
};

// One ball-wall contact as the wear laws see it, in the lab frame.
struct WearContact {
  Vec3 normal;                   // unit, from the wall towards the ball
  Vec3 velocity_rel_m_s;         // the ball's material at the contact point minus the wall's
  Vec3 centre_velocity_rel_m_s;  // the ball's centre minus the wall at the contact point
  double normal_force_N;         // the normal part of the contact force, ≥ 0
  double force_N;                // magnitude of the whole contact force
  double mass_kg;                // the ball's
  bool first_touch;              // the contact began in this evaluation
};

struct WearModelSpec {
  std::string_view name;
  std::string_view description;
  WearModel model;
};

// Every wear law by name: the schema's allowed values and docs/input-reference.md come from here.
std::span<const WearModelSpec> wear_models();

// Finnie's (1960) angle function of the incidence angle α from the surface (rad):
// sin 2α − 3 sin²α for tan α ≤ 1/3, cos²α / 3 above (the branches meet at 0.3); largest,
// (√13 − 3) / 2 ≈ 0.3028, at α = ½ atan(2/3) ≈ 16.85°.
double finnie_angle_function(double alpha_rad);

// The volume this contact removes from the wall over a step dt_s (m³); 0 for WearModel::none.
//   archard: k F_n |v_t| Δt / H, v_t the slip velocity at the contact point (Archard 1953);
//   finnie, impact: (c/p) m v² f(α) at first touch, v and α of the contact point's velocity
//     relative to the wall, α from the surface (Finnie 1960), 0 at later steps;
//   finnie, liggghts: 2 (c/p) |v| |F| f(γ) Δt while the centre approaches the wall, v the
//     centre's velocity relative to the wall (spin left out) and γ its angle from the surface,
//     as LIGGGHTS 3.8 computes it (mesh_module_stress.cpp; below 1e-7 m/s nothing).
double contact_wear_m3(const WearSettings& w, const WearContact& c, double dt_s);

}  // namespace millsim::dem
