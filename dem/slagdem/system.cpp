#include "slagdem/system.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <limits>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "slagdem/contact/model.hpp"
#include "slagdem/lanes.hpp"
#include "slagdem/parallel/domain.hpp"

namespace slagdem {

namespace {
// max that keeps a NaN once it has seen one (std::max(m, NaN) is m): the displacement guard must see
// a non-finite particle, not drop it
inline double nan_max(double m, double d) { return d > m || d != d ? d : m; }
}  // namespace

// What the force loops update in a system besides the particles.
class ForceEngineAccess {
 public:
  static ContactCounts& counts(System& s) { return s.rec_.counts; }
  static NeighborList& neighbor_list(System& s) { return s.nl_; }
};

namespace {

using contact::Contact;
using contact::ContactResult;

[[noreturn]] void overlap_fault(const System& s, std::size_t i, std::int64_t other_id, double delta,
                                double r) {
  const Particles& p = s.particles();
  const Case& c = s.config();
  double max_mu_r = 0.0;
  for (const Interaction& in : c.interactions) max_mu_r = std::max(max_mu_r, in.rolling_friction);
  const std::string hint =
      (c.models.rolling == "cdt" && max_mu_r > 1.0)
          ? fmt::format(" With rolling friction mu_r = {:g} the cdt torque reverses a particle's spin every step at "
                        "this time step and pumps energy into the contacts: use models.rolling: cdt_noreverse, or a "
                        "time step of 1e-10 s.", max_mu_r)
          : std::string();
  throw SimulationError(fmt::format(
      "excessive overlap at step {} (t = {:.9g} s): particle {} at ({:.6g}, {:.6g}, {:.6g}) m overlaps {} "
      "by {:.4g} m = {:.3g} R (limit {} R). The contact is too stiff for the time step or the particles "
      "hit too fast: reduce time.dt (now {:.3g} s) or check the case's forces.{}",
      s.step_count(), s.time(), p.id[i], p.x[i].x(), p.x[i].y(), p.x[i].z(),
      other_id < 0 ? std::string(other_id == -1 ? "the cylinder wall" : "a plane wall")
                   : fmt::format("particle {}", other_id),
      delta, delta / r, c.guards.max_overlap_fraction, s.dt(), hint));
}

template <class M>
class ForceEngineImpl final : public ForceEngine {
 public:
  // the model's history, then one slot that is 1 while the pair touches (the contact flag)
  int history_size() const override { return H; }

  void contacts(System& s, const std::vector<std::uint32_t>* pairs) override {
    Particles& p = s.particles();
    ContactCounts& cc = ForceEngineAccess::counts(s);
    cc.pair_contacts = cc.wall_contacts = 0;
    if (pairs == nullptr) {
      const auto n_pairs = static_cast<std::uint32_t>(s.neighbor_list().pair_count());
      pairs_of(s, p, cc, n_pairs, [](std::uint32_t m) { return m; });
    } else {
      const std::uint32_t* ks = pairs->data();
      pairs_of(s, p, cc, static_cast<std::uint32_t>(pairs->size()), [ks](std::uint32_t m) { return ks[m]; });
    }
    wall_loop(s, p, cc);
  }

  void contacts_in_two_parts(System& s, const std::vector<std::uint32_t>& first,
                             const std::vector<std::uint32_t>& second, const std::function<void()>& between) override {
    Particles& p = s.particles();
    ContactCounts& cc = ForceEngineAccess::counts(s);
    cc.pair_contacts = cc.wall_contacts = 0;
    const std::uint32_t* k1 = first.data();
    pairs_of(s, p, cc, static_cast<std::uint32_t>(first.size()), [k1](std::uint32_t m) { return k1[m]; });
    wall_loop(s, p, cc);
    between();
    const std::uint32_t* k2 = second.data();
    pairs_of(s, p, cc, static_cast<std::uint32_t>(second.size()), [k2](std::uint32_t m) { return k2[m]; });
  }

 private:
  static constexpr int H = M::history_size + 1;
  static constexpr int kFlag = H - 1;
  static constexpr int kWallFlag = kWallHistorySize - 1;
  static_assert(M::history_size <= kWallFlag, "wall history slots too few for this model");

  // The listed pairs pair(0), ..., pair(count - 1) (increasing). One loop over the pairs (not over
  // the rows of the list, which hold 1-3 pairs each here: the row loop's exits cost more than the
  // pairs). The force and torque
  // on the head i of the touching pairs are summed apart and added to p.f[i] when the next
  // touching pair has another head, and at the end: the same sums in the same order as a loop over
  // the rows that adds its sum at the end of a row with contacts.
  template <class Pair>
  void pair_loop(System& s, Particles& p, ContactCounts& cc, std::uint32_t count, Pair pair) {
    const Geometry& g = s.geometry();
    const contact::PairTable& table = s.pairs();
    NeighborList& nl = ForceEngineAccess::neighbor_list(s);
    const double dt = s.dt();
    const double overlap_limit = s.config().guards.max_overlap_fraction;
    const std::size_t n_owned = s.owned_count();
    const std::uint32_t* heads = nl.heads.data();
    const std::uint32_t* partners = nl.neighbors.data();
    std::uint8_t* const loaded = s.loaded_forces(p.size());
    constexpr std::uint32_t kNone = 0xffffffffu;
    std::uint32_t head = kNone;  // the particle whose sums fi, ti are open
    Vec3 fi = Vec3::Zero();
    Vec3 ti = Vec3::Zero();
    for (std::uint32_t m = 0; m < count; ++m) {
      const std::uint32_t k = pair(m);
      const std::uint32_t i = heads[k];
      const std::uint32_t j = partners[k];
      Vec3 d = p.x[i] - p.x[j];
      d.z() = g.wrap_dz(d.z());
      const double ri = p.radius[i];
      const double rsum = ri + p.radius[j];
      const double r2 = d.squaredNorm();
      if (r2 >= rsum * rsum) {
        if (nl.slot[k] != NeighborList::kNoSlot) separated(nl, k);
        continue;
      }
      if (i != head) {
        if (head != kNone) {
          p.f[head] += fi;
          p.torque[head] += ti;
        }
        head = i;
        loaded[i] = 1;
        fi = Vec3::Zero();
        ti = Vec3::Zero();
      }
      // a pair is listed under its lower id; one whose lower-id particle is a ghost (a copy of a
      // particle of another process) is computed here too, for the owned partner, and counted
      // where that particle is owned
      const int own = i < n_owned;
      double* hist = nl.slot[k] == NeighborList::kNoSlot ? nl.acquire(k) : nl.history(k);
      const Contact c = pair_contact(s, p, i, j, d, r2, rsum, overlap_limit);
      if (hist[kFlag] == 0.0) {
        cc.pair_impacts += own;
        hist[kFlag] = 1.0;
      }
      cc.pair_contacts += own;
      const ContactResult r = M::evaluate(table(p.material[i], p.material[j]), c, hist, dt);
      fi += r.f_i;
      ti += r.torque_i;
      p.f[j] -= r.f_i;
      p.torque[j] += r.torque_j;
      loaded[j] = 1;
    }
    if (head != kNone) {  // (adding the zero vectors would change nothing, not even a zero's sign)
      p.f[head] += fi;
      p.torque[head] += ti;
    }
  }

