// The arithmetic the contact models are written in, for one contact at a time (double, Vec3) and
// for two contacts at once in SSE2 lanes (lanes::D2, lanes::V3).
//
// A model's formula is written once, generic in the vector type V (Vec3 or lanes::V3) and the number
// type num_t<V> (double or lanes::D2). Every lane operation is the IEEE operation of the scalar code
// on that lane, in the scalar code's order: the vector operations follow Eigen's order for a Vec3
// (dot: (x x + y y) + z z; cross: Eigen's three differences; v / s: each component divided), and no
// multiply is fused with an add. A branch of the scalar code is a select: both sides are computed
// and one is kept, per lane, so two contacts in two lanes give the bits of each alone. A quotient
// that only the kept side uses is taken with quotient_where, so that the side not kept divides
// by no zero (a process that traps floating-point exceptions, as OpenFOAM's solvers do, must not
// stop on a result that is thrown away).
#pragma once

#include <cmath>
#include <type_traits>

#include "slagdem/lanes.hpp"
#include "slagdem/vec.hpp"

namespace slagdem::contact {

// ---- one contact: double and Vec3
inline double select(bool m, double a, double b) { return m ? a : b; }
// a / b where m holds, else 1 (no division)
inline double quotient_where(bool m, double a, double b) { return m ? a / b : 1.0; }
inline Vec3 select(bool m, const Vec3& a, const Vec3& b) { return m ? a : b; }
inline Vec3 load3(const double* h, int o) { return Vec3(h[o], h[o + 1], h[o + 2]); }
inline void store3(double* h, int o, const Vec3& v) {
  h[o] = v.x();
  h[o + 1] = v.y();
  h[o + 2] = v.z();
}

template <class V>
struct NumOf {
  using type = double;
};
template <class V>
using num_t = typename NumOf<V>::type;

}  // namespace slagdem::contact

