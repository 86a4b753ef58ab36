#include "slagdem/particles.hpp"

#include <algorithm>

namespace slagdem {

namespace {
template <class T>
void apply(std::vector<T>& a, const std::vector<std::uint32_t>& perm, std::vector<T>& scratch) {
  scratch.resize(a.size());
  for (std::size_t k = 0; k < perm.size(); ++k) scratch[k] = a[perm[k]];
  a.swap(scratch);
}
}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& perm) {
  for_each_field([&](auto, auto& a) {
    std::remove_reference_t<decltype(a)> s;
    apply(a, perm, s);
  });
  const auto w = static_cast<std::size_t>(n_walls);
  if (w > 0) {
    std::vector<std::uint32_t> s(wall_slot.size());
    for (std::size_t k = 0; k < perm.size(); ++k) std::copy_n(&wall_slot[perm[k] * w], w, &s[k * w]);
    wall_slot.swap(s);
  }
}

}  // namespace slagdem
