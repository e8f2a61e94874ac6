// SphSystem's neighbour lists (system.hpp): when to rebuild them, the cell-sorted fluid, the
// fluid-fluid half list, the fluid-wall lists and their transpose, and the chunks of the half list
// whose buffers keep the pair sums independent of the thread count.
#include <fmt/format.h>

#include <algorithm>

#include "millsim/core/error.hpp"
#include "millsim/core/parallel.hpp"
#include "millsim/sph/loop_blocks.hpp"
#include "millsim/sph/system.hpp"

namespace millsim::sph {

bool SphSystem::needs_rebuild() const {
  // A pair first comes within the support when the two have together moved by the skin.
  const double half_skin = 0.5 * (list_radius_m_ - settings_.support_m());
  const double limit2 = half_skin * half_skin;
  const std::size_t nf = fluid_.size();
  for (std::size_t i = 0; i < nf; ++i)
    if (bins_.separation(fluid_.position_m[i], fluid_at_build_[i]).squaredNorm() > limit2)
      return true;
  // By the nearest image: a ball's boundary particles, which follow its centre across a
  // periodic seam, have not moved when it wraps.
  for (std::size_t w = 0; w < walls_.size(); ++w)
    if (bins_.separation(walls_.position_m[w], wall_at_build_[w]).squaredNorm() > limit2)
      return true;
  return false;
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
        "({{sph.courant}}) or refine the spacing ({{sph.dp_m}})",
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

}  // namespace millsim::sph
