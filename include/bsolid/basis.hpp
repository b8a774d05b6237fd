#pragma once
// B-spline basis functions (The NURBS Book, A2.1-A2.3) and the parameters where they peak (u_max,
// the paper's material coordinates of Eq. 2). Templated on the scalar type.
#include <bsolid/knots.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <span>
#include <vector>

namespace bsolid {

/// Highest degree the fixed-size evaluation buffers hold.
inline constexpr int kMaxDegree = 15;

/// Knot span index s with t_s <= u < t_{s+1}, in [p, n-1] (A2.1); u is clamped to the domain and
/// u = t_n belongs to the last non-empty span.
template <class S>
int find_span(std::span<const S> t, int p, S u) {
  const int n = static_cast<int>(t.size()) - p - 1;
  assert(p >= 1 && n > p - 1);
  if (u >= t[n]) {
    int s = n - 1;
    while (s > p && t[s] == t[n]) --s;  // skip empty spans at a clamped end
    return s;
  }
  if (u <= t[p]) {
    int s = p;
    while (s < n - 1 && t[s + 1] == t[p]) ++s;
    return s;
  }
  // first knot greater than u, minus one
  const auto it = std::upper_bound(t.begin() + p, t.begin() + n + 1, u);
  return static_cast<int>(it - t.begin()) - 1;
}

/// The p + 1 non-zero basis functions N_{s-p..s, p}(u) on span s (A2.2), written to N[0..p].
template <class S>
void basis_functions(int s, S u, int p, std::span<const S> t, S* N) {
  assert(p <= kMaxDegree);
  S left[kMaxDegree + 1], right[kMaxDegree + 1];
  N[0] = S(1);
  for (int j = 1; j <= p; ++j) {
    left[j] = u - t[s + 1 - j];
    right[j] = t[s + j] - u;
    S saved = S(0);
    for (int r = 0; r < j; ++r) {
      const S temp = N[r] / (right[r + 1] + left[j - r]);
      N[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    N[j] = saved;
  }
}

/// Basis functions and their derivatives up to order nd on span s (A2.3):
/// ders[k * (p + 1) + r] = d^k/du^k N_{s-p+r, p}(u), k = 0..nd. ders must hold (nd + 1)(p + 1).
template <class S>
void basis_derivatives(int s, S u, int p, int nd, std::span<const S> t, S* ders) {
  assert(p <= kMaxDegree);
  constexpr int M = kMaxDegree + 1;
  S ndu[M][M], left[M], right[M];
  S a[2][M] = {};  // zeroed: GCC cannot see that only written entries are read
  ndu[0][0] = S(1);
  for (int j = 1; j <= p; ++j) {
    left[j] = u - t[s + 1 - j];
    right[j] = t[s + j] - u;
    S saved = S(0);
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];  // lower triangle: knot differences
      const S temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;  // upper triangle: basis functions
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  const int w = p + 1;
  for (int j = 0; j <= p; ++j) ders[j] = ndu[j][p];
  for (int k = 1; k <= nd; ++k)
    for (int j = 0; j <= p; ++j) ders[k * w + j] = S(0);
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = S(1);
    for (int k = 1; k <= std::min(nd, p); ++k) {
      S d = S(0);
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      ders[k * w + r] = d;
      std::swap(s1, s2);
    }
  }
  S f = static_cast<S>(p);
  for (int k = 1; k <= std::min(nd, p); ++k) {
    for (int j = 0; j <= p; ++j) ders[k * w + j] *= f;
    f *= static_cast<S>(p - k);
  }
}

/// Value of the single basis function N_{i,p} at u (evaluated on the span containing u).
template <class S>
S basis_function(std::span<const S> t, int p, int i, S u) {
  const int s = find_span(t, p, u);
  if (i < s - p || i > s) return S(0);
  S N[kMaxDegree + 1];
  basis_functions(s, u, p, t, N);
  return N[i - (s - p)];
}

namespace detail {
// Value, first and second derivative of the polynomial piece of N_{i,p} on span s, at any u.
inline void piece(std::span<const double> t, int p, int i, int s, double u, double out[3]) {
  double d[3 * (kMaxDegree + 1)];
  basis_derivatives(s, u, p, 2, t, d);
  const int r = i - (s - p);
  out[0] = d[r];
  out[1] = d[(p + 1) + r];
  out[2] = d[2 * (p + 1) + r];
}
}  // namespace detail

/// Parameter where basis function N_{i,p} reaches its maximum (exact to rounding): the root of N'
/// on the span where N' changes sign (Newton safeguarded by bisection), or a knot where it jumps.
/// B-spline basis functions are unimodal, so the largest candidate is the maximum.
inline double basis_maximum(const KnotVector& kv, int index) {
  const int p = kv.degree;
  // N_{index,p} depends only on its knots t_index .. t_{index+p+1}. A2.3 on a span s reads
  // t_{s-p+1} .. t_{s+p}, which for the wrapped functions of a periodic vector (spans below p or
  // above n - 1) lies before the start or past the end of the stored knots. So the pieces are
  // evaluated on a local copy of the support's knots, padded by p repeats of the end knots; the
  // values of N_{index,p} are the same, since its recurrence never uses the padding.
  double local[3 * kMaxDegree + 2];
  for (int k = 0; k < 3 * p + 2; ++k)
    local[k] = kv.knots[std::clamp(index + k - p, index, index + p + 1)];
  const std::span<const double> t(local, 3 * p + 2);
  const int i = p;  // N_{index,p} is local basis function p
  double best_u = t[i], best = -1.0;
  for (int s = i; s <= i + p; ++s) {
    const double a = t[s], b = t[s + 1];
    if (!(b > a)) continue;
    double fa[3], fb[3];
    detail::piece(t, p, i, s, a, fa);
    detail::piece(t, p, i, s, b, fb);
    if (fa[0] > best) best = fa[0], best_u = a;
    if (fb[0] > best) best = fb[0], best_u = b;
    // Non-strict: at a clamped end or a multiple knot N' can vanish at the end of the span
    // that holds the maximum (e.g. the cubic Bernstein B_1 at u = 1).
    if (fa[1] >= 0 && fb[1] <= 0) {
      double lo = a, hi = b, u = 0.5 * (a + b);
      for (int it = 0; it < 200; ++it) {
        double f[3];
        detail::piece(t, p, i, s, u, f);
        if (f[1] > 0)
          lo = u;
        else
          hi = u;
        // Newton converges quadratically: a step at the rounding level of u means u is the root.
        // Test it before the bracket, which the converged u itself has just become an end of.
        const double tol = 4e-16 * (std::abs(u) + (b - a));
        const double step = (f[2] < 0) ? -f[1] / f[2] : INFINITY;
        if (std::abs(step) <= tol || hi - lo <= tol) break;
        // Otherwise Newton must stay strictly inside the bracket: an end where N' = 0 can be a
        // minimum (N = 0, e.g. the degree-6 Bernstein B_2 at u = 0, which Newton from u = 1/2
        // hits exactly), and there f' > 0 fails, so it would close the bracket on the wrong root.
        const double next = u + step;
        u = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
      }
      double f[3];
      detail::piece(t, p, i, s, u, f);
      if (f[0] >= best) best = f[0], best_u = u;
    }
  }
  return best_u;
}

/// u_max of every basis function, in index order (non-decreasing).
inline std::vector<double> basis_maxima(const KnotVector& kv) {
  std::vector<double> u(kv.size());
  for (int i = 0; i < kv.size(); ++i) u[i] = basis_maximum(kv, i);
  return u;
}

}  // namespace bsolid

namespace bsolid {

/// For a periodic knot vector with m distinct control points: the index c0 (mod m) of the basis
/// function that peaks at `u` (u in the domain). Placing the sample at u in row c0 of a cyclic
/// collocation system (and the following samples in the rows after it) puts each row's largest
/// entry on the diagonal, which the unpivoted envelope LU needs.
inline int periodic_column_shift(const KnotVector& kv, double u) {
  const std::span<const double> t(kv.knots);
  const int p = kv.degree, m = kv.distinct(), s = find_span(t, p, u);
  double N[kMaxDegree + 1];
  basis_functions(s, u, p, t, N);
  const int r = static_cast<int>(std::max_element(N, N + p + 1) - N);
  return (s - p + r) % m;
}

}  // namespace bsolid

namespace bsolid {

/// The non-zero basis functions of every knot span as polynomials in the span's local variable
/// tau = (u - t_s) / (t_{s+1} - t_s), built once by running the Cox-de Boor recurrence on
/// polynomials. Evaluation is then p + 1 Horner sums without a division: the fast path of point
/// evaluation. The power basis on [0, 1] is well conditioned for the low degrees it is used for
/// (max_degree()); higher degrees keep to basis_functions.
class SpanPolynomials {
 public:
  static constexpr int max_degree() { return 5; }