  // The overlap guard of pair (i, j): a fault when delta exceeds the limit's share of the smaller radius.
  static void pair_overlap_check(const System& s, const Particles& p, std::uint32_t i, std::uint32_t j, double delta,
                                 double overlap_limit) {
    const double r = std::min(p.radius[i], p.radius[j]);
    if (delta > overlap_limit * r) overlap_fault(s, i, p.id[j], delta, r);
  }

  // Pair (i, j) at d = x_i - x_j (z wrapped), |d|^2 = r2 < rsum^2, rsum = r_i + r_j.
  static Contact pair_contact(const System& s, const Particles& p, std::uint32_t i, std::uint32_t j, const Vec3& d,
                              double r2, double rsum, double overlap_limit) {
    Contact c;
    c.dist = std::sqrt(r2);
    c.n = d / c.dist;
    c.delta = rsum - c.dist;
    c.ri = p.radius[i];
    c.rj = p.radius[j];
    pair_overlap_check(s, p, i, j, c.delta, overlap_limit);
    c.reff = c.ri * c.rj / rsum;
    c.meff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
    c.cri = c.ri - 0.5 * c.delta;
    c.crj = c.rj - 0.5 * c.delta;
    c.inv_inertia_i = p.inv_inertia[i];
    c.inv_inertia_j = p.inv_inertia[j];
    c.vr = p.v[i] - p.v[j];
    c.wi = p.omega[i];
    c.wj = p.omega[j];
    c.wall = false;
    return c;
  }

  template <class Pair>
  void pairs_of(System& s, Particles& p, ContactCounts& cc, std::uint32_t count, Pair pair) {
#if defined(SLAGDEM_HAVE_LANES)
    if (s.lane_contacts()) return pair_loop_lanes(s, p, cc, count, pair);
#endif
    pair_loop(s, p, cc, count, pair);
  }

#if defined(SLAGDEM_HAVE_LANES)
  // A pair that touches: its list index k, i and j, d = x_i - x_j (z wrapped), |d|^2, r_i + r_j.
  struct Touching {
    std::uint32_t k, i, j;
    double r2, rsum;
    Vec3 d;
  };
  std::vector<Touching> touching_;

  // pair_loop's results, bit for bit, with the contacts evaluated two at a time in SIMD lanes:
  // 1. in the list's order, the pairs that touch are collected, their history slots taken and their
  //    impacts counted, and the slots of pairs that have just separated given back (the slot pool's
  //    operations in pair_loop's order);
  // 2. the touching pairs are evaluated in twos (an odd last one alone), and their forces and torques
  //    added in pair_loop's order; each lane does the one-contact formulas' operations
  //    (contact/lane_math.hpp), and a pair whose overlap is too large is reported where pair_loop
  //    reports it.
  template <class Pair>
  void pair_loop_lanes(System& s, Particles& p, ContactCounts& cc, std::uint32_t count, Pair pair) {
    using contact::lanes2::D2;
    using contact::lanes2::V3;
    const Geometry& g = s.geometry();
    NeighborList& nl = ForceEngineAccess::neighbor_list(s);
    const std::size_t n_owned = s.owned_count();
    const std::uint32_t* heads = nl.heads.data();
    const std::uint32_t* partners = nl.neighbors.data();
    touching_.clear();
    for (std::uint32_t m = 0; m < count; ++m) {
      const std::uint32_t k = pair(m);
      // (pair_loop's lines: kept inline in both loops, a shared helper returning them cost 3 % here)
      const std::uint32_t i = heads[k];
      const std::uint32_t j = partners[k];
      Vec3 d = p.x[i] - p.x[j];
      d.z() = g.wrap_dz(d.z());
      const double rsum = p.radius[i] + p.radius[j];
      const double r2 = d.squaredNorm();
      if (r2 >= rsum * rsum) {
        if (nl.slot[k] != NeighborList::kNoSlot) separated(nl, k);
        continue;
      }
      const int own = i < n_owned;
      double* hist = nl.slot[k] == NeighborList::kNoSlot ? nl.acquire(k) : nl.history(k);
      if (hist[kFlag] == 0.0) {
        cc.pair_impacts += own;
        hist[kFlag] = 1.0;
      }
      cc.pair_contacts += own;
      touching_.push_back({k, i, j, r2, rsum, d});
    }

    const contact::PairTable& table = s.pairs();
    const double dt = s.dt();
    const double overlap_limit = s.config().guards.max_overlap_fraction;
    std::uint8_t* const loaded = s.loaded_forces(p.size());
    constexpr std::uint32_t kNone = 0xffffffffu;
    std::uint32_t head = kNone;  // the particle whose sums fi, ti are open
    Vec3 fi = Vec3::Zero();
    Vec3 ti = Vec3::Zero();
    auto add = [&](const Touching& t, const Vec3& f_i, const Vec3& torque_i, const Vec3& torque_j) {
      if (t.i != head) {
        if (head != kNone) {
          p.f[head] += fi;
          p.torque[head] += ti;
        }
        head = t.i;
        loaded[t.i] = 1;
        fi = Vec3::Zero();
        ti = Vec3::Zero();
      }
      fi += f_i;
      ti += torque_i;
      p.f[t.j] -= f_i;
      p.torque[t.j] += torque_j;
      loaded[t.j] = 1;
    };
    auto check = [&](const Touching& t, double delta) { pair_overlap_check(s, p, t.i, t.j, delta, overlap_limit); };
    const std::size_t n = touching_.size();
    std::size_t b = 0;
    for (; b + 1 < n; b += 2) {
      const Touching& a = touching_[b];
      const Touching& e = touching_[b + 1];
      contact::ContactT<V3> c;
      const D2 rsum(a.rsum, e.rsum);
      c.dist = sqrt(D2(a.r2, e.r2));
      c.n = V3(a.d, e.d) / c.dist;
      c.delta = rsum - c.dist;
      c.ri = D2(p.radius[a.i], p.radius[e.i]);
      c.rj = D2(p.radius[a.j], p.radius[e.j]);
      c.reff = c.ri * c.rj / rsum;
      const D2 mi(p.mass[a.i], p.mass[e.i]), mj(p.mass[a.j], p.mass[e.j]);
      c.meff = mi * mj / (mi + mj);
      c.cri = c.ri - 0.5 * c.delta;
      c.crj = c.rj - 0.5 * c.delta;
      c.inv_inertia_i = D2(p.inv_inertia[a.i], p.inv_inertia[e.i]);
      c.inv_inertia_j = D2(p.inv_inertia[a.j], p.inv_inertia[e.j]);
      c.vr = V3(p.v[a.i], p.v[e.i]) - V3(p.v[a.j], p.v[e.j]);
      c.wi = V3(p.omega[a.i], p.omega[e.i]);
      c.wj = V3(p.omega[a.j], p.omega[e.j]);
      c.wall = false;
      const contact::PairCoeffs2 pc(table(p.material[a.i], p.material[a.j]), table(p.material[e.i], p.material[e.j]));
      const contact::ContactResultT<V3> r = M::evaluate(pc, c, contact::lanes2::Hist2{nl.history(a.k), nl.history(e.k)}, dt);
      check(a, c.delta.lane0());
      add(a, r.f_i.lane0(), r.torque_i.lane0(), r.torque_j.lane0());
      check(e, c.delta.lane1());
      add(e, r.f_i.lane1(), r.torque_i.lane1(), r.torque_j.lane1());
    }
    if (b < n) {
      const Touching& a = touching_[b];
      const Contact c = pair_contact(s, p, a.i, a.j, a.d, a.r2, a.rsum, overlap_limit);
      const ContactResult r = M::evaluate(table(p.material[a.i], p.material[a.j]), c, nl.history(a.k), dt);
      add(a, r.f_i, r.torque_i, r.torque_j);
    }
    if (head != kNone) {
      p.f[head] += fi;
      p.torque[head] += ti;
    }
  }
#endif

