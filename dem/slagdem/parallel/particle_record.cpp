#include "slagdem/parallel/particle_record.hpp"

#include <algorithm>
#include <type_traits>

namespace slagdem::parallel {

namespace {
// one entry of an array as bytes (Eigen vectors: their three doubles)
template <class T>
void put_value(std::string& out, const T& v) {
  if constexpr (std::is_same_v<T, Vec3>) out.append(reinterpret_cast<const char*>(v.data()), 3 * sizeof(double));
  else put(out, v);
}
template <class T>
T get_value(const std::string& in, std::size_t& pos) {
  if constexpr (std::is_same_v<T, Vec3>) {
    Vec3 v;
    std::memcpy(v.data(), in.data() + pos, 3 * sizeof(double));
    pos += 3 * sizeof(double);
    return v;
  } else {
    return get<T>(in, pos);
  }
}
// Appends the particle whose migrated (or ghost) fields are at `pos` of `in`, in the order of
// Particles::fields, and advances pos: the other fields zero, its wall slots empty.
template <bool Ghost>
void append_record(const std::string& in, std::size_t& pos, Particles& p) {
  p.for_each_field([&](auto use, auto& a) {
    static_assert(Ghost || use.migrated || use.derived, "a per-particle field neither migrated nor derived");
    using T = element_of<decltype(a)>;
    if constexpr (Ghost ? use.ghost : use.migrated) a.push_back(get_value<T>(in, pos));
    else a.push_back(zero_value<T>());
  });
  p.wall_slot.resize(p.wall_slot.size() + static_cast<std::size_t>(p.n_walls), kNoWallSlot);
}
// the derived fields of particle i: mass and inertia from `density` [kg/m^3] of its material
void set_derived(Particles& p, std::size_t i, const std::vector<double>& density) {
  p.set_mass(i, density[static_cast<std::size_t>(p.material[i])]);
}
// a particle's wall slots: one per wall
std::size_t walls(const Particles& p) { return static_cast<std::size_t>(p.n_walls); }
// gives back the wall slots of particle i (zeroed, to the free list)
void release_walls(Particles& p, std::size_t i) {
  for (int w = 0; w < p.n_walls; ++w)
    if (p.wall_slot_of(i, w) != kNoWallSlot) p.wall_release(i, w);
}
}  // namespace

void pack_particle(const Particles& p, std::size_t i, std::string& out) {
  p.for_each_field([&](auto use, const auto& a) {
    if constexpr (use.migrated) put_value(out, a[i]);
  });
  // the histories of the walls it touches: a flag per wall, then the history if set
  for (int w = 0; w < p.n_walls; ++w) {
    const double* h = p.wall_hist(i, w);
    put<std::uint8_t>(out, h != nullptr ? 1 : 0);
    if (h != nullptr) out.append(reinterpret_cast<const char*>(h), kWallHistorySize * sizeof(double));
  }
}

void unpack_particle(const std::string& in, std::size_t& pos, Particles& p, const std::vector<double>& density) {
  append_record<false>(in, pos, p);
  const std::size_t i = p.size() - 1;
  for (int w = 0; w < p.n_walls; ++w) {
    if (get<std::uint8_t>(in, pos) == 0) continue;
    double* h = p.wall_acquire(i, w);
    std::memcpy(h, in.data() + pos, kWallHistorySize * sizeof(double));
    pos += kWallHistorySize * sizeof(double);
  }
  set_derived(p, i, density);
}

void pack_ghost(const Particles& p, std::size_t i, std::string& out) {
  p.for_each_field([&](auto use, const auto& a) {
    if constexpr (use.ghost) put_value(out, a[i]);
  });
}

void unpack_ghost(const std::string& in, std::size_t& pos, Particles& p, const std::vector<double>& density) {
  append_record<true>(in, pos, p);  // a ghost touches no wall here
  set_derived(p, p.size() - 1, density);
}

namespace {
template <class T>
void keep_in(std::vector<T>& a, const std::vector<std::uint32_t>& keep) {
  for (std::size_t k = 0; k < keep.size(); ++k) a[k] = a[keep[k]];  // keep is increasing: k <= keep[k]
  a.resize(keep.size());
}
}  // namespace

void keep_particles(Particles& p, const std::vector<std::uint32_t>& keep) {
  // the wall histories of the particles that go are given back to the pool
  for (std::size_t i = 0, k = 0; i < p.size(); ++i) {
    if (k < keep.size() && keep[k] == i) ++k;
    else release_walls(p, i);
  }
  p.for_each_field([&](auto, auto& a) { keep_in(a, keep); });
  const std::size_t w = walls(p);
  for (std::size_t k = 0; k < keep.size(); ++k)
    if (keep[k] != k) std::copy_n(&p.wall_slot[keep[k] * w], w, &p.wall_slot[k * w]);
  p.wall_slot.resize(keep.size() * w);
}

void reserve_particles(Particles& p, std::size_t n) {
  p.for_each_field([n](auto, auto& a) { a.reserve(n); });
  p.wall_slot.reserve(n * walls(p));
}

void truncate_particles(Particles& p, std::size_t n) {
  if (p.size() <= n) return;
  for (std::size_t i = n; i < p.size(); ++i) release_walls(p, i);
  p.for_each_field([n](auto, auto& a) { a.resize(n, zero_value<element_of<decltype(a)>>()); });
  p.wall_slot.resize(n * walls(p));
}

}  // namespace slagdem::parallel
