#include "millsim/sph/system.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <span>

#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/spatial/closest_point.hpp"

namespace millsim::sph {

namespace {

// η² = 0.01 h² keeps the artificial viscosity finite for nearly coincident particles (Monaghan
// 1992). The laminar term of Morris et al. (1997, eq. 8) needs no such guard here: its
// x_ab·∇W/(r² + η²) = r² F/(r² + η²) with F = W'/r, which both kernels keep finite at r = 0, so it
// is written as F itself. With η² it under-stated the viscosity by 1.25 % at h = 1.5 dp (the
// lattice sum Σ V_b (−F) y_ab² r²/(r² + η²) is 0.985 instead of 0.997), which a Poiseuille
// channel reads as a centre-line speed 1.5 % too high at every resolution.
constexpr double kEta2Fraction = 0.01;
constexpr double kDefaultFreeSurface2D = 1.5;  // ∇·r below which a particle is at the surface
constexpr double kDefaultFreeSurface3D = 2.4;
// No-penetration condition: the triangles a fluid particle may be behind are those of the
// boundary particles within this many spacings (a point just behind a face has boundary
// particles of its triangle within √3/2 dp, the half diagonal of a lattice cell).
constexpr double kGuardReachFraction = 1.0;
constexpr int kGuardMaxTriangles = 32;
// Chunks of the fluid for the half-list pair loops (SphSystem::plan_pair_chunks): enough for the
// threads of one node, few enough that the buffers stay near the fluid's own size.
constexpr Index kPairChunks = 32;
// Boundary particles per block of the balanced wall loops (their cost differs: most have no fluid
// near them, those of the balls all do).
constexpr std::size_t kWallBlock = 512;
// Fluid particles per block of the balanced fluid loops whose cost depends on what is near a
// particle (its lists, the walls it is tested against): a cell-sorted fluid puts the particles by
// the walls and the balls in long runs, so an even split by index leaves one thread waiting.
constexpr std::size_t kFluidBlock = 256;
// Two faces of one surface whose normals differ by more than this angle (cosine of 30°) form a
// corner that can trap a particle (a lifter's face and the shell at 90°; the shell's own facets
// differ by mill.facet_angle_deg, a degree or so).
constexpr double kCornerCosine = 0.8660254037844387;
// Distances equal within this fraction of dp are ties between triangles sharing an edge or vertex.
constexpr double kTieFractionOfSpacing = 1e-9;

// Fourtakas et al. (2019), eq. 10: the density difference of the hydrostatic pressure field
// between b and a, for the diffusion term to leave alone. Over a kernel support it is, to first
// order in the pair separation, ρ_a g·x_ba / c_a², with c_a² = dp/dρ at ρ_a, the local sound
// speed: the density a hydrostatic pressure step ρ_a g·x_ba makes at a's state. Fourtakas et
// al. evaluate it at the reference state, ρ₀ g·x_ba / c₀², which at depth d under a Tait
// equation is too large by the factor (ρ/ρ₀)^(γ−2) ≈ 1 + (γ − 2) g d / c₀² (5 % at the bottom
// of a column with c₀ = 10 √(g H)): the diffusion then pulls towards a pressure gradient that
// much too steep, and the settled hydrostatic tank held particle pressures 1.6 % above ρ g d at
// the floor. The local factor ρ_a / c_a² costs one pow() per particle, not per pair.
inline double hydrostatic_density_difference(double rho_over_c2_a, const Vec3& g,
                                             const Vec3& x_ba) {
  return rho_over_c2_a * g.dot(x_ba);
}

}  // namespace

SphSystem::SphSystem(Fluid fluid, WallParticles walls,
                     std::vector<const geometry::Surface*> surfaces, SphSettings settings)
    : fluid_(std::move(fluid)),
      walls_(std::move(walls)),
      surfaces_(std::move(surfaces)),
      settings_(settings) {
  if (!(settings_.dp_m > 0.0)) throw Error("SPH: particle spacing must be positive");
  if (settings_.dimension != 2 && settings_.dimension != 3)
    throw Error("SPH: dimension must be 2 or 3");
  if (!(settings_.eos.c0_m_s > 0.0)) throw Error("SPH: speed of sound must be positive");
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const Index s = walls_.surface[w];
    if (s < 0 || static_cast<std::size_t>(s) >= surfaces_.size() || walls_.triangle[w] < 0 ||
        static_cast<std::size_t>(walls_.triangle[w]) >= surfaces_[s]->triangles.size())
      throw Error("SPH: a boundary particle refers to a surface or triangle that does not exist");
  }
  if (settings_.free_surface_divergence <= 0.0)
    settings_.free_surface_divergence =
        settings_.dimension == 2 ? kDefaultFreeSurface2D : kDefaultFreeSurface3D;
  list_radius_m_ = settings_.support_m() * (1.0 + settings_.skin_fraction);
  bins_ = CellBins(settings_.domain_lower_m, settings_.domain_upper_m, list_radius_m_,
                   settings_.periodic, settings_.dimension);
  wall_bins_ = bins_;
  loads_.assign(surfaces_.size(), SurfaceLoad{});
  node_forces_.resize(surfaces_.size());
  for (std::size_t s = 0; s < surfaces_.size(); ++s)
    node_forces_[s].assign(surfaces_[s]->node_count(), Vec3::Zero());
  surface_wall_start_.assign(surfaces_.size() + 1, 0);
  for (std::size_t w = 0; w < walls_.size(); ++w)
    ++surface_wall_start_[static_cast<std::size_t>(walls_.surface[w]) + 1];
  for (std::size_t s = 0; s < surfaces_.size(); ++s)
    surface_wall_start_[s + 1] += surface_wall_start_[s];
  surface_walls_.resize(walls_.size());
  {
    std::vector<Index> fill(surface_wall_start_.begin(), surface_wall_start_.end() - 1);
    for (std::size_t w = 0; w < walls_.size(); ++w)
      surface_walls_[static_cast<std::size_t>(
          fill[static_cast<std::size_t>(walls_.surface[w])]++)] = static_cast<Index>(w);
  }
  surface_power_W_.assign(surfaces_.size(), 0.0);
  shift_.assign(fluid_.size(), Vec3::Zero());
  penetration_limit_.assign(surfaces_.size(), settings_.penetration_limit);
  triangle_penetration_limit_.assign(surfaces_.size(), {});
  spheres_.assign(surfaces_.size(), Sphere{});
}

void SphSystem::set_sphere(Index surface, const Sphere& sphere) {
  if (surface < 0 || static_cast<std::size_t>(surface) >= surfaces_.size())
    throw Error("SPH: a sphere for a surface that does not exist");
  spheres_[static_cast<std::size_t>(surface)] = sphere;
}

void SphSystem::set_outer_radius(double radius_m, double fraction_of_dp, Index surfaces) {
  if (surfaces < 0 || static_cast<std::size_t>(surfaces) > surfaces_.size())
    throw Error("SPH: an outer radius for surfaces that do not exist");
  outer_radius_m_ = radius_m;
  outer_limit_ = fraction_of_dp;
  outer_surfaces_ = surfaces;
}

