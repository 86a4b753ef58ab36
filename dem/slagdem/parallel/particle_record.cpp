#include "slagdem/parallel/particle_record.hpp"

namespace slagdem::parallel {

namespace {
void put_vec3(std::string& out, const Vec3& v) { out.append(reinterpret_cast<const char*>(v.data()), 3 * sizeof(double)); }
Vec3 get_vec3(const std::string& in, std::size_t& pos) {
  Vec3 v;
  std::memcpy(v.data(), in.data() + pos, 3 * sizeof(double));
  pos += 3 * sizeof(double);
  return v;
}
void add_mass(Particles& p, const std::vector<double>& density) {
  const std::size_t i = p.size() - 1;
  p.mass.push_back(0.0);
  p.inv_mass.push_back(0.0);
  p.inv_inertia.push_back(0.0);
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
  put(out, p.id[i]);
  put_vec3(out, p.x[i]);
  put_vec3(out, p.v[i]);
  put_vec3(out, p.omega[i]);
  put_vec3(out, p.f[i]);
  put_vec3(out, p.torque[i]);
  put(out, p.radius[i]);
  put(out, p.material[i]);
  put_vec3(out, p.x_build[i]);
  put(out, p.touched_wall[i]);
  // the histories of the walls it touches: a flag per wall, then the history if set
  for (int w = 0; w < p.n_walls; ++w) {
    const double* h = p.wall_hist(i, w);
    put<std::uint8_t>(out, h != nullptr ? 1 : 0);
    if (h != nullptr) out.append(reinterpret_cast<const char*>(h), kWallHistorySize * sizeof(double));
  }
}

void unpack_particle(const std::string& in, std::size_t& pos, Particles& p, const std::vector<double>& density) {
  p.id.push_back(get<std::int64_t>(in, pos));
  p.x.push_back(get_vec3(in, pos));
  p.v.push_back(get_vec3(in, pos));
  p.omega.push_back(get_vec3(in, pos));
  p.f.push_back(get_vec3(in, pos));
  p.torque.push_back(get_vec3(in, pos));
  p.radius.push_back(get<double>(in, pos));
  p.material.push_back(get<int>(in, pos));
  p.x_build.push_back(get_vec3(in, pos));
  p.touched_wall.push_back(get<std::uint8_t>(in, pos));
  const std::size_t i = p.size() - 1;
  p.wall_slot.resize(p.wall_slot.size() + walls(p), kNoWallSlot);
  for (int w = 0; w < p.n_walls; ++w) {
    if (get<std::uint8_t>(in, pos) == 0) continue;
    double* h = p.wall_acquire(i, w);
    std::memcpy(h, in.data() + pos, kWallHistorySize * sizeof(double));
    pos += kWallHistorySize * sizeof(double);
  }
  add_mass(p, density);
}

void pack_ghost(const Particles& p, std::size_t i, std::string& out) {
  put(out, p.id[i]);
  put_vec3(out, p.x[i]);
  put_vec3(out, p.v[i]);
  put_vec3(out, p.omega[i]);
  put(out, p.radius[i]);
  put(out, p.material[i]);
  put_vec3(out, p.x_build[i]);
}

void unpack_ghost(const std::string& in, std::size_t& pos, Particles& p, const std::vector<double>& density) {
  p.id.push_back(get<std::int64_t>(in, pos));
  p.x.push_back(get_vec3(in, pos));
  p.v.push_back(get_vec3(in, pos));
  p.omega.push_back(get_vec3(in, pos));
  p.f.push_back(Vec3::Zero());
  p.torque.push_back(Vec3::Zero());
  p.radius.push_back(get<double>(in, pos));
  p.material.push_back(get<int>(in, pos));
  p.x_build.push_back(get_vec3(in, pos));
  p.touched_wall.push_back(0);
  p.wall_slot.resize(p.wall_slot.size() + walls(p), kNoWallSlot);  // a ghost touches no wall here
  add_mass(p, density);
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
  keep_in(p.id, keep);
  keep_in(p.x, keep);
  keep_in(p.v, keep);
  keep_in(p.omega, keep);
  keep_in(p.f, keep);
  keep_in(p.torque, keep);
  keep_in(p.radius, keep);
  keep_in(p.mass, keep);
  keep_in(p.inv_mass, keep);
  keep_in(p.inv_inertia, keep);
  keep_in(p.material, keep);
  keep_in(p.x_build, keep);
  keep_in(p.touched_wall, keep);
  const std::size_t w = walls(p);
  for (std::size_t k = 0; k < keep.size(); ++k)
    if (keep[k] != k) std::copy_n(&p.wall_slot[keep[k] * w], w, &p.wall_slot[k * w]);
  p.wall_slot.resize(keep.size() * w);
}

void reserve_particles(Particles& p, std::size_t n) {
  p.id.reserve(n);
  p.x.reserve(n);
  p.v.reserve(n);
  p.omega.reserve(n);
  p.f.reserve(n);
  p.torque.reserve(n);
  p.radius.reserve(n);
  p.mass.reserve(n);
  p.inv_mass.reserve(n);
  p.inv_inertia.reserve(n);
  p.material.reserve(n);
  p.x_build.reserve(n);
  p.touched_wall.reserve(n);
  p.wall_slot.reserve(n * walls(p));
}

void truncate_particles(Particles& p, std::size_t n) {
  if (p.size() <= n) return;
  for (std::size_t i = n; i < p.size(); ++i) release_walls(p, i);
  p.id.resize(n);
  p.x.resize(n);
  p.v.resize(n);
  p.omega.resize(n);
  p.f.resize(n);
  p.torque.resize(n);
  p.radius.resize(n);
  p.mass.resize(n);
  p.inv_mass.resize(n);
  p.inv_inertia.resize(n);
  p.material.resize(n);
  p.x_build.resize(n);
  p.touched_wall.resize(n);
  p.wall_slot.resize(n * walls(p));
}

}  // namespace slagdem::parallel
