#include "slagdem/errors.hpp"

#include <new>

namespace slagdem {

static_assert(sizeof(kErrorKinds) / sizeof(kErrorKinds[0]) == static_cast<int>(ErrorKind::other) + 1);

ErrorKind classify(const std::exception_ptr& e, std::string& message) {
  try {
    std::rethrow_exception(e);
  } catch (const InsertionError& x) {  // (before InputError, of which it is a kind)
    message = x.what();
    return ErrorKind::insertion;
  } catch (const InputError& x) {
    message = x.what();
    return ErrorKind::input;
  } catch (const SimulationError& x) {
    message = x.what();
    return ErrorKind::physical;
  } catch (const OutputError& x) {
    message = x.what();
    return ErrorKind::output;
  } catch (const std::bad_alloc&) {
    message = "out of memory";
    return ErrorKind::memory;
  } catch (const std::exception& x) {
    message = x.what();
    return ErrorKind::other;
  } catch (...) {
    message = "unknown error";
    return ErrorKind::other;
  }
}

void throw_error(ErrorKind kind, const std::string& message) {
  switch (kind) {
    case ErrorKind::input: throw InputError(message);
    case ErrorKind::insertion: throw InsertionError(message);
    case ErrorKind::physical: throw SimulationError(message);
    case ErrorKind::output: throw OutputError(message);
    case ErrorKind::memory: throw std::bad_alloc();
    case ErrorKind::none:
    case ErrorKind::other: break;
  }
  throw std::runtime_error(message);
}

std::string error_line(ErrorKind kind, const std::string& message) {
  if (kind == ErrorKind::memory) return std::string(info(kind).prefix) + "\n";
  return info(kind).prefix + message + "\n";
}

}  // namespace slagdem
