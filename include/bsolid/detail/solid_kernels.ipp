// The point kernels of evaluate_points (solid.hpp): for degrees 1-3 in each direction, compiled
// for the degrees at compile time, two points per SSE2 register on x86-64 (scalar elsewhere) or
// one point per AVX2 register (function versions chosen at run time); any other degree through
// BSplineSolid::basis. Every kernel performs the operations of BSplineSolid::evaluate in the same
// order, so all give the same values. Included at the end of solid.hpp when header-only, and
// compiled once into bsolid::core_compiled (src/core/solid_kernels.cpp) otherwise.
#pragma once

#include <bsolid/detail/parallel.hpp>
#include <bsolid/solid.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define BSOLID_POINTS_SSE2 1
#endif
// AVX2 point kernels, compiled as function versions for any x86-64 target with GCC or Clang and
// chosen at run time (evaluate_points): the library still runs on a CPU without AVX2. Not "fma":
// the kernels must round as evaluate() does, and with FMA enabled the compiler may fuse a multiply
// and an add.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define BSOLID_POINTS_AVX2 1
#define BSOLID_TARGET_AVX2 __attribute__((target("avx2")))
#endif
#if defined(__GNUC__) && !defined(__clang__)
#define BSOLID_UNROLL _Pragma("GCC unroll 4")
#elif defined(__clang__)
#define BSOLID_UNROLL _Pragma("unroll")
#else
#define BSOLID_UNROLL
#endif
// Keeps GCC from hoisting all of a point's loads to the top and spilling them.
#if defined(__GNUC__)
#define BSOLID_SCHEDULE_BARRIER __asm__ volatile("" ::: "memory")
#else
#define BSOLID_SCHEDULE_BARRIER
#endif

namespace bsolid {

namespace detail {

struct SolidInternals {
  static const SpanFinder& finder(const BSplineSolid& s, int d) { return s.finder_[d]; }
  static const SpanPolynomials& poly(const BSplineSolid& s, int d) { return s.poly_[d]; }
};

// One direction as the point kernels read it: BSplineSolid::to_domain and the span lookup and
// polynomials of BSplineSolid::basis, with the domain ends cached.
struct PointsDirection {
  double a, b;
  bool closed;
  SpanFinder finder;
  std::span<const double> t;
  SpanPolynomials::View poly;

