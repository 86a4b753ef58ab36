#include "slagdem/parallel/comm.hpp"

#include <cstdlib>
#include <cstring>
#include <stdexcept>

#ifdef SLAGDEM_HAVE_MPI
#include <mpi.h>
#endif

namespace slagdem::parallel {

namespace {
Comm g_world;
bool g_started = false;

bool launched_by_mpi() {
  if (const char* v = std::getenv("SLAGDEM_MPI")) return std::strcmp(v, "0") != 0;
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}
}  // namespace

const Comm& Comm::world() { return g_world; }

#ifdef SLAGDEM_HAVE_MPI

namespace {
MPI_Comm g_mpi = MPI_COMM_WORLD;  // the DEM's communicator (a duplicate when it joins a host's MPI)
bool g_joined = false;
}  // namespace

bool built_with_mpi() { return true; }

bool init(int& argc, char**& argv) {
  if (g_started || g_joined || !launched_by_mpi()) return false;
  MPI_Init(&argc, &argv);
  g_started = true;
  MPI_Comm_rank(g_mpi, &g_world.rank_);
  MPI_Comm_size(g_mpi, &g_world.size_);
  return true;
}

bool join_running_mpi() {
  if (g_started || g_joined) return g_world.size_ > 1;
  int running = 0;
  MPI_Initialized(&running);
  if (!running) return false;
  MPI_Comm_dup(MPI_COMM_WORLD, &g_mpi);
  g_joined = true;
  MPI_Comm_rank(g_mpi, &g_world.rank_);
  MPI_Comm_size(g_mpi, &g_world.size_);
  return g_world.size_ > 1;
}

void finalize() {
  if (!g_started) return;
  g_started = false;
  MPI_Finalize();
}

namespace {
// Byte counts and displacements of a variable exchange (MPI counts are int).
int as_count(std::size_t n) {
  if (n > static_cast<std::size_t>(2147483647)) throw std::length_error("a message of more than 2 GB between processes");
  return static_cast<int>(n);
}
}  // namespace

void Comm::barrier() const {
  if (parallel()) MPI_Barrier(g_mpi);
}

double Comm::max(double v) const {
  if (!parallel()) return v;
  double out;
  MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, MPI_MAX, g_mpi);
  return out;
}

std::int64_t Comm::max(std::int64_t v) const {
  if (!parallel()) return v;
  std::int64_t out;
  MPI_Allreduce(&v, &out, 1, MPI_INT64_T, MPI_MAX, g_mpi);
  return out;
}

std::int64_t Comm::sum(std::int64_t v) const {
  if (!parallel()) return v;
  std::int64_t out;
  MPI_Allreduce(&v, &out, 1, MPI_INT64_T, MPI_SUM, g_mpi);
  return out;
}

void Comm::sum(std::vector<std::int64_t>& v) const {
  if (!parallel() || v.empty()) return;
  MPI_Allreduce(MPI_IN_PLACE, v.data(), as_count(v.size()), MPI_INT64_T, MPI_SUM, g_mpi);
}

void Comm::sum(std::vector<double>& v) const {
  if (!parallel() || v.empty()) return;
  // gathered and added in process order, so that every process (and every run) adds the same way
  const int n = as_count(v.size());
  std::vector<double> all(static_cast<std::size_t>(n) * static_cast<std::size_t>(size_));
  MPI_Allgather(v.data(), n, MPI_DOUBLE, all.data(), n, MPI_DOUBLE, g_mpi);
  for (int k = 0; k < n; ++k) {
    double s = 0.0;
    for (int r = 0; r < size_; ++r) s += all[static_cast<std::size_t>(r) * static_cast<std::size_t>(n) + static_cast<std::size_t>(k)];
    v[static_cast<std::size_t>(k)] = s;
  }
}

std::vector<double> Comm::all_gather(const double* v, int n) const {
  std::vector<double> all(static_cast<std::size_t>(n) * static_cast<std::size_t>(size_));
  if (!parallel()) {
    std::memcpy(all.data(), v, sizeof(double) * static_cast<std::size_t>(n));
    return all;
  }
  MPI_Allgather(v, n, MPI_DOUBLE, all.data(), n, MPI_DOUBLE, g_mpi);
  return all;
}

void Comm::broadcast(std::string& bytes, int from) const {
  if (!parallel()) return;
  std::uint64_t n = bytes.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, from, g_mpi);
  bytes.resize(n);
  for (std::uint64_t done = 0; done < n;) {  // in pieces below 2 GB
    const std::uint64_t piece = std::min<std::uint64_t>(n - done, 1u << 30);
    MPI_Bcast(bytes.data() + done, static_cast<int>(piece), MPI_BYTE, from, g_mpi);
    done += piece;
  }
}

