// The traffic of particles between the slabs of a run over ranks (docs/parallel.md), one pattern for
// every system that spreads its particles over slabs (dem/distribute.cpp, sph/distribute.cpp):
// which particles leave their slab for which rank, which are ghosts of which neighbour slab, and
// the exchange of their packed state. A system says what a particle's message holds; these say
// where it goes and in which order messages are written and read.
//
// Every function here is collective (comm.hpp): all ranks call it, in the same order.
#pragma once

#include <fmt/format.h>

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "millsim/core/comm.hpp"
#include "millsim/core/error.hpp"
#include "millsim/core/slabs.hpp"
#include "millsim/core/types.hpp"

namespace millsim {

// Sends each other rank r what pack(r, buffer) writes into its buffer, then calls
// unpack(r, reader) on what each other rank sent, in rank order. `out` and `in` may live from call
// to call: once the messages stop growing nothing is allocated.
template <class Pack, class Unpack>
void exchange_with_ranks(const Comm& comm, std::vector<Bytes>& out, std::vector<Bytes>& in,
                         const Pack& pack, const Unpack& unpack) {
  const int ranks = comm.size(), me = comm.rank();
  out.resize(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) {
    Bytes& o = out[static_cast<std::size_t>(r)];
    o.clear();
    if (r == me) continue;
    pack(r, o);
  }
  comm.exchange(out, in);
  for (int r = 0; r < ranks; ++r) {
    if (r == me) continue;
    BitReader rd(in[static_cast<std::size_t>(r)]);
    unpack(r, rd);
  }
}

// Migration: of the n local particles, each owned one (owned[i] != 0) whose coordinate(i) lies in
// another rank's slab is written for that rank by send(buffer, i), each other owned one is kept by
// keep(i), in local order; then receive(reader) is called for every particle the other ranks
// sent, in rank order, until each message ends (receive reads one particle).
template <class Coordinate, class Keep, class Send, class Receive>
void migrate_to_slabs(const Comm& comm, const Slabs& slabs, std::size_t n,
                      const std::vector<std::uint8_t>& owned, const Coordinate& coordinate,
                      const Keep& keep, const Send& send, const Receive& receive) {
  const int ranks = comm.size(), me = comm.rank();
  std::vector<Bytes> out(static_cast<std::size_t>(ranks));
  for (std::size_t i = 0; i < n; ++i) {
    if (!owned[i]) continue;
    const int dest = slabs.owner(coordinate(i));
    if (dest == me)
      keep(i);
    else
      send(out[static_cast<std::size_t>(dest)], i);
  }
  std::vector<Bytes> in;
  comm.exchange(out, in);
  for (int r = 0; r < ranks; ++r) {
    if (r == me) continue;
    BitReader rd(in[static_cast<std::size_t>(r)]);
    while (!rd.done()) receive(rd);
  }
}

// Ghosts: each of the n particles this rank owns (after the migration) goes to every other rank
// whose slab lies nearer than halo_m to its coordinate(i): send(buffer, rank, i) writes it for
// that rank (and notes it in the rank's send list). Then receive(rank, reader) is called for every
// ghost the other ranks sent, in rank order, until each message ends.
template <class Coordinate, class Send, class Receive>
void send_ghosts(const Comm& comm, const Slabs& slabs, double halo_m, std::size_t n,
                 const Coordinate& coordinate, const Send& send, const Receive& receive) {
  const int ranks = comm.size(), me = comm.rank();
  std::vector<Bytes> out(static_cast<std::size_t>(ranks));
  for (std::size_t i = 0; i < n; ++i)
    for (int r = 0; r < ranks; ++r) {
      if (r == me || !(slabs.distance_m(r, coordinate(i)) < halo_m)) continue;
      send(out[static_cast<std::size_t>(r)], r, i);
    }
  std::vector<Bytes> in;
  comm.exchange(out, in);
  for (int r = 0; r < ranks; ++r) {
    if (r == me) continue;
    BitReader rd(in[static_cast<std::size_t>(r)]);
    while (!rd.done()) receive(r, rd);
  }
}

// Renews the ghosts from their owners: to each other rank r, pack(buffer, i) for its send list
// send[r] (local particles, in order); from it, unpack(reader, i) for its receive list recv[r]
// (the local ghosts its particles are). A message longer than its list is an internal error,
// named after `system`.
template <class Pack, class Unpack>
void renew_ghosts(const Comm& comm, const std::vector<std::vector<Index>>& send,
                  const std::vector<std::vector<Index>>& recv, std::vector<Bytes>& out,
                  std::vector<Bytes>& in, std::string_view system, const Pack& pack,
                  const Unpack& unpack) {
  exchange_with_ranks(
      comm, out, in,
      [&](int r, Bytes& o) {
        for (const Index i : send[static_cast<std::size_t>(r)]) pack(o, i);
      },
      [&](int r, BitReader& rd) {
        for (const Index i : recv[static_cast<std::size_t>(r)]) unpack(rd, i);
        if (!rd.done())
          throw Error(fmt::format("{} rank {}: ghost message from rank {} too long", system,
                                  comm.rank(), r));
      });
}

}  // namespace millsim