void SphSystem::set_penetration_limit(Index surface, double fraction_of_dp) {
  if (surface < 0 || static_cast<std::size_t>(surface) >= surfaces_.size())
    throw Error("SPH: a penetration limit for a surface that does not exist");
  penetration_limit_[static_cast<std::size_t>(surface)] = fraction_of_dp;
}

void SphSystem::set_penetration_limits(Index surface, std::vector<double> fraction_of_dp) {
  if (surface < 0 || static_cast<std::size_t>(surface) >= surfaces_.size())
    throw Error("SPH: penetration limits for a surface that does not exist");
  if (fraction_of_dp.size() != surfaces_[static_cast<std::size_t>(surface)]->triangles.size())
    throw Error("SPH: penetration limits for a surface need one value per triangle");
  triangle_penetration_limit_[static_cast<std::size_t>(surface)] = std::move(fraction_of_dp);
}

void SphSystem::initialise() {
  update_wall_kinematics(0.0);
  rebuild_neighbours();
  density_rates();  // the shifting of the first step; the density itself starts as given
  forces();
  const SphEnergy e = energy();
  initial_mechanical_J_ = e.kinetic_J + e.potential_J + e.internal_J;
  wall_work_J_ = 0.0;
}

double SphSystem::stable_dt_s(double v_expected_m_s) const {
  const double h = settings_.h_m();
  double dt = settings_.courant * h / (settings_.eos.c0_m_s + v_expected_m_s);
  if (settings_.viscosity_Pa_s > 0.0)
    dt = std::min(dt, settings_.viscous_coefficient * h * h * settings_.eos.rho0_kg_m3 /
                          settings_.viscosity_Pa_s);
  const double g = settings_.gravity_m_s2.norm();
  if (g > 0.0) dt = std::min(dt, settings_.force_coefficient * std::sqrt(h / g));
  return dt;
}

void SphSystem::update_wall_kinematics(double dt_s) {
  parallel_for_balanced(walls_.size(), kWallBlock, [&](std::size_t w) {
    const auto& s = *surfaces_[walls_.surface[w]];
    const auto& t = s.triangles[walls_.triangle[w]];
    const auto& lam = walls_.weight[w];
    const Vec3 &xa = s.nodes_m[t[0]], &xb = s.nodes_m[t[1]], &xc = s.nodes_m[t[2]];
    const Vec3 &va = s.velocities_m_s[t[0]], &vb = s.velocities_m_s[t[1]],
               &vc = s.velocities_m_s[t[2]];
    const Vec3 e1 = xb - xa, e2 = xc - xa;
    const Vec3 m = e1.cross(e2);
    const double mn = m.norm();
    const Vec3 n = m / mn;
    // d/dt of the unit normal: ṅ = (ṁ − n (n·ṁ)) / |m|, ṁ = ė₁ × e₂ + e₁ × ė₂.
    const Vec3 m_dot = (vb - va).cross(e2) + e1.cross(vc - va);
    const Vec3 n_dot = (m_dot - n * n.dot(m_dot)) / mn;
    const double d = walls_.offset_m[w];
    walls_.position_m[w] = lam[0] * xa + lam[1] * xb + lam[2] * xc + d * n;
    const Vec3 v_face = lam[0] * va + lam[1] * vb + lam[2] * vc;
    walls_.face_velocity_m_s[w] = v_face;
    const Vec3 v = v_face + d * n_dot;
    if (!s.accelerations_m_s2.empty())
      walls_.acceleration_m_s2[w] = lam[0] * s.accelerations_m_s2[t[0]] +
                                    lam[1] * s.accelerations_m_s2[t[1]] +
                                    lam[2] * s.accelerations_m_s2[t[2]];
    else
      walls_.acceleration_m_s2[w] =
          dt_s > 0.0 ? Vec3((v - walls_.velocity_m_s[w]) / dt_s) : Vec3(Vec3::Zero());
    walls_.velocity_m_s[w] = v;
  });
}

bool SphSystem::needs_rebuild() const {
  // A pair first comes within the support when the two have together moved by the skin.
  const double half_skin = 0.5 * (list_radius_m_ - settings_.support_m());
  const double limit2 = half_skin * half_skin;
  const std::size_t nf = fluid_.size();
  for (std::size_t i = 0; i < nf; ++i)
    if (bins_.separation(fluid_.position_m[i], fluid_at_build_[i]).squaredNorm() > limit2)
      return true;
  for (std::size_t w = 0; w < walls_.size(); ++w)
    if ((walls_.position_m[w] - wall_at_build_[w]).squaredNorm() > limit2) return true;
  return false;
}

