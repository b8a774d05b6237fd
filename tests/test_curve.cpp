// BSplineCurve (curve.hpp): values against hand-computed examples, derivatives against central
// differences, and closed curves across the seam.
#include <bsolid/curve.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace {

using bsolid::BSplineCurve;
using bsolid::KnotVector;
using bsolid::Point;

void expect_near(const Point& a, const Point& b, double tol, const std::string& what = "") {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

std::vector<Point> random_points(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Point> P(n);
  for (auto& q : P) q = Point(U(rng), U(rng), U(rng));
  return P;
}

TEST(Curve, NurbsBookExample23Curve) {
  // With the Ex. 2.3 basis at u = 5/2 (N_2 = N_4 = 1/8, N_3 = 6/8; N'_2 = -1/2, N'_3 = 0,
  // N'_4 = 1/2), C(5/2) = (P2 + 6 P3 + P4) / 8 and C'(5/2) = (P4 - P2) / 2. Control points are
  // small integers, so the only error is rounding of a few products: 1e-14.
  const KnotVector kv = bsolid::clamped_knots({0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5}, 2);
  std::vector<Point> P(8);
  for (int i = 0; i < 8; ++i) P[i] = Point(i, i * i, (i % 3) - 1.0);
  const BSplineCurve c(kv, P);
  expect_near(c.evaluate(2.5), (P[2] + 6.0 * P[3] + P[4]) / 8.0, 1e-14);
  Point d[3];
  c.derivatives(2.5, 2, d);
  expect_near(d[0], (P[2] + 6.0 * P[3] + P[4]) / 8.0, 1e-14);
  expect_near(d[1], (P[4] - P[2]) / 2.0, 1e-14);
  // Second derivative on [2, 3]: N'' = (1, -2, 1) (from the pieces, see test_basis).
  expect_near(d[2], P[2] - 2.0 * P[3] + P[4], 1e-14);
  // Clamped ends interpolate the end control points (exactly: one basis value is 1).
  expect_near(c.evaluate(0.0), P.front(), 0.0);
  expect_near(c.evaluate(5.0), P.back(), 0.0);
  // Outside the domain an open curve is clamped.
  expect_near(c.evaluate(-1.0), P.front(), 0.0);
  expect_near(c.evaluate(7.0), P.back(), 0.0);
}

TEST(Curve, QuadraticBezierClosedForm) {
  // C(u) = (1-u)^2 P0 + 2u(1-u) P1 + u^2 P2, C' = 2(1-u)(P1 - P0) + 2u(P2 - P1),
  // C'' = 2 (P2 - 2 P1 + P0); C''' = 0. Rounding of a few operations on unit-sized data: 1e-14.
  const Point P0(1, 2, 3), P1(-2, 0.5, 4), P2(0.25, -1, 1);
  const BSplineCurve c(bsolid::clamped_uniform_knots(3, 2), {P0, P1, P2});
  for (double u : {0.0, 0.1, 0.37, 0.5, 0.8, 1.0}) {
    Point d[4];
    c.derivatives(u, 3, d);
    const Point x = (1 - u) * (1 - u) * P0 + 2 * u * (1 - u) * P1 + u * u * P2;
    expect_near(c.evaluate(u), x, 1e-14, "u " + std::to_string(u));
    expect_near(d[0], x, 1e-14);
    expect_near(d[1], 2 * (1 - u) * (P1 - P0) + 2 * u * (P2 - P1), 1e-14);
    expect_near(d[2], 2.0 * (P2 - 2.0 * P1 + P0), 1e-14);
    expect_near(d[3], Point(0.0), 0.0);
    expect_near(c.tangent(u), d[1], 0.0);
  }
}

// Open and closed curves of degrees 1-5, uniform and non-uniform knots.
std::vector<BSplineCurve> curve_family(std::mt19937_64& rng) {
  std::vector<BSplineCurve> all;
  std::uniform_real_distribution<double> gap(0.5, 1.5);
  for (int p = 1; p <= 5; ++p) {
    all.emplace_back(bsolid::clamped_uniform_knots(p + 5, p), random_points(p + 5, rng));
    std::vector<double> t(p + 1, 0.0);
    double acc = 0;
    for (int i = 0; i < 4; ++i) t.push_back(acc += gap(rng));
    const double end = acc + gap(rng);
    for (double& x : t) x /= end;
    t.insert(t.end(), p + 1, 1.0);
    all.emplace_back(bsolid::clamped_knots(t, p),
                     random_points(static_cast<int>(t.size()) - p - 1, rng));
    all.push_back(BSplineCurve::from_distinct(bsolid::periodic_uniform_knots(p + 4, p),
                                              random_points(p + 4, rng)));
    std::vector<double> b{0.0};
    for (int i = 1; i < p + 3; ++i) b.push_back(b.back() + gap(rng));
    all.push_back(BSplineCurve::from_distinct(bsolid::periodic_knots(b, b.back() + gap(rng), p),
                                              random_points(p + 3, rng)));
  }
  return all;
}

double min_gap(const KnotVector& kv) {
  double g = INFINITY;
  for (std::size_t i = 0; i + 1 < kv.knots.size(); ++i)
    if (kv.knots[i + 1] > kv.knots[i]) g = std::min(g, kv.knots[i + 1] - kv.knots[i]);
  return g;
}

TEST(Curve, DerivativesAgainstFiniteDifferences) {
  // Central differences of C^(k-1) at u +- h inside one span (u keeps a tenth of the span from
  // its knots, h is far smaller). As in test_basis: with S_k = (2p / g)^k and h = 1e-5 g / 2p the
  // truncation and rounding errors are ~1e-10 S_k per unit of control point size (|P| <= sqrt 3,
  // p + 1 terms); the tolerance is 1e-8 S_k (p + 1) sqrt 3.
  std::mt19937_64 rng(31);
  for (const BSplineCurve& c : curve_family(rng)) {
    const KnotVector& kv = c.knots();
    const int p = kv.degree;
    const double g = min_gap(kv), h = 1e-5 * g / (2 * p);
    SCOPED_TRACE((c.closed() ? "closed p=" : "open p=") + std::to_string(p));
    for (int s = p; s < kv.size(); ++s) {
      const double a = kv.knots[s], b = kv.knots[s + 1];
      if (!(b > a)) continue;
      std::uniform_real_distribution<double> U(a + 0.1 * (b - a), b - 0.1 * (b - a));
      for (int trial = 0; trial < 5; ++trial) {
        const double u = U(rng);
        Point d0[8], dp[8], dm[8];
        c.derivatives(u, p, d0);
        c.derivatives(u + h, p, dp);
        c.derivatives(u - h, p, dm);
        expect_near(d0[0], c.evaluate(u), 1e-15);
        for (int k = 1; k <= p; ++k) {
          const double S = std::pow(2.0 * p / g, k);
          expect_near(d0[k], (dp[k - 1] - dm[k - 1]) / (2 * h), 1e-8 * S * (p + 1) * std::sqrt(3.0),
                      "order " + std::to_string(k));
        }
      }
    }
  }
}

TEST(Curve, ClosedCurveSeamContinuity) {
  // A closed curve of degree p is C^(p-1) across the seam: the last span's polynomial, evaluated at
  // the end of the domain (A2.3 on that span, i.e. the left limit), must match the first span's at
  // the start in value and derivatives up to order p - 1. Same rounding as above with no
  // truncation: 1e-12 S_k.
  std::mt19937_64 rng(32);
  for (const BSplineCurve& c : curve_family(rng)) {
    if (!c.closed()) continue;
    const KnotVector& kv = c.knots();
    const int p = kv.degree, n = kv.size(), w = p + 1;
    const std::span<const double> t(kv.knots);
    ASSERT_GT(t[n], t[n - 1]);
    double d[(bsolid::kMaxDegree + 1) * (bsolid::kMaxDegree + 1)];
    bsolid::basis_derivatives(n - 1, kv.upper(), p, p - 1, t, d);
    Point start[8];
    c.derivatives(kv.lower(), p - 1, start);
    const double g = min_gap(kv);
    for (int k = 0; k < p; ++k) {
      Point left(0.0);
      for (int r = 0; r <= p; ++r) left += d[k * w + r] * c.control_points()[n - 1 - p + r];
      expect_near(left, start[k], 1e-12 * std::pow(2.0 * p / g, k),
                  "p " + std::to_string(p) + " order " + std::to_string(k));
    }
    // The evaluator wraps: a whole period further is the same point (rounding of the wrap and of
    // the evaluation: 1e-13).
    const double T = kv.period();
    for (double u : {kv.lower() + 0.3 * T, kv.lower() + 0.9 * T}) {
      expect_near(c.evaluate(u + T), c.evaluate(u), 1e-13);
      expect_near(c.evaluate(u - 2 * T), c.evaluate(u), 1e-13);
    }
    // Either side of the seam through evaluate() alone: |C'| <= (p / g) max |P_i - P_(i-1)|
    // <= S_1 sqrt 3, so |C(b - d) - C(a + d)| <= 2 d S_1 sqrt 3.
    for (double delta : {1e-3, 1e-6, 1e-9, 1e-12}) {
      const Point x0 = c.evaluate(kv.upper() - delta), x1 = c.evaluate(kv.lower() + delta);
      EXPECT_LE(glm::length(x0 - x1), 2 * delta * (2.0 * p / g) * std::sqrt(3.0) + 1e-14);
    }
    // The wrapped control points repeat the first p.
    for (int i = 0; i < p; ++i)
      expect_near(c.control_points()[n - p + i], c.control_points()[i], 0.0);
  }
}

TEST(Curve, ControlPointCountChecked) {
  const KnotVector kv = bsolid::clamped_uniform_knots(5, 3);
  EXPECT_THROW(BSplineCurve(kv, std::vector<Point>(4)), bsolid::Error);
  EXPECT_THROW(BSplineCurve(kv, std::vector<Point>(6)), bsolid::Error);
  EXPECT_NO_THROW(BSplineCurve(kv, std::vector<Point>(5)));
  // A periodic vector wants the wrapped points as well.
  const KnotVector per = bsolid::periodic_uniform_knots(5, 3);
  EXPECT_THROW(BSplineCurve(per, std::vector<Point>(5)), bsolid::Error);
  EXPECT_EQ(BSplineCurve::from_distinct(per, std::vector<Point>(5)).control_points().size(), 8u);
  // Bad knots are rejected.
  EXPECT_THROW(BSplineCurve(KnotVector{2, {0, 0, 1, 1}, false}, std::vector<Point>(1)),
               bsolid::InvalidKnots);
}

}  // namespace