  SpanPolynomials() = default;
  explicit SpanPolynomials(const KnotVector& kv) : p_(kv.degree), t_(kv.knots) {
    const int n = kv.size(), w = p_ + 1;
    coef_.assign(static_cast<std::size_t>(n - p_) * w * w, 0.0);
    inv_h_.assign(n - p_, 0.0);
    for (int s = p_; s < n; ++s) {
      const double h = t_[s + 1] - t_[s];
      if (!(h > 0)) continue;
      inv_h_[s - p_] = 1.0 / h;
      // level[r][k]: coefficient k of N_{s-j+r, j}, for the current level j.
      double level[kMaxDegree + 1][kMaxDegree + 1] = {};
      level[0][0] = 1.0;
      for (int j = 1; j <= p_; ++j) {
        double next[kMaxDegree + 1][kMaxDegree + 1] = {};
        for (int r = 0; r <= j; ++r) {
          const int i = s - j + r;
          if (r >= 1) {  // (x - t_i) / (t_{i+j} - t_i) N_{i, j-1}
            const double den = t_[i + j] - t_[i];
            if (den > 0) {
              const double a = (t_[s] - t_[i]) / den, b = h / den;
              for (int k = 0; k < j; ++k)
                next[r][k] += a * level[r - 1][k], next[r][k + 1] += b * level[r - 1][k];
            }
          }
          if (r <= j - 1) {  // (t_{i+j+1} - x) / (t_{i+j+1} - t_{i+1}) N_{i+1, j-1}
            const double den = t_[i + j + 1] - t_[i + 1];
            if (den > 0) {
              const double a = (t_[i + j + 1] - t_[s]) / den, b = -h / den;
              for (int k = 0; k < j; ++k)
                next[r][k] += a * level[r][k], next[r][k + 1] += b * level[r][k];
            }
          }
        }
        std::copy(&next[0][0], &next[0][0] + sizeof(next) / sizeof(double), &level[0][0]);
      }
      double* c = &coef_[static_cast<std::size_t>(s - p_) * w * w];
      for (int r = 0; r <= p_; ++r)
        for (int k = 0; k <= p_; ++k) c[r * w + k] = level[r][k];
    }
  }