  // Exactly BSplineSolid::to_domain.
  double to_domain(double u) const {
    if (!closed) return std::clamp(u, a, b);
    if (u >= a && u < b) return u;
    const double T = b - a;
    double x = u - a;
    x -= std::floor(x / T) * T;
    return x >= T ? a : a + x;
  }
};

struct PointsSetup {
  const BSplineSolid* solid;
  PointsDirection dir[3];
  const Point* q;
  std::ptrdiff_t nu, plane;
  // Locality buckets: points are visited grouped by a coarse (w, v) cell of the parameter domain,
  // kw x kv cells, so that the control points of one cell's slab stay in cache while its points are
  // summed. buckets() == 1: no grouping.
  int kw = 1, kv = 1;
  double sw = 0, sv = 0;  // cells per parameter unit
  int buckets() const { return kw * kv; }
  int bucket(const MaterialCoords& t) const {
    const int gw = std::clamp(static_cast<int>((dir[2].to_domain(t.w) - dir[2].a) * sw), 0, kw - 1);
    if (kv == 1) return gw;
    const int gv = std::clamp(static_cast<int>((dir[1].to_domain(t.v) - dir[1].a) * sv), 0, kv - 1);
    return gw * kv + gv;
  }
};

// Points per block: all bases of a block first, then its sums (see evaluate_points).
inline constexpr int kPointsBlock = 64;  // even

// Direction d's basis of degree P for the block params[idx[0..n)], N[r][i] = value r of point i,
// and the first control index times `stride` added to off[i].
template <int P>
void points_basis(const PointsDirection& d, int comp, const MaterialCoords* params,
                  const std::uint32_t* idx, int n, std::ptrdiff_t stride, double (*N)[kPointsBlock],
                  std::ptrdiff_t* off) {
  // Locals, so that the stores below need not reload them.
  const PointsDirection dir = d;
  const SpanFinder& f = dir.finder;
  const double* t = dir.t.data();
  // Coordinate comp of point j: param[3 * j] (MaterialCoords is three doubles, types.hpp).
  const double* param = reinterpret_cast<const double*>(params) + comp;
  if (!f.uniform) {
    for (int i = 0; i < n; ++i) {
      const double u = dir.to_domain(param[3 * static_cast<std::size_t>(idx[i])]);
      const int s = find_span(dir.t, P, u);
      double v[P + 1];
      SpanPolynomials::evaluate_values<P>(dir.poly, s, u, v);
      for (int r = 0; r <= P; ++r) N[r][i] = v[r];
      off[i] += (s - P) * stride;
    }
    return;
  }
  const double a = f.a, inv_h = f.inv_h;
  const int last = P + f.spans - 1;
  for (int i = 0; i < n; ++i) {
    const double u = dir.to_domain(param[3 * static_cast<std::size_t>(idx[i])]);
    // SpanFinder::find, uniform case.
    int s = P + std::clamp(static_cast<int>((u - a) * inv_h), 0, f.spans - 1);
    while (s > P && u < t[s]) --s;
    while (s < last && u >= t[s + 1]) ++s;
    double v[P + 1];
    SpanPolynomials::evaluate_values<P>(dir.poly, s, u, v);
    for (int r = 0; r <= P; ++r) N[r][i] = v[r];
    off[i] += (s - P) * stride;
  }
}

#ifdef BSOLID_POINTS_SSE2
// The (PV + 1) (PW + 1) rows of PU + 1 control points a point at lattice address p reads.
template <int PU, int PV, int PW>
[[gnu::always_inline]] inline void points_prefetch_rows(const double* p, std::ptrdiff_t nu3,
                                                        std::ptrdiff_t plane3) {
  for (int c = 0; c <= PW; ++c)
    for (int b = 0; b <= PV; ++b) {
      const char* r = reinterpret_cast<const char*>(p + c * plane3 + b * nu3);
      _mm_prefetch(r, _MM_HINT_T0);
      _mm_prefetch(r + (3 * (PU + 1) - 1) * sizeof(double), _MM_HINT_T0);
    }
}
#endif

// evaluate() for degrees known at compile time, over the block of points params[idx[0..n)],
// results to out[idx[i]]. The same operations in the same order as BSplineSolid::evaluate (except
// that each sum starts from its first term instead of 0 + it, which can only change the sign of a
// zero), hence the same values. With SSE2 two points run side by side in the two lanes.
template <int PU, int PV, int PW>
void points_block_fixed(const PointsSetup& S, const MaterialCoords* params,
                        const std::uint32_t* idx, int n, int next_n, Point* out) {
  alignas(16) double Nu[PU + 1][kPointsBlock], Nv[PV + 1][kPointsBlock], Nw[PW + 1][kPointsBlock];
  std::ptrdiff_t off[kPointsBlock] = {};
  const std::ptrdiff_t nu = S.nu, plane = S.plane;
  points_basis<PU>(S.dir[0], 0, params, idx, n, 1, Nu, off);
  points_basis<PV>(S.dir[1], 1, params, idx, n, nu, Nv, off);
  points_basis<PW>(S.dir[2], 2, params, idx, n, plane, Nw, off);
#ifdef BSOLID_POINTS_SSE2
  if (n % 2) {  // pad to a pair: the last point twice
    for (int r = 0; r <= PU; ++r) Nu[r][n] = Nu[r][n - 1];
    for (int r = 0; r <= PV; ++r) Nv[r][n] = Nv[r][n - 1];
    for (int r = 0; r <= PW; ++r) Nw[r][n] = Nw[r][n - 1];
    off[n] = off[n - 1];
  }
  const double* q = reinterpret_cast<const double*>(S.q);
  const std::ptrdiff_t nu3 = 3 * nu, plane3 = 3 * plane;  // row and plane strides in doubles
  const auto prefetch_rows = [&](const double* p) {
    points_prefetch_rows<PU, PV, PW>(p, nu3, plane3);
  };
  // Prefetch distance, in points, for the control points of this block.
  constexpr int kAhead = 4;
  for (int i = 0; i < kAhead && i < n; ++i) prefetch_rows(q + 3 * off[i]);
  for (int i = 0; i < n; i += 2) {
    const double *p0 = q + 3 * off[i], *p1 = q + 3 * off[i + 1];
    for (int j = i + kAhead; j < i + kAhead + 2 && j < n; ++j) prefetch_rows(q + 3 * off[j]);
    // The parameters and results of the next block (params and out are read and written in the
    // order of the buckets, not in memory order).
    for (int j = i; j < i + 2 && j < next_n; ++j) {
      const char* t = reinterpret_cast<const char*>(params + idx[n + j]);
      _mm_prefetch(t, _MM_HINT_T0);
      _mm_prefetch(t + 2 * sizeof(double), _MM_HINT_T0);
      const char* o = reinterpret_cast<const char*>(out + idx[n + j]);
      _mm_prefetch(o, _MM_HINT_T0);
      _mm_prefetch(o + 2 * sizeof(double), _MM_HINT_T0);
    }
    __m128d bu[PU + 1], x[3];
    for (int a = 0; a <= PU; ++a) bu[a] = _mm_load_pd(&Nu[a][i]);
    // One coordinate at a time keeps the live registers within the 16 of SSE2; the v and w values
    // are read from memory by the multiplies.
    BSOLID_UNROLL for (int k = 0; k < 3; ++k) {
      __m128d xk = _mm_setzero_pd();
      BSOLID_UNROLL for (int c = 0; c <= PW; ++c) {
        const double *c0 = p0 + c * plane3 + k, *c1 = p1 + c * plane3 + k;
        __m128d xv = _mm_setzero_pd();
        BSOLID_UNROLL for (int b = 0; b <= PV; ++b) {
          const double *r0 = c0 + b * nu3, *r1 = c1 + b * nu3;
          __m128d xu = _mm_mul_pd(_mm_loadh_pd(_mm_load_sd(r0), r1), bu[0]);
          BSOLID_UNROLL for (int a = 1; a <= PU; ++a) xu =
              _mm_add_pd(xu, _mm_mul_pd(_mm_loadh_pd(_mm_load_sd(r0 + 3 * a), r1 + 3 * a), bu[a]));
          const __m128d t = _mm_mul_pd(_mm_load_pd(&Nv[b][i]), xu);
          xv = b == 0 ? t : _mm_add_pd(xv, t);
        }
        const __m128d t = _mm_mul_pd(_mm_load_pd(&Nw[c][i]), xv);
        xk = c == 0 ? t : _mm_add_pd(xk, t);
        BSOLID_SCHEDULE_BARRIER;
      }
      x[k] = xk;
    }
    double* o = reinterpret_cast<double*>(out + idx[i]);
    _mm_storeu_pd(o, _mm_unpacklo_pd(x[0], x[1]));
    _mm_store_sd(o + 2, x[2]);
    if (i + 1 < n) {
      o = reinterpret_cast<double*>(out + idx[i + 1]);
      _mm_storeu_pd(o, _mm_unpackhi_pd(x[0], x[1]));
      _mm_storeh_pd(o + 2, x[2]);
    }
  }
#else
  (void)next_n;
  for (int i = 0; i < n; ++i) {
    const Point* base = S.q + off[i];
    Point x(0.0);
    for (int c = 0; c <= PW; ++c) {
      Point xv(0.0);
      for (int b = 0; b <= PV; ++b) {
        const Point* row = base + c * plane + b * nu;
        Point xu = Nu[0][i] * row[0];
        for (int a = 1; a <= PU; ++a) xu += Nu[a][i] * row[a];
        xv = b == 0 ? Nv[0][i] * xu : xv + Nv[b][i] * xu;
      }
      x = c == 0 ? Nw[0][i] * xv : x + Nw[c][i] * xv;
    }
    out[idx[i]] = x;
  }
#endif
}

#ifdef BSOLID_POINTS_AVX2
// base[i[l]] in lane l (a masked gather from zero, which keeps GCC's -Wmaybe-uninitialized quiet).
// The standard attribute first: clang refuses one after a GNU __attribute__.
[[gnu::always_inline]] BSOLID_TARGET_AVX2 inline __m256d points_gather(const double* base,
                                                                       __m128i i) {
  return _mm256_mask_i32gather_pd(_mm256_setzero_pd(), base, i,
                                  _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), 8);
}

// points_basis for a uniform knot vector, four points per AVX2 register; the same operations as
// the scalar version (to_domain, span guess and correction, Horner sums), hence the same values.
// idx[0..n) is padded to a multiple of 4 (within kPointsBlock) by repeating its last entry.
template <int P>
BSOLID_TARGET_AVX2 void points_basis_avx2(const PointsDirection& d, int comp,
                                          const MaterialCoords* params, const std::uint32_t* idx,
                                          int n, std::ptrdiff_t stride, double (*N)[kPointsBlock],
                                          std::ptrdiff_t* off) {
  if (!d.finder.uniform) {
    points_basis<P>(d, comp, params, idx, n, stride, N, off);
    return;
  }
  constexpr int w = P + 1;
  const PointsDirection dir = d;
  const SpanFinder& f = dir.finder;
  const double* t = dir.t.data();
  const double* param = reinterpret_cast<const double*>(params) + comp;
  const __m256d a = _mm256_set1_pd(dir.a), b = _mm256_set1_pd(dir.b), T = _mm256_sub_pd(b, a);
  const __m256d fa = _mm256_set1_pd(f.a), inv_h = _mm256_set1_pd(f.inv_h);
  const __m128i vp = _mm_set1_epi32(P), top = _mm_set1_epi32(f.spans - 1);
  const __m128i zero = _mm_setzero_si128(), ww = _mm_set1_epi32(w * w);
  const __m256i vstride = _mm256_set1_epi64x(stride);
  const int last = P + f.spans - 1;
  for (int i = 0; i < n; i += 4) {
    const __m128i j = _mm_loadu_si128(reinterpret_cast<const __m128i*>(idx + i));
    __m256d u = points_gather(param, _mm_add_epi32(j, _mm_add_epi32(j, j)));
    // PointsDirection::to_domain.
    if (!dir.closed) {
      u = _mm256_blendv_pd(u, b, _mm256_cmp_pd(b, u, _CMP_LT_OQ));
      u = _mm256_blendv_pd(u, a, _mm256_cmp_pd(u, a, _CMP_LT_OQ));
    } else {
      const __m256d in =
          _mm256_and_pd(_mm256_cmp_pd(u, a, _CMP_GE_OQ), _mm256_cmp_pd(u, b, _CMP_LT_OQ));
      if (_mm256_movemask_pd(in) != 15) {
        __m256d x = _mm256_sub_pd(u, a);
        x = _mm256_sub_pd(x, _mm256_mul_pd(_mm256_floor_pd(_mm256_div_pd(x, T)), T));
        const __m256d r = _mm256_blendv_pd(_mm256_add_pd(a, x), a, _mm256_cmp_pd(x, T, _CMP_GE_OQ));
        u = _mm256_blendv_pd(r, u, in);
      }
    }
    // SpanFinder::find, uniform case: the guess, then the rare correction at knots lane by lane.
    __m128i s = _mm256_cvttpd_epi32(_mm256_mul_pd(_mm256_sub_pd(u, fa), inv_h));
    s = _mm_add_epi32(vp, _mm_min_epi32(_mm_max_epi32(s, zero), top));
    __m256d ts = points_gather(t, s);
    const __m256d ts1 = points_gather(t + 1, s);
    if (_mm256_movemask_pd(
            _mm256_or_pd(_mm256_cmp_pd(u, ts, _CMP_LT_OQ), _mm256_cmp_pd(u, ts1, _CMP_GE_OQ)))) {
      alignas(32) double ul[4];
      alignas(16) int sl[4];
      _mm256_store_pd(ul, u);
      _mm_store_si128(reinterpret_cast<__m128i*>(sl), s);
      for (int l = 0; l < 4; ++l) {
        while (sl[l] > P && ul[l] < t[sl[l]]) --sl[l];
        while (sl[l] < last && ul[l] >= t[sl[l] + 1]) ++sl[l];
      }
      s = _mm_load_si128(reinterpret_cast<const __m128i*>(sl));
      ts = points_gather(t, s);
    }
    // SpanPolynomials::evaluate_values<P>.
    const __m128i sp = _mm_sub_epi32(s, vp);
    const __m256d tau = _mm256_mul_pd(_mm256_sub_pd(u, ts), points_gather(dir.poly.inv_h, sp));
    const __m128i c = _mm_mullo_epi32(sp, ww);
    for (int r = 0; r <= P; ++r) {
      const double* cr = dir.poly.coef + r * w;
      __m256d x = points_gather(cr + P, c);
      for (int k = P - 1; k >= 0; --k)
        x = _mm256_add_pd(_mm256_mul_pd(x, tau), points_gather(cr + k, c));
      _mm256_store_pd(&N[r][i], x);
    }
    __m256i* o = reinterpret_cast<__m256i*>(off + i);
    _mm256_store_si256(o, _mm256_add_epi64(_mm256_load_si256(o),
                                           _mm256_mul_epi32(_mm256_cvtepi32_epi64(sp), vstride)));
  }
}

// points_block_fixed with one point at a time, its three coordinates in lanes 0-2 of an AVX
// register: one load serves a whole control point, and the sums are those of
// BSplineSolid::evaluate, term for term (lane 3 carries a neighbouring coordinate, discarded).
template <int PU, int PV, int PW>
BSOLID_TARGET_AVX2 void points_block_avx2(const PointsSetup& S, const MaterialCoords* params,
                                          const std::uint32_t* idx, int n, int next_n, Point* out) {
  static_assert(sizeof(std::ptrdiff_t) == 8 && kPointsBlock % 4 == 0);
  alignas(32) double Nu[PU + 1][kPointsBlock], Nv[PV + 1][kPointsBlock], Nw[PW + 1][kPointsBlock];
  alignas(32) std::ptrdiff_t off[kPointsBlock] = {};
  alignas(16) std::uint32_t id[kPointsBlock];
  for (int i = 0; i < n; ++i) id[i] = idx[i];
  for (int i = n; i % 4; ++i) id[i] = idx[n - 1];
  const std::ptrdiff_t nu = S.nu, plane = S.plane;
  points_basis_avx2<PU>(S.dir[0], 0, params, id, n, 1, Nu, off);
  points_basis_avx2<PV>(S.dir[1], 1, params, id, n, nu, Nv, off);
  points_basis_avx2<PW>(S.dir[2], 2, params, id, n, plane, Nw, off);
  const double* q = reinterpret_cast<const double*>(S.q);
  const std::ptrdiff_t nu3 = 3 * nu, plane3 = 3 * plane;
  constexpr int kAhead = 4;  // prefetch distance in points
  for (int i = 0; i < kAhead && i < n; ++i)
    points_prefetch_rows<PU, PV, PW>(q + 3 * off[i], nu3, plane3);
  for (int i = 0; i < n; ++i) {
    const double* p = q + 3 * off[i];
    if (i + kAhead < n) points_prefetch_rows<PU, PV, PW>(q + 3 * off[i + kAhead], nu3, plane3);
    if (i < next_n) {
      const char* t = reinterpret_cast<const char*>(params + idx[n + i]);
      _mm_prefetch(t, _MM_HINT_T0);
      _mm_prefetch(t + 2 * sizeof(double), _MM_HINT_T0);
      const char* o = reinterpret_cast<const char*>(out + idx[n + i]);
      _mm_prefetch(o, _MM_HINT_T0);
      _mm_prefetch(o + 2 * sizeof(double), _MM_HINT_T0);
    }
    __m256d bu[PU + 1], bv[PV + 1], x = _mm256_setzero_pd();
    for (int a = 0; a <= PU; ++a) bu[a] = _mm256_broadcast_sd(&Nu[a][i]);
    for (int b = 0; b <= PV; ++b) bv[b] = _mm256_broadcast_sd(&Nv[b][i]);
    BSOLID_UNROLL for (int c = 0; c <= PW; ++c) {
      __m256d xv = _mm256_setzero_pd();
      BSOLID_UNROLL for (int b = 0; b <= PV; ++b) {
        const double* r = p + c * plane3 + b * nu3;
        __m256d xu = _mm256_mul_pd(_mm256_loadu_pd(r), bu[0]);
        BSOLID_UNROLL for (int a = 1; a < PU; ++a) xu =
            _mm256_add_pd(xu, _mm256_mul_pd(_mm256_loadu_pd(r + 3 * a), bu[a]));
        // The row's last point, loaded from one double before it so as not to read past the
        // lattice, then rotated into lanes 0-2.
        const __m256d ql = _mm256_permute4x64_pd(_mm256_loadu_pd(r + 3 * PU - 1), 0x39);
        xu = _mm256_add_pd(xu, _mm256_mul_pd(ql, bu[PU]));
        const __m256d t = _mm256_mul_pd(bv[b], xu);
        xv = b == 0 ? t : _mm256_add_pd(xv, t);
      }
      const __m256d t = _mm256_mul_pd(_mm256_broadcast_sd(&Nw[c][i]), xv);
      x = c == 0 ? t : _mm256_add_pd(x, t);
    }
    double* o = reinterpret_cast<double*>(out + idx[i]);
    _mm_storeu_pd(o, _mm256_castpd256_pd128(x));
    _mm_store_sd(o + 2, _mm256_extractf128_pd(x, 1));
  }
}
#endif

// Any degree and knots: BSplineSolid::basis and the sums of evaluate().
inline void points_block_general(const PointsSetup& S, const MaterialCoords* params,
                                 const std::uint32_t* idx, int n, int, Point* out) {
  BasisAt B[3 * kPointsBlock];
  const BSplineSolid& s = *S.solid;
  for (int i = 0; i < n; ++i) {
    const MaterialCoords& t = params[idx[i]];
    s.basis(0, t.u, false, B[3 * i]);
    s.basis(1, t.v, false, B[3 * i + 1]);
    s.basis(2, t.w, false, B[3 * i + 2]);
  }
  const int pu = s.degree(0), pv = s.degree(1), pw = s.degree(2);
  for (int i = 0; i < n; ++i) {
    const BasisAt &bu = B[3 * i], &bv = B[3 * i + 1], &bw = B[3 * i + 2];
    Point x(0.0);
    for (int c = 0; c <= pw; ++c) {
      Point xv(0.0);
      for (int b = 0; b <= pv; ++b) {
        const Point* row = S.q + ((bw.first + c) * S.plane + (bv.first + b) * S.nu + bu.first);
        Point xu(0.0);
        for (int a = 0; a <= pu; ++a) xu += bu.N[a] * row[a];
        xv += bv.N[b] * xu;
      }
      x += bw.N[c] * xv;
    }
    out[idx[i]] = x;
  }
}

using PointsBlockFn = void (*)(const PointsSetup&, const MaterialCoords*, const std::uint32_t*, int,
                               int, Point*);

// The kernel for degrees (pu, pv, pw), or null when they are not specialised (1..3 each).
// The AVX2 versions when `avx2` (the caller checked the CPU).
template <int PU = 1, int PV = 1, int PW = 1>
PointsBlockFn points_kernel(int pu, int pv, int pw, [[maybe_unused]] bool avx2) {
  if (PU == pu && PV == pv && PW == pw) {
#ifdef BSOLID_POINTS_AVX2
    if (avx2) return &points_block_avx2<PU, PV, PW>;
#endif
    return &points_block_fixed<PU, PV, PW>;
  }
  if constexpr (PW < 3) return points_kernel<PU, PV, PW + 1>(pu, pv, pw, avx2);
  if constexpr (PW == 3 && PV < 3) return points_kernel<PU, PV + 1, 1>(pu, pv, pw, avx2);
  if constexpr (PW == 3 && PV == 3 && PU < 3) return points_kernel<PU + 1, 1, 1>(pu, pv, pw, avx2);
  return nullptr;
}

}  // namespace detail

