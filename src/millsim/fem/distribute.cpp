// FeSystem over several ranks: elements by the slab of their reference centroid, nodes by the
// slab of their reference position, straddling elements' corner forces sent slot by slot to the
// nodes' owners, and the owners' new node states to the ranks that need them (docs/parallel.md; the
// method in system.hpp, distribute()).
#include <fmt/format.h>

#include <algorithm>
#include <span>

#include "millsim/core/error.hpp"
#include "millsim/fem/system.hpp"

namespace millsim::fem {

void FeSystem::distribute(const Comm& comm, Slabs slabs, int axis, double halo_m) {
  if (comm_) throw Error("FE: the structure is already distributed");
  if (slabs.ranks() != comm.size())
    throw Error(fmt::format("FE: {} slabs for {} ranks", slabs.ranks(), comm.size()));
  if (axis < 0 || axis > 2) throw Error(fmt::format("FE: slab axis {} is not an axis", axis));
  if (steps_ != 0) throw Error("FE: distribute() must come before the first step");
  comm_ = &comm;
  slabs_ = std::move(slabs);
  const int ranks = comm.size(), me = comm.rank();
  const std::size_t nh = mesh_.hexes.size(), nn = mesh_.node_count(), ne = element_count();
  // Owners, from the reference configuration (the same on every rank, and for the whole run: the
  // structure turns about the axis and deforms little along it).
  std::vector<int> node_owner(nn);
  for (std::size_t n = 0; n < nn; ++n) node_owner[n] = slabs_.owner(mesh_.nodes_m[n][axis]);
  std::vector<int> element_owner(ne);
  for (std::size_t e = 0; e < ne; ++e) {
    int count = 0;
    const std::array<Index, 8> nodes = element_nodes(e, count);
    double c = 0.0;
    for (int a = 0; a < count; ++a) c += mesh_.nodes_m[nodes[a]][axis];
    element_owner[e] = slabs_.owner(c / count);
  }
  node_owned_.assign(nn, 0);
  element_owned_.assign(ne, 0);
  owned_nodes_.clear();
  owned_elements_.clear();
  for (std::size_t n = 0; n < nn; ++n)
    if (node_owner[n] == me) {
      node_owned_[n] = 1;
      owned_nodes_.push_back(static_cast<Index>(n));
    }
  for (std::size_t e = 0; e < ne; ++e)
    if (element_owner[e] == me) {
      element_owned_[e] = 1;
      owned_elements_.push_back(static_cast<Index>(e));
    }

  // The traffic, planned alike on every rank: slot s of element e on node n goes from e's owner
  // to n's owner; node n's state goes from its owner to every rank with an element on it or
  // holding it within the halo.
  const auto R = static_cast<std::size_t>(ranks);
  slot_send_.assign(R, {});
  slot_recv_.assign(R, {});
  node_send_.assign(R, {});
  node_recv_.assign(R, {});
  std::vector<std::vector<std::uint8_t>> needs(R, std::vector<std::uint8_t>(nn, 0));
  for (std::size_t e = 0; e < ne; ++e) {
    int count = 0;
    const std::array<Index, 8> nodes = element_nodes(e, count);
    const int p = element_owner[e];
    for (int a = 0; a < count; ++a) {
      const auto n = static_cast<std::size_t>(nodes[a]);
      needs[static_cast<std::size_t>(p)][n] = 1;
      const int q = node_owner[n];
      if (q == p) continue;
      const Index slot =
          e < nh ? static_cast<Index>(8 * e + static_cast<std::size_t>(a))
                 : static_cast<Index>(8 * nh + 4 * (e - nh) + static_cast<std::size_t>(a));
      if (p == me) slot_send_[static_cast<std::size_t>(q)].push_back(slot);
      if (q == me) slot_recv_[static_cast<std::size_t>(p)].push_back(slot);
    }
  }
  for (int r = 0; r < ranks; ++r)
    for (std::size_t n = 0; n < nn; ++n)
      if (slabs_.distance_m(r, mesh_.nodes_m[n][axis]) < halo_m)
        needs[static_cast<std::size_t>(r)][n] = 1;
  for (int r = 0; r < ranks; ++r) {
    std::sort(slot_send_[static_cast<std::size_t>(r)].begin(),
              slot_send_[static_cast<std::size_t>(r)].end());
    std::sort(slot_recv_[static_cast<std::size_t>(r)].begin(),
              slot_recv_[static_cast<std::size_t>(r)].end());
    if (r == me) continue;
    for (std::size_t n = 0; n < nn; ++n) {
      if (node_owner[n] == me && needs[static_cast<std::size_t>(r)][n])
        node_send_[static_cast<std::size_t>(r)].push_back(static_cast<Index>(n));
      if (node_owner[n] == r && needs[static_cast<std::size_t>(me)][n])
        node_recv_[static_cast<std::size_t>(r)].push_back(static_cast<Index>(n));
    }
  }
  // A coupling's loads on the surface nodes a rank holds go to their owners (the node-state
  // traffic's reverse).
  surface_send_.assign(R, {});
  surface_recv_.assign(R, {});
  for (std::size_t i = 0; i < surface_node_.size(); ++i) {
    const auto n = static_cast<std::size_t>(surface_node_[i]);
    const int q = node_owner[n];
    if (q != me && needs[static_cast<std::size_t>(me)][n])
      surface_send_[static_cast<std::size_t>(q)].push_back(static_cast<Index>(i));
    if (q == me)
      for (int r = 0; r < ranks; ++r)
        if (r != me && needs[static_cast<std::size_t>(r)][n])
          surface_recv_[static_cast<std::size_t>(r)].push_back(static_cast<Index>(i));
  }
  // Every element and node has one owner.
  const long long counts[2] = {static_cast<long long>(owned_elements_.size()),
                               static_cast<long long>(owned_nodes_.size())};
  long long total[2] = {counts[0], counts[1]};
  comm.sum(std::span<long long>(total, 2));
  if (static_cast<std::size_t>(total[0]) != ne || static_cast<std::size_t>(total[1]) != nn)
    throw Error(
        fmt::format("FE rank {}: {} elements and {} nodes owned over the ranks, of {} and {}", me,
                    total[0], total[1], ne, nn));
}

void FeSystem::send_slot_forces() {
  const int ranks = comm_->size(), me = comm_->rank();
  out_.resize(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) {
    Bytes& o = out_[static_cast<std::size_t>(r)];
    o.clear();
    if (r == me) continue;
    for (const Index s : slot_send_[static_cast<std::size_t>(r)]) put_bits(o, slot_force_[s]);
  }
  comm_->exchange(out_, in_);
  for (int r = 0; r < ranks; ++r) {
    if (r == me) continue;
    BitReader rd(in_[static_cast<std::size_t>(r)]);
    for (const Index s : slot_recv_[static_cast<std::size_t>(r)]) rd.get(slot_force_[s]);
    if (!rd.done())
      throw Error(fmt::format("FE rank {}: slot message from rank {} too long", me, r));
  }
}

void FeSystem::send_node_states() {
  const int ranks = comm_->size(), me = comm_->rank();
  out_.resize(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) {
    Bytes& o = out_[static_cast<std::size_t>(r)];
    o.clear();
    if (r == me) continue;
    for (const Index n : node_send_[static_cast<std::size_t>(r)]) {
      put_bits(o, x_[n]);
      put_bits(o, v_[n]);
      put_bits(o, a_[n]);
    }
  }
  comm_->exchange(out_, in_);
  for (int r = 0; r < ranks; ++r) {
    if (r == me) continue;
    BitReader rd(in_[static_cast<std::size_t>(r)]);
    for (const Index n : node_recv_[static_cast<std::size_t>(r)]) {
      rd.get(x_[n]);
      rd.get(v_[n]);
      rd.get(a_[n]);
    }
    if (!rd.done())
      throw Error(fmt::format("FE rank {}: node message from rank {} too long", me, r));
  }
}

std::vector<Vec3> FeSystem::gather_nodes(const std::vector<Vec3>& values) const {
  if (!comm_) return values;
  Bytes mine;
  for (const Index n : owned_nodes_) {
    put_bits(mine, n);
    put_bits(mine, values[n]);
  }
  const std::vector<Bytes> to(static_cast<std::size_t>(comm_->size()), mine);
  std::vector<Bytes> parts;
  comm_->exchange(to, parts);
  std::vector<Vec3> all(values.size(), Vec3::Zero());
  std::size_t seen = 0;
  for (const Bytes& part : parts) {
    BitReader rd(part);
    while (!rd.done()) {
      const auto n = rd.get<Index>();
      if (n < 0 || static_cast<std::size_t>(n) >= all.size())
        throw Error(fmt::format("FE gather: node {} does not exist", n));
      rd.get(all[static_cast<std::size_t>(n)]);
      ++seen;
    }
  }
  if (seen != all.size())
    throw Error(fmt::format("FE gather: {} nodes from the ranks, of {}", seen, all.size()));
  return all;
}

void FeSystem::gather_surface_loads(std::vector<Vec3>& loads) const {
  if (!comm_) return;
  const int ranks = comm_->size(), me = comm_->rank();
  if (loads.size() != surface_node_.size())
    throw Error(fmt::format("FE rank {}: {} surface loads for {} surface nodes", me, loads.size(),
                            surface_node_.size()));
  out_.resize(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) {
    Bytes& o = out_[static_cast<std::size_t>(r)];
    o.clear();
    if (r == me) continue;
    for (const Index i : surface_send_[static_cast<std::size_t>(r)]) {
      put_bits(o, loads[static_cast<std::size_t>(i)]);
      loads[static_cast<std::size_t>(i)] = Vec3::Zero();
    }
  }
  // What is left on another rank's node was not sent: the coupling reached a node out of reach.
  for (std::size_t i = 0; i < loads.size(); ++i)
    if (!node_owned_[surface_node_[i]] && loads[i] != Vec3::Zero())
      throw Error(fmt::format(
          "FE rank {}: a coupling load on structure node {}, which this rank neither owns nor "
          "holds within its halo (the coupling reaches farther than the halo it was spread with)",
          me, surface_node_[i]));
  comm_->exchange(out_, in_);
  for (int r = 0; r < ranks; ++r) {
    if (r == me) continue;
    BitReader rd(in_[static_cast<std::size_t>(r)]);
    for (const Index i : surface_recv_[static_cast<std::size_t>(r)])
      loads[static_cast<std::size_t>(i)] += rd.get<Vec3>();
    if (!rd.done())
      throw Error(fmt::format("FE rank {}: surface load message from rank {} too long", me, r));
  }
}

std::vector<Vec3> FeSystem::gather_accelerations() const {
  return gather_nodes(a_);
}

std::vector<Vec3> FeSystem::gather_positions() const {
  return gather_nodes(x_);
}
std::vector<Vec3> FeSystem::gather_velocities() const {
  return gather_nodes(v_);
}

}  // namespace millsim::fem
