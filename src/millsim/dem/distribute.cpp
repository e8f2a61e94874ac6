// DemSystem over several ranks: slabs along z, migration of balls with their contact histories,
// ghosts within contact reach of each slab (docs/parallel.md; the method in system.hpp,
// distribute()).
#include <fmt/format.h>

#include <algorithm>
#include <numeric>

#include "millsim/core/error.hpp"
#include "millsim/core/slab_exchange.hpp"
#include "millsim/dem/system.hpp"

namespace millsim::dem {

namespace {

// One ball as it travels between ranks or is rebuilt into the local arrays.
struct BallRecord {
  Index gid = 0;
  std::uint8_t owned = 0;
  Vec3 x = Vec3::Zero(), v = Vec3::Zero(), w = Vec3::Zero(), f = Vec3::Zero(), t = Vec3::Zero();
  double radius = 0.0, mass = 0.0, inertia = 0.0;
  double dn = 0.0, dtan = 0.0, dr = 0.0;  // dissipation ledgers
  std::uint8_t slots = 0;
  std::array<WallSlot, DemSystem::kMaxWallContacts> slot{};
};

// What a ghost needs for the pair contacts it is in: identity, motion and inertia.
void put_ghost(Bytes& out, const BallRecord& r) {
  put_bits(out, r.gid);
  put_bits(out, r.x);
  put_bits(out, r.v);
  put_bits(out, r.w);
  put_bits(out, r.radius);
  put_bits(out, r.mass);
  put_bits(out, r.inertia);
}

BallRecord get_ghost(BitReader& rd) {
  BallRecord g;
  rd.get(g.gid);
  rd.get(g.x);
  rd.get(g.v);
  rd.get(g.w);
  rd.get(g.radius);
  rd.get(g.mass);
  rd.get(g.inertia);
  return g;
}

}  // namespace

void DemSystem::distribute(const Comm& comm, Slabs slabs) {
  if (comm_) throw Error("DEM: the system is already distributed");
  if (slabs.ranks() != comm.size())
    throw Error(fmt::format("DEM: {} slabs for {} ranks", slabs.ranks(), comm.size()));
  if (!start_.empty()) throw Error("DEM: distribute() must come before initialise()");
  comm_ = &comm;
  slabs_ = std::move(slabs);
  // Every rank holds the whole charge here, so max_radius_m_ is the global largest radius.
  halo_m_ = halo_m();
  charge_radius_m_ = balls_.radius_m;
  charge_mass_kg_ = balls_.mass_kg;
  list_gid_.clear();
  // Each rank keeps the balls of its slab; the others are dropped here, and come back as ghosts.
  for (std::size_t b = 0; b < balls_.size(); ++b)
    owned_[b] = slabs_.owner(balls_.position_m[b].z()) == comm.rank() ? 1 : 0;
  redistribute(/*rebuild=*/false);  // initialise() builds the first neighbour list
}

void DemSystem::redistribute(bool rebuild) {
  const int ranks = comm_->size(), me = comm_->rank();
  const std::size_t n = balls_.size();
  const int buf = wall_buffer_;  // the last evaluation's wall contacts

  auto record_of = [&](std::size_t b) {
    BallRecord r;
    r.gid = gid_[b];
    r.owned = owned_[b];
    r.x = balls_.position_m[b];
    r.v = balls_.velocity_m_s[b];
    r.w = balls_.omega_rad_s[b];
    r.f = balls_.force_N[b];
    r.t = balls_.torque_Nm[b];
    r.radius = balls_.radius_m[b];
    r.mass = balls_.mass_kg[b];
    r.inertia = balls_.inertia_kg_m2[b];
    r.dn = dissipated_normal_[b];
    r.dtan = dissipated_tangential_[b];
    r.dr = dissipated_rolling_[b];
    r.slots = wall_slot_count_[buf][b];
    r.slot = wall_slots_[buf][b];
    return r;
  };

  // 1. Balls whose centre left this rank's slab go to the rank of their slab, with the histories
  // of the pairs they are in that this rank evaluated (the new rank may not have had the partner).
  std::vector<BallRecord> mine;
  std::vector<std::vector<std::pair<std::uint64_t, std::pair<ContactHistory, std::uint8_t>>>>
      pair_of_ball;
  if (!start_.empty()) {
    pair_of_ball.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      for (Index k = start_[i]; k < start_[i + 1]; ++k) {
        if (!pair_active_[k]) continue;
        const Index j = partner_[k];
        const auto entry = std::make_pair(pair_key(gid_[i], gid_[j]),
                                          std::make_pair(pair_history_[k], pair_active_[k]));
        pair_of_ball[i].push_back(entry);
        pair_of_ball[static_cast<std::size_t>(j)].push_back(entry);
      }
  }
  migrate_to_slabs(
      *comm_, slabs_, n, owned_, [&](std::size_t b) { return balls_.position_m[b].z(); },
      [&](std::size_t b) { mine.push_back(record_of(b)); },
      [&](Bytes& o, std::size_t b) {
        put_bits(o, record_of(b));
        const std::uint64_t pairs = pair_of_ball.empty() ? 0 : pair_of_ball[b].size();
        put_bits(o, pairs);
        for (std::uint64_t p = 0; p < pairs; ++p) put_bits(o, pair_of_ball[b][p]);
      },
      [&](BitReader& rd) {
        BallRecord rec = rd.get<BallRecord>();
        rec.owned = 1;
        mine.push_back(rec);
        const auto pairs = rd.get<std::uint64_t>();
        for (std::uint64_t p = 0; p < pairs; ++p) {
          const auto entry =
              rd.get<std::pair<std::uint64_t, std::pair<ContactHistory, std::uint8_t>>>();
          arrived_history_.insert(entry);
        }
      });

  // 2. Ghosts: each own ball goes to every other rank whose slab is within contact reach.
  std::vector<std::vector<Index>> send_gid(static_cast<std::size_t>(ranks));
  std::vector<std::vector<Index>> recv_gid(static_cast<std::size_t>(ranks));
  std::vector<BallRecord> all = std::move(mine);
  owned_count_ = all.size();
  send_ghosts(
      *comm_, slabs_, halo_m_, owned_count_, [&](std::size_t k) { return all[k].x.z(); },
      [&](Bytes& o, int r, std::size_t k) {
        put_ghost(o, all[k]);
        send_gid[static_cast<std::size_t>(r)].push_back(all[k].gid);
      },
      [&](int r, BitReader& rd) {
        BallRecord g = get_ghost(rd);
        g.owned = 0;
        recv_gid[static_cast<std::size_t>(r)].push_back(g.gid);
        all.push_back(g);
      });

  // 3. Everything held here in increasing global number: pairs are then oriented and summed as
  // on one rank.
  std::sort(all.begin(), all.end(),
            [](const BallRecord& a, const BallRecord& b) { return a.gid < b.gid; });
  const std::size_t m = all.size();
  Balls nb;
  nb.position_m.resize(m);
  nb.velocity_m_s.resize(m);
  nb.omega_rad_s.resize(m);
  nb.force_N.resize(m);
  nb.torque_Nm.resize(m);
  nb.radius_m.resize(m);
  nb.mass_kg.resize(m);
  nb.inertia_kg_m2.resize(m);
  gid_.resize(m);
  owned_.resize(m);
  dissipated_normal_.resize(m);
  dissipated_tangential_.resize(m);
  dissipated_rolling_.resize(m);
  for (int b2 = 0; b2 < 2; ++b2) {
    wall_slots_[b2].assign(m, {});
    wall_slot_count_[b2].assign(m, 0);
  }
  for (std::size_t b = 0; b < m; ++b) {
    const BallRecord& r = all[b];
    if (b > 0 && r.gid == all[b - 1].gid)
      throw Error(fmt::format("DEM rank {}: ball {} arrived twice", me, r.gid));
    gid_[b] = r.gid;
    owned_[b] = r.owned;
    nb.position_m[b] = r.x;
    nb.velocity_m_s[b] = r.v;
    nb.omega_rad_s[b] = r.w;
    nb.force_N[b] = r.f;
    nb.torque_Nm[b] = r.t;
    nb.radius_m[b] = r.radius;
    nb.mass_kg[b] = r.mass;
    nb.inertia_kg_m2[b] = r.inertia;
    dissipated_normal_[b] = r.dn;
    dissipated_tangential_[b] = r.dtan;
    dissipated_rolling_[b] = r.dr;
    wall_slot_count_[buf][b] = r.slots;
    wall_slots_[buf][b] = r.slot;
  }
  balls_ = std::move(nb);
  resize_per_ball(m);

  const auto local_of = [&](Index g) {
    const auto at = std::lower_bound(gid_.begin(), gid_.end(), g);
    if (at == gid_.end() || *at != g)
      throw Error(fmt::format("DEM rank {}: ball {} is not held here", me, g));
    return static_cast<Index>(at - gid_.begin());
  };
  ghost_send_.assign(static_cast<std::size_t>(ranks), {});
  ghost_recv_.assign(static_cast<std::size_t>(ranks), {});
  for (int r = 0; r < ranks; ++r) {
    for (Index g : send_gid[static_cast<std::size_t>(r)])
      ghost_send_[static_cast<std::size_t>(r)].push_back(local_of(g));
    for (Index g : recv_gid[static_cast<std::size_t>(r)])
      ghost_recv_[static_cast<std::size_t>(r)].push_back(local_of(g));
  }
  // Every ball is owned by exactly one rank: the counts add up to the charge.
  global_balls_ = static_cast<std::size_t>(comm_->sum(static_cast<long long>(owned_count_)));
  if (rebuild) rebuild_neighbours();
}

void DemSystem::update_ghosts(bool positions) {
  // The buffers live from step to step: after the first steps nothing is allocated here.
  renew_ghosts(
      *comm_, ghost_send_, ghost_recv_, ghost_out_, ghost_in_, "DEM",
      [&](Bytes& o, Index b) {
        if (positions) put_bits(o, balls_.position_m[b]);
        put_bits(o, balls_.velocity_m_s[b]);
        put_bits(o, balls_.omega_rad_s[b]);
      },
      [&](BitReader& rd, Index b) {
        if (positions) rd.get(balls_.position_m[b]);
        rd.get(balls_.velocity_m_s[b]);
        rd.get(balls_.omega_rad_s[b]);
      });
}

Balls DemSystem::gather_balls(int root) const {
  if (!comm_ && by_number_.empty()) return balls_;
  if (!comm_) return balls_by_number();  // one rank in spatial order
  Bytes mine;
  for (std::size_t b = 0; b < balls_.size(); ++b) {
    if (!owned_[b]) continue;
    put_bits(mine, gid_[b]);
    put_bits(mine, balls_.position_m[b]);
    put_bits(mine, balls_.velocity_m_s[b]);
    put_bits(mine, balls_.omega_rad_s[b]);
    put_bits(mine, balls_.force_N[b]);
    put_bits(mine, balls_.torque_Nm[b]);
    put_bits(mine, balls_.radius_m[b]);
    put_bits(mine, balls_.mass_kg[b]);
    put_bits(mine, balls_.inertia_kg_m2[b]);
  }
  std::vector<Bytes> parts;
  if (root >= 0) {
    parts = comm_->gather(mine, root);
  } else {
    // To every rank: each sends its part to all.
    const std::vector<Bytes> to(static_cast<std::size_t>(comm_->size()), mine);
    comm_->exchange(to, parts);
  }
  Balls all;
  if (root >= 0 && comm_->rank() != root) return all;
  const std::size_t n = global_balls_;
  all.position_m.assign(n, Vec3::Zero());
  all.velocity_m_s.assign(n, Vec3::Zero());
  all.omega_rad_s.assign(n, Vec3::Zero());
  all.force_N.assign(n, Vec3::Zero());
  all.torque_Nm.assign(n, Vec3::Zero());
  all.radius_m.assign(n, 0.0);
  all.mass_kg.assign(n, 0.0);
  all.inertia_kg_m2.assign(n, 0.0);
  std::vector<std::uint8_t> seen(n, 0);
  for (const Bytes& part : parts) {
    BitReader rd(part);
    while (!rd.done()) {
      const auto g = rd.get<Index>();
      if (g < 0 || static_cast<std::size_t>(g) >= n || seen[static_cast<std::size_t>(g)])
        throw Error(fmt::format("DEM gather: ball {} is missing a unique owner", g));
      const auto b = static_cast<std::size_t>(g);
      seen[b] = 1;
      rd.get(all.position_m[b]);
      rd.get(all.velocity_m_s[b]);
      rd.get(all.omega_rad_s[b]);
      rd.get(all.force_N[b]);
      rd.get(all.torque_Nm[b]);
      rd.get(all.radius_m[b]);
      rd.get(all.mass_kg[b]);
      rd.get(all.inertia_kg_m2[b]);
    }
  }
  return all;
}

}  // namespace millsim::dem