  // A listed pair with a history that no longer touches.
  static void separated(NeighborList& nl, std::uint32_t k) {
    if constexpr (M::tangential_type::keep_after_separation) {
      // LIGGGHTS 3.8: xi is kept until the next list rebuild; the rolling history is cleared
      double* hist = nl.history(k);
      if (hist[kFlag] != 0.0)  // the contact just ended
        for (int m = M::tangential_type::history_size; m < H; ++m) hist[m] = 0.0;
    } else {
      nl.release(k);  // the contact just ended: its history is zeroed and its slot given back
    }
  }

  // One particle against one wall: n points from the wall into the particle, s is the
  // centre's distance to the wall.
  static void wall_contact(System& s, Particles& p, std::size_t i, int wall, const Vec3& n, double dist,
                           const contact::PairCoeffs& pc, ContactCounts& cc, std::uint8_t* loaded) {
    if (!wall_touches(s, p, i, wall, n, dist, cc)) return;
    const Contact c = wall_contact_of(s, p, i, wall, n, dist);
    const ContactResult r = M::evaluate(pc, c, p.wall_hist(i, wall), s.dt());
    p.f[i] += r.f_i;
    p.torque[i] += r.torque_i;
    loaded[i] = 1;
  }
  // Whether particle i touches the wall (its history slot taken, the impact counted and a first
  // touch recorded); if not, a slot it holds is given back.
  static bool wall_touches(System& s, Particles& p, std::size_t i, int wall, const Vec3& n, double dist,
                           ContactCounts& cc) {
    if (dist >= p.radius[i]) {
      if (p.wall_slot_of(i, wall) != kNoWallSlot) p.wall_release(i, wall);  // the contact just ended
      return false;
    }
    double* hist = p.wall_slot_of(i, wall) == kNoWallSlot ? p.wall_acquire(i, wall) : p.wall_hist(i, wall);
    if (hist[kWallFlag] == 0.0) {
      ++cc.wall_impacts;
      hist[kWallFlag] = 1.0;
    }
    ++cc.wall_contacts;
    if (!p.touched_wall[i]) s.note_first_wall_contact(i, wall, n);
    return true;
  }
  static void wall_overlap_check(const System& s, std::size_t i, int wall, double delta, double ri) {
    if (delta > s.config().guards.max_overlap_fraction * ri) overlap_fault(s, i, wall == kCylinder ? -1 : -2, delta, ri);
  }
  static Contact wall_contact_of(const System& s, const Particles& p, std::size_t i, int wall, const Vec3& n,
                                 double dist) {
    const double ri = p.radius[i];
    Contact c;
    c.n = n;
    c.dist = dist;
    c.delta = ri - dist;
    wall_overlap_check(s, i, wall, c.delta, ri);
    c.ri = ri;
    c.rj = 0.0;
    c.reff = ri;
    c.meff = p.mass[i];
    c.cri = ri - 0.5 * c.delta;
    c.crj = 0.0;
    c.inv_inertia_i = p.inv_inertia[i];
    c.inv_inertia_j = 0.0;
    c.vr = p.v[i];
    c.wi = p.omega[i];
    c.wj = Vec3::Zero();
    c.wall = true;
    return c;
  }

#if defined(SLAGDEM_HAVE_LANES)
  // A particle touching a wall: its normal into the particle and its centre's distance to the wall.
  struct WallTouching {
    std::uint32_t i;
    int wall;
    const contact::PairCoeffs* pc;
    double dist;
    Vec3 n;
  };
  std::vector<WallTouching> wall_touching_;