// No penetration. The boundary particles' pressure keeps the fluid off a wall only as far as
// the fluid presses on it: where the pressure is near zero (the contact line of a free surface
// on a wall, the wake of a lifter) a particle pressed by gravity or its own inertia can drift
// into the wall. After each drift, every fluid particle with boundary particles within a spacing
// is tested against their triangles by its signed distance to each surface (closest point, sign
// from the most squarely seen triangle, as the lattice classifies its points); one found behind a
// surface is put back on it and its velocity into the wall, relative to the wall, is removed (a
// perfectly inelastic impact with the wall). The wall takes the momentum the particle lost as a
// force over the step at the contact point, so fluid and walls still exchange momentum exactly;
// the kinetic energy lost appears in the energy ledger as dissipation. The count of corrections is
// kept (wall_corrections()) as a measure of how often the pressure alone did not hold the wall.
void SphSystem::keep_fluid_in_front_of_walls(double dt_s) {
  const std::size_t nf = fluid_.size();
  if (walls_.size() == 0 || nf == 0 || settings_.penetration_limit < 0.0) {
    guard_.clear();
    return;
  }
  const double dp = settings_.dp_m;
  const double reach2 = kGuardReachFraction * kGuardReachFraction * dp * dp;
  const double tie = kTieFractionOfSpacing * dp;
  const bool planar = settings_.dimension == 2;
  Fluid& f = fluid_;
  const WallParticles& wp = walls_;
  guarded_.assign(nf, 0);
  guard_scratch_.resize(nf);
  parallel_for_balanced(nf, kFluidBlock, [&](std::size_t a) {
    if (!is_owned(a)) return;  // a ghost: its owner corrects it
    Vec3& x = f.position_m[a];
    // The triangles of the boundary particles within reach, each with the image of x next to it
    // (periodic domains).
    struct Candidate {
      Index surface, triangle;
      Vec3 image;
    };
    std::array<Candidate, kGuardMaxTriangles> cand;
    int nc = 0;
    for (Index k = fw_start_[a]; k < fw_start_[a + 1] && nc < kGuardMaxTriangles; ++k) {
      const Index w = fw_[k];
      const Vec3 r = bins_.separation(x, wp.position_m[w]);
      if (r.squaredNorm() > reach2) continue;
      const Index s = wp.surface[w], t = wp.triangle[w];
      bool seen = false;
      for (int c = 0; c < nc && !seen; ++c) seen = cand[c].surface == s && cand[c].triangle == t;
      if (!seen) cand[nc++] = Candidate{s, t, Vec3(wp.position_m[w] + r)};
    }
    if (nc == 0) return;
    // The deepest signed distance over the surfaces met.
    spatial::SignedDistance deepest, nearest_outer;
    Index deepest_surface = -1, outer_surface = -1;
    Vec3 deepest_image = x;
    for (int c = 0; c < nc; ++c) {
      bool done = false;  // this surface was measured already
      for (int e = 0; e < c && !done; ++e) done = cand[e].surface == cand[c].surface;
      if (done) continue;
      const auto& surf = *surfaces_[cand[c].surface];
      spatial::SignedDistance sd;
      const Sphere& sph = spheres_[static_cast<std::size_t>(cand[c].surface)];
      if (sph.radius_m > 0.0) {
        // A sphere: its exact distance (the few triangles of its boundary particles near x are
        // not the whole of the sphere near x, and their planes misjudge it).
        const Vec3 r = cand[c].image - sph.centre_m;
        const double rn = r.norm();
        sd.normal = rn > 0.0 ? Vec3(r / rn) : Vec3(0.0, 1.0, 0.0);
        sd.distance = std::abs(rn - sph.radius_m);
        sd.cosine = rn > sph.radius_m ? 1.0 : -1.0;
        sd.point = sph.centre_m + sph.radius_m * sd.normal;
        sd.triangle = cand[c].triangle;
      } else {
        for (int e = c; e < nc; ++e) {
          if (cand[e].surface != cand[c].surface) continue;
          const auto& tri = surf.triangles[cand[e].triangle];
          sd.add(cand[e].image, cand[e].triangle, surf.nodes_m[tri[0]], surf.nodes_m[tri[1]],
                 surf.nodes_m[tri[2]], tie);
        }
      }
      if (deepest_surface < 0 || sd.value() < deepest.value()) {
        deepest = sd;
        deepest_surface = cand[c].surface;
        deepest_image = cand[c].image;
      }
      if (cand[c].surface < outer_surfaces_ && sph.radius_m == 0.0 &&
          (outer_surface < 0 || sd.distance < nearest_outer.distance)) {
        nearest_outer = sd;
        outer_surface = cand[c].surface;
      }
    }
    const auto& per_triangle =
        triangle_penetration_limit_[static_cast<std::size_t>(deepest_surface)];
    const double depth_limit =
        (per_triangle.empty() ? penetration_limit_[static_cast<std::size_t>(deepest_surface)]
                              : per_triangle[static_cast<std::size_t>(deepest.triangle)]) *
        dp;
    // The correction: the surface and triangle that take it, the contact point, the normal.
    Index surface = deepest_surface;
    Index triangle = deepest.triangle;
    Vec3 point = deepest.point;
    Vec3 n = deepest.normal;
    bool outer = false;
    if (depth_limit >= 0.0 && deepest.value() < -depth_limit) {
      if (planar) {
        n[2] = 0.0;
        n.normalize();
      }
      // Back to the limit depth along the normal.
      x += (-depth_limit - deepest.value()) * n;
      if (planar) x[2] = deepest_image[2];
      bins_.wrap(x);
    } else {
      // In front of every triangle's limit: the outer radial bound.
      const double rxy = std::hypot(x[0], x[1]);
      const double bound = outer_radius_m_ + outer_limit_ * dp;
      if (outer_surface < 0 || outer_limit_ < 0.0 || !(rxy > bound)) return;
      n = Vec3(-x[0] / rxy, -x[1] / rxy, 0.0);
      point = Vec3(-outer_radius_m_ * n[0], -outer_radius_m_ * n[1], x[2]);
      x[0] = -bound * n[0];
      x[1] = -bound * n[1];
      surface = outer_surface;
      triangle = nearest_outer.triangle;
      outer = true;
    }
    const auto& surf = *surfaces_[surface];
    const auto& tri = surf.triangles[triangle];
    const Vec3 &n0 = surf.nodes_m[tri[0]], &n1 = surf.nodes_m[tri[1]], &n2 = surf.nodes_m[tri[2]];
    // The wall's velocity at the contact point, from the barycentric coordinates of the point
    // (of its closest point on the triangle, for the outer bound).
    const Vec3 on_triangle =
        outer ? spatial::closest_point_on_triangle(point, n0, n1, n2).point : point;
    const Vec3 e1 = n1 - n0, e2 = n2 - n0, rq = on_triangle - n0;
    const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2);
    const double r1 = rq.dot(e1), r2 = rq.dot(e2), det = d11 * d22 - d12 * d12;
    const double l1 = (d22 * r1 - d12 * r2) / det, l2 = (d11 * r2 - d12 * r1) / det;
    const Vec3 lambda(1.0 - l1 - l2, l1, l2);
    const Sphere& sph = spheres_[static_cast<std::size_t>(surface)];
    Vec3 v_wall = sph.radius_m > 0.0
                      ? Vec3(sph.velocity_m_s + sph.omega_rad_s.cross(point - sph.centre_m))
                      : Vec3(lambda[0] * surf.velocities_m_s[tri[0]] +
                             lambda[1] * surf.velocities_m_s[tri[1]] +
                             lambda[2] * surf.velocities_m_s[tri[2]]);
    // The bound is a cylinder that moves along itself only (a rotating shell): the triangle's
    // velocity, a spacing or so away, less its radial part (ω × r turned by that angle).
    if (outer) v_wall -= v_wall.dot(n) * n;
    const double vn = (f.velocity_m_s[a] - v_wall).dot(n);
    Vec3 dv = Vec3::Zero();
    if (vn < 0.0) dv = -vn * n;
    f.velocity_m_s[a] += dv;
    guarded_[a] = 1;
    guard_scratch_[a] =
        WallGuardLoad{surface, triangle, lambda, point, v_wall, Vec3(-f.mass_kg[a] * dv / dt_s)};
  });
  guard_.clear();
  for (std::size_t a = 0; a < nf; ++a)
    if (guarded_[a]) guard_.push_back(guard_scratch_[a]);
  wall_corrections_ += static_cast<long long>(guard_.size());
}

