// SPH particle sets as structure-of-arrays state: the fluid (pulp) particles, and the boundary
// particles that carry a wall surface into the fluid's kernel support.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "millsim/core/types.hpp"

namespace millsim::sph {

struct Fluid {
  std::vector<Vec3> position_m;
  std::vector<Vec3> velocity_m_s;
  std::vector<Vec3> acceleration_m_s2;  // of the last evaluation
  std::vector<double> density_kg_m3;
  std::vector<double> density_rate;  // dρ/dt of the last evaluation, kg/(m³ s)
  std::vector<double> mass_kg;       // per unit depth in 2-D (kg/m)
  std::vector<double> pressure_Pa;   // from the equation of state at the last evaluation
  std::vector<std::int64_t> id;      // stable identity: particles are reordered for locality

  std::size_t size() const { return position_m.size(); }
  void add(const Vec3& x, const Vec3& v, double rho, double m) {
    id.push_back(static_cast<std::int64_t>(position_m.size()));
    position_m.push_back(x);
    velocity_m_s.push_back(v);
    acceleration_m_s2.push_back(Vec3::Zero());
    density_kg_m3.push_back(rho);
    density_rate.push_back(0.0);
    mass_kg.push_back(m);
    pressure_Pa.push_back(0.0);
  }
};

// Boundary particles, each attached to one triangle of a Surface: its position is
// x = Σ λ_i x_i + d n over the triangle's current nodes x_i and unit normal n (λ may lie outside
// [0, 1]: the particle need not sit above the triangle), so the particles follow the surface
// through rigid motion and deformation alike. Pressure and the no-slip velocity are extrapolated
// from the fluid each step (Adami, Hu & Adams 2012).
struct WallParticles {
  std::vector<Index> surface;
  std::vector<Index> triangle;
  std::vector<std::array<double, 3>> weight;  // λ
  std::vector<double> offset_m;               // d, negative behind the face
  std::vector<double> volume;                 // m³ (m² per unit depth in 2-D)
  // Kinematics from the surface, and the state extrapolated from the fluid, of this step.
  std::vector<Vec3> position_m, velocity_m_s, acceleration_m_s2;
  std::vector<Vec3> face_velocity_m_s;  // of the surface point the particle hangs from, Σ λ v_i
  std::vector<Vec3> no_slip_velocity_m_s;  // 2 v_w − ṽ (Adami et al. 2012, eq. 23), v_w the face's
  std::vector<double> pressure_Pa, density_kg_m3;
  std::vector<Vec3> force_N;  // of the fluid on the particle, last evaluation

  std::size_t size() const { return surface.size(); }
  void add(Index s, Index t, const std::array<double, 3>& w, double d, double v, const Vec3& x) {
    surface.push_back(s);
    triangle.push_back(t);
    weight.push_back(w);
    offset_m.push_back(d);
    volume.push_back(v);
    position_m.push_back(x);
    velocity_m_s.push_back(Vec3::Zero());
    acceleration_m_s2.push_back(Vec3::Zero());
    face_velocity_m_s.push_back(Vec3::Zero());
    no_slip_velocity_m_s.push_back(Vec3::Zero());
    pressure_Pa.push_back(0.0);
    density_kg_m3.push_back(0.0);
    force_N.push_back(Vec3::Zero());
  }
  // Appends another set (its surface indices as they are).
  void append(const WallParticles& o) {
    for (std::size_t k = 0; k < o.size(); ++k)
      add(o.surface[k], o.triangle[k], o.weight[k], o.offset_m[k], o.volume[k], o.position_m[k]);
  }
};

}  // namespace millsim::sph
