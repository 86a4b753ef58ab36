// Domain decomposition of the DEM particles among the processes of a run (azimuthal sectors,
// sectors.hpp). Each process owns the particles of its sector and keeps behind them, in the same
// arrays, ghosts: copies of the particles of other sectors within r_i + r_max + skin of its sector
// at the last neighbour build. A pair of an owned particle and a ghost is computed on both
// processes from the same numbers (each applies the force to its own particle only; no forces are
// sent back), listed under its lower id on both, so both keep the same contact history, bit for bit.
// Ghost positions, velocities and spins are refreshed from their owners every step. Particles
// change process only at neighbour builds (they move less than skin/2 in between), with their wall
// histories and the contact histories of their pairs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "slagdem/neighbor.hpp"
#include "slagdem/parallel/comm.hpp"
#include "slagdem/parallel/sectors.hpp"
#include "slagdem/particles.hpp"

namespace slagdem::parallel {

class Domain {
 public:
  // Bins of the azimuth histogram from which balanced sectors are cut.
  static constexpr int kHistogramBins = 4096;

  explicit Domain(const Comm& comm) : comm_(comm), sectors_(Sectors::equal(comm.size())) {}

  const Comm& comm() const { return comm_; }
  const Sectors& sectors() const { return sectors_; }
  // Fixed sectors (no rebalancing): for tests that need a boundary at a known place.
  void fix_sectors(const Sectors& s) {
    sectors_ = s;
    rebalance_ = false;
  }
  void set_densities(std::vector<double> d) { density_ = std::move(d); }

  // At a neighbour build, after x_build of the owned particles is set: drops the ghosts (p keeps
  // its first n_owned particles), cuts new sectors with equal particle counts from the owned x_build
  // (collective), and sends every particle now in another process's sector to it, with the
  // histories in `saved` of its pairs. Received particles are appended, their pair histories merged
  // into `saved` (sorted by key). Returns the new number of owned particles (= p.size()).
  std::size_t migrate(Particles& p, std::size_t n_owned, NeighborList::Saved& saved, int history_size);
  // After migrate (and any re-sorting of the owned particles): appends the ghosts (by x_build) and
  // records which owned particles to send to whom every step. Collective.
  void exchange_ghosts(Particles& p, std::size_t n_owned, double skin);
  // Every step after the drift: the ghosts' x, v and omega from their owners; ghost forces zeroed.
  void update_ghosts(Particles& p, std::size_t n_owned) {
    start_ghost_update(p, n_owned);
    finish_ghost_update(p, n_owned);
  }
  // The same in two halves: the owned values sent (non-blocking), then received into the ghosts.
  void start_ghost_update(const Particles& p, std::size_t n_owned);
  void finish_ghost_update(Particles& p, std::size_t n_owned);
  // From now until the next exchange_ghosts, the per-step updates carry only the ghosts `needed`
  // (indices of p's ghosts, increasing): each process tells the owners which of their particles
  // it needs. The others keep the values of their last update. Collective. (exchange_ghosts
  // starts with every ghost needed.)
  void select_ghosts(const std::vector<std::uint32_t>& needed, std::size_t n_owned);

  std::size_t ghost_count() const { return ghosts_; }
  std::int64_t migrated() const { return migrated_; }  // particles sent away, cumulative

 private:
  const Comm& comm_;
  Sectors sectors_;
  bool rebalance_ = true;
  std::vector<double> density_;
  // per-step ghost exchange: owned indices to send to send_peers_[k]; ghosts from recv_peers_[k]
  std::vector<int> send_peers_, recv_peers_;
  std::vector<std::vector<std::uint32_t>> send_index_;
  std::vector<std::size_t> recv_offset_;  // first ghost row of each recv peer (relative to n_owned)
  std::vector<std::vector<double>> send_buf_, recv_buf_;
  // after select_ghosts: positions in send_index_[k] to send, and in the ghost block of
  // recv_peers_[k] to receive
  bool all_ghosts_ = true;
  std::vector<std::vector<std::uint32_t>> send_pick_, recv_pick_;
  std::size_t ghosts_ = 0;
  std::int64_t migrated_ = 0;
};

// Merges the sorted (key, history) set `more` into `into` (sorted by key; a key in both keeps
// into's values: the two are the same contact seen by two processes).
void merge_saved(NeighborList::Saved& into, const NeighborList::Saved& more, int history_size);

}  // namespace slagdem::parallel
