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
  { std::vector<std::int64_t> s; apply(id, perm, s); }
  {
    std::vector<Vec3> s;
    apply(x, perm, s); apply(v, perm, s); apply(omega, perm, s);
    apply(f, perm, s); apply(torque, perm, s); apply(x_build, perm, s);
  }
  {
    std::vector<double> s;
    apply(radius, perm, s); apply(mass, perm, s); apply(inv_mass, perm, s); apply(inv_inertia, perm, s);
  }
  { std::vector<int> s; apply(material, perm, s); }
  { std::vector<std::uint8_t> s; apply(touched_wall, perm, s); }
  const auto w = static_cast<std::size_t>(n_walls);
  if (w > 0) {
    std::vector<std::uint32_t> s(wall_slot.size());
    for (std::size_t k = 0; k < perm.size(); ++k) std::copy_n(&wall_slot[perm[k] * w], w, &s[k * w]);
    wall_slot.swap(s);
  }
}

}  // namespace slagdem