void SphSystem::rebuild_neighbours() {
  ++rebuilds_;
  auto report_outside = [&](Index outside) {
    if (outside < 0) return;
    const bool is_fluid = static_cast<std::size_t>(outside) < fluid_.size();
    const Vec3& p = is_fluid ? fluid_.position_m[outside]
                             : walls_.position_m[outside - static_cast<Index>(fluid_.size())];
    throw InstabilityError(fmt::format(
        "{} particle {} left the SPH domain at step {} (position {:.4g}, {:.4g}, {:.4g} m): "
        "it passed through a wall or the flow became unstable; reduce the time step "
        "(pulp.courant) or refine the spacing (pulp.dp_m)",
        is_fluid ? "pulp" : "boundary",
        is_fluid ? fluid_.id[outside] : outside - static_cast<Index>(fluid_.size()), steps_, p[0],
        p[1], p[2]));
  };
  // Fluid and boundary particles in separate bins: a pair list scans only the kind it wants.
  // The fluid is sorted by cell for memory locality, then binned again in that order.
  const std::vector<Vec3> none;
  report_outside(bins_.build(fluid_.position_m, none));
  const Index wall_outside = wall_bins_.build(walls_.position_m, none);
  if (wall_outside >= 0) report_outside(wall_outside + static_cast<Index>(fluid_.size()));
  const std::vector<Index> order = bins_.first_in_cell_order();
  auto permute = [&](auto& v) {
    auto copy = v;
    for (std::size_t k = 0; k < order.size(); ++k) v[k] = copy[order[k]];
  };
  permute(fluid_.position_m);
  permute(fluid_.velocity_m_s);
  permute(fluid_.acceleration_m_s2);
  permute(fluid_.density_kg_m3);
  permute(fluid_.density_rate);
  permute(fluid_.mass_kg);
  permute(fluid_.pressure_Pa);
  permute(fluid_.id);
  permute(shift_);
  if (comm_) {
    permute(owned_);
    // The ghost lists follow their particles to their new places.
    std::vector<Index> place(order.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      place[static_cast<std::size_t>(order[k])] = static_cast<Index>(k);
    for (auto* lists : {&ghost_send_, &ghost_recv_})
      for (auto& list : *lists)
        for (Index& a : list) a = place[static_cast<std::size_t>(a)];
  }
  bins_.build(fluid_.position_m, none);

  const std::size_t nf = fluid_.size();
  const double r2max = list_radius_m_ * list_radius_m_;
  // One scan per list: each block of kFluidBlock particles gathers its partners, in the fixed
  // order of the cell scan, into its own buffer; the buffers are then laid end to end.
  auto build_list = [&](std::size_t count, const std::vector<Vec3>& from, const CellBins& bins,
                        bool half, std::vector<Index>& start, std::vector<Index>& list) {
    start.assign(count + 1, 0);
    const std::size_t blocks = (count + kFluidBlock - 1) / kFluidBlock;
    list_blocks_.resize(std::max(list_blocks_.size(), blocks));
    parallel_for_balanced(blocks, 1, [&](std::size_t blk) {
      std::vector<Index>& buffer = list_blocks_[blk];
      buffer.clear();
      const std::size_t end = std::min(count, (blk + 1) * kFluidBlock);
      for (std::size_t i = blk * kFluidBlock; i < end; ++i) {
        const Vec3& p = from[i];
        const std::size_t before = buffer.size();
        // The half list is built over the fluid as sorted by cell: the cells below p's hold
        // only lower indices, and are not scanned (the list is the same).
        bins.for_each_near_point(
            p,
            [&](Index j, const Vec3& xj) {
              if (half && j <= static_cast<Index>(i)) return;
              if (bins_.separation(p, xj).squaredNorm() < r2max) buffer.push_back(j);
            },
            half ? bins.cell_index(p) : 0);
        start[i + 1] = static_cast<Index>(buffer.size() - before);
      }
    });
    for (std::size_t i = 0; i < count; ++i) start[i + 1] += start[i];
    list.resize(static_cast<std::size_t>(start[count]));
    parallel_for(blocks, [&](std::size_t blk) {
      const std::vector<Index>& buffer = list_blocks_[blk];
      std::copy(buffer.begin(), buffer.end(), list.begin() + start[blk * kFluidBlock]);
    });
  };
  const auto& xf = fluid_.position_m;
  build_list(nf, xf, bins_, true, ff_start_, ff_);
  plan_pair_chunks();
  build_list(nf, xf, wall_bins_, false, fw_start_, fw_);
  transpose_wall_lists();
  fluid_at_build_ = fluid_.position_m;
  wall_at_build_ = walls_.position_m;
}

// The boundary particles' lists are the fluid's lists transposed (the pair criterion is
// symmetric), each in ascending fluid order, with the slot of each pair in the fluid's list: the
// reaction on a boundary particle is then the sum of the pair terms the fluid's gather computed,
// not a second evaluation of them.
void SphSystem::transpose_wall_lists() {
  const std::size_t nf = fluid_.size(), nw = walls_.size();
  wf_start_.assign(nw + 1, 0);
  for (Index w : fw_) ++wf_start_[static_cast<std::size_t>(w) + 1];
  for (std::size_t w = 0; w < nw; ++w) wf_start_[w + 1] += wf_start_[w];
  wf_.resize(fw_.size());
  wf_slot_.resize(fw_.size());
  std::vector<Index> fill(wf_start_.begin(), wf_start_.end() - 1);
  for (std::size_t a = 0; a < nf; ++a)
    for (Index k = fw_start_[a]; k < fw_start_[a + 1]; ++k) {
      const Index slot = fill[static_cast<std::size_t>(fw_[k])]++;
      wf_[slot] = static_cast<Index>(a);
      wf_slot_[slot] = k;
    }
  wall_pair_acc_.assign(fw_.size(), Vec3::Zero());
}

// Chunks of the half list (see the header): kPairChunks of about equal size, each with the
// highest partner it meets.
void SphSystem::plan_pair_chunks() {
  const auto nf = static_cast<Index>(fluid_.size());
  const Index chunks = std::max<Index>(1, std::min<Index>(kPairChunks, nf));
  pair_chunk_start_.resize(static_cast<std::size_t>(chunks) + 1);
  pair_chunk_top_.resize(static_cast<std::size_t>(chunks));
  pair_buffer_offset_.resize(static_cast<std::size_t>(chunks));
  for (Index c = 0; c <= chunks; ++c)
    pair_chunk_start_[static_cast<std::size_t>(c)] =
        static_cast<Index>(static_cast<long long>(nf) * c / chunks);
  pair_buffer_size_ = 0;
  for (std::size_t c = 0; c < pair_chunk_top_.size(); ++c) {
    const Index lo = pair_chunk_start_[c], hi = pair_chunk_start_[c + 1];
    Index top = hi;
    for (Index k = ff_start_[static_cast<std::size_t>(lo)];
         k < ff_start_[static_cast<std::size_t>(hi)]; ++k)
      top = std::max(top, ff_[static_cast<std::size_t>(k)] + 1);
    pair_chunk_top_[c] = top;
    pair_buffer_offset_[c] = pair_buffer_size_;
    pair_buffer_size_ += top - lo;
  }
}

void SphSystem::density_rates() {
  with_kernel(settings_.kernel, settings_.h_m(), settings_.dimension,
              [&](const auto& kernel) { density_rates_with(kernel); });
}

void SphSystem::forces() {
  with_kernel(settings_.kernel, settings_.h_m(), settings_.dimension,
              [&](const auto& kernel) { forces_with(kernel); });
  book_loads();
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
      // with nothing to bring it back; the particles then left the plane and the walls took
      // out-of-plane loads the fluid never felt (a 2-D closed tank lost momentum balance).
      if (planar) shift_[a][2] = 0.0;
    }
  });
}

