// The processes of a run. Under mpirun or srun (and with MPI built in, CMake option SLAGDEM_MPI)
// this is MPI_COMM_WORLD; otherwise one process, and nothing here calls MPI. Only the few
// collective operations the decomposition needs, on plain bytes and doubles, so that no other
// file includes <mpi.h>.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace slagdem::parallel {

class Comm {
 public:
  // The processes of this run (one process unless init() started MPI with more).
  static const Comm& world();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  bool parallel() const { return size_ > 1; }

  // Collectives: every process must call them in the same order.
  void barrier() const;
  double max(double v) const;
  std::int64_t max(std::int64_t v) const;
  std::int64_t sum(std::int64_t v) const;
  void sum(std::vector<std::int64_t>& v) const;  // element-wise, in place
  void sum(std::vector<double>& v) const;        // element-wise, in place (the same result on every process)
  // Every process's `n` doubles, process after process (n the same everywhere).
  std::vector<double> all_gather(const double* v, int n) const;
  // Root's bytes to every process.
  void broadcast(std::string& bytes, int from = 0) const;
  // Every process's bytes at the root (empty elsewhere), in process order.
  std::vector<std::string> gather(const std::string& bytes, int to = 0) const;
  // send[r]: the bytes for process r; returns recv[r]: the bytes process r sent here.
  std::vector<std::string> all_to_all(const std::vector<std::string>& send) const;

  // Point-to-point exchange with a fixed set of partners: send[k] goes to peers[k] and recv[k]
  // (already sized by the caller) is filled from recv_peers[k]. Non-blocking sends and receives,
  // then one wait for all.
  void exchange(const std::vector<int>& peers, const std::vector<std::vector<double>>& send,
                const std::vector<int>& recv_peers, std::vector<std::vector<double>>& recv) const;
  // The same in two halves: start_exchange posts the receives and sends (the buffers must stay
  // untouched), finish_exchange waits for all of them. One exchange at a time. Empty buffers are
  // not sent (nor waited for): the sizes must match on both sides.
  void start_exchange(const std::vector<int>& peers, const std::vector<std::vector<double>>& send,
                      const std::vector<int>& recv_peers, std::vector<std::vector<double>>& recv) const;
  void finish_exchange() const;

  // Ends every process of the run with this exit status (a fault on one process while the others
  // wait in a collective). One process: std::exit.
  [[noreturn]] void abort(int status) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  friend bool init(int& argc, char**& argv);
  friend bool join_running_mpi();
};

// Whether this slagdem was built with MPI.
bool built_with_mpi();
// Starts MPI if slagdem was started by an MPI launcher (mpirun, mpiexec, srun: OMPI_COMM_WORLD_SIZE,
// PMIX_RANK, PMI_RANK or PMI_SIZE in the environment) or SLAGDEM_MPI=1, never with SLAGDEM_MPI=0.
// Returns whether MPI was started. Call once, first thing in main.
bool init(int& argc, char**& argv);
// For a host program that started MPI itself (slagdemFoam -parallel: OpenFOAM's Pstream): the
// DEM runs on the host's processes, on a duplicate of MPI_COMM_WORLD (its messages never meet the
// host's). Returns whether there is more than one process; false if MPI is not running. The host
// ends MPI (finalize() does nothing then).
bool join_running_mpi();
// Ends MPI if init() started it (at the end of main; harmless otherwise).
void finalize();

}  // namespace slagdem::parallel
