#pragma once
// Gauss-Legendre rules on [-1, 1]: n points integrate polynomials of degree 2n - 1 exactly; and
// span_rule, such a rule on every knot span of a direction (measures, masses, cell volumes).
// Nodes come from Newton's method on the Legendre recurrence, to rounding.
#include <bsolid/knots.hpp>

#include <cmath>
#include <numbers>
#include <vector>

namespace bsolid {

struct GaussRule {
  std::vector<double> nodes, weights;  ///< on [-1, 1]
};

inline GaussRule gauss_legendre(int n) {
  GaussRule g{std::vector<double>(n), std::vector<double>(n)};
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;  // P_0, P_1
      for (int k = 2; k <= n; ++k) {
        const double pk = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = pk;
      }
      if (n == 1) p1 = x, p0 = 1.0;
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    g.nodes[i] = -x;
    g.nodes[n - 1 - i] = x;
    g.weights[i] = g.weights[n - 1 - i] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
  if (n % 2 == 1) g.nodes[n / 2] = 0.0;
  return g;
}

/// A Gauss rule over a knot vector's domain: `q` Gauss-Legendre points on every non-empty knot
/// span, their nodes appended to `x` and weights to `w` (exact for piecewise polynomials of degree
/// 2q - 1 between the knots).
inline void span_rule(const KnotVector& kv, int q, std::vector<double>& x, std::vector<double>& w) {
  const GaussRule g = gauss_legendre(q);
  const int p = kv.degree, n = kv.size();
  for (int s = p; s < n; ++s) {
    const double a = kv.knots[s], b = kv.knots[s + 1];
    if (!(b > a)) continue;
    for (int i = 0; i < q; ++i) {
      x.push_back(0.5 * (a + b) + 0.5 * (b - a) * g.nodes[i]);
      w.push_back(0.5 * (b - a) * g.weights[i]);
    }
  }
}

}  // namespace bsolid
