// The per-particle fields declared once (Particles::fields): every declared array goes through
// re-sorting, the migration and ghost records, keeping and truncating, and a checkpoint round
// trip as its flags say. The arrays are filled generically, field by field, so a field added to
// the declaration is checked here without a line more.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <unistd.h>

#include "slagdem/io/checkpoint.hpp"
#include "slagdem/parallel/particle_record.hpp"
#include "test_support.hpp"

namespace slagdem::test {
namespace {

namespace fs = std::filesystem;

// A value of field number k for particle i, distinct over fields and particles, never zero.
template <class T>
T value_for(int k, std::size_t i) {
  const double u = static_cast<double>(k + 1) + 0.001 * static_cast<double>(i + 1);
  if constexpr (std::is_same_v<T, Vec3>) return Vec3(u, -2.0 * u, 1.0e-3 * u);
  else if constexpr (std::is_floating_point_v<T>) return static_cast<T>(u);
  else return static_cast<T>(1 + (k * 37 + static_cast<int>(i)) % 100);
}

const std::vector<double> kDensities = {1100.0, 2500.0, 900.0};

// n particles, every declared array filled; radius and material physical, mass and inertia derived
// from them; some wall histories set.
Particles filled(std::size_t n, int walls) {
  Particles p;
  p.resize(n, walls);
  int k = 0;
  p.for_each_field([&](auto, auto& a) {
    for (std::size_t i = 0; i < n; ++i) a[i] = value_for<element_of<decltype(a)>>(k, i);
    ++k;
  });
  for (std::size_t i = 0; i < n; ++i) {
    p.radius[i] = kRadius * (1.0 + 0.01 * static_cast<double>(i));
    p.material[i] = static_cast<int>(i % kDensities.size());
    p.set_mass(i, kDensities[static_cast<std::size_t>(p.material[i])]);
    for (int w = 0; w < walls; ++w)
      if ((i + static_cast<std::size_t>(w)) % 3 == 0) {
        double* h = p.wall_acquire(i, w);
        for (int m = 0; m < kWallHistorySize; ++m) h[m] = 1.0e-6 * static_cast<double>(i + 1) + static_cast<double>(w * 10 + m);
      }
  }
  return p;
}

// Particle j of b holds what particle i of a holds in the wall histories.
void expect_same_walls(const Particles& a, std::size_t i, const Particles& b, std::size_t j) {
  ASSERT_EQ(a.n_walls, b.n_walls);
  for (int w = 0; w < a.n_walls; ++w) {
    const double* ha = a.wall_hist(i, w);
    const double* hb = b.wall_hist(j, w);
    ASSERT_EQ(ha == nullptr, hb == nullptr) << "particle " << i << " wall " << w;
    if (ha == nullptr) continue;
    for (int m = 0; m < kWallHistorySize; ++m) EXPECT_EQ(ha[m], hb[m]) << "particle " << i << " wall " << w;
  }
}

TEST(ParticleFields, DeclarationIsConsistent) {
  std::set<std::string> names;
  Particles::fields([&](auto use, auto) {
    EXPECT_TRUE(names.insert(use.name).second) << use.name << " declared twice";
    // a restart and a migration must find every field again: stored or sent, else recomputed
    EXPECT_TRUE(use.checkpointed || use.derived) << use.name;
    EXPECT_TRUE(use.migrated || use.derived) << use.name;
    // a ghost field is a field its particle carries
    if (use.ghost) EXPECT_TRUE(use.migrated) << use.name;
  });
  // resize sizes every array
  Particles p;
  p.resize(5, 3);
  p.for_each_field([&](auto use, const auto& a) { EXPECT_EQ(a.size(), 5u) << use.name; });
  EXPECT_EQ(p.wall_slot.size(), 15u);
}

TEST(ParticleFields, MigrationRecordCarriesEveryMigratedField) {
  for (const int walls : {1, 3}) {
    const Particles p = filled(7, walls);
    std::string buf;
    for (std::size_t i = 0; i < p.size(); ++i) parallel::pack_particle(p, i, buf);
    Particles q;
    q.resize(0, walls);
    std::size_t pos = 0;
    while (pos < buf.size()) parallel::unpack_particle(buf, pos, q, kDensities);
    EXPECT_EQ(pos, buf.size());
    ASSERT_EQ(q.size(), p.size());
    // migrated fields as sent, the derived ones recomputed to the same bits
    Particles::fields([&](auto use, auto m) {
      EXPECT_TRUE(q.*m == p.*m) << use.name << " (walls " << walls << ")";
    });
    for (std::size_t i = 0; i < p.size(); ++i) expect_same_walls(p, i, q, i);
  }
}

TEST(ParticleFields, GhostRecordCarriesTheGhostFields) {
  const Particles p = filled(6, 3);
  std::string buf;
  for (std::size_t i = 0; i < p.size(); ++i) parallel::pack_ghost(p, i, buf);
  Particles q;
  q.resize(0, 3);
  std::size_t pos = 0;
  while (pos < buf.size()) parallel::unpack_ghost(buf, pos, q, kDensities);
  EXPECT_EQ(pos, buf.size());
  ASSERT_EQ(q.size(), p.size());
  Particles::fields([&](auto use, auto m) {
    using T = element_of<decltype(p.*m)>;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if constexpr (use.ghost || use.derived) EXPECT_TRUE((q.*m)[i] == (p.*m)[i]) << use.name << " " << i;
      else EXPECT_TRUE((q.*m)[i] == zero_value<T>()) << use.name << " " << i;
    }
  });
  for (std::size_t i = 0; i < q.size(); ++i)
    for (int w = 0; w < 3; ++w) EXPECT_EQ(q.wall_hist(i, w), nullptr);
}

TEST(ParticleFields, PermuteKeepAndTruncateMoveEveryField) {
  const Particles p = filled(9, 3);
  const std::vector<std::uint32_t> perm = {4, 0, 8, 2, 7, 1, 3, 6, 5};
  Particles q = p;
  q.permute(perm);
  Particles::fields([&](auto use, auto m) {
    ASSERT_EQ((q.*m).size(), p.size()) << use.name;
    for (std::size_t k = 0; k < perm.size(); ++k) EXPECT_TRUE((q.*m)[k] == (p.*m)[perm[k]]) << use.name << " " << k;
  });
  for (std::size_t k = 0; k < perm.size(); ++k) expect_same_walls(p, perm[k], q, k);

  const std::vector<std::uint32_t> keep = {1, 2, 5, 8};
  Particles r = p;
  parallel::keep_particles(r, keep);
  Particles::fields([&](auto use, auto m) {
    ASSERT_EQ((r.*m).size(), keep.size()) << use.name;
    for (std::size_t k = 0; k < keep.size(); ++k) EXPECT_TRUE((r.*m)[k] == (p.*m)[keep[k]]) << use.name << " " << k;
  });
  for (std::size_t k = 0; k < keep.size(); ++k) expect_same_walls(p, keep[k], r, k);

  Particles t = p;
  parallel::truncate_particles(t, 4);
  Particles::fields([&](auto use, auto m) {
    ASSERT_EQ((t.*m).size(), 4u) << use.name;
    for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE((t.*m)[i] == (p.*m)[i]) << use.name << " " << i;
  });
  for (std::size_t i = 0; i < 4; ++i) expect_same_walls(p, i, t, i);
}

std::string bytes_of(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A checkpoint of a system with wall and pair contacts restores every declared field (the stored
// ones as written, the derived ones recomputed to the same bits), and written again is the same file.
TEST(ParticleFields, CheckpointRoundTripRestoresEveryField) {
  Case c = make_case({0.5, 0.3, 0.0, 0.0}, {0.5, 0.3, 0.1, 0.0}, "cdt");
  c.domain.z_boundary = ZBoundary::walls;
  // pairs of touching particles against the cylinder wall, every third one against an end wall too
  std::vector<Body> bodies;
  const double rc = c.domain.cylinder_radius;
  for (int m = 0; m < 24; ++m) {
    const double a = 2.0 * pi * m / 24.0;
    const Vec3 out(std::cos(a), std::sin(a), 0.0);
    const double z = m % 3 == 0 ? 0.999 * kRadius : m % 3 == 1 ? c.domain.z_max - 0.999 * kRadius : 0.5 * c.domain.z_max;
    Body b;
    b.x = (rc - 0.999 * kRadius) * out + Vec3(0.0, 0.0, z);
    b.v = 0.3 * out + Vec3(0.0, 0.05, 0.0);
    b.w = Vec3(10.0, -20.0, 30.0);
    bodies.push_back(b);
    b.x -= 1.999 * kRadius * out;
    b.w = -b.w;
    bodies.push_back(b);
  }
  c.particles.count = static_cast<std::int64_t>(bodies.size());
  System s = make_system(c, bodies);
  s.run(200);
  std::size_t touching = 0;
  for (const std::uint32_t slot : s.particles().wall_slot) touching += slot != kNoWallSlot ? 1 : 0;
  ASSERT_GT(touching, 0u) << "the test wants wall histories in the checkpoint";
  ASSERT_FALSE(s.neighbor_list().save_history(s.particles()).keys.empty()) << "and pair histories";

  const fs::path dir = fs::temp_directory_path() / ("slagdem-test-fields-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const io::OutputSchedule sched{11, 22, 33, 2, 1.5, 2.5};
  const fs::path file = io::write_checkpoint(dir / "a", s, sched);
  System t(c);
  const io::OutputSchedule back = io::read_checkpoint(file, t);
  EXPECT_EQ(back.next_checkpoint, sched.next_checkpoint);
  const Particles& a = s.particles();
  const Particles& b = t.particles();
  ASSERT_EQ(b.size(), a.size());
  Particles::fields([&](auto use, auto m) { EXPECT_TRUE(b.*m == a.*m) << use.name; });
  for (std::size_t i = 0; i < a.size(); ++i) expect_same_walls(a, i, b, i);
  const fs::path again = io::write_checkpoint(dir / "b", t, sched);
  EXPECT_EQ(bytes_of(again), bytes_of(file));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace slagdem::test
