// DemSystem's ball-ball contacts: one ball's pairs of the Verlet list evaluated with the pair law,
// their results stored per pair for the gather.
#include "millsim/dem/system.hpp"

#include <algorithm>
#include <cmath>

#include "millsim/dem/impact_energy.hpp"

namespace millsim::dem {

void DemSystem::pair_forces(std::size_t i) {
  const double dt = settings_.dt_s;
  PairCount count;
  {
    const Vec3& xi = balls_.position_m[i];
    const double ri = balls_.radius_m[i];
    for (Index k = start_[i]; k < start_[i + 1]; ++k) {
      const Index j = partner_[k];
      const Vec3 d = separation(xi, balls_.position_m[j]);
      const double rj = balls_.radius_m[j];
      const double dist2 = d.squaredNorm();
      const double rsum = ri + rj;
      if (dist2 >= rsum * rsum) {
        pair_impact_J_[k] = 0.0;
        if (pair_active_[k]) {
          // The springs' energy is lost with the contact: book it as dissipated (on the rank of
          // ball i, which books the pair).
          if (owned_[i]) {
            dissipated_tangential_[i] += pair_history_[k].tangential_energy_J;
            dissipated_rolling_[i] += pair_history_[k].rolling_energy_J;
          }
          pair_history_[k] = ContactHistory{};
          pair_work_[k] = ContactWork{};
          pair_force_[k].setZero();
          pair_torque_i_[k].setZero();
          pair_torque_j_[k].setZero();
          pair_elastic_[k] = 0.0;
          pair_active_[k] = 0;
          pair_impact_J_[k] = 0.0;
        }
        continue;
      }
      const double dist = std::sqrt(dist2);
      const Vec3 n = d / dist;
      const double overlap = rsum - dist;
      const double ai = ri - 0.5 * overlap, aj = rj - 0.5 * overlap;  // centre to contact point
      const Vec3 vci = balls_.velocity_m_s[i] + balls_.omega_rad_s[i].cross(-ai * n);
      const Vec3 vcj = balls_.velocity_m_s[j] + balls_.omega_rad_s[j].cross(aj * n);
      const double mi = balls_.mass_kg[i], mj = balls_.mass_kg[j];
      const ContactKinematics kin{n,
                                  overlap,
                                  vci - vcj,
                                  balls_.omega_rad_s[i] - balls_.omega_rad_s[j],
                                  ri * rj / rsum,
                                  mi * mj / (mi + mj)};
      pair_impact_J_[k] = pair_active_[k] ? 0.0 : impact_energy_J(kin);
      count.impact = count.impact || pair_impact_J_[k] > 0.0;
      ++count.active;
      const ContactResult r = evaluate_contact(ball_ball_, kin, pair_history_[k], dt);
      pair_force_[k] = r.force_N;
      pair_torque_i_[k] = (-ai * n).cross(r.force_N) + r.rolling_torque_Nm;
      pair_torque_j_[k] = (-aj * n).cross(r.force_N) - r.rolling_torque_Nm;
      pair_elastic_[k] = r.elastic_energy_J;
      pair_active_[k] = 1;
      pair_work_[k] = r.work;
      pair_arm_[k] = {ai, aj};
      overlap_ratio_[i] = std::max(overlap_ratio_[i], overlap / std::min(ri, rj));
      contact_omega2_[i] = std::max(
          contact_omega2_[i], std::max(ball_ball_weights_.normal * r.normal_stiffness_N_m,
                                       ball_ball_weights_.tangential * r.tangential_stiffness_N_m) /
                                  kin.m_eff_kg);
    }
  }
  pair_active_count_[i] = count;
}

}  // namespace millsim::dem
