// The errors of slagdem, at the bottom of the layers (the standard library only): one exception
// type per kind of failure, and one table from which follow the exit status of the command, the
// first words of its message, and how an error is passed between the processes of a run.
//
//   kind        thrown for                                                     exit status
//   input       a bad case, particle file, run folder, option or sweep file        2
//   insertion   the particles of the case do not fit in the insertion region       2
//   physical    a physical fault in the time loop (overlap, non-finite value,      3
//               a particle through the wall, a time step too large)
//   output      an output that cannot be written (full disk, file-size limit)     4
//   memory      std::bad_alloc                                                     1
//   other       any other exception                                                1
//
// The README's "Robustness" section documents the exit statuses for users.
#pragma once

#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>

namespace slagdem {

// Invalid input. what() is the full message (file:line, the key, what is allowed).
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The requested particles cannot all be placed; says how many fit (a kind of bad input).
struct InsertionError : InputError {
  using InputError::InputError;
  std::int64_t placed = 0;
};

// A physical fault that stops a run (excessive overlap, a non-finite value, a particle leaving the
// domain, a time step too large for the contacts).
struct SimulationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An output that could not be written (disk full, file-size limit, folder removed or not writable);
// what() names the file and the system's reason.
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class ErrorKind : int { none = 0, input, insertion, physical, output, memory, other };

struct ErrorKindInfo {
  ErrorKind kind;
  int exit_status;
  const char* prefix;  // the message's first words (a memory error's whole message)
};

inline constexpr ErrorKindInfo kErrorKinds[] = {
    {ErrorKind::none, 0, ""},
    {ErrorKind::input, 2, "slagdem: error: "},
    {ErrorKind::insertion, 2, "slagdem: error: "},
    {ErrorKind::physical, 3, "slagdem: physical fault: "},
    {ErrorKind::output, 4, "slagdem: error: "},
    {ErrorKind::memory, 1,
     "slagdem: error: out of memory: the case needs more memory than this machine gives (many particles, or a "
     "domain with very many neighbour cells: domain.cylinder_radius and the height against particles.radius + "
     "neighbor.skin)"},
    {ErrorKind::other, 1, "slagdem: error: "},
};

constexpr const ErrorKindInfo& info(ErrorKind k) { return kErrorKinds[static_cast<int>(k)]; }
constexpr int exit_status(ErrorKind k) { return info(k).exit_status; }

// The kind of an exception and its message ("out of memory" for std::bad_alloc).
ErrorKind classify(const std::exception_ptr& e, std::string& message);
// Throws the exception of `kind` with `message` (std::bad_alloc for memory).
[[noreturn]] void throw_error(ErrorKind kind, const std::string& message);
// The line a command prints for an error of `kind` (prefix, message, newline).
std::string error_line(ErrorKind kind, const std::string& message);

}  // namespace slagdem
