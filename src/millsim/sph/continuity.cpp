// SphSystem's continuity equation (system.hpp): the density rate, the δ-SPH density diffusion
// (Molteni & Colagrossi 2009; Antuono et al. 2010; Fourtakas et al. 2019) and the
// particle-shifting gradient (Skillen et al. 2013).
#include <cmath>

#include "millsim/core/parallel.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::sph {

namespace {

// Fourtakas et al. (2019), eq. 10: the density difference of the hydrostatic pressure field
// between b and a, for the diffusion term to leave alone. Over a kernel support it is, to first
// order in the pair separation, ρ_a g·x_ba / c_a², with c_a² = dp/dρ at ρ_a, the local sound
// speed: the density a hydrostatic pressure step ρ_a g·x_ba makes at a's state. Fourtakas et
// al. evaluate it at the reference state, ρ₀ g·x_ba / c₀², which at depth d under a Tait
// equation is too large by the factor (ρ/ρ₀)^(γ−2) ≈ 1 + (γ − 2) g d / c₀² (5 % at the bottom
// of a column with c₀ = 10 √(g H)): the diffusion then pulls towards a pressure gradient that
// much too steep (docs/theory.md sec. 13). The local factor ρ_a / c_a² costs one pow() per
// particle, not per pair.
inline double hydrostatic_density_difference(double rho_over_c2_a, const Vec3& g,
                                             const Vec3& x_ba) {
  return rho_over_c2_a * g.dot(x_ba);
}

}  // namespace

void SphSystem::density_rates() {
  with_kernel(settings_.kernel, settings_.h_m(), settings_.dimension,
              [&](const auto& kernel) { density_rates_with(kernel); });
}

// Continuity equation with δ-SPH diffusion, and the particle-shifting gradient, at the current
// positions and velocities. Each fluid pair is evaluated once (the half list, b > a): a's terms
// are summed on the spot, b's go to the buffer of a's chunk, and the buffers are summed per
// particle in chunk order afterwards (plan_pair_chunks), so the bits do not depend on the number
// of threads.
template <class K>
void SphSystem::density_rates_with(const K& kernel) {
  const SphSettings& st = settings_;
  const Tait& eos = st.eos;
  const double h = st.h_m();
  const double support2 = kernel.support() * kernel.support();
  const double c0 = eos.c0_m_s;
  const double diffusion = 2.0 * st.delta * h * c0;  // Molteni & Colagrossi (2009), eq. 11
  const bool fourtakas = st.diffusion == DensityDiffusion::fourtakas;
  const bool diffuse = st.diffusion != DensityDiffusion::none;
  const Vec3 g = st.gravity_m_s2;
  const bool shifting = st.shifting;
  const bool planar = st.dimension == 2;
  Fluid& f = fluid_;
  const WallParticles& wp = walls_;
  const std::size_t nf = f.size();
  // Per-particle quotients, so that the pair loop divides as little as possible.
  volume_.resize(nf);
  rho_over_c2_.resize(nf);
  parallel_for(nf, [&](std::size_t a) {
    const double rho = f.density_kg_m3[a];
    volume_[a] = f.mass_kg[a] / rho;
    const double c = fourtakas ? eos.sound_speed_m_s(rho) : c0;
    rho_over_c2_[a] = rho / (c * c);
  });
  density_sums_.resize(nf);
  density_pair_buffer_.resize(pair_buffer_size_);
  parallel_for_balanced(pair_chunk_start_.size() - 1, 1, [&](std::size_t chunk) {
    const Index lo = pair_chunk_start_[chunk], hi = pair_chunk_start_[chunk + 1];
    DensitySum* other = density_pair_buffer_.data() + pair_buffer_offset_[chunk] - lo;
    std::fill(other + lo, other + pair_chunk_top_[chunk], DensitySum{});
    for (Index ia = lo; ia < hi; ++ia) {
      const auto a = static_cast<std::size_t>(ia);
      const Vec3& xa = f.position_m[a];
      const Vec3& va = f.velocity_m_s[a];
      const double rho_a = f.density_kg_m3[a], m_a = f.mass_kg[a], V_a = volume_[a];
      DensitySum sum;
      for (Index k = ff_start_[a]; k < ff_start_[a + 1]; ++k) {
        const Index b = ff_[k];
        const Vec3 r = bins_.separation(xa, f.position_m[b]);
        const double r2 = r.squaredNorm();
        if (r2 >= support2) continue;
        const double F = kernel.gradient_factor(std::sqrt(r2));
        const double m_b = f.mass_kg[b], rho_b = f.density_kg_m3[b], V_b = volume_[b];
        DensitySum& sb = other[b];
        const double vr_F = (va - f.velocity_m_s[b]).dot(r) * F;  // the same seen from b
        sum.drho += m_b * vr_F;
        sb.drho += m_a * vr_F;
        if (diffuse) {
          double d_ab = rho_b - rho_a, d_ba = rho_a - rho_b;
          if (fourtakas) {
            d_ab -= hydrostatic_density_difference(rho_over_c2_[a], g, -r);
            d_ba -= hydrostatic_density_difference(rho_over_c2_[b], g, r);
          }
          sum.diff += d_ab * F * V_b;
          sb.diff += d_ba * F * V_a;
        }
        if (shifting) {
          sum.grad_c += (V_b * F) * r;
          sb.grad_c -= (V_a * F) * r;
          sum.div_r -= V_b * r2 * F;
          sb.div_r -= V_a * r2 * F;
        }
      }
      // The wall's own velocity (Adami et al. 2012 use it in the continuity equation too).
      for (Index k = fw_start_[a]; k < fw_start_[a + 1]; ++k) {
        const Index w = fw_[k];
        const Vec3 r = bins_.separation(xa, wp.position_m[w]);
        const double r2 = r.squaredNorm();
        if (r2 >= support2) continue;
        const double F = kernel.gradient_factor(std::sqrt(r2));
        sum.drho += rho_a * wp.volume[w] * (va - wp.velocity_m_s[w]).dot(r) * F;
        if (shifting) {
          sum.grad_c += (wp.volume[w] * F) * r;
          sum.div_r -= wp.volume[w] * r2 * F;
        }
      }
      density_sums_[a] = sum;
    }
  });
  parallel_for(nf, [&](std::size_t a) {
    DensitySum sum = density_sums_[a];
    gather_pair_buffers(a, density_pair_buffer_, [&](const DensitySum& s) {
      sum.drho += s.drho;
      sum.diff += s.diff;
      sum.grad_c += s.grad_c;
      sum.div_r += s.div_r;
    });
    // δ-SPH: D_a = δ h c₀ Σ ψ_ab·∇W V_b with ψ_ab·∇W = −2 (ρ_b − ρ_a) F (Antuono et al. 2010).
    f.density_rate[a] = sum.drho - diffusion * sum.diff;
    if (shifting) {
      // Skillen et al. (2013): δr = −A h |v| Δt ∇C, off at the free surface; Δt applied in step().
      shift_[a] = sum.div_r < st.free_surface_divergence
                      ? Vec3(Vec3::Zero())
                      : Vec3(-st.shifting_coefficient * h * f.velocity_m_s[a].norm() * sum.grad_c);
      // In 2-D the shift stays in the plane, as the acceleration does (forces_with): out of the
      // plane it would push a particle off by round-off further off (away from its neighbours),
      // with nothing to bring it back (docs/theory.md sec. 13).
      if (planar) shift_[a][2] = 0.0;
    }
  });
}

}  // namespace millsim::sph