  // wall_loop's results, bit for bit, with the wall contacts evaluated two at a time in SIMD lanes
  // (as pair_loop_lanes): the contacts are found, and their slots, impacts and first touches noted,
  // in wall_loop's order; then evaluated in twos and added to the particles in that order.
  void wall_loop_lanes(System& s, Particles& p, ContactCounts& cc) {
    using contact::lanes2::D2;
    using contact::lanes2::V3;
    const int wm = s.wall_material_index();
    const contact::PairTable& table = s.pairs();
    std::uint8_t* const loaded = s.loaded_forces(p.size());
    wall_touching_.clear();
    for_each_wall_candidate(s, p, [&](std::uint32_t i, int wall, const Vec3& n, double dist) {
      if (wall_touches(s, p, i, wall, n, dist, cc)) wall_touching_.push_back({i, wall, &table(p.material[i], wm), dist, n});
    });

    const double dt = s.dt();
    auto add = [&](std::uint32_t i, const Vec3& f, const Vec3& torque) {
      p.f[i] += f;
      p.torque[i] += torque;
      loaded[i] = 1;
    };
    const std::size_t n = wall_touching_.size();
    std::size_t b = 0;
    for (; b + 1 < n; b += 2) {
      const WallTouching& a = wall_touching_[b];
      const WallTouching& e = wall_touching_[b + 1];
      contact::ContactT<V3> c;
      c.n = V3(a.n, e.n);
      c.dist = D2(a.dist, e.dist);
      c.ri = D2(p.radius[a.i], p.radius[e.i]);
      c.delta = c.ri - c.dist;
      c.rj = D2(0.0, 0.0);
      c.reff = c.ri;
      c.meff = D2(p.mass[a.i], p.mass[e.i]);
      c.cri = c.ri - 0.5 * c.delta;
      c.crj = D2(0.0, 0.0);
      c.inv_inertia_i = D2(p.inv_inertia[a.i], p.inv_inertia[e.i]);
      c.inv_inertia_j = D2(0.0, 0.0);
      c.vr = V3(p.v[a.i], p.v[e.i]);
      c.wi = V3(p.omega[a.i], p.omega[e.i]);
      c.wj = V3::Zero();
      c.wall = true;
      const contact::ContactResultT<V3> r = M::evaluate(
          contact::PairCoeffs2(*a.pc, *e.pc), c, contact::lanes2::Hist2{p.wall_hist(a.i, a.wall), p.wall_hist(e.i, e.wall)}, dt);
      wall_overlap_check(s, a.i, a.wall, c.delta.lane0(), p.radius[a.i]);
      add(a.i, r.f_i.lane0(), r.torque_i.lane0());
      wall_overlap_check(s, e.i, e.wall, c.delta.lane1(), p.radius[e.i]);
      add(e.i, r.f_i.lane1(), r.torque_i.lane1());
    }
    if (b < n) {
      const WallTouching& a = wall_touching_[b];
      const Contact c = wall_contact_of(s, p, a.i, a.wall, a.n, a.dist);
      const ContactResult r = M::evaluate(*a.pc, c, p.wall_hist(a.i, a.wall), dt);
      add(a.i, r.f_i, r.torque_i);
    }
  }
#endif

  void wall_loop(System& s, Particles& p, ContactCounts& cc) {
#if defined(SLAGDEM_HAVE_LANES)
    if (s.lane_contacts()) return wall_loop_lanes(s, p, cc);
#endif
    const int wm = s.wall_material_index();
    const contact::PairTable& table = s.pairs();
    std::uint8_t* const loaded = s.loaded_forces(p.size());
    for_each_wall_candidate(s, p, [&](std::uint32_t i, int wall, const Vec3& n, double dist) {
      wall_contact(s, p, i, wall, n, dist, table(p.material[i], wm), cc, loaded);
    });
  }