inline namespace BSOLID_CORE_FORM {

BSOLID_CORE_INLINE bool points_avx2_available() {
#ifdef BSOLID_POINTS_AVX2
  static const bool yes = (__builtin_cpu_init(), __builtin_cpu_supports("avx2"));
  return yes;
#else
  return false;
#endif
}

BSOLID_CORE_INLINE std::vector<Point> evaluate_points(const BSplineSolid& solid,
                                                      std::span<const MaterialCoords> params,
                                                      PointsKernel kernel_choice) {
  std::vector<Point> out(params.size());
  const std::ptrdiff_t N = static_cast<std::ptrdiff_t>(params.size());
  if (N == 0) return out;
  detail::PointsSetup S;
  S.solid = &solid;
  for (int d = 0; d < 3; ++d) {
    const KnotVector& kv = solid.knots(d);
    S.dir[d] = {kv.lower(),
                kv.upper(),
                kv.periodic,
                detail::SolidInternals::finder(solid, d),
                std::span<const double>(kv.knots),
                detail::SolidInternals::poly(solid, d).view()};
  }
  S.q = solid.control_points().data();
  S.nu = solid.stored_count(0);
  S.plane = S.nu * solid.stored_count(1);
  const int pu = solid.degree(0), pv = solid.degree(1), pw = solid.degree(2);
  detail::PointsBlockFn kernel = nullptr;
  bool usable = true;
  for (int d = 0; d < 3; ++d) usable = usable && detail::SolidInternals::poly(solid, d).usable();
  if (usable)
    kernel = detail::points_kernel(
        pu, pv, pw, kernel_choice != PointsKernel::baseline && points_avx2_available());
  if (!kernel) kernel = &detail::points_block_general;

  // Locality: random points read p + 1 rows of p + 1 control points in each of p + 1 planes, a
  // dozen or more cache lines per point, which a lattice larger than the cache serves from far
  // away. So each chunk of points is visited bucket by bucket, a bucket being a coarse (w, v) cell
  // whose slab of control points is at most kSlab bytes; indices within a bucket stay increasing,
  // so params and out are still read and written forwards.
  constexpr double kSlab = 512.0 * 1024;
  const double row_bytes = static_cast<double>(S.nu) * sizeof(Point);
  const int spans_v = solid.stored_count(1) - pv, spans_w = solid.stored_count(2) - pw;
  const auto slab = [&](int kw, int kv) {
    return (std::ceil(double(spans_w) / kw) + pw) * (std::ceil(double(spans_v) / kv) + pv) *
           row_bytes;
  };
  while (slab(S.kw, S.kv) > kSlab && S.buckets() < 4096) {
    // w first (down to two spans a cell): a bucket key from w alone is cheaper.
    if (S.kw < spans_w && (S.kv >= spans_v || double(spans_w) / S.kw > 2 ||
                           double(spans_w) / S.kw >= double(spans_v) / S.kv))
      S.kw = std::min(spans_w, 2 * S.kw);
    else if (S.kv < spans_v)
      S.kv = std::min(spans_v, 2 * S.kv);
    else
      break;
  }
  S.sw = S.kw / (S.dir[2].b - S.dir[2].a);
  S.sv = S.kv / (S.dir[1].b - S.dir[1].a);

  constexpr std::ptrdiff_t kChunk = 65536;
  const std::ptrdiff_t chunk = std::clamp<std::ptrdiff_t>(N / 8, 4096, kChunk);
  const std::ptrdiff_t chunks = (N + chunk - 1) / chunk;
  const MaterialCoords* P = params.data();
  Point* X = out.data();
  detail::parallel_for(chunks, 1, [&](std::ptrdiff_t cb, std::ptrdiff_t ce) {
    std::vector<std::uint32_t> idx(static_cast<std::size_t>(std::min(chunk, N)));
    std::vector<std::uint32_t> key(S.buckets() > 1 ? idx.size() : 0), start(S.buckets() + 1);
    for (std::ptrdiff_t ch = cb; ch < ce; ++ch) {
      const std::ptrdiff_t lo = ch * chunk, n = std::min(chunk, N - lo);
      if (S.buckets() > 1) {
        std::fill(start.begin(), start.end(), 0u);
        for (std::ptrdiff_t i = 0; i < n; ++i) ++start[(key[i] = S.bucket(P[lo + i])) + 1];
        for (int k = 0; k < S.buckets(); ++k) start[k + 1] += start[k];
        for (std::ptrdiff_t i = 0; i < n; ++i) idx[start[key[i]]++] = static_cast<std::uint32_t>(i);
      } else {
        for (std::ptrdiff_t i = 0; i < n; ++i) idx[i] = static_cast<std::uint32_t>(i);
      }
      for (std::ptrdiff_t i = 0; i < n; i += detail::kPointsBlock) {
        const auto size = [&](std::ptrdiff_t at) {
          return static_cast<int>(std::clamp<std::ptrdiff_t>(n - at, 0, detail::kPointsBlock));
        };
        kernel(S, P + lo, idx.data() + i, size(i), size(i + detail::kPointsBlock), X + lo);
      }
    }
  });
  return out;
}

}  // namespace BSOLID_CORE_FORM

}  // namespace bsolid