// Pressure from the equation of state, the boundary particles' extrapolated state, the momentum
// equation of the fluid and the reaction on the boundary particles.
template <class K>
void SphSystem::forces_with(const K& kernel) {
  const SphSettings& st = settings_;
  const Tait& eos = st.eos;
  const double h = st.h_m();
  const double eta2 = kEta2Fraction * h * h;
  const double support2 = kernel.support() * kernel.support();
  const double c0 = eos.c0_m_s;
  const double two_mu = 2.0 * st.viscosity_Pa_s;
  const double alpha = st.alpha;
  const Vec3 g = st.gravity_m_s2;
  const std::size_t nf = fluid_.size();
  Fluid& f = fluid_;
  WallParticles& wp = walls_;

  inverse_density_.resize(nf);
  pressure_over_rho2_.resize(nf);
  wall_mass_.resize(wp.size());
  wall_pressure_over_rho2_.resize(wp.size());
  wall_inverse_density_.resize(wp.size());
  parallel_for(nf, [&](std::size_t a) {
    const double rho = f.density_kg_m3[a];
    f.pressure_Pa[a] = eos.pressure_Pa(rho);
    inverse_density_[a] = 1.0 / rho;
    pressure_over_rho2_[a] = f.pressure_Pa[a] / (rho * rho);
  });

  // Boundary particles: pressure extrapolated from the fluid with the wall's acceleration, and
  // the no-slip velocity 2 v_w − ṽ (Adami, Hu & Adams 2012, eqs. 22-23, 27). One with no fluid
  // within the list radius (most of the mill's wall away from the charge) takes the background
  // state, computed once.
  const double rho_background = eos.density(eos.background_Pa);
  parallel_for_balanced(wp.size(), kWallBlock, [&](std::size_t w) {
    if (wf_start_[w] == wf_start_[w + 1]) {
      wp.pressure_Pa[w] = eos.background_Pa;
      wp.no_slip_velocity_m_s[w] = wp.face_velocity_m_s[w];
      wp.density_kg_m3[w] = rho_background;
      wall_mass_[w] = rho_background * wp.volume[w];
      wall_pressure_over_rho2_[w] = eos.background_Pa / (rho_background * rho_background);
      wall_inverse_density_[w] = 1.0 / rho_background;
      return;
    }
    const Vec3& xw = wp.position_m[w];
    double sum_w = 0.0, sum_p = 0.0;
    Vec3 sum_rho_r = Vec3::Zero(), sum_v = Vec3::Zero();
    for (Index k = wf_start_[w]; k < wf_start_[w + 1]; ++k) {
      const Index b = wf_[k];
      const Vec3 r = bins_.separation(xw, f.position_m[b]);
      const double r2 = r.squaredNorm();
      if (r2 >= support2) continue;
      const double W = kernel.value(std::sqrt(r2));
      sum_w += W;
      sum_p += f.pressure_Pa[b] * W;
      sum_rho_r += (f.density_kg_m3[b] * W) * r;
      sum_v += W * f.velocity_m_s[b];
    }
    if (sum_w > 0.0) {
      // Wall suction would glue the fluid to the wall (tensile instability): p_w ≥ 0.
      const double p = (sum_p + (g - wp.acceleration_m_s2[w]).dot(sum_rho_r)) / sum_w;
      wp.pressure_Pa[w] = std::max(p, 0.0);
      // The fluid's velocity mirrored about the wall: v_w is the wall's velocity at the surface,
      // not the particle's own (it hangs a depth d behind a turning surface and moves at
      // Ω (R + |d|)): with that, a drum's no-slip wall ran the liquid up to 2 % ahead of the shell.
      wp.no_slip_velocity_m_s[w] = 2.0 * wp.face_velocity_m_s[w] - sum_v / sum_w;
    } else {
      wp.pressure_Pa[w] = eos.background_Pa;
      wp.no_slip_velocity_m_s[w] = wp.face_velocity_m_s[w];
    }
    const double rho_w = eos.density(wp.pressure_Pa[w]);
    wp.density_kg_m3[w] = rho_w;
    wall_mass_[w] = rho_w * wp.volume[w];  // fixed volume, density from the wall pressure
    wall_pressure_over_rho2_[w] = wp.pressure_Pa[w] / (rho_w * rho_w);
    wall_inverse_density_[w] = 1.0 / rho_w;
  });

  // The acceleration of fluid particle a by wall particle w (pressure and viscosity): one
  // function for the fluid's gather and for the reaction on the wall, so the two are equal and
  // opposite to the last bit.
  const bool no_slip = st.no_slip;
  auto wall_pair = [&](std::size_t a, Index w, const Vec3& r, double r2, double F) {
    const double m_w = wall_mass_[w];
    const double p_term = pressure_over_rho2_[a] + wall_pressure_over_rho2_[w];
    Vec3 acc = (-m_w * p_term * F) * r;
    const double vr = (f.velocity_m_s[a] - wp.velocity_m_s[w]).dot(r);
    if (vr < 0.0 && alpha > 0.0) {
      const double mu_ab = h * vr / (r2 + eta2);
      const double pi_ab = -alpha * c0 * mu_ab / (0.5 * (f.density_kg_m3[a] + wp.density_kg_m3[w]));
      acc -= (m_w * pi_ab * F) * r;
    }
    if (no_slip && two_mu > 0.0) {
      const Vec3 v_visc = f.velocity_m_s[a] - wp.no_slip_velocity_m_s[w];
      acc += (m_w * two_mu * inverse_density_[a] * wall_inverse_density_[w] * F) * v_visc;
    }
    return acc;
  };

  // Each fluid pair once (the half list), b's share to the buffer of a's chunk, as in
  // density_rates_with.
  const bool planar = st.dimension == 2;
  acceleration_pair_buffer_.resize(pair_buffer_size_);
  parallel_for_balanced(pair_chunk_start_.size() - 1, 1, [&](std::size_t chunk) {
    const Index lo = pair_chunk_start_[chunk], hi = pair_chunk_start_[chunk + 1];
    Vec3* other = acceleration_pair_buffer_.data() + pair_buffer_offset_[chunk] - lo;
    std::fill(other + lo, other + pair_chunk_top_[chunk], Vec3(Vec3::Zero()));
    for (Index ia = lo; ia < hi; ++ia) {
      const auto a = static_cast<std::size_t>(ia);
      const Vec3& xa = f.position_m[a];
      const Vec3& va = f.velocity_m_s[a];
      const double rho_a = f.density_kg_m3[a], m_a = f.mass_kg[a];
      const double pa_term = pressure_over_rho2_[a];
      const double inv_rho_a = inverse_density_[a];
      Vec3 acc = g;
      for (Index k = ff_start_[a]; k < ff_start_[a + 1]; ++k) {
        const Index b = ff_[k];
        const Vec3 r = bins_.separation(xa, f.position_m[b]);
        const double r2 = r.squaredNorm();
        if (r2 >= support2) continue;
        const double F = kernel.gradient_factor(std::sqrt(r2));
        const double m_b = f.mass_kg[b], rho_b = f.density_kg_m3[b];
        const Vec3 v_ab = va - f.velocity_m_s[b];
        const double vr = v_ab.dot(r);
        // Pressure (Monaghan 1992, eq. 3.3) and artificial viscosity (eq. 4.1): the pair's
        // factor is symmetric in a and b, its direction r antisymmetric.
        double scalar = -(pa_term + pressure_over_rho2_[b]);
        if (vr < 0.0 && alpha > 0.0) {
          const double mu_ab = h * vr / (r2 + eta2);
          scalar += alpha * c0 * mu_ab / (0.5 * (rho_a + rho_b));
        }
        Vec3 pair = (scalar * F) * r;
        // Laminar viscosity (Morris, Fox & Zhu 1997, eq. 8).
        if (two_mu > 0.0) pair += (two_mu * inv_rho_a * inverse_density_[b] * F) * v_ab;
        acc += m_b * pair;
        other[b] -= m_a * pair;
      }
      for (Index k = fw_start_[a]; k < fw_start_[a + 1]; ++k) {
        const Index w = fw_[k];
        const Vec3 r = bins_.separation(xa, wp.position_m[w]);
        const double r2 = r.squaredNorm();
        if (r2 >= support2) {
          wall_pair_acc_[k] = Vec3::Zero();
          continue;
        }
        wall_pair_acc_[k] = wall_pair(a, w, r, r2, kernel.gradient_factor(std::sqrt(r2)));
        acc += wall_pair_acc_[k];
      }
      f.acceleration_m_s2[a] = acc;
    }
  });
  parallel_for(nf, [&](std::size_t a) {
    Vec3 acc = f.acceleration_m_s2[a];
    gather_pair_buffers(a, acceleration_pair_buffer_, [&](const Vec3& v) { acc += v; });
    // In 2-D the motion stays in the plane: the out-of-plane component is round-off, and left to
    // itself the compressed layer would buckle out of the plane.
    if (planar) acc[2] = 0.0;
    f.acceleration_m_s2[a] = acc;
  });

  // Reaction on the boundary particles: the pair terms of the fluid's gather, summed per wall
  // particle in a fixed order, so action and reaction are equal and opposite to the last bit.
  parallel_for_balanced(wp.size(), kWallBlock, [&](std::size_t w) {
    // Over ranks, of the fluid owned here only (the ghosts' owners book theirs).
    Vec3 force = Vec3::Zero();
    for (Index k = wf_start_[w]; k < wf_start_[w + 1]; ++k)
      if (is_owned(static_cast<std::size_t>(wf_[k])))
        force -= f.mass_kg[wf_[k]] * wall_pair_acc_[wf_slot_[k]];
    wp.force_N[w] = force;
  });
}

