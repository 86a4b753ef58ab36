// The collective outputs of a decomposed run: every process's particles gathered at the root into
// one System (the image), which the one-process writers turn into one energy row, one VTK frame,
// one final_state.csv and one checkpoint, exactly as for a run on one process.
#pragma once

#include <memory>

#include "slagdem/system.hpp"

namespace slagdem::parallel {

// At the root: a System of the run's case holding the owned particles of every process (process
// after process, each in its storage order: a restart on as many processes puts each back in its
// place), the first wall contacts of all in (step, id) order, the contact counts of all, and the
// step, time and counters; its neighbour list is not built. With `pair_histories`, every pair
// contact history of every process there (for a checkpoint). Elsewhere: nullptr.
// Collective. Without a decomposition: nullptr (write from the system itself).
std::unique_ptr<System> gather_system(const System& s, NeighborList::Saved* pair_histories = nullptr);

}  // namespace slagdem::parallel
