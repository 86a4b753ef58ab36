// Two particles' 3-vectors as SSE2 lanes, for the pass over the particles.
//
// The particle arrays hold Vec3 (24 bytes, x y z) one after the other, so two particles' vectors
// are six doubles: x0 y0 z0 x1 y1 z1. load() turns them into three registers of two lanes (x0 x1),
// (y0 y1), (z0 z1), store() back. Every operation on lanes is the IEEE operation of the scalar
// code on each lane, so code that does, lane by lane, the scalar code's operations in its order
// gives the same bits (no fused multiply-add: the lanes use separate multiplies and adds).
#pragma once

#if defined(__SSE2__)
#define SLAGDEM_HAVE_LANES 1
#include <emmintrin.h>

namespace slagdem::lanes {

struct V2 {
  __m128d x, y, z;
};

inline __m128d splat(double a) { return _mm_set1_pd(a); }
inline __m128d zero() { return _mm_setzero_pd(); }

// p: x0 y0 z0 x1 y1 z1 (two consecutive Vec3)
inline V2 load(const double* p) {
  const __m128d a = _mm_loadu_pd(p);      // x0 y0
  const __m128d b = _mm_loadu_pd(p + 2);  // z0 x1
  const __m128d c = _mm_loadu_pd(p + 4);  // y1 z1
  return {_mm_shuffle_pd(a, b, 0b10), _mm_shuffle_pd(a, c, 0b01), _mm_shuffle_pd(b, c, 0b10)};
}

inline void store(double* p, const V2& v) {
  _mm_storeu_pd(p, _mm_shuffle_pd(v.x, v.y, 0b00));      // x0 y0
  _mm_storeu_pd(p + 2, _mm_shuffle_pd(v.z, v.x, 0b10));  // z0 x1
  _mm_storeu_pd(p + 4, _mm_shuffle_pd(v.y, v.z, 0b11));  // y1 z1
}

// a + s * b, lane by lane (the scalar a += s * b of Vec3)
inline V2 add_scaled(const V2& a, __m128d s, const V2& b) {
  return {_mm_add_pd(a.x, _mm_mul_pd(s, b.x)), _mm_add_pd(a.y, _mm_mul_pd(s, b.y)),
          _mm_add_pd(a.z, _mm_mul_pd(s, b.z))};
}

inline V2 sub(const V2& a, const V2& b) {
  return {_mm_sub_pd(a.x, b.x), _mm_sub_pd(a.y, b.y), _mm_sub_pd(a.z, b.z)};
}

// (x x + y y) + z z: Eigen's squaredNorm of a Vec3, in its order
inline __m128d squared_norm(const V2& v) {
  return _mm_add_pd(_mm_add_pd(_mm_mul_pd(v.x, v.x), _mm_mul_pd(v.y, v.y)), _mm_mul_pd(v.z, v.z));
}

// all bits set in the lanes whose flag is non-zero, +0 in the others
inline __m128d mask(bool lane0, bool lane1) {
  return _mm_castsi128_pd(_mm_set_epi64x(lane1 ? -1 : 0, lane0 ? -1 : 0));
}

inline V2 select(const V2& v, __m128d m) { return {_mm_and_pd(v.x, m), _mm_and_pd(v.y, m), _mm_and_pd(v.z, m)}; }

inline double lane0(__m128d v) { return _mm_cvtsd_f64(v); }
inline double lane1(__m128d v) { return _mm_cvtsd_f64(_mm_unpackhi_pd(v, v)); }

}  // namespace slagdem::lanes
#endif