void SphSystem::book_loads() {
  // Per surface, its boundary particles in ascending order: the same sums for any thread count.
  parallel_for_balanced(surfaces_.size(), 1, [&](std::size_t s) {
    SurfaceLoad load;
    std::vector<Vec3>& nodes = node_forces_[s];
    std::fill(nodes.begin(), nodes.end(), Vec3::Zero());
    const auto& triangles = surfaces_[s]->triangles;
    double power = 0.0;
    for (Index k = surface_wall_start_[s]; k < surface_wall_start_[s + 1]; ++k) {
      const auto w = static_cast<std::size_t>(surface_walls_[static_cast<std::size_t>(k)]);
      if (wf_start_[w] == wf_start_[w + 1]) continue;  // no fluid near: no force
      const Vec3& F = walls_.force_N[w];
      const auto& t = triangles[walls_.triangle[w]];
      for (int i = 0; i < 3; ++i) nodes[t[i]] += walls_.weight[w][i] * F;
      load.force_N += F;
      const Vec3& x = walls_.position_m[w];
      load.torque_z_Nm += x[0] * F[1] - x[1] * F[0];
      power -= F.dot(walls_.velocity_m_s[w]);
    }
    loads_[s] = load;
    surface_power_W_[s] = power;
  });
  double power = 0.0;
  for (double p : surface_power_W_) power += p;
  for (const WallGuardLoad& g : guard_) {
    const auto& t = surfaces_[g.surface]->triangles[g.triangle];
    for (int i = 0; i < 3; ++i) node_forces_[g.surface][t[i]] += g.weight[i] * g.force_N;
    loads_[g.surface].force_N += g.force_N;
    loads_[g.surface].torque_z_Nm += g.point_m[0] * g.force_N[1] - g.point_m[1] * g.force_N[0];
    power -= g.force_N.dot(g.wall_velocity_m_s);
  }
  if (comm_) {
    // The loads of the whole fluid; the node forces stay this rank's share.
    std::vector<double>& sums = reduce_buffer_;  // kept: no allocation per step
    sums.assign({power});
    for (const SurfaceLoad& load : loads_) {
      sums.push_back(load.torque_z_Nm);
      for (int d = 0; d < 3; ++d) sums.push_back(load.force_N[d]);
    }
    comm_->sum(sums);
    power = sums[0];
    for (std::size_t s = 0; s < loads_.size(); ++s) {
      loads_[s].torque_z_Nm = sums[1 + 4 * s];
      loads_[s].force_N = Vec3(sums[2 + 4 * s], sums[3 + 4 * s], sums[4 + 4 * s]);
    }
  }
  wall_power_W_ = power;
}

void SphSystem::step(double dt_s) {
  // Kick-drift-kick with the density advanced like a position, from the half-step velocities
  // (the continuity equation), before the forces that depend on it: the acoustic mode is then a
  // leapfrog, stable for c₀Δt/h below the Courant limit (cf. Zhang, Hu & Adams 2017, eq. 16).
  const double half = 0.5 * dt_s;
  const std::size_t nf = fluid_.size();
  Fluid& f = fluid_;
  const bool shifting = settings_.shifting;
  parallel_for(nf, [&](std::size_t a) {
    f.velocity_m_s[a] += half * f.acceleration_m_s2[a];
    f.position_m[a] += dt_s * f.velocity_m_s[a];
    if (shifting) f.position_m[a] += dt_s * shift_[a];
    bins_.wrap(f.position_m[a]);
  });
  const double power_before = wall_power_W_;
  update_wall_kinematics(dt_s);
  keep_fluid_in_front_of_walls(dt_s);
  // Over ranks the ghosts take their owners' positions and velocities (their own drift used
  // accelerations evaluated without all of their neighbours), and every rank rebuilds at the same
  // step, the particles that left their slab moving to its owner first.
  if (comm_) update_ghosts(/*motion=*/true);
  if (any_rank(needs_rebuild())) {
    if (comm_) redistribute();
    rebuild_neighbours();
  }
  density_rates();
  const std::size_t nl = fluid_.size();  // the local fluid, after a migration
  parallel_for(nl, [&](std::size_t a) { f.density_kg_m3[a] += dt_s * f.density_rate[a]; });
  hold_density_limits();
  if (comm_) update_ghosts(/*motion=*/false);
  forces();
  parallel_for(nl, [&](std::size_t a) { f.velocity_m_s[a] += half * f.acceleration_m_s2[a]; });
  wall_work_J_ += half * (power_before + wall_power_W_);
  ++steps_;
  check_state(dt_s);
}

// Two states a weakly compressible fluid cannot resolve, held at the hold level
// (pulp.density_hold_variation) instead of stopping the run, and counted (density_holds()):
// - Compression: a particle caught in a gap between two walls narrower than the kernel (a ball
//   closing on the shell or on another ball, at a resolution that cannot resolve the thin film
//   between them) cannot flow out of the gap, and the walls' motion keeps compressing it through
//   the continuity equation: one with boundary particles of two or more surfaces within its
//   kernel is held at ρ₀ (1 + limit). The film's lubrication pressure is beyond the resolution;
//   the DEM contact carries the load.
// - Tension: held at ρ₀ (1 − limit), a pressure floor (a liquid cavitates rather than carry
//   unbounded tension). It happens next to a wall that pulls away from the liquid (the wake of a
//   ball) and in pulp thrown through the air, whose stream stretches in flight: a real slurry
//   opens voids to the air there, while the continuity equation lowers its density.
// Any other particle beyond the stop limit (pulp.max_density_variation, at least the hold level;
// compressed without two walls near) still stops the run (check_state): in the open fluid it
// means the flow is too fast for the speed of sound.
Vec3 SphSystem::wall_normal(Index w) const {
  const auto& surf = *surfaces_[walls_.surface[w]];
  const auto& t = surf.triangles[walls_.triangle[w]];
  const Vec3 m =
      (surf.nodes_m[t[1]] - surf.nodes_m[t[0]]).cross(surf.nodes_m[t[2]] - surf.nodes_m[t[0]]);
  const double mn = m.norm();
  return mn > 0.0 ? Vec3(m / mn) : Vec3(Vec3::Zero());
}

