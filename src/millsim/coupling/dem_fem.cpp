#include "millsim/coupling/dem_fem.hpp"

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "millsim/core/constants.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/core/rotation.hpp"
#include "millsim/dem/impact_energy.hpp"
#include "millsim/dem/surface_contacts.hpp"
#include "millsim/dem/wall_contact.hpp"

namespace millsim::coupling {

namespace {

// Nodes may move this fraction of the largest ball radius away from where the search grid saw
// them before it is rebuilt (a steel lining moves micrometres, a rubber lifter millimetres).
constexpr double kGridAllowanceFraction = 0.5;

}  // namespace

std::array<Vec3, 3> couple_to_nodes(const std::array<Vec3, 3>& p, const Vec3& moment_Nm) {
  // Stationarity of ½ Σ |f_i|² under Σ f_i = 0 and Σ r_i × f_i = M (r_i from the centroid) gives
  // f_i = ω × r_i, a rigid-rotation field, with J ω = M for J = Σ (|r_i|² I − r_i r_iᵀ), the
  // points' second-moment tensor (positive definite for a triangle that is not degenerate).
  const Vec3 c = (p[0] + p[1] + p[2]) / 3.0;
  std::array<Vec3, 3> r;
  Mat3 J = Mat3::Zero();
  for (int i = 0; i < 3; ++i) {
    r[i] = p[i] - c;
    J += r[i].squaredNorm() * Mat3::Identity() - r[i] * r[i].transpose();
  }
  const Vec3 omega = J.ldlt().solve(moment_Nm);
  return {omega.cross(r[0]), omega.cross(r[1]), omega.cross(r[2])};
}

DemFemContact::DemFemContact(std::vector<dem::PairLaw> laws, std::vector<std::uint8_t> triangle_law,
                             const geometry::Surface& surface, std::size_t balls,
                             double max_radius_m, DemFemSettings settings)
    : laws_(std::move(laws)),
      triangle_law_(std::move(triangle_law)),
      settings_(settings),
      triangles_(surface.triangles),
      max_radius_m_(max_radius_m) {
  if (!(max_radius_m > 0.0)) throw Error("DEM-FEM contact: the ball radius must be positive");
  if (laws_.empty()) throw Error("DEM-FEM contact: no contact law");
  if (triangle_law_.empty()) triangle_law_.assign(triangles_.size(), 0);
  if (triangle_law_.size() != triangles_.size())
    throw Error("DEM-FEM contact: one contact law per surface triangle expected");
  for (std::uint8_t l : triangle_law_)
    if (l >= laws_.size()) throw Error("DEM-FEM contact: a triangle names no contact law");
  for (const dem::PairLaw& law : laws_) weights_.push_back(dem::stability_weights(law));
  allowance_m_ = kGridAllowanceFraction * max_radius_m_;
  merge_cos_ = std::cos(settings_.merge_angle_deg * kRadPerDeg);
  resize_per_ball(balls);
  grid_mesh_.name = surface.name;
  grid_mesh_.triangles = triangles_;
  rebuild_grid(surface.nodes_m);
}

void DemFemContact::resize_per_ball(std::size_t n) {
  for (int buf = 0; buf < 2; ++buf) {
    slots_[buf].assign(n, {});
    count_[buf].assign(n, 0);
  }
  for (auto* v : {&elastic_, &overlap_ratio_, &omega2_, &work_scratch_, &dissipated_normal_,
                  &dissipated_tangential_, &dissipated_rolling_})
    v->assign(n, 0.0);
}

void DemFemContact::distribute(const Comm& comm) {
  if (comm_) throw Error("DEM-FEM contact: already distributed");
  comm_ = &comm;
}

void DemFemContact::follow(const dem::DemSystem& dem) {
  if (!comm_ || !dem.distributed()) return;
  const std::size_t n = dem.balls().size();
  std::vector<Index> gid(n);
  std::vector<std::uint8_t> owned(n);
  for (std::size_t b = 0; b < n; ++b) {
    gid[b] = dem.global_id(b);
    owned[b] = dem.is_owned(b) ? 1 : 0;
  }
  const int me = comm_->rank();
  // Balls change rank, and ghosts come and go, only at the DEM's neighbour-list rebuilds, which
  // every rank makes at the same step.
  if (dem.neighbour_rebuilds() == followed_rebuilds_) {
    if (gid != gid_ || owned != owned_)
      throw Error(fmt::format(
          "DEM-FEM contact rank {}: the DEM's balls changed without a neighbour-list rebuild", me));
    return;
  }
  followed_rebuilds_ = dem.neighbour_rebuilds();
  if (!following_) {  // the first call: the contact is as built, without contacts
    following_ = true;
    resize_per_ball(n);
    gid_ = std::move(gid);
    owned_ = std::move(owned);
    return;
  }
  const auto index_of = [&](Index g) -> std::ptrdiff_t {
    const auto it = std::lower_bound(gid.begin(), gid.end(), g);
    return it != gid.end() && *it == g ? it - gid.begin() : -1;
  };
  const int cur = buffer_;
  std::vector<std::array<DemFemSlot, kMaxContacts>> slots(n);
  std::vector<std::uint8_t> count(n, 0), filled(n, 0);
  std::vector<double> elastic(n, 0.0), normal(n, 0.0), tangential(n, 0.0), rolling(n, 0.0);
  // Balls owned here before stay, or leave with their state for every other rank to pick up
  // (the new owner is the one that owns the ball now and did not before).
  Bytes leaving;
  for (std::size_t b = 0; b < gid_.size(); ++b) {
    if (!owned_[b]) continue;
    const std::ptrdiff_t k = index_of(gid_[b]);
    if (k >= 0 && owned[static_cast<std::size_t>(k)]) {
      const auto j = static_cast<std::size_t>(k);
      slots[j] = slots_[cur][b];
      count[j] = count_[cur][b];
      elastic[j] = elastic_[b];
      normal[j] = dissipated_normal_[b];
      tangential[j] = dissipated_tangential_[b];
      rolling[j] = dissipated_rolling_[b];
      filled[j] = 1;
      continue;
    }
    put_bits(leaving, gid_[b]);
    put_bits(leaving, count_[cur][b]);
    for (int c = 0; c < count_[cur][b]; ++c) put_bits(leaving, slots_[cur][b][c]);
    for (double x :
         {elastic_[b], dissipated_normal_[b], dissipated_tangential_[b], dissipated_rolling_[b]})
      put_bits(leaving, x);
  }
  const std::vector<Bytes> to(static_cast<std::size_t>(comm_->size()), leaving);
  std::vector<Bytes> from;
  comm_->exchange(to, from);
  for (int r = 0; r < comm_->size(); ++r) {
    if (r == me) continue;
    BitReader rd(from[static_cast<std::size_t>(r)]);
    while (!rd.done()) {
      const auto g = rd.get<Index>();
      const auto c = rd.get<std::uint8_t>();
      if (c > kMaxContacts)
        throw Error(fmt::format("DEM-FEM contact rank {}: {} contacts of ball {} from rank {}", me,
                                c, g, r));
      std::array<DemFemSlot, kMaxContacts> sl{};
      for (int i = 0; i < c; ++i) rd.get(sl[static_cast<std::size_t>(i)]);
      double e[4];
      for (double& x : e) rd.get(x);
      const std::ptrdiff_t k = index_of(g);
      if (k < 0 || !owned[static_cast<std::size_t>(k)]) continue;  // another rank's now
      const auto j = static_cast<std::size_t>(k);
      if (filled[j])
        throw Error(fmt::format("DEM-FEM contact rank {}: two contact states for ball {}", me, g));
      slots[j] = sl;
      count[j] = c;
      elastic[j] = e[0];
      normal[j] = e[1];
      tangential[j] = e[2];
      rolling[j] = e[3];
      filled[j] = 1;
    }
  }
  for (std::size_t j = 0; j < n; ++j)
    if (owned[j] && !filled[j])
      throw Error(fmt::format(
          "DEM-FEM contact rank {}: ball {} came to this rank without its contact state", me,
          gid[j]));
  resize_per_ball(n);
  slots_[cur] = std::move(slots);
  count_[cur] = std::move(count);
  elastic_ = std::move(elastic);
  dissipated_normal_ = std::move(normal);
  dissipated_tangential_ = std::move(tangential);
  dissipated_rolling_ = std::move(rolling);
  gid_ = std::move(gid);
  owned_ = std::move(owned);
}

void DemFemContact::evaluate(const dem::DemSystem& dem, geometry::Surface& surface,
                             double frame_angle_rad, double frame_omega_rad_s, double dt_s,
                             std::vector<Vec3>& ball_force_N, std::vector<Vec3>& ball_torque_Nm) {
  follow(dem);
  evaluate(dem.balls(), surface, frame_angle_rad, frame_omega_rad_s, dt_s, ball_force_N,
           ball_torque_Nm);
}

void DemFemContact::rebuild_grid(const std::vector<Vec3>& body_nodes) {
  grid_mesh_.nodes_m = body_nodes;
  // Cells of one radius that list every triangle within reach of a ball touching it from
  // anywhere in the cell, while the nodes stay within the allowance.
  const double reach = max_radius_m_ + allowance_m_;
  grid_ = spatial::TriangleGrid({&grid_mesh_}, reach, max_radius_m_);
}

void DemFemContact::evaluate(const dem::Balls& balls, geometry::Surface& surface,
                             double frame_angle_rad, double frame_omega_rad_s, double dt_s,
                             std::vector<Vec3>& ball_force_N, std::vector<Vec3>& ball_torque_Nm) {
  const std::size_t n = balls.size();
  const std::size_t nn = surface.node_count();
  if (surface.forces_N.size() != nn) surface.forces_N.assign(nn, Vec3::Zero());
  const Mat3 rot = rotation_z(frame_angle_rad);
  const Mat3 rot_t = rot.transpose();
  frame_omega_rad_s_ = frame_omega_rad_s;

  // The surface in its own frame, and the triangles' normals there.
  body_nodes_.resize(nn);
  parallel_for(nn, [&](std::size_t i) { body_nodes_[i] = rot_t * surface.nodes_m[i]; });
  double moved2 = 0.0;
  for (std::size_t i = 0; i < nn; ++i)
    moved2 = std::max(moved2, (body_nodes_[i] - grid_mesh_.nodes_m[i]).squaredNorm());
  if (!(moved2 < allowance_m_ * allowance_m_)) {
    if (!std::isfinite(moved2))
      throw InstabilityError(
          "DEM-FEM contact: the structure surface has non-finite node positions");
    rebuild_grid(body_nodes_);
  }
  triangle_normal_.resize(triangles_.size());
  parallel_for(triangles_.size(), [&](std::size_t t) {
    const auto& tri = triangles_[t];
    const Vec3 a = body_nodes_[tri[0]];
    const Vec3 nrm = (body_nodes_[tri[1]] - a).cross(body_nodes_[tri[2]] - a);
    const double len = nrm.norm();
    triangle_normal_[t] = len > 0.0 ? Vec3(nrm / len) : Vec3::Zero();
  });

  buffer_ ^= 1;
  ball_force_N.resize(n);
  ball_torque_Nm.resize(n);
  const Vec3 omega_frame = frame_omega_rad_s * Vec3::UnitZ();
  if (comm_ && !owned_.empty() && owned_.size() != n)
    throw Error(fmt::format("DEM-FEM contact rank {}: {} balls, the contact follows {}",
                            comm_->rank(), n, owned_.size()));
  parallel_for(n, [&](std::size_t b) {
    ball_force_N[b].setZero();
    ball_torque_Nm[b].setZero();
    if (!owned_.empty() && !owned_[b]) {  // a ghost: its owner evaluates it
      count_[buffer_][b] = 0;
      elastic_[b] = overlap_ratio_[b] = omega2_[b] = 0.0;
      return;
    }
    ball_contacts(b, balls, surface, rot, omega_frame, dt_s);
    const auto& slots = slots_[buffer_][b];
    for (int c = 0; c < count_[buffer_][b]; ++c) {
      const DemFemSlot& s = slots[c];
      ball_force_N[b] += s.force_N;
      ball_torque_Nm[b] +=
          (s.wall.point_lab - balls.position_m[b]).cross(s.force_N) + s.rolling_torque_Nm;
    }
  });

  reapply_loads(surface);
  max_overlap_fraction_ = 0.0;
  for (double r : overlap_ratio_) max_overlap_fraction_ = std::max(max_overlap_fraction_, r);
  if (comm_) max_overlap_fraction_ = comm_->max(max_overlap_fraction_);

  // Stops with a diagnosis, in ball order, as DemSystem does for its own contacts.
  const double limit = settings_.stability_fraction * 2.0;
  for (std::size_t b = 0; b < n; ++b) {
    if (count_[buffer_][b] == 0) continue;
    if (!(overlap_ratio_[b] <= settings_.max_overlap_fraction))
      throw InstabilityError(fmt::format(
          "overlap beyond the safe fraction: ball {} overlaps the FE structure surface by {:.3g} "
          "of its radius (limit {{dem.max_overlap_fraction}} = {}): the impact was too fast for "
          "the contact stiffness and time step; reduce {{dem.dt_fraction}}",
          gid_.empty() ? static_cast<Index>(b) : gid_[b], overlap_ratio_[b],
          settings_.max_overlap_fraction));
    if (!(dt_s * dt_s * omega2_[b] <= limit * limit)) {
      const double omega = std::sqrt(omega2_[b]);
      throw InstabilityError(fmt::format(
          "time step beyond the stability limit: a contact of ball {} with the FE structure is so "
          "stiff (effective omega = {:.4g} rad/s) that velocity Verlet needs dt < {:.4g} s; the "
          "run "
          "stops above {} of that and dt is {:.4g} s: raise {{dem.reference_speed_m_s}} or reduce "
          "{{dem.dt_fraction}}",
          gid_.empty() ? static_cast<Index>(b) : gid_[b], omega, 2.0 / omega,
          settings_.stability_fraction, dt_s));
    }
  }
}

void DemFemContact::reapply_loads(geometry::Surface& surface) {
  // Reactions to the nodes and the reductions: serial, in ball order (thread-count independent).
  const std::size_t n = count_[buffer_].size();
  if (surface.forces_N.size() != surface.node_count())
    surface.forces_N.assign(surface.node_count(), Vec3::Zero());
  double torque = 0.0;
  Vec3 force = Vec3::Zero();
  std::size_t contacts = 0;
  impacts_J_.clear();
  wear_.clear();
  for (std::size_t b = 0; b < n; ++b) {
    const int count = count_[buffer_][b];
    if (count == 0) continue;
    contacts += static_cast<std::size_t>(count);
    for (int c = 0; c < count; ++c) {
      const DemFemSlot& s = slots_[buffer_][b][c];
      torque += s.wall.point_lab.cross(s.force_N)[2] + s.rolling_torque_Nm[2];
      if (s.wall.impact_J > 0.0) impacts_J_.push_back(s.wall.impact_J);
      if (s.wall.wear_m3 != 0.0 && settings_.wear.on())
        wear_.push_back({0, s.wall.triangle, s.wall.point_body, s.wall.wear_m3});
      force -= s.force_N;
      std::array<Vec3, 3> couple{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
      if (s.rolling_torque_Nm.squaredNorm() > 0.0)
        couple = couple_to_nodes(
            {surface.nodes_m[s.nodes[0]], surface.nodes_m[s.nodes[1]], surface.nodes_m[s.nodes[2]]},
            -s.rolling_torque_Nm);
      for (int k = 0; k < 3; ++k)
        surface.forces_N[s.nodes[k]] += -s.weights[k] * s.force_N + couple[k];
    }
  }
  if (comm_) {
    std::array<double, 5> sums = {static_cast<double>(contacts), torque, force[0], force[1],
                                  force[2]};
    comm_->sum(sums);
    contacts = static_cast<std::size_t>(std::llround(sums[0]));
    torque = sums[1];
    force = Vec3(sums[2], sums[3], sums[4]);
  }
  contacts_ = contacts;
  drive_torque_Nm_ = torque;
  force_on_surface_N_ = force;
}

void DemFemContact::ball_contacts(std::size_t b, const dem::Balls& balls,
                                  const geometry::Surface& surface, const Mat3& rot,
                                  const Vec3& omega_frame, double dt_s) {
  elastic_[b] = 0.0;
  overlap_ratio_[b] = 0.0;
  omega2_[b] = 0.0;
  count_[buffer_][b] = 0;
  const Vec3& x_lab = balls.position_m[b];
  const Vec3 x = rot.transpose() * x_lab;
  const double radius = balls.radius_m[b];
  // Last evaluation's contacts are in the other buffer: read them there, write this one's here.
  const dem::SurfaceScan scan = dem::surface_contacts(
      dem::NodeTriangles(grid_, triangles_, body_nodes_, triangle_normal_), x, radius, merge_cos_,
      slots_[buffer_ ^ 1][b], count_[buffer_ ^ 1][b], slots_[buffer_][b],
      [](auto& slot) -> auto& { return slot.wall; },
      [&](const dem::WallCandidate& c, DemFemSlot& slot, bool inherited) {
        const auto& tri = triangles_[c.triangle];
        slot.nodes = {tri[0], tri[1], tri[2]};
        slot.weights = dem::barycentric(c.point, body_nodes_[tri[0]], body_nodes_[tri[1]],
                                        body_nodes_[tri[2]]);
        const Vec3 nrm = rot * c.normal;
        const Vec3 p = rot * c.point;
        const Vec3 branch = p - x_lab;
        Vec3 v_wall = Vec3::Zero();
        for (int k = 0; k < 3; ++k) v_wall += slot.weights[k] * surface.velocities_m_s[tri[k]];
        const dem::ContactKinematics kin{
            nrm,
            c.overlap_m,
            balls.velocity_m_s[b] + balls.omega_rad_s[b].cross(branch) - v_wall,
            balls.omega_rad_s[b] - omega_frame,
            radius,
            balls.mass_kg[b]};
        slot.wall.impact_J = inherited ? 0.0 : dem::impact_energy_J(kin);
        const std::uint8_t law = triangle_law_[c.triangle];
        const dem::ContactResult r =
            dem::evaluate_contact(laws_[law], kin, slot.wall.history, dt_s);
        slot.force_N = r.force_N;
        slot.rolling_torque_Nm = r.rolling_torque_Nm;
        slot.wall_velocity_m_s = v_wall;
        slot.wall.work = r.work;
        slot.wall.point_lab = p;
        slot.wall.triangle = c.triangle;
        if (settings_.wear.on())
          slot.wall.wear_m3 = dem::contact_wear_m3(
              settings_.wear,
              {nrm, kin.velocity_rel_m_s, balls.velocity_m_s[b] - v_wall, r.normal_force_N,
               r.force_N.norm(), balls.mass_kg[b], !inherited},
              dt_s);
        elastic_[b] += r.elastic_energy_J;
        overlap_ratio_[b] = std::max(overlap_ratio_[b], c.overlap_m / radius);
        const dem::StabilityWeights& w = weights_[law];
        omega2_[b] = std::max(omega2_[b], std::max(w.normal * r.normal_stiffness_N_m,
                                                   w.tangential * r.tangential_stiffness_N_m) /
                                              kin.m_eff_kg);
      },
      dissipated_tangential_[b], dissipated_rolling_[b]);
  count_[buffer_][b] = static_cast<std::uint8_t>(scan.contacts);
}

void DemFemContact::book_step(const dem::Balls& balls, double dt_s) {
  const Vec3 omega_frame = frame_omega_rad_s_ * Vec3::UnitZ();
  std::vector<double>& work = work_scratch_;
  parallel_for(balls.size(), [&](std::size_t b) {
    work[b] = 0.0;
    const Vec3& v = balls.velocity_m_s[b];
    const Vec3& w = balls.omega_rad_s[b];
    for (int c = 0; c < count_[buffer_][b]; ++c) {
      const DemFemSlot& s = slots_[buffer_][b][c];
      const Vec3 v_rel = v + w.cross(s.wall.point_lab - balls.position_m[b]) - s.wall_velocity_m_s;
      const dem::ContactDissipation d =
          dem::contact_dissipation(s.wall.work, v_rel, w - omega_frame, dt_s);
      dissipated_normal_[b] += d.normal_J;
      dissipated_tangential_[b] += d.tangential_J;
      dissipated_rolling_[b] += d.rolling_J;
      work[b] += (s.force_N.dot(s.wall_velocity_m_s) + s.rolling_torque_Nm.dot(omega_frame)) * dt_s;
    }
  });
  for (double x : work) work_on_balls_J_ += x;
}

DemFemEnergy DemFemContact::energy() const {
  DemFemEnergy e;
  for (std::size_t b = 0; b < elastic_.size(); ++b) {
    e.elastic_J += elastic_[b];
    e.dissipated_normal_J += dissipated_normal_[b];
    e.dissipated_tangential_J += dissipated_tangential_[b];
    e.dissipated_rolling_J += dissipated_rolling_[b];
  }
  e.work_on_balls_J = work_on_balls_J_;
  if (comm_) {
    std::array<double, 5> sums = {e.elastic_J, e.dissipated_normal_J, e.dissipated_tangential_J,
                                  e.dissipated_rolling_J, e.work_on_balls_J};
    comm_->sum(sums);
    e = {sums[0], sums[1], sums[2], sums[3], sums[4]};
  }
  return e;
}

DemFemState DemFemContact::state() const {
  DemFemState s;
  const std::size_t n = count_[buffer_].size();
  s.slots.reserve(n * kMaxContacts);
  for (std::size_t b = 0; b < n; ++b)
    for (const DemFemSlot& slot : slots_[buffer_][b]) s.slots.push_back(slot);
  s.count = count_[buffer_];
  s.elastic = elastic_;
  s.dissipated_normal = dissipated_normal_;
  s.dissipated_tangential = dissipated_tangential_;
  s.dissipated_rolling = dissipated_rolling_;
  s.work_on_balls_J = work_on_balls_J_;
  s.gid = gid_;
  s.owned = owned_;
  return s;
}

void DemFemContact::restore(DemFemState s) {
  // Over ranks the state is this rank's at the checkpoint (its balls then; the next evaluation
  // follows the DEM from there).
  const std::size_t n = comm_ ? s.count.size() : count_[buffer_].size();
  if (comm_ != nullptr ? (s.gid.size() != n || s.owned.size() != n) : !s.gid.empty())
    throw Error(
        "the checkpoint does not belong to this run: its DEM-FEM contacts were spread over "
        "another number of ranks");
  if (comm_) {
    resize_per_ball(n);
    gid_ = std::move(s.gid);
    owned_ = std::move(s.owned);
    followed_rebuilds_ = -1;
    following_ = true;
  }
  if (s.count.size() != n || s.slots.size() != n * kMaxContacts ||
      s.dissipated_normal.size() != n || s.dissipated_tangential.size() != n ||
      s.dissipated_rolling.size() != n || s.elastic.size() != n)
    throw Error(
        "the checkpoint does not belong to this scenario: its DEM-FEM contacts are for another "
        "charge");
  for (std::size_t b = 0; b < n; ++b)
    for (int c = 0; c < kMaxContacts; ++c) slots_[buffer_][b][c] = s.slots[b * kMaxContacts + c];
  count_[buffer_] = std::move(s.count);
  elastic_ = std::move(s.elastic);
  dissipated_normal_ = std::move(s.dissipated_normal);
  dissipated_tangential_ = std::move(s.dissipated_tangential);
  dissipated_rolling_ = std::move(s.dissipated_rolling);
  work_on_balls_J_ = s.work_on_balls_J;
}

}  // namespace millsim::coupling