#if defined(SLAGDEM_HAVE_LANES)
namespace slagdem::contact::lanes2 {

// two numbers (lane 0, lane 1)
struct D2 {
  __m128d v;
  D2() = default;
  explicit D2(__m128d x) : v(x) {}
  explicit D2(double both) : v(_mm_set1_pd(both)) {}
  D2(double lane0, double lane1) : v(_mm_set_pd(lane1, lane0)) {}
  double lane0() const { return _mm_cvtsd_f64(v); }
  double lane1() const { return _mm_cvtsd_f64(_mm_unpackhi_pd(v, v)); }
};
// a comparison's result: all bits set in the lanes where it holds
struct M2 {
  __m128d m;
};

inline D2 bc(double a) { return D2(_mm_set1_pd(a)); }
inline D2 operator+(D2 a, D2 b) { return D2(_mm_add_pd(a.v, b.v)); }
inline D2 operator-(D2 a, D2 b) { return D2(_mm_sub_pd(a.v, b.v)); }
inline D2 operator*(D2 a, D2 b) { return D2(_mm_mul_pd(a.v, b.v)); }
inline D2 operator/(D2 a, D2 b) { return D2(_mm_div_pd(a.v, b.v)); }
inline D2 operator+(double a, D2 b) { return bc(a) + b; }
inline D2 operator+(D2 a, double b) { return a + bc(b); }
inline D2 operator-(double a, D2 b) { return bc(a) - b; }
inline D2 operator-(D2 a, double b) { return a - bc(b); }
inline D2 operator*(double a, D2 b) { return bc(a) * b; }
inline D2 operator*(D2 a, double b) { return a * bc(b); }
inline D2 operator/(double a, D2 b) { return bc(a) / b; }
inline D2 operator/(D2 a, double b) { return a / bc(b); }
inline D2 operator-(D2 a) { return D2(_mm_xor_pd(a.v, _mm_set1_pd(-0.0))); }  // the sign flipped, as -x
inline D2 sqrt(D2 a) { return D2(_mm_sqrt_pd(a.v)); }
inline D2 fabs(D2 a) { return D2(_mm_andnot_pd(_mm_set1_pd(-0.0), a.v)); }
// comparisons: ordered, false where either side is a NaN, as in the scalar code
inline M2 operator>(D2 a, D2 b) { return {_mm_cmpgt_pd(a.v, b.v)}; }
inline M2 operator>(D2 a, double b) { return a > bc(b); }
inline M2 operator&(M2 a, M2 b) { return {_mm_and_pd(a.m, b.m)}; }
inline D2 select(M2 m, D2 a, D2 b) { return D2(_mm_or_pd(_mm_and_pd(m.m, a.v), _mm_andnot_pd(m.m, b.v))); }
// a / b in the lanes where m holds, 1 in the others (which divide 1 by 1)
inline D2 quotient_where(M2 m, D2 a, D2 b) {
  const D2 one = bc(1.0);
  return select(m, a, one) / select(m, b, one);
}

// two 3-vectors: x, y and z each a D2, with the members of Eigen's Vec3 the models use
struct V3 {
  D2 x_, y_, z_;
  V3() = default;
  V3(D2 x, D2 y, D2 z) : x_(x), y_(y), z_(z) {}
  // lane 0 from a, lane 1 from b
  V3(const Vec3& a, const Vec3& b) {
    const __m128d ab_x = _mm_loadu_pd(a.data()), bb_x = _mm_loadu_pd(b.data());
    x_ = D2(_mm_unpacklo_pd(ab_x, bb_x));
    y_ = D2(_mm_unpackhi_pd(ab_x, bb_x));
    z_ = D2(_mm_set_pd(b.z(), a.z()));
  }
  static V3 Zero() {
    const D2 z(_mm_setzero_pd());
    return {z, z, z};
  }
  void setZero() { *this = Zero(); }
  D2 x() const { return x_; }
  D2 y() const { return y_; }
  D2 z() const { return z_; }
  D2 dot(const V3& b) const { return (x_ * b.x_ + y_ * b.y_) + z_ * b.z_; }
  D2 squaredNorm() const { return dot(*this); }
  D2 norm() const { return sqrt(squaredNorm()); }
  V3 cross(const V3& b) const {
    return {y_ * b.z_ - z_ * b.y_, z_ * b.x_ - x_ * b.z_, x_ * b.y_ - y_ * b.x_};
  }
  Vec3 lane0() const { return Vec3(x_.lane0(), y_.lane0(), z_.lane0()); }
  Vec3 lane1() const { return Vec3(x_.lane1(), y_.lane1(), z_.lane1()); }
  V3& operator+=(const V3& b) { return *this = {x_ + b.x_, y_ + b.y_, z_ + b.z_}; }
  V3& operator-=(const V3& b) { return *this = {x_ - b.x_, y_ - b.y_, z_ - b.z_}; }
  V3& operator*=(D2 s) { return *this = {x_ * s, y_ * s, z_ * s}; }
};
inline V3 operator+(const V3& a, const V3& b) { return {a.x_ + b.x_, a.y_ + b.y_, a.z_ + b.z_}; }
inline V3 operator-(const V3& a, const V3& b) { return {a.x_ - b.x_, a.y_ - b.y_, a.z_ - b.z_}; }
inline V3 operator-(const V3& a) { return {-a.x_, -a.y_, -a.z_}; }
inline V3 operator*(D2 s, const V3& a) { return {s * a.x_, s * a.y_, s * a.z_}; }
inline V3 operator*(const V3& a, D2 s) { return {a.x_ * s, a.y_ * s, a.z_ * s}; }
inline V3 operator*(const V3& a, double s) { return a * bc(s); }
inline V3 operator*(double s, const V3& a) { return bc(s) * a; }
inline V3 operator/(const V3& a, D2 s) { return {a.x_ / s, a.y_ / s, a.z_ / s}; }
inline V3 select(M2 m, const V3& a, const V3& b) {
  return {select(m, a.x_, b.x_), select(m, a.y_, b.y_), select(m, a.z_, b.z_)};
}

// the histories of the two contacts (each history_size doubles)
struct Hist2 {
  double* a;
  double* b;
};
inline Hist2 operator+(Hist2 h, int o) { return {h.a + o, h.b + o}; }
inline V3 load3(Hist2 h, int o) {
  return {D2(h.a[o], h.b[o]), D2(h.a[o + 1], h.b[o + 1]), D2(h.a[o + 2], h.b[o + 2])};
}
inline void store3(Hist2 h, int o, const V3& v) {
  _mm_storel_pd(h.a + o, v.x_.v);
  _mm_storeh_pd(h.b + o, v.x_.v);
  _mm_storel_pd(h.a + o + 1, v.y_.v);
  _mm_storeh_pd(h.b + o + 1, v.y_.v);
  _mm_storel_pd(h.a + o + 2, v.z_.v);
  _mm_storeh_pd(h.b + o + 2, v.z_.v);
}

}  // namespace slagdem::contact::lanes2

namespace slagdem::contact {
template <>
struct NumOf<lanes2::V3> {
  using type = lanes2::D2;
};
}  // namespace slagdem::contact
#endif