void SphSystem::hold_density_limits() {
  const std::size_t nf = fluid_.size();
  const double rho0 = settings_.eos.rho0_kg_m3;
  // Just inside the hold level, so that the check after the step (|ρ/ρ₀ − 1| > the stop
  // limit, which is at least the hold level) passes it.
  const double v = settings_.density_hold_variation * (1.0 - 1e-9);
  const double hi = rho0 * (1.0 + v), lo = rho0 * (1.0 - v);
  const double support2 = settings_.support_m() * settings_.support_m();
  Fluid& f = fluid_;
  long long held = 0;
  for (std::size_t a = 0; a < nf; ++a) {
    if (!is_owned(a)) continue;  // a ghost: its owner holds it
    const double rho = f.density_kg_m3[a];
    if (rho < lo) {
      f.density_kg_m3[a] = lo;
      ++held;
      continue;
    }
    if (!(rho > hi)) continue;
    // Caught: boundary particles of two surfaces within the kernel (a ball and the shell), or of
    // two faces of one surface that meet at a corner (the shell and a lifter's face).
    Index first = -1;
    Vec3 first_normal = Vec3::Zero();
    bool two = false;
    for (Index k = fw_start_[a]; k < fw_start_[a + 1] && !two; ++k) {
      const Index w = fw_[k];
      if (bins_.separation(f.position_m[a], walls_.position_m[w]).squaredNorm() >= support2)
        continue;
      const Vec3 n = wall_normal(w);
      if (first < 0) {
        first = walls_.surface[w];
        first_normal = n;
      }
      two = walls_.surface[w] != first || n.dot(first_normal) < kCornerCosine;
    }
    if (two) {
      f.density_kg_m3[a] = hi;
      ++held;
    }
  }
  density_holds_ += held;
}

void SphSystem::check_state(double dt_s) const {
  const std::size_t nf = fluid_.size();
  const Fluid& f = fluid_;
  const double rho0 = settings_.eos.rho0_kg_m3;
  double v2max = 0.0, a2max = 0.0;
  for (std::size_t a = 0; a < nf; ++a) {
    if (!is_owned(a)) continue;
    const double v2 = f.velocity_m_s[a].squaredNorm(), a2 = f.acceleration_m_s2[a].squaredNorm();
    const double rho = f.density_kg_m3[a];
    if (!std::isfinite(v2) || !std::isfinite(a2) || !std::isfinite(rho) ||
        !f.position_m[a].allFinite())
      throw InstabilityError(fmt::format(
          "pulp particle {} has a non-finite state at step {} (position {:.4g}, {:.4g}, "
          "{:.4g} m): the SPH integration diverged; reduce the time step (pulp.courant)",
          f.id[a], steps_, f.position_m[a][0], f.position_m[a][1], f.position_m[a][2]));
    if (std::abs(rho / rho0 - 1.0) > settings_.max_density_variation)
      throw InstabilityError(fmt::format(
          "pulp particle {} has density {:.6g} kg/m³ at step {} (position {:.4g}, {:.4g}, "
          "{:.4g} m), {:.3g} % from the reference {:.6g}: more than the {:.3g} % a weakly "
          "compressible fluid allows; raise the speed of sound (pulp.speed_of_sound_m_s) or "
          "reduce the time step",
          f.id[a], rho, steps_, f.position_m[a][0], f.position_m[a][1], f.position_m[a][2],
          100.0 * (rho / rho0 - 1.0), rho0, 100.0 * settings_.max_density_variation));
    v2max = std::max(v2max, v2);
    a2max = std::max(a2max, a2);
  }
  if (comm_) {
    v2max = comm_->max(v2max);
    a2max = comm_->max(a2max);
  }
  const double h = settings_.h_m();
  const double tol = settings_.limit_tolerance;
  const double acoustic = settings_.courant * h / (settings_.eos.c0_m_s + std::sqrt(v2max));
  if (dt_s > tol * acoustic)
    throw InstabilityError(fmt::format(
        "SPH time step {:.4g} s exceeds {} times the acoustic limit {:.4g} s at step {} (flow "
        "speed {:.4g} m/s against the speed of sound {:.4g} m/s); raise pulp.speed_of_sound_m_s "
        "or lower pulp.courant",
        dt_s, tol, acoustic, steps_, std::sqrt(v2max), settings_.eos.c0_m_s));
  if (a2max > 0.0) {
    const double force = settings_.force_coefficient * std::sqrt(h / std::sqrt(a2max));
    if (dt_s > tol * force)
      throw InstabilityError(fmt::format(
          "SPH time step {:.4g} s exceeds {} times the force limit {:.4g} s at step {} (particle "
          "acceleration {:.4g} m/s²): the flow is too violent for the step; lower pulp.courant",
          dt_s, tol, force, steps_, std::sqrt(a2max)));
  }
}

double SphSystem::total_mass_kg() const {
  double m = 0.0;
  for (std::size_t a = 0; a < fluid_.size(); ++a)
    if (is_owned(a)) m += fluid_.mass_kg[a];
  return comm_ ? comm_->sum(m) : m;
}

Vec3 SphSystem::total_momentum() const {
  Vec3 p = Vec3::Zero();
  for (std::size_t a = 0; a < fluid_.size(); ++a)
    if (is_owned(a)) p += fluid_.mass_kg[a] * fluid_.velocity_m_s[a];
  if (comm_) comm_->sum(std::span<double>(p.data(), 3));
  return p;
}

double SphSystem::max_speed_m_s() const {
  double v2 = 0.0;
  for (std::size_t a = 0; a < fluid_.size(); ++a)
    if (is_owned(a)) v2 = std::max(v2, fluid_.velocity_m_s[a].squaredNorm());
  if (comm_) v2 = comm_->max(v2);
  return std::sqrt(v2);
}

double SphSystem::max_pressure_Pa() const {
  double p = 0.0;
  for (std::size_t a = 0; a < fluid_.size(); ++a)
    if (is_owned(a)) p = std::max(p, fluid_.pressure_Pa[a]);
  return comm_ ? comm_->max(p) : p;
}

SphEnergy SphSystem::energy() const {
  SphEnergy e;
  const Tait& eos = settings_.eos;
  for (std::size_t a = 0; a < fluid_.size(); ++a) {
    if (!is_owned(a)) continue;
    const double m = fluid_.mass_kg[a];
    e.kinetic_J += 0.5 * m * fluid_.velocity_m_s[a].squaredNorm();
    e.potential_J -= m * settings_.gravity_m_s2.dot(fluid_.position_m[a]);
    e.internal_J += m * eos.energy_J_kg(fluid_.density_kg_m3[a]);
  }
  if (comm_) {
    std::array<double, 3> sums = {e.kinetic_J, e.potential_J, e.internal_J};
    comm_->sum(sums);
    e.kinetic_J = sums[0];
    e.potential_J = sums[1];
    e.internal_J = sums[2];
  }
  e.wall_work_J = wall_work_J_;
  e.dissipated_J =
      wall_work_J_ - (e.kinetic_J + e.potential_J + e.internal_J - initial_mechanical_J_);
  return e;
}