  // visit(i, wall, n, dist) for each wall candidate: n the wall's normal into particle i, dist its
  // centre's distance to the wall; cylinder, then z_min, then z_max. A cylinder candidate with rho^2
  // below (R - r)^2 (1 - 1e-12) is clear of the wall (R - rho exceeds r by about 1e-12 R, far more
  // than the rounding of rho and of R - rho): its slot is given back here, as wall_touches would with
  // rho computed, without the square root, and it is not visited.
  template <class Visit>
  static void for_each_wall_candidate(System& s, Particles& p, Visit&& visit) {
    const Geometry& g = s.geometry();
    const double R = g.cylinder_radius;
    for (const std::uint32_t i : s.wall_candidates(kCylinder)) {
      const Vec3& x = p.x[i];
      const double rho2 = x.x() * x.x() + x.y() * x.y();
      const double ri = p.radius[i];
      if (ri < R && rho2 < (R - ri) * (R - ri) * (1.0 - 1e-12)) {
        if (p.wall_slot_of(i, kCylinder) != kNoWallSlot) p.wall_release(i, kCylinder);
        continue;
      }
      const double rho = std::sqrt(rho2);
      visit(i, kCylinder, rho > 0.0 ? Vec3(-x.x() / rho, -x.y() / rho, 0.0) : Vec3(1.0, 0.0, 0.0), R - rho);
    }
    for (const std::uint32_t i : s.wall_candidates(kZMin)) visit(i, kZMin, Vec3(0, 0, 1), p.x[i].z() - g.z_min);
    for (const std::uint32_t i : s.wall_candidates(kZMax)) visit(i, kZMax, Vec3(0, 0, -1), g.z_max - p.x[i].z());
  }
};

}  // namespace

System::System(const Case& c) : case_(c), geom_(Geometry::of(c.domain)), table_(c) {
  dt_ = c.time.dt;
  wall_material_index_ = c.material_index(c.wall_material);
  engine_ = contact::with_model<std::unique_ptr<ForceEngine>>(c.models, [](auto model) -> std::unique_ptr<ForceEngine> {
    return std::make_unique<ForceEngineImpl<decltype(model)>>();
  });
}

System::~System() = default;
System::System(System&&) noexcept = default;
System& System::operator=(System&&) noexcept = default;

int System::history_size() const { return engine_->history_size(); }

void System::attach(parallel::Domain* domain) {
  domain_ = domain;
  if (domain_ == nullptr) return;
  std::vector<double> density;
  for (const Material& m : case_.materials) density.push_back(m.density);
  domain_->set_densities(std::move(density));
}

void System::set_particles(Particles p) {
  const int walls = geom_.periodic_z ? 1 : 3;
  const std::size_t n = p.size();
  if (p.n_walls != walls || p.wall_slot.size() != n * static_cast<std::size_t>(walls)) p.reset_wall_history(walls);
  p.resize_fields(n);  // the arrays not given (forces, build positions, wall flags, the derived ones) zero
  for (std::size_t i = 0; i < n; ++i)
    p.set_mass(i, case_.materials[static_cast<std::size_t>(p.material[i])].density);
  p_ = std::move(p);
  n_owned_ = n;
  need_rebuild_ = true;
  stepped_ = false;
}

void System::setup() {
  rebuild(true);  // the first build sorts too: particles from a file or the insertion come in any order
  compute_forces();
}

void System::compute_forces() {
  for (std::size_t i = 0; i < p_.size(); ++i) {
    p_.f[i].setZero();
    p_.torque[i].setZero();
  }
  engine_->contacts(*this, nullptr);
  if (case_.body_force.type == BodyForceType::swirl)
    for (std::size_t i = 0; i < n_owned_; ++i) p_.f[i] += body_force(p_.mass[i], p_.x[i]);
  loaded_.assign(p_.size(), 1);
}

namespace {
// (of the first n particles: the owned ones)
void find_wall_candidates(const Particles& p, std::size_t n, const std::vector<Vec3>& xs, const Geometry& g,
                          double skin, std::vector<std::uint32_t>& cyl,
                          std::vector<std::uint32_t>& zmin, std::vector<std::uint32_t>& zmax) {
  cyl.clear();
  zmin.clear();
  zmax.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = xs[i];
    const double reach = g.cylinder_radius - p.radius[i] - skin;
    if (reach <= 0.0 || x.x() * x.x() + x.y() * x.y() > reach * reach) cyl.push_back(static_cast<std::uint32_t>(i));
    if (!g.periodic_z) {
      if (x.z() - g.z_min < p.radius[i] + skin) zmin.push_back(static_cast<std::uint32_t>(i));
      if (g.z_max - x.z() < p.radius[i] + skin) zmax.push_back(static_cast<std::uint32_t>(i));
    }
  }
}
}  // namespace

// Every neighbor.sort_every builds: the particles re-sorted by cell for memory locality (a pure
// reordering: the forces on each particle are summed in another order, which changes round-off only).
void System::sort_by_cell_if_due(bool allow_sort) {
  const int sort_every = case_.neighbor.sort_every;
  if (!allow_sort || sort_every <= 0 || nl_.builds % sort_every != 0) return;
  if (p_.size() > 0) {
    double rmax = 0.0;
    for (double r : p_.radius) rmax = std::max(rmax, r);
    nl_.grid.build(p_.x, geom_, 2.0 * rmax + case_.neighbor.skin);
    p_.permute(nl_.grid.by_cell());
  }
  ++rec_.sorts;
}

void System::rebuild(bool allow_sort) {
  if (domain_ != nullptr) {
    rebuild_decomposed(allow_sort);
    return;
  }
  // wrap periodic z (only here, as LIGGGHTS does at re-neighbouring)
  if (geom_.periodic_z) {
    const double l = geom_.lz();
    for (Vec3& x : p_.x) {
      if (x.z() < geom_.z_min) x.z() += l;
      else if (x.z() >= geom_.z_max) x.z() -= l;
    }
  }
  NeighborList::Saved saved = nl_.save_history(p_);
  sort_by_cell_if_due(allow_sort);
  for (std::size_t i = 0; i < p_.size(); ++i) p_.x_build[i] = p_.x[i];
  rebuild_from_build_positions(saved);
}

void System::rebuild_from_build_positions(const NeighborList::Saved& history) {
  const double skin = case_.neighbor.skin;
  // from x_build (equal to x except on restart, where x may have moved since)
  nl_.build(p_, p_.x_build, geom_, skin, engine_->history_size(), history, n_owned_);
  find_wall_candidates(p_, n_owned_, p_.x_build, geom_, skin, near_wall_[kCylinder], near_wall_[kZMin], near_wall_[kZMax]);
  if (domain_ != nullptr) {
    // rows whose pairs need no ghost (computed while the ghosts' positions are on their way),
    // then the rest: owned particles with a ghost partner, and the ghosts that head a pair
    // (as spans of the pair list: the pairs of consecutive rows of one kind are one span)
    interior_spans_.clear();
    boundary_spans_.clear();
    const auto add_row = [&](std::vector<std::uint32_t>& spans, std::size_t i) {
      const std::uint32_t k0 = nl_.offsets[i], k1 = nl_.offsets[i + 1];
      if (k1 == k0) return;
      if (!spans.empty() && spans.back() == k0) spans.back() = k1;
      else spans.insert(spans.end(), {k0, k1});
    };
    for (std::size_t i = 0; i < n_owned_; ++i) {
      bool ghost_partner = false;
      for (std::uint32_t k = nl_.offsets[i]; k < nl_.offsets[i + 1] && !ghost_partner; ++k)
        ghost_partner = nl_.neighbors[k] >= n_owned_;
      add_row(ghost_partner ? boundary_spans_ : interior_spans_, i);
    }
    for (std::size_t i = n_owned_; i < p_.size(); ++i) add_row(boundary_spans_, i);
  }
  note_uniformity();
  need_rebuild_ = false;
  max_disp2_ = 0.0;
  near_reach_ = -1.0;
  loaded_.assign(p_.size(), 1);  // (the particles may have been reordered, or come and gone)
}