  bool usable() const { return p_ >= 1 && p_ <= max_degree(); }

  /// The p + 1 values on span s at u (and first derivatives when dN is not null).
  void evaluate(int s, double u, double* N, double* dN = nullptr) const {
    const int w = p_ + 1;
    const double inv_h = inv_h_[s - p_], tau = (u - t_[s]) * inv_h;
    const double* c = &coef_[static_cast<std::size_t>(s - p_) * w * w];
    for (int r = 0; r <= p_; ++r) {
      const double* cr = c + r * w;
      double v = cr[p_];
      for (int k = p_ - 1; k >= 0; --k) v = v * tau + cr[k];
      N[r] = v;
      if (dN) {
        double d = p_ * cr[p_];
        for (int k = p_ - 1; k >= 1; --k) d = d * tau + k * cr[k];
        dN[r] = d * inv_h;
      }
    }
  }

  /// The tables evaluate() reads, for kernels that evaluate many points at a fixed degree.
  struct View {
    const double *t, *coef, *inv_h;
  };
  View view() const { return {t_.data(), coef_.data(), inv_h_.data()}; }

  /// evaluate() without derivatives for a degree known at compile time (P must be the degree of
  /// `v`): the same operations in the same order, so the same values, unrolled.
  template <int P>
  [[gnu::always_inline]] static inline void evaluate_values(const View& v, int s, double u,
                                                            double* N) {
    constexpr int w = P + 1;
    const double tau = (u - v.t[s]) * v.inv_h[s - P];
    const double* c = v.coef + static_cast<std::size_t>(s - P) * w * w;
    for (int r = 0; r <= P; ++r) {
      const double* cr = c + r * w;
      double x = cr[P];
      for (int k = P - 1; k >= 0; --k) x = x * tau + cr[k];
      N[r] = x;
    }
  }

 private:
  int p_ = 0;
  std::vector<double> t_, coef_, inv_h_;
};

}  // namespace bsolid