std::vector<double> SphSystem::sample_pressure_Pa(const std::vector<Vec3>& points_m) const {
  std::vector<double> out(points_m.size(), 0.0);
  const std::size_t nf = fluid_.size();
  with_kernel(settings_.kernel, settings_.h_m(), settings_.dimension, [&](const auto& kernel) {
    const double support2 = kernel.support() * kernel.support();
    for (std::size_t i = 0; i < points_m.size(); ++i) {
      Vec3 p = points_m[i];
      // Over ranks each point is the owner's of its slab (the fluid near it is held there).
      if (comm_ && slabs_.owner(p[axis_]) != comm_->rank()) continue;
      if (settings_.dimension == 2) p[2] = 0.0;
      double sum_w = 0.0, sum_p = 0.0;
      bins_.for_each_near(p, [&](Index j) {
        if (static_cast<std::size_t>(j) >= nf) return;
        Vec3 q = fluid_.position_m[j];
        if (settings_.dimension == 2) q[2] = 0.0;
        const double r2 = bins_.separation(p, q).squaredNorm();
        if (r2 >= support2) return;
        const double vw = fluid_.mass_kg[j] / fluid_.density_kg_m3[j] * kernel.value(std::sqrt(r2));
        sum_w += vw;
        sum_p += vw * fluid_.pressure_Pa[j];
      });
      out[i] = sum_w > 0.0 ? sum_p / sum_w : 0.0;
    }
  });
  if (comm_) comm_->sum(std::span<double>(out));
  return out;
}

SphState SphSystem::state() const {
  SphState s;
  s.fluid = fluid_;
  s.wall_position = walls_.position_m;
  s.wall_velocity = walls_.velocity_m_s;
  s.wall_acceleration = walls_.acceleration_m_s2;
  s.wall_no_slip = walls_.no_slip_velocity_m_s;
  s.wall_force = walls_.force_N;
  s.wall_pressure = walls_.pressure_Pa;
  s.wall_density = walls_.density_kg_m3;
  s.ff_start = ff_start_;
  s.ff = ff_;
  s.fw_start = fw_start_;
  s.fw = fw_;
  s.wf_start = wf_start_;
  s.wf = wf_;
  s.fluid_at_build = fluid_at_build_;
  s.wall_at_build = wall_at_build_;
  s.shift = shift_;
  s.guard = guard_;
  s.wall_corrections = wall_corrections_;
  s.density_holds = density_holds_;
  s.steps = steps_;
  s.rebuilds = rebuilds_;
  s.wall_work_J = wall_work_J_;
  s.wall_power_W = wall_power_W_;
  s.initial_mechanical_J = initial_mechanical_J_;
  if (comm_) {
    s.ranks = comm_->size();
    s.axis = axis_;
    s.slab_cuts_m = slabs_.cuts_m();
    s.owned = owned_;
    s.ghost_send = ghost_send_;
    s.ghost_recv = ghost_recv_;
    s.global_particles = global_particles_;
  }
  return s;
}

void SphSystem::restore(SphState s) {
  const int ranks = comm_ ? comm_->size() : 1;
  if (s.ranks != ranks)
    throw Error(fmt::format(
        "checkpoint does not fit this run: its pulp was spread over {} ranks, this run has {} "
        "(resume on the same number of ranks)",
        s.ranks, ranks));
  // Over ranks a rank holds its own particles and its ghosts: their number is the checkpoint's.
  const std::size_t nf = comm_ ? s.fluid.size() : fluid_.size(), nw = walls_.size();
  if (comm_) {
    bool fits = s.axis == axis_ && s.slab_cuts_m == slabs_.cuts_m() && s.owned.size() == nf &&
                s.ghost_send.size() == static_cast<std::size_t>(ranks) &&
                s.ghost_recv.size() == static_cast<std::size_t>(ranks) &&
                s.global_particles == global_particles_ && s.fluid.id.size() == nf;
    for (const auto* lists : {&s.ghost_send, &s.ghost_recv})
      for (const auto& list : *lists)
        for (const Index a : list) fits = fits && a >= 0 && static_cast<std::size_t>(a) < nf;
    if (!fits)
      throw Error(
          "checkpoint does not fit this run: its pulp's slabs, particle count or ghost lists "
          "are not this run's");
  }
  if (s.fluid.size() != nf || s.wall_position.size() != nw || s.ff_start.size() != nf + 1 ||
      s.fw_start.size() != nf + 1 || s.wf_start.size() != nw + 1 || s.shift.size() != nf ||
      s.fluid_at_build.size() != nf || s.wall_at_build.size() != nw)
    throw Error(
        fmt::format("checkpoint does not fit this scenario: it holds {} pulp and {} "
                    "boundary particles, the scenario builds {} and {}",
                    s.fluid.size(), s.wall_position.size(), nf, nw));
  fluid_ = std::move(s.fluid);
  walls_.position_m = std::move(s.wall_position);
  walls_.velocity_m_s = std::move(s.wall_velocity);
  walls_.acceleration_m_s2 = std::move(s.wall_acceleration);
  walls_.no_slip_velocity_m_s = std::move(s.wall_no_slip);
  walls_.force_N = std::move(s.wall_force);
  walls_.pressure_Pa = std::move(s.wall_pressure);
  walls_.density_kg_m3 = std::move(s.wall_density);
  ff_start_ = std::move(s.ff_start);
  ff_ = std::move(s.ff);
  fw_start_ = std::move(s.fw_start);
  fw_ = std::move(s.fw);
  wf_start_ = std::move(s.wf_start);
  wf_ = std::move(s.wf);
  transpose_wall_lists();  // and the pair slots (the restored lists are these)
  plan_pair_chunks();
  fluid_at_build_ = std::move(s.fluid_at_build);
  wall_at_build_ = std::move(s.wall_at_build);
  shift_ = std::move(s.shift);
  for (const WallGuardLoad& g : s.guard)
    if (g.surface < 0 || static_cast<std::size_t>(g.surface) >= surfaces_.size() ||
        g.triangle < 0 ||
        static_cast<std::size_t>(g.triangle) >= surfaces_[g.surface]->triangles.size())
      throw Error(
          "checkpoint does not fit this scenario: a wall correction refers to a surface "
          "or triangle that does not exist");
  guard_ = std::move(s.guard);
  wall_corrections_ = s.wall_corrections;
  density_holds_ = s.density_holds;
  steps_ = s.steps;
  rebuilds_ = s.rebuilds;
  wall_work_J_ = s.wall_work_J;
  wall_power_W_ = s.wall_power_W;
  initial_mechanical_J_ = s.initial_mechanical_J;
  if (comm_) {
    owned_ = std::move(s.owned);
    owned_count_ = static_cast<std::size_t>(std::count(owned_.begin(), owned_.end(), 1));
    ghost_send_ = std::move(s.ghost_send);
    ghost_recv_ = std::move(s.ghost_recv);
  }
  // The bins serve probes and the next rebuild; bin the restored positions as they were built.
  bins_.build(fluid_at_build_, {});
  book_loads();
}

}  // namespace millsim::sph