// The pairs the force loop must visit until a particle moves farther than a reach r from its
// position at the last build (dynamic pruning of the Verlet list): a pair whose centres were
// d0 >= ri + rj + 2 r apart at the build cannot touch before then (each centre has moved less
// than r), so with the same forces in the same order only the pairs with d0 < ri + rj + 2 r, or
// with a history slot (touching, or holding a history kept after separation), are visited.
// The reach is twice the current largest displacement (at least skin/64, at most skin/2, where
// the list is rebuilt), so the selection is redone a few times between two builds.
void System::select_near_pairs() {
  const double skin = case_.neighbor.skin;
  const double reach = !prune_ ? std::numeric_limits<double>::infinity()
                               : std::min(0.5 * skin, std::max(2.0 * std::sqrt(max_disp2_), skin / 64.0));
  const auto select = [&](std::vector<std::uint32_t>& out, std::uint32_t k0, std::uint32_t k1) {
    for (std::uint32_t k = k0; k < k1; ++k) {
      const std::uint32_t i = nl_.heads[k], j = nl_.neighbors[k];
      Vec3 d = p_.x_build[i] - p_.x_build[j];
      d.z() = geom_.wrap_dz(d.z());
      // (a relative margin of 1e-9 covers the round-off of both distances by far)
      const double lim = (p_.radius[i] + p_.radius[j] + 2.0 * reach) * (1.0 + 1e-9);
      if (d.squaredNorm() < lim * lim || nl_.slot[k] != NeighborList::kNoSlot) out.push_back(k);
    }
  };
  for (auto& v : near_pairs_) v.clear();
  if (domain_ == nullptr) {
    select(near_pairs_[0], 0, static_cast<std::uint32_t>(nl_.pair_count()));
  } else {
    for (std::size_t m = 0; m < interior_spans_.size(); m += 2) select(near_pairs_[0], interior_spans_[m], interior_spans_[m + 1]);
    for (std::size_t m = 0; m < boundary_spans_.size(); m += 2) select(near_pairs_[1], boundary_spans_[m], boundary_spans_[m + 1]);
  }
  near_reach_ = reach;
  ++pair_selections_;
  if (domain_ != nullptr) {
    // The ghosts' per-step update then carries only the ghosts of these pairs (the others cannot
    // touch an owned particle meanwhile). The update of this step was started with the previous
    // selection: it is finished, and the newly selected ghosts are brought up to date at once.
    std::vector<std::uint32_t> needed;
    for (const std::uint32_t k : near_pairs_[1]) {
      if (nl_.heads[k] >= n_owned_) needed.push_back(nl_.heads[k]);
      if (nl_.neighbors[k] >= n_owned_) needed.push_back(nl_.neighbors[k]);
    }
    std::sort(needed.begin(), needed.end());
    needed.erase(std::unique(needed.begin(), needed.end()), needed.end());
    finish_ghosts();
    const auto t0 = std::chrono::steady_clock::now();
    domain_->select_ghosts(needed, n_owned_);
    domain_->update_ghosts(p_, n_owned_);
    communication_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
}

// A neighbour build of a decomposed run: the owned particles' z wrapped and x_build set, the
// particles that left the sector sent to their process with their histories (parallel/domain.hpp),
// the owned ones re-sorted by cell when due, the ghosts exchanged, the list built over both.
void System::rebuild_decomposed(bool allow_sort) {
  finish_ghosts();  // (their values are not needed: the build sends new ghosts)
  if (geom_.periodic_z) {
    const double l = geom_.lz();
    for (std::size_t i = 0; i < n_owned_; ++i) {
      Vec3& x = p_.x[i];
      if (x.z() < geom_.z_min) x.z() += l;
      else if (x.z() >= geom_.z_max) x.z() -= l;
    }
  }
  NeighborList::Saved saved = nl_.save_history(p_);
  for (std::size_t i = 0; i < n_owned_; ++i) p_.x_build[i] = p_.x[i];
  const auto t0 = std::chrono::steady_clock::now();
  n_owned_ = domain_->migrate(p_, n_owned_, saved, engine_->history_size());
  communication_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sort_by_cell_if_due(allow_sort);  // (the owned particles only: the ghosts were dropped)
  const auto t1 = std::chrono::steady_clock::now();
  domain_->exchange_ghosts(p_, n_owned_, case_.neighbor.skin);
  communication_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  rebuild_from_build_positions(saved);
}

void System::distribute_from_build_positions(NeighborList::Saved history) {
  if (domain_ == nullptr) {
    rebuild_from_build_positions(history);
    return;
  }
  n_owned_ = domain_->migrate(p_, n_owned_, history, engine_->history_size());
  domain_->exchange_ghosts(p_, n_owned_, case_.neighbor.skin);
  rebuild_from_build_positions(history);
}

// With a decomposition, after a pass: the largest displacement of all processes and the sum of
// their kinetic energies (one collective: each process's three numbers gathered, then reduced in
// process order, the same on every process), and the ghosts refreshed.
void System::synchronize(PassState& ps, bool ghosts) {
  const double mine[3] = {ps.maxd2, ps.e.translational, ps.e.rotational};
  if (!(ps.maxd2 < 1e300)) report_nan();  // here, before the others are waited for
  const auto t0 = std::chrono::steady_clock::now();
  // the ghosts' new positions go out first and arrive while the energies are gathered and the
  // contacts away from the sector boundaries are computed (finish_ghosts, in advance)
  if (ghosts) {
    domain_->start_ghost_update(p_, n_owned_);
    ghosts_pending_ = true;
  }
  const std::vector<double> all = domain_->comm().all_gather(mine, 3);
  PassState out;
  for (std::size_t r = 0; r < all.size(); r += 3) {
    out.maxd2 = nan_max(out.maxd2, all[r]);
    out.e.translational += all[r + 1];
    out.e.rotational += all[r + 2];
  }
  ps = out;
  communication_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void System::finish_ghosts() {
  if (!ghosts_pending_) return;
  const auto t0 = std::chrono::steady_clock::now();
  domain_->finish_ghost_update(p_, n_owned_);
  ghosts_pending_ = false;
  communication_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The passes over the particles. One step of velocity Verlet is: half kick and drift (A), the
// contact forces, the body force and the second half kick (B). Between two steps that nobody
// looks at, B of one step and A of the next run as one pass (BA) over the particles, and that
// pass also clears the forces for the next contact loop. Each particle sees exactly the
// operations, in the same order, of the separate passes, so the results are bitwise the same.
void System::note_uniformity() {
  Uniform u;
  const std::size_t n = n_owned_;
  if (n > 0) {
    u = {true, p_.mass[0], p_.radius[0], p_.inv_mass[0], p_.inv_inertia[0]};
    for (std::size_t i = 1; i < n && u.on; ++i)
      u.on = p_.mass[i] == u.mass && p_.radius[i] == u.radius && p_.inv_mass[i] == u.inv_mass &&
             p_.inv_inertia[i] == u.inv_inertia;
  }
  uniform_ = u;
}

template <bool kBodyAndSecondHalf, bool kFirstHalf, bool kUniform>
void System::pass(PassState& ps) {
  const double dt = dt_;
  const double h = 0.5 * dt;
  const bool swirl = case_.body_force.type == BodyForceType::swirl;
  const std::size_t n = n_owned_;
  if (loaded_.size() != p_.size()) loaded_.assign(p_.size(), 1);
  // (local pointers: stores through them cannot move the arrays, so nothing is reloaded)
  Vec3* const x = p_.x.data();
  Vec3* const v = p_.v.data();
  Vec3* const w = p_.omega.data();
  Vec3* const force = p_.f.data();
  Vec3* const torque = p_.torque.data();
  const Vec3* const xb = p_.x_build.data();
  const double* const inv_mass = p_.inv_mass.data();
  const double* const inv_inertia = p_.inv_inertia.data();
  const double* const mass = p_.mass.data();
  const double* const radius = p_.radius.data();
  std::uint8_t* const loaded = loaded_.data();
  const Swirl swirl_force(case_.body_force);
  const Uniform u = uniform_;  // (in registers: stores to the particles cannot change it)
  Energies e;
  double maxd2 = 0.0;
  std::size_t i0 = 0;
#ifdef SLAGDEM_HAVE_LANES
  if (kBodyAndSecondHalf && kFirstHalf && kUniform && lanes_) {
    // Two particles at a time, in lanes: each lane does the operations of the loop below in the
    // same order (the swirl force's zero outside r' is added as +0 there too) and the energies are
    // summed in the particles' order, so the results are bitwise those of the loop below (the
    // largest displacement, kept lane by lane, is the same in any order).
    namespace L = lanes;
    const __m128d vhm = L::splat(h * u.inv_mass), vhi = L::splat(h * u.inv_inertia), vdt = L::splat(dt);
    const __m128d vk = L::splat(u.mass * swirl_force.omega * swirl_force.omega);
    const __m128d va = L::splat(swirl_force.a), vc2 = L::splat(swirl_force.cutoff2);
    const double ct = 0.5 * u.mass, cr = 0.5 * (0.4 * u.mass * u.radius * u.radius);
    const __m128d vct = L::splat(ct), vcr = L::splat(cr);
    __m128d vmax = L::zero();
    for (; i0 + 2 <= n; i0 += 2) {
      const std::size_t i = i0;
      const bool l0 = loaded[i] != 0, l1 = loaded[i + 1] != 0;
      L::V2 f{L::zero(), L::zero(), L::zero()}, t = f;
      if (l0 || l1) {
        const __m128d m = L::mask(l0, l1);
        f = L::select(L::load(force[i].data()), m);
        t = L::select(L::load(torque[i].data()), m);
      }
      L::V2 xi = L::load(x[i].data());
      if (swirl) {
        const __m128d rho2 = _mm_add_pd(_mm_mul_pd(xi.x, xi.x), _mm_mul_pd(xi.y, xi.y));
        const __m128d inside = _mm_cmpnge_pd(rho2, vc2);
        const __m128d sx = _mm_mul_pd(vk, _mm_sub_pd(xi.x, _mm_mul_pd(va, xi.y)));
        const __m128d sy = _mm_mul_pd(vk, _mm_add_pd(xi.y, _mm_mul_pd(va, xi.x)));
        f.x = _mm_add_pd(f.x, _mm_and_pd(sx, inside));
        f.y = _mm_add_pd(f.y, _mm_and_pd(sy, inside));
        f.z = _mm_add_pd(f.z, L::zero());
      }
      L::V2 vi = L::add_scaled(L::load(v[i].data()), vhm, f);
      L::V2 wi = L::add_scaled(L::load(w[i].data()), vhi, t);
      const __m128d et = _mm_mul_pd(vct, L::squared_norm(vi));
      const __m128d er = _mm_mul_pd(vcr, L::squared_norm(wi));
      e.translational += L::lane0(et);
      e.rotational += L::lane0(er);
      e.translational += L::lane1(et);
      e.rotational += L::lane1(er);
      vi = L::add_scaled(vi, vhm, f);
      xi = L::add_scaled(xi, vdt, vi);
      wi = L::add_scaled(wi, vhi, t);
      // (lane by lane: the largest of a set is the same in any order, a NaN is kept)
      const __m128d d2 = L::squared_norm(L::sub(xi, L::load(xb[i].data())));
      const __m128d keep = _mm_or_pd(_mm_cmpunord_pd(vmax, vmax), _mm_cmple_pd(d2, vmax));
      vmax = _mm_or_pd(_mm_and_pd(keep, vmax), _mm_andnot_pd(keep, d2));
      L::store(x[i].data(), xi);
      L::store(v[i].data(), vi);
      L::store(w[i].data(), wi);
      if (l0) {
        force[i].setZero();
        torque[i].setZero();
        loaded[i] = 0;
      }
      if (l1) {
        force[i + 1].setZero();
        torque[i + 1].setZero();
        loaded[i + 1] = 0;
      }
    }
    maxd2 = nan_max(nan_max(maxd2, L::lane0(vmax)), L::lane1(vmax));
  }
#endif
  for (std::size_t i = i0; i < n; ++i) {
    // a particle that no contact touched since its forces were cleared has f = torque = +0: they
    // are not read (nor cleared again), the same zeros are used
    const bool li = loaded[i] != 0;
    Vec3 f = Vec3::Zero();
    Vec3 t = Vec3::Zero();
    if (li) {
      f = force[i];
      t = torque[i];
    }
    const double hm = h * (kUniform ? u.inv_mass : inv_mass[i]);
    const double hi = h * (kUniform ? u.inv_inertia : inv_inertia[i]);
    const double mi = kUniform ? u.mass : mass[i];
    if constexpr (kBodyAndSecondHalf) {
      if (swirl) f += swirl_force(mi, x[i]);
      v[i] += hm * f;
      w[i] += hi * t;
      add_energies(mi, kUniform ? u.radius : radius[i], v[i], w[i], e);
    }
    if constexpr (kFirstHalf) {
      v[i] += hm * f;
      x[i] += dt * v[i];
      w[i] += hi * t;
      maxd2 = nan_max(maxd2, (x[i] - xb[i]).squaredNorm());
      if (li) {
        force[i].setZero();
        torque[i].setZero();
        loaded[i] = 0;
      }
    } else {
      force[i] = f;  // the state between runs: forces of the step just done, body force included
      loaded[i] = 1;
    }
  }
  ps.e = e;
  ps.maxd2 = maxd2;
}

bool System::lane_contacts() const {
#if defined(SLAGDEM_HAVE_LANES)
  return lane_contacts_;
#else
  return false;
#endif
}

bool System::lane_pass_active() const {
#ifdef SLAGDEM_HAVE_LANES
  return lanes_ && uniform_.on;
#else
  return false;
#endif
}

void System::end_of_step(const Energies& e) {
  step_energies_ = e;
  stepped_ = true;
  const double ke = e.total();
  note_kinetic_energy(ke);
}

void System::note_kinetic_energy(double ke) {
  if (ke > rec_.kinetic_peak.energy) rec_.kinetic_peak = {ke, rec_.time};
}

void System::note_first_wall_contact(std::size_t i, int wall, const Vec3& n) {
  Particles& p = p_;
  p.touched_wall[i] = 1;
  const double vn = -p.v[i].dot(n);
  rec_.impacts.push_back({p.id[i], rec_.step, rec_.time, {p.x[i].x(), p.x[i].y(), p.x[i].z()}, vn,
                          (p.v[i] + vn * n).norm(), wall});
}

RunRecord System::record() const {
  RunRecord r = rec_;
  r.builds = nl_.builds;
  return r;
}

void System::restore(RunRecord r) {
  nl_.builds = r.builds;
  rec_ = std::move(r);
}

void System::check_displacement(double maxd2) {
  if (!(maxd2 < 1e300)) report_nan();
  max_disp2_ = maxd2;
}

void System::advance(std::int64_t steps) {
  if (steps <= 0) return;
  if (need_rebuild_) setup();
  PassState ps;
  pass<false, true>(ps);  // A of the first step
  if (domain_ != nullptr) synchronize(ps, true);
  check_displacement(ps.maxd2);
  const double half_skin = 0.5 * case_.neighbor.skin;
  for (std::int64_t k = 0; k < steps; ++k) {
    if (max_disp2_ > half_skin * half_skin) rebuild(true);
    ++rec_.step;
    rec_.time = static_cast<double>(rec_.step) * dt_;
    if (near_reach_ < 0.0 || !(max_disp2_ <= near_reach_ * near_reach_)) select_near_pairs();
    if (domain_ == nullptr) engine_->contacts(*this, &near_pairs_[0]);
    else engine_->contacts_in_two_parts(*this, near_pairs_[0], near_pairs_[1], [this] { finish_ghosts(); });
    check_escape();
    if (k + 1 < steps) {
      pass<true, true>(ps);  // B of this step, A of the next
      if (domain_ != nullptr) synchronize(ps, true);
      end_of_step(ps.e);
      check_displacement(ps.maxd2);
    } else {
      pass<true, false>(ps);
      if (domain_ != nullptr) synchronize(ps, false);  // (the ghosts move with the next step's drift)
      end_of_step(ps.e);
    }
  }
}

// a particle that escaped the cylinder is a fault, not a silent loss
void System::check_escape() const {
  for (const std::uint32_t i : near_wall_[kCylinder]) {
    const Vec3& x = p_.x[i];
    if (x.x() * x.x() + x.y() * x.y() > geom_.cylinder_radius * geom_.cylinder_radius)
      throw SimulationError(fmt::format(
          "particle {} left the cylinder at step {} (t = {:.9g} s): at radius {:.6g} m > {:.6g} m. "
          "It went through the wall within one step: reduce time.dt (now {:.3g} s)",
          p_.id[i], rec_.step, rec_.time, std::hypot(x.x(), x.y()), geom_.cylinder_radius, dt_));
  }
}

void System::report_nan() const {
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!p_.x[i].allFinite() || !p_.v[i].allFinite() || !p_.omega[i].allFinite()) {
      throw SimulationError(fmt::format(
          "particle {} has a non-finite position, velocity or spin at step {} (t = {:.9g} s); "
          "last finite forces were too large: reduce time.dt (now {:.3g} s)",
          p_.id[i], rec_.step, rec_.time, dt_));
    }
  }
  throw SimulationError(fmt::format("non-finite displacement at step {}", rec_.step));
}

Energies System::energies() const {
  Energies e;
  for (std::size_t i = 0; i < n_owned_; ++i) add_energies(i, e);
  if (domain_ != nullptr) {
    std::vector<double> v = {e.translational, e.rotational};
    domain_->comm().sum(v);
    e.translational = v[0];
    e.rotational = v[1];
  }
  return e;
}

Vec3 System::momentum() const {
  Vec3 m = Vec3::Zero();
  for (std::size_t i = 0; i < n_owned_; ++i) m += p_.mass[i] * p_.v[i];
  if (domain_ != nullptr) {
    std::vector<double> v = {m.x(), m.y(), m.z()};
    domain_->comm().sum(v);
    m = Vec3(v[0], v[1], v[2]);
  }
  return m;
}

ContactCounts System::total_counts() const {
  const ContactCounts& c = rec_.counts;
  if (domain_ == nullptr) return c;
  std::vector<std::int64_t> v = {c.pair_contacts, c.wall_contacts, c.pair_impacts, c.wall_impacts};
  domain_->comm().sum(v);
  return {v[0], v[1], v[2], v[3]};
}

std::int64_t System::total_particles() const {
  const auto n = static_cast<std::int64_t>(n_owned_);
  return domain_ != nullptr ? domain_->comm().sum(n) : n;
}

}  // namespace slagdem
