#include "slagdem/parallel/collective.hpp"

namespace slagdem::parallel {

namespace {
bool g_collective = false;
}

bool error_is_collective() { return g_collective; }

namespace detail {
void set_collective_error(bool v) { g_collective = v; }
}  // namespace detail

}  // namespace slagdem::parallel
