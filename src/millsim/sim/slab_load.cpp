#include "millsim/sim/simulation.hpp"

namespace millsim::sim {

SlabLoad Simulation::slab_load(int ranks) const {
  SlabLoad load;
  if (ranks < 1) return load;
  const Slabs slabs = Slabs::uniform(0.0, scenario_.drum.length_m, ranks, scenario_.drum.periodic);
  load.cuts_m = slabs.cuts_m();
  auto count = [&](const std::vector<double>& zs, double halo, std::vector<std::size_t>& own,
                   std::vector<std::size_t>& ghosts) {
    own.assign(static_cast<std::size_t>(ranks), 0);
    ghosts.assign(static_cast<std::size_t>(ranks), 0);
    for (const double z : zs) {
      const int owner = slabs.owner(z);
      ++own[static_cast<std::size_t>(owner)];
      for (int r = 0; r < ranks; ++r)
        if (r != owner && slabs.distance_m(r, z) < halo) ++ghosts[static_cast<std::size_t>(r)];
    }
  };
  if (dem_) {
    load.halo_m = dem_->halo_m();
    count(initial_z_m_, load.halo_m, load.balls, load.ghosts);
  }
  if (pulp_) {
    load.pulp_halo_m = pulp_->system().halo_m();
    count(pulp_initial_z_m_, load.pulp_halo_m, load.pulp, load.pulp_ghosts);
  }
  if (fe_) {
    const fem::Mesh& m = fe_->mesh();
    std::vector<double> centroid_z;
    for (std::size_t e = 0; e < fe_->element_count(); ++e) {
      int n = 0;
      const auto nodes = fe_->element_nodes(e, n);
      double z = 0.0;
      for (int a = 0; a < n; ++a) z += m.nodes_m[nodes[a]].z();
      centroid_z.push_back(z / n);
    }
    std::vector<std::size_t> unused;
    count(centroid_z, 0.0, load.elements, unused);
    std::vector<double> node_z;
    for (const Vec3& p : m.nodes_m) node_z.push_back(p.z());
    load.structure_halo_m = structure_halo_m();
    count(node_z, load.structure_halo_m, load.nodes, load.node_ghosts);
  }
  return load;
}

}  // namespace millsim::sim
