// Gauss-Legendre rules (quadrature.hpp): exact for polynomials of degree 2n - 1 and not beyond;
// nodes and weights against the closed forms for n = 1, 2, 3.
#include <bsolid/quadrature.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace {

// Integral of x^k over [-1, 1].
double monomial_integral(int k) {
  return k % 2 ? 0.0 : 2.0 / (k + 1);
}

double apply(const bsolid::GaussRule& g, int k) {
  double s = 0;
  for (std::size_t i = 0; i < g.nodes.size(); ++i) s += g.weights[i] * std::pow(g.nodes[i], k);
  return s;
}

TEST(Quadrature, ExactToDegree2nMinus1) {
  // n terms of |w x^k| <= w, weights summing to 2, nodes accurate to ~1 ulp: the error is a few
  // times n eps, so 1e-14 for n <= 24.
  for (int n = 1; n <= 24; ++n) {
    const bsolid::GaussRule g = bsolid::gauss_legendre(n);
    ASSERT_EQ(static_cast<int>(g.nodes.size()), n);
    ASSERT_EQ(static_cast<int>(g.weights.size()), n);
    for (int k = 0; k <= 2 * n - 1; ++k)
      EXPECT_NEAR(apply(g, k), monomial_integral(k), 1e-14) << "n " << n << " x^" << k;
    // Degree 2n is not integrated exactly: the error is
    // 2^(2n+1) (n!)^4 / ((2n+1) ((2n)!)^3) * (2n)!, well above rounding for small n.
    if (n <= 8) {
      double fact_n = 1, fact_2n = 1;
      for (int i = 2; i <= n; ++i) fact_n *= i;
      for (int i = 2; i <= 2 * n; ++i) fact_2n *= i;
      const double err =
          std::pow(2.0, 2 * n + 1) * std::pow(fact_n, 4) / ((2 * n + 1) * std::pow(fact_2n, 2));
      EXPECT_NEAR(monomial_integral(2 * n) - apply(g, 2 * n), err, 1e-12 * err + 1e-15)
          << "n " << n;
    }
    // Nodes ascending in (-1, 1) and symmetric, weights positive and symmetric.
    for (int i = 0; i < n; ++i) {
      EXPECT_GT(g.nodes[i], -1.0);
      EXPECT_LT(g.nodes[i], 1.0);
      EXPECT_GT(g.weights[i], 0.0);
      if (i + 1 < n) {
        EXPECT_LT(g.nodes[i], g.nodes[i + 1]);
      }
      EXPECT_NEAR(g.nodes[i], -g.nodes[n - 1 - i], 1e-15);
      EXPECT_NEAR(g.weights[i], g.weights[n - 1 - i], 1e-15);
    }
  }
}

TEST(Quadrature, ClosedFormRules) {
  // Midpoint rule; +-1/sqrt 3 with weights 1; 0, +-sqrt(3/5) with weights 8/9, 5/9. Newton
  // converges to the nearest double or one ulp off: 2e-16 absolute.
  const auto g1 = bsolid::gauss_legendre(1);
  EXPECT_NEAR(g1.nodes[0], 0.0, 2e-16);
  EXPECT_NEAR(g1.weights[0], 2.0, 4e-16);
  const auto g2 = bsolid::gauss_legendre(2);
  EXPECT_NEAR(g2.nodes[1], 1 / std::sqrt(3.0), 2e-16);
  EXPECT_NEAR(g2.weights[0], 1.0, 4e-16);
  EXPECT_NEAR(g2.weights[1], 1.0, 4e-16);
  const auto g3 = bsolid::gauss_legendre(3);
  EXPECT_EQ(g3.nodes[1], 0.0);
  EXPECT_NEAR(g3.nodes[2], std::sqrt(0.6), 2e-16);
  EXPECT_NEAR(g3.weights[1], 8.0 / 9, 4e-16);
  EXPECT_NEAR(g3.weights[0], 5.0 / 9, 4e-16);
}

}  // namespace
