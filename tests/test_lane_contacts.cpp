// The contacts evaluated two at a time in SIMD lanes (contact/lane_math.hpp) against one at a time:
// the same formulas must give the same bits. Dense, cohesive, frictional gases of two materials and
// two sizes (lanes that pair different coefficients, radii and masses), against the cylinder wall
// and plane walls, for every combination of the tangential, rolling and cohesion models: after
// each chunk of steps the states, the step energies and the contact counts must be the same bit for
// bit, and sliding and sticking contacts, odd and even contact counts must all have occurred.
#include <gtest/gtest.h>

#include <array>
#include <cfenv>
#include <cstdio>
#include <random>
#include <string>
#include <string_view>
#include <tuple>

#include "slagdem/contact/lane_math.hpp"
#include "slagdem/contact/model.hpp"
#include "slagdem/contact/registry.hpp"
#include "slagdem/system.hpp"
#include "test_support.hpp"

namespace slagdem {
namespace {

using namespace slagdem::test;

// Two particle materials (the reference one and a denser, stiffer ash), the wall; every pair of
// materials its own coefficients.
Case two_material_case(const std::string& tangential, const std::string& rolling, const std::string& cohesion,
                       ZBoundary z) {
  Case c = make_case(Coeffs{0.5, 0.3, 0.2, 2e5}, Coeffs{0.6, 0.4, 0.3, 3e5}, rolling, cohesion);
  c.models.tangential = tangential;
  c.materials.push_back(Material{"ash", 2.0 * kDensity, 2.0 * kYoung, 0.3});
  c.interactions.push_back(Interaction{"particle", "ash", 0.4, 0.5, 0.1, 1e5});
  c.interactions.push_back(Interaction{"ash", "ash", 0.7, 0.2, 0.25, 4e5});
  c.interactions.push_back(Interaction{"ash", "wall", 0.3, 0.6, 0.15, 2.5e5});
  c.domain.cylinder_radius = 0.0015;
  c.domain.z_boundary = z;
  c.body_force.type = BodyForceType::swirl;
  c.body_force.omega = 2000.0;
  c.body_force.tangential_ratio = 2.29;
  c.body_force.cutoff_radius = 0.001;
  return c;
}

template <std::size_t N>
std::vector<std::string> names_of(const std::array<std::string_view, N>& a) {
  return std::vector<std::string>(a.begin(), a.end());
}

class LaneContacts : public ::testing::TestWithParam<std::tuple<std::string, std::string, std::string>> {};

TEST_P(LaneContacts, SameStateAsOneContactAtATime) {
  const auto& [tangential, rolling, cohesion] = GetParam();
  for (const ZBoundary z : {ZBoundary::periodic, ZBoundary::walls}) {
    const Case c = two_material_case(tangential, rolling, cohesion, z);
    std::mt19937_64 rng(11);
    std::vector<Body> b = random_bodies(rng, 400, c.domain.cylinder_radius, c, kRadius, 1.3 * kRadius, 1.5, 2e4);
    ASSERT_EQ(b.size(), 400u);
    for (std::size_t i = 0; i < b.size(); i += 3) b[i].material = 2;  // every third particle ash
    System lanes = make_system(c, b);
    System one = make_system(c, b);
    one.set_lane_contacts(false);
#ifdef SLAGDEM_HAVE_LANES
    ASSERT_TRUE(lanes.lane_contacts());
#endif
    ASSERT_FALSE(one.lane_contacts());
    std::int64_t odd_pairs = 0, even_pairs = 0, odd_walls = 0, pair_steps = 0;
    for (int k = 0; k < 200; ++k) {
      lanes.advance(25);
      one.advance(25);
      const Particles& a = lanes.particles();
      const Particles& e = one.particles();
      for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a.id[i], e.id[i]);
        ASSERT_TRUE(a.x[i] == e.x[i] && a.v[i] == e.v[i] && a.omega[i] == e.omega[i] && a.f[i] == e.f[i] &&
                    a.torque[i] == e.torque[i])
            << tangential << "/" << rolling << "/" << cohesion << ": particle " << a.id[i] << " differs after "
            << 25 * (k + 1) << " steps";
      }
      const Energies ea = lanes.last_step_energies(), ee = one.last_step_energies();
      ASSERT_EQ(ea.translational, ee.translational);
      ASSERT_EQ(ea.rotational, ee.rotational);
      const ContactCounts& ca = lanes.counts();
      const ContactCounts& ce = one.counts();
      ASSERT_EQ(ca.pair_contacts, ce.pair_contacts);
      ASSERT_EQ(ca.wall_contacts, ce.wall_contacts);
      ASSERT_EQ(ca.pair_impacts, ce.pair_impacts);
      ASSERT_EQ(ca.wall_impacts, ce.wall_impacts);
      (ca.pair_contacts % 2 ? odd_pairs : even_pairs) += 1;
      odd_walls += ca.wall_contacts % 2;
      pair_steps += ca.pair_contacts;
    }
    ASSERT_EQ(lanes.impacts().size(), one.impacts().size());
    std::size_t on_planes = 0;
    for (const WallImpact& w : lanes.impacts()) on_planes += w.wall != kCylinder;
    std::printf("  %s/%s/%s, z %s: %lld pair contacts at the chunks' ends (an odd count in %lld chunks, even in "
                "%lld), an odd wall count in %lld; %zu first wall touches, %zu on a plane wall\n",
                tangential.c_str(), rolling.c_str(), cohesion.c_str(), z == ZBoundary::walls ? "walls" : "periodic",
                static_cast<long long>(pair_steps), static_cast<long long>(odd_pairs),
                static_cast<long long>(even_pairs), static_cast<long long>(odd_walls), lanes.impacts().size(),
                on_planes);
    EXPECT_GT(odd_pairs, 10);
    EXPECT_GT(even_pairs, 10);
    EXPECT_GT(odd_walls, 10);
    if (z == ZBoundary::walls) EXPECT_GT(on_planes, 5u) << "no particle reached a plane wall";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Models, LaneContacts,
    ::testing::Combine(::testing::ValuesIn(names_of(contact::tangential_models)),
                       ::testing::ValuesIn(names_of(contact::rolling_models)),
                       ::testing::ValuesIn(names_of(contact::cohesion_models))),  // (every model of the registry)
    [](const auto& info) {
      return std::get<0>(info.param) + "_" + std::get<1>(info.param) + "_" + std::get<2>(info.param);
    });

#if defined(SLAGDEM_HAVE_LANES)
// One model's evaluate on two random contacts in lanes against each alone: forces, torques and the
// histories written, bit for bit. The contacts are drawn so that both sides of every select occur:
// sliding and sticking (a history far beyond or within the Coulomb limit), equal spins (no rolling
// torque from cdt), the rolling limit of epsd2 reached or not, pairs and walls.
template <class M>
void compare_lanes_on_random_contacts(const Models& names) {
  using contact::lanes2::D2;
  using contact::lanes2::V3;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto unit = [&] { return random_unit(rng); };
  auto coeffs = [&] {
    return contact::make_pair_coeffs(Material{"a", 1100.0 * (1 + u(rng)), 3e9 * (1 + u(rng)), 0.2 + 0.2 * u(rng)},
                                     Material{"b", 1100.0, 3e9 * (1 + u(rng)), 0.3},
                                     Interaction{"a", "b", 0.1 + 0.8 * u(rng), u(rng), u(rng), 1e6 * u(rng)});
  };
  auto contact_of = [&](bool wall) {
    contact::Contact c;
    c.wall = wall;
    c.ri = kRadius * (1 + u(rng));
    c.rj = wall ? 0.0 : kRadius * (1 + u(rng));
    c.delta = 1e-3 * c.ri * u(rng);
    c.dist = wall ? c.ri - c.delta : c.ri + c.rj - c.delta;
    c.n = unit();
    c.reff = wall ? c.ri : c.ri * c.rj / (c.ri + c.rj);
    c.meff = sphere_mass(c.ri) * (wall ? 1.0 : 0.5);
    c.cri = c.ri - 0.5 * c.delta;
    c.crj = wall ? 0.0 : c.rj - 0.5 * c.delta;
    c.inv_inertia_i = 1.0 / sphere_inertia(c.ri);
    c.inv_inertia_j = wall ? 0.0 : 1.0 / sphere_inertia(c.rj);
    c.vr = 2.0 * (u(rng) - 0.5) * unit();
    c.wi = 1e4 * u(rng) * unit();
    c.wj = wall ? Vec3::Zero() : Vec3(u(rng) < 0.2 ? c.wi : Vec3(1e4 * u(rng) * unit()));
    return c;
  };
  constexpr int H = M::history_size;
  int sliding = 0, sticking = 0;
  for (int t = 0; t < 4000; ++t) {
    const bool wall = t % 2 == 1;
    const contact::PairCoeffs p0 = coeffs(), p1 = coeffs();
    const contact::Contact c0 = contact_of(wall);
    contact::Contact c1 = contact_of(wall);
    double h0[8] = {0}, h1[8] = {0};
    for (int m = 0; m < H; ++m) {  // from none to far beyond the limits
      h0[m] = std::pow(10.0, -12.0 + 8.0 * u(rng)) * (u(rng) - 0.5);
      h1[m] = std::pow(10.0, -12.0 + 8.0 * u(rng)) * (u(rng) - 0.5);
    }
    if (t % 7 == 0) {  // lane 1 at rest, no history: zero shear, zero relative spin (quotients of 0)
      c1.vr.setZero();
      c1.wi.setZero();
      c1.wj.setZero();
      std::fill(h1, h1 + 8, 0.0);
    }
    double g0[8], g1[8];
    std::copy(h0, h0 + 8, g0);
    std::copy(h1, h1 + 8, g1);
    const contact::ContactResult r0 = M::evaluate(p0, c0, h0, 1e-8);
    const contact::ContactResult r1 = M::evaluate(p1, c1, h1, 1e-8);
    contact::ContactT<V3> c;
    c.wall = wall;
    c.n = V3(c0.n, c1.n);
    c.dist = D2(c0.dist, c1.dist);
    c.delta = D2(c0.delta, c1.delta);
    c.ri = D2(c0.ri, c1.ri);
    c.rj = D2(c0.rj, c1.rj);
    c.reff = D2(c0.reff, c1.reff);
    c.meff = D2(c0.meff, c1.meff);
    c.cri = D2(c0.cri, c1.cri);
    c.crj = D2(c0.crj, c1.crj);
    c.inv_inertia_i = D2(c0.inv_inertia_i, c1.inv_inertia_i);
    c.inv_inertia_j = D2(c0.inv_inertia_j, c1.inv_inertia_j);
    c.vr = V3(c0.vr, c1.vr);
    c.wi = V3(c0.wi, c1.wi);
    c.wj = V3(c0.wj, c1.wj);
    const contact::ContactResultT<V3> r = M::evaluate(contact::PairCoeffs2(p0, p1), c, contact::lanes2::Hist2{g0, g1}, 1e-8);
    ASSERT_TRUE(r.f_i.lane0() == r0.f_i && r.f_i.lane1() == r1.f_i) << names.rolling << "/" << names.cohesion << " contact " << t;
    ASSERT_TRUE(r.torque_i.lane0() == r0.torque_i && r.torque_i.lane1() == r1.torque_i) << "contact " << t;
    ASSERT_TRUE(r.torque_j.lane0() == r0.torque_j && r.torque_j.lane1() == r1.torque_j) << "contact " << t;
    for (int m = 0; m < H; ++m) {
      ASSERT_EQ(g0[m], h0[m]) << "history " << m << " of contact " << t;
      ASSERT_EQ(g1[m], h1[m]) << "history " << m << " of contact " << t;
    }
    // sliding leaves |k_t xi| at mu |F_n| (the normal state of the one-contact formula)
    const contact::NormalState ns = contact::Hertz::eval(p0, c0);
    const double shear = ns.kt * Vec3(h0[0], h0[1], h0[2]).norm(), limit = p0.friction * std::fabs(ns.fn);
    if (std::fabs(shear - limit) <= 1e-9 * limit) ++sliding;
    else if (shear < limit) ++sticking;
  }
  std::printf("  %s/%s/%s: %d sliding, %d sticking of 4000\n", names.tangential.c_str(), names.rolling.c_str(),
              names.cohesion.c_str(), sliding, sticking);
  EXPECT_GT(sliding, 400);
  EXPECT_GT(sticking, 400);
}

// With division by zero, invalid operations and overflow trapping (as in OpenFOAM's solvers, which
// run the DEM through the coupling): a side of a select that is not kept must not raise them.
TEST(LaneModels, EachLaneIsTheOneContactFormula) {
  feenableexcept(FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW);
  struct Untrap {
    ~Untrap() { fedisableexcept(FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW); }
  } untrap;
  for (const std::string_view no : contact::normal_models)
  for (const std::string_view t : contact::tangential_models)
    for (const std::string_view r : contact::rolling_models)
      for (const std::string_view co : contact::cohesion_models) {  // (every model of the registry)
        Models names;
        names.normal = no;
        names.tangential = t;
        names.rolling = r;
        names.cohesion = co;
        contact::with_model<int>(names, [&](auto model) {
          compare_lanes_on_random_contacts<decltype(model)>(names);
          return 0;
        });
      }
}

// The lane types themselves: each operation lane by lane the scalar one, including a select's choice
// and the ordered comparisons that are false for a NaN (as the scalar branches).
TEST(LaneMath, EachLaneIsTheScalarOperation) {
  using contact::lanes2::D2;
  using contact::lanes2::V3;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int t = 0; t < 1000; ++t) {
    const Vec3 a0(u(rng), u(rng), u(rng)), a1(u(rng), u(rng), u(rng)), b0(u(rng), u(rng), u(rng)),
        b1(u(rng), u(rng), u(rng));
    const V3 a(a0, a1), b(b0, b1);
    EXPECT_EQ(a.dot(b).lane0(), a0.dot(b0));
    EXPECT_EQ(a.dot(b).lane1(), a1.dot(b1));
    EXPECT_EQ(a.norm().lane1(), a1.norm());
    EXPECT_TRUE(a.cross(b).lane0() == a0.cross(b0));
    EXPECT_TRUE(a.cross(b).lane1() == a1.cross(b1));
    const D2 s(u(rng), u(rng));
    EXPECT_TRUE((a / s).lane0() == Vec3(a0 / s.lane0()));
    EXPECT_TRUE((s * a - b).lane1() == Vec3(s.lane1() * a1 - b1));
    EXPECT_EQ(fabs(s).lane0(), std::fabs(s.lane0()));
    EXPECT_EQ((-s).lane1(), -s.lane1());
    const auto m = s > 0.0;
    EXPECT_TRUE(select(m, a, b).lane0() == (s.lane0() > 0.0 ? a0 : b0));
    EXPECT_TRUE(select(m, a, b).lane1() == (s.lane1() > 0.0 ? a1 : b1));
  }
  const double nan = std::nan("");
  const D2 x(nan, 1.0);
  EXPECT_EQ(select(x > 0.0, D2(1.0, 1.0), D2(2.0, 2.0)).lane0(), 2.0);  // NaN > 0 is false
  EXPECT_EQ(select(x > 0.0, D2(1.0, 1.0), D2(2.0, 2.0)).lane1(), 1.0);
}
#endif

}  // namespace
}  // namespace slagdem
