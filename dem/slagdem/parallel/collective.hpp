// Errors of a run on several processes. An error that every process sees (bad input, a full disk
// at the root) must end every process the same way, with the same exit status and one message; a
// fault that one process meets in the middle of a step (an excessive overlap of one of its
// particles) cannot wait for the others and ends the run (Comm::abort).
#pragma once

#include <cstdint>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "slagdem/errors.hpp"
#include "slagdem/parallel/comm.hpp"

namespace slagdem::parallel {

// Whether the exception being handled was thrown by collective() on every process.
bool error_is_collective();

namespace detail {
void set_collective_error(bool v);
}  // namespace detail

// Runs f (on every process, or with root_only on the root only). If it throws on any process,
// every process throws the error (kind and message, slagdem/errors.hpp) of the lowest process where
// it failed.
template <class F>
void collective(const Comm& comm, F&& f, bool root_only = false) {
  if (!comm.parallel()) {
    f();
    return;
  }
  int kind = 0;
  std::string message;
  if (!root_only || comm.root()) {
    try {
      f();
    } catch (...) {
      kind = static_cast<int>(classify(std::current_exception(), message));
    }
  }
  const double mine = kind;
  const std::vector<double> all = comm.all_gather(&mine, 1);
  int from = -1;
  for (std::size_t r = 0; r < all.size() && from < 0; ++r)
    if (all[r] != 0.0) from = static_cast<int>(r);
  if (from < 0) return;
  kind = static_cast<int>(all[static_cast<std::size_t>(from)]);
  comm.broadcast(message, from);
  detail::set_collective_error(true);
  throw_error(static_cast<ErrorKind>(kind), message);
}

// The root's value of a trivially copyable object on every process.
template <class T>
void broadcast_value(const Comm& comm, T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (!comm.parallel()) return;
  std::string b(reinterpret_cast<const char*>(&v), sizeof(T));
  comm.broadcast(b);
  std::memcpy(&v, b.data(), sizeof(T));
}

}  // namespace slagdem::parallel