std::vector<std::string> Comm::gather(const std::string& bytes, int to) const {
  std::vector<std::string> out;
  if (!parallel()) {
    out.push_back(bytes);
    return out;
  }
  const int n = as_count(bytes.size());
  std::vector<int> counts(static_cast<std::size_t>(size_)), displ(static_cast<std::size_t>(size_));
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, to, g_mpi);
  std::string all;
  if (rank_ == to) {
    std::size_t total = 0;
    for (int r = 0; r < size_; ++r) {
      displ[static_cast<std::size_t>(r)] = as_count(total);
      total += static_cast<std::size_t>(counts[static_cast<std::size_t>(r)]);
    }
    all.resize(total);
  }
  MPI_Gatherv(bytes.data(), n, MPI_BYTE, all.data(), counts.data(), displ.data(), MPI_BYTE, to, g_mpi);
  if (rank_ == to)
    for (int r = 0; r < size_; ++r)
      out.push_back(all.substr(static_cast<std::size_t>(displ[static_cast<std::size_t>(r)]),
                               static_cast<std::size_t>(counts[static_cast<std::size_t>(r)])));
  return out;
}

std::vector<std::string> Comm::all_to_all(const std::vector<std::string>& send) const {
  if (!parallel()) return send;
  const auto p = static_cast<std::size_t>(size_);
  std::vector<int> scount(p), sdispl(p), rcount(p), rdispl(p);
  std::string sbuf;
  for (std::size_t r = 0; r < p; ++r) {
    sdispl[r] = as_count(sbuf.size());
    scount[r] = as_count(send[r].size());
    sbuf += send[r];
  }
  MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, g_mpi);
  std::size_t total = 0;
  for (std::size_t r = 0; r < p; ++r) {
    rdispl[r] = as_count(total);
    total += static_cast<std::size_t>(rcount[r]);
  }
  std::string rbuf(total, '\0');
  MPI_Alltoallv(sbuf.data(), scount.data(), sdispl.data(), MPI_BYTE, rbuf.data(), rcount.data(), rdispl.data(),
                MPI_BYTE, g_mpi);
  std::vector<std::string> out(p);
  for (std::size_t r = 0; r < p; ++r) out[r] = rbuf.substr(static_cast<std::size_t>(rdispl[r]), static_cast<std::size_t>(rcount[r]));
  return out;
}

namespace {
std::vector<MPI_Request> g_pending;  // the exchange started and not yet finished
}

void Comm::start_exchange(const std::vector<int>& peers, const std::vector<std::vector<double>>& send,
                          const std::vector<int>& recv_peers, std::vector<std::vector<double>>& recv) const {
  if (!parallel()) return;
  if (!g_pending.empty()) throw std::logic_error("Comm::start_exchange: an exchange is still pending");
  g_pending.reserve(peers.size() + recv_peers.size());
  // (an empty buffer is no message: the receive buffers are sized to what the peers send, so an
  // empty one on one side is an empty one on the other)
  for (std::size_t k = 0; k < recv_peers.size(); ++k) {
    if (recv[k].empty()) continue;
    g_pending.emplace_back();
    MPI_Irecv(recv[k].data(), as_count(recv[k].size()), MPI_DOUBLE, recv_peers[k], 7, g_mpi, &g_pending.back());
  }
  for (std::size_t k = 0; k < peers.size(); ++k) {
    if (send[k].empty()) continue;
    g_pending.emplace_back();
    MPI_Isend(const_cast<double*>(send[k].data()), as_count(send[k].size()), MPI_DOUBLE, peers[k], 7, g_mpi,
              &g_pending.back());
  }
}

void Comm::finish_exchange() const {
  if (g_pending.empty()) return;
  MPI_Waitall(static_cast<int>(g_pending.size()), g_pending.data(), MPI_STATUSES_IGNORE);
  g_pending.clear();
}

void Comm::exchange(const std::vector<int>& peers, const std::vector<std::vector<double>>& send,
                    const std::vector<int>& recv_peers, std::vector<std::vector<double>>& recv) const {
  start_exchange(peers, send, recv_peers, recv);
  finish_exchange();
}

void Comm::abort(int status) const {
  if (g_started || g_joined) MPI_Abort(g_mpi, status);
  std::exit(status);
}

#else  // built without MPI: one process

bool built_with_mpi() { return false; }
bool init(int&, char**&) { (void)launched_by_mpi; return false; }
bool join_running_mpi() { return false; }
void finalize() {}
void Comm::barrier() const {}
double Comm::max(double v) const { return v; }
std::int64_t Comm::max(std::int64_t v) const { return v; }
std::int64_t Comm::sum(std::int64_t v) const { return v; }
void Comm::sum(std::vector<std::int64_t>&) const {}
void Comm::sum(std::vector<double>&) const {}
std::vector<double> Comm::all_gather(const double* v, int n) const { return std::vector<double>(v, v + n); }
void Comm::broadcast(std::string&, int) const {}
std::vector<std::string> Comm::gather(const std::string& bytes, int) const { return {bytes}; }
std::vector<std::string> Comm::all_to_all(const std::vector<std::string>& send) const { return send; }
void Comm::exchange(const std::vector<int>&, const std::vector<std::vector<double>>&, const std::vector<int>&,
                    std::vector<std::vector<double>>&) const {}
void Comm::start_exchange(const std::vector<int>&, const std::vector<std::vector<double>>&, const std::vector<int>&,
                          std::vector<std::vector<double>>&) const {}
void Comm::finish_exchange() const {}
void Comm::abort(int status) const { std::exit(status); }

#endif

}  // namespace slagdem::parallel
