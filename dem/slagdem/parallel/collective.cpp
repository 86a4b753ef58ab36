#include "slagdem/parallel/collective.hpp"

#include <new>

namespace slagdem::parallel {

namespace {
bool g_collective = false;
}

bool error_is_collective() { return g_collective; }

namespace detail {

void set_collective_error(bool v) { g_collective = v; }

// 1 input, 2 insertion, 3 physical fault, 4 output, 5 out of memory, 6 anything else
int error_kind(const std::exception_ptr& e, std::string& message) {
  try {
    std::rethrow_exception(e);
  } catch (const io::InputError& x) {
    message = x.what();
    return 1;
  } catch (const InsertionError& x) {
    message = x.what();
    return 2;
  } catch (const SimulationError& x) {
    message = x.what();
    return 3;
  } catch (const io::OutputError& x) {
    message = x.what();
    return 4;
  } catch (const std::bad_alloc&) {
    message = "out of memory";
    return 5;
  } catch (const std::exception& x) {
    message = x.what();
    return 6;
  } catch (...) {
    message = "unknown error";
    return 6;
  }
}

void throw_kind(int kind, const std::string& message) {
  switch (kind) {
    case 1: throw io::InputError(message);
    case 2: throw InsertionError(message);
    case 3: throw SimulationError(message);
    case 4: throw io::OutputError(message);
    case 5: throw std::bad_alloc();
    default: throw std::runtime_error(message);
  }
}

}  // namespace detail
}  // namespace slagdem::parallel
