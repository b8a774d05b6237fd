#pragma once
// The one-dimensional helpers of the continuous re-indexing that the contour CVSF (Sect. 4.1) and
// the profile CVSF (Sect. 6.3) share: Brent's minimiser for the cyclic shift between two closed
// curves, and wrapping of arclength fractions into [0, 1).
#include <cmath>

namespace bsolid {

namespace detail {
// Brent's minimiser (golden section with parabolic steps) of f on [a, b], to absolute tolerance
// tol.
template <class F>
double brent_minimize(const F& f, double a, double b, double tol) {
  constexpr double cg = 0.3819660112501051;
  double x = a + cg * (b - a), w = x, v = x;
  double fx = f(x), fw = fx, fv = fx, d = 0, e = 0;
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (a + b), tol1 = tol + 1e-12 * std::abs(x), tol2 = 2 * tol1;
    if (std::abs(x - m) <= tol2 - 0.5 * (b - a)) break;
    bool golden = true;
    if (std::abs(e) > tol1) {
      const double r = (x - w) * (fx - fv);
      double q = (x - v) * (fx - fw), pp = (x - v) * q - (x - w) * r;
      q = 2 * (q - r);
      if (q > 0) pp = -pp;
      q = std::abs(q);
      const double etemp = e;
      e = d;
      if (std::abs(pp) < std::abs(0.5 * q * etemp) && pp > q * (a - x) && pp < q * (b - x)) {
        d = pp / q;
        const double u = x + d;
        if (u - a < tol2 || b - u < tol2) d = m - x >= 0 ? tol1 : -tol1;
        golden = false;
      }
    }
    if (golden) {
      e = x >= m ? a - x : b - x;
      d = cg * e;
    }
    const double u = std::abs(d) >= tol1 ? x + d : x + (d >= 0 ? tol1 : -tol1);
    const double fu = f(u);
    if (fu <= fx) {
      (u >= x ? a : b) = x;
      v = w, fv = fw, w = x, fw = fx, x = u, fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w, fv = fw, w = u, fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u, fv = fu;
      }
    }
  }
  return x;
}

inline double wrap01(double x) {
  x -= std::floor(x);
  return x >= 1 ? 0.0 : x;
}
}  // namespace detail

}  // namespace bsolid
