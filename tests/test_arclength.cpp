// ArclengthCurve (arclength.hpp): exact length of a straight line, the length of a closed curve
// against composite Simpson on 10^6 intervals, the inverse parameter_at, and equal spacing of
// at_fraction checked by an independent Simpson integration; bounded work on curves that stand
// still, turn at a cusp, or lie 2 m from the origin.
#include <bsolid/arclength.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

using bsolid::ArclengthCurve;
using bsolid::BSplineCurve;
using bsolid::Point;

// Composite Simpson for the length of c between parameters a and b on `n` (even) intervals, with
// Kahan summation so that 10^6 terms add no more than a few ulps.
double simpson_length(const BSplineCurve& c, double a, double b, long n) {
  const double h = (b - a) / n;
  double sum = 0, comp = 0;
  for (long i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    const double term = w * glm::length(c.tangent(a + h * i)) - comp;
    const double next = sum + term;
    comp = (next - sum) - term;
    sum = next;
  }
  return sum * h / 3;
}

BSplineCurve straight_line() {
  // Collinear control points at increasing, uneven positions along d: the curve runs monotonically
  // from P0 to P5 at non-constant speed, so its length is |P5 - P0| exactly.
  const Point P0(1, -2, 0.5), d(3, 4, 12);  // |d| = 13
  const double a[] = {0.0, 0.1, 0.5, 0.6, 1.7, 2.0};
  std::vector<Point> P;
  for (double x : a) P.push_back(P0 + x * d);
  return BSplineCurve(bsolid::clamped_knots({0, 0, 0, 0, 0.2, 0.7, 1, 1, 1, 1}, 3), P);
}

// A closed, non-planar, circle-like cubic: 8 control points on an ellipse with a vertical wobble.
BSplineCurve closed_loop() {
  std::vector<Point> P;
  for (int i = 0; i < 8; ++i) {
    const double a = 2 * std::numbers::pi * i / 8;
    P.push_back(Point(3 * std::cos(a), 2 * std::sin(a), 0.5 * std::sin(2 * a)));
  }
  return BSplineCurve::from_distinct(bsolid::periodic_uniform_knots(8, 3), P);
}

TEST(Arclength, StraightLineExact) {
  const ArclengthCurve ac(straight_line());
  const double L = 2.0 * 13;
  // The speed is |d| times a polynomial of degree 2 per span, which 8-point Gauss integrates
  // exactly; only the summation rounds: 1e-14 relative.
  EXPECT_NEAR(ac.length(), L, 1e-14 * L);
  const Point P0(1, -2, 0.5), dir = glm::normalize(Point(3, 4, 12));
  for (int i = 0; i <= 20; ++i) {
    const double f = i / 20.0;
    // On a line the arclength position is the distance from the start; parameter_at is accurate
    // to ~1e-13 of the length, so 1e-12 L.
    const Point x = ac.at_fraction(f);
    EXPECT_NEAR(glm::length(x - P0), f * L, 1e-12 * L) << "f " << f;
    EXPECT_NEAR(glm::length(glm::cross(x - P0, dir)), 0.0, 1e-12 * L);
    const Point tan = ac.tangent_at_fraction(f);
    EXPECT_NEAR(glm::length(tan - dir), 0.0, 1e-12);
  }
}

TEST(Arclength, ClosedCurveAgainstSimpson) {
  const BSplineCurve c = closed_loop();
  const ArclengthCurve ac(c);
  // 10^6 intervals, 125000 per knot span, so every Simpson panel lies inside one span where the
  // speed is smooth: truncation ~h^4 |f''''| / 180 is negligible, Kahan-summed rounding ~1e-15.
  const double ref = simpson_length(c, 0.0, 1.0, 1000000);
  EXPECT_NEAR(ac.length(), ref, 1e-11 * ref);
  // Sanity of the reference itself: the curve runs close to the 3 x 2 ellipse (perimeter ~15.9).
  EXPECT_GT(ac.length(), 10.0);
  EXPECT_LT(ac.length(), 20.0);
  // Partial lengths from the start against Simpson as well (1/8 of the period = one span).
  for (double u : {0.125, 0.3, 0.5, 0.875}) {
    const long n = 2 * static_cast<long>(std::lround(u * 400000));
    EXPECT_NEAR(ac.arclength_at(u), simpson_length(c, 0.0, u, n), 1e-11 * ref) << "u " << u;
  }
}

TEST(Arclength, ParameterAtInvertsArclengthAt) {
  // Inverse to 1e-9 relative, as the header promises ~1e-13 of the length.
  for (const BSplineCurve& c : {straight_line(), closed_loop()}) {
    const ArclengthCurve ac(c);
    const double L = ac.length(), W = c.upper() - c.lower();
    EXPECT_EQ(ac.parameter_at(0.0), c.lower());
    EXPECT_EQ(ac.parameter_at(L), c.upper());
    EXPECT_NEAR(ac.arclength_at(c.upper()), L, 1e-14 * L);
    double prev = -1;
    for (int i = 0; i <= 200; ++i) {
      const double u = c.lower() + W * i / 200.0;
      const double s = ac.arclength_at(u);
      EXPECT_GT(s, prev);  // strictly increasing: the speed never vanishes on these curves
      prev = s;
      EXPECT_NEAR(ac.parameter_at(s), u, 1e-9 * W) << "u " << u;
      const double s2 = L * (i + 0.37) / 201.0;
      EXPECT_NEAR(ac.arclength_at(ac.parameter_at(s2)), s2, 1e-9 * L) << "s " << s2;
    }
  }
}

TEST(Arclength, AtFractionEquallySpaced) {
  // Consecutive at_fraction points (f = i / 16) bound arcs of length L / 16 each. Checked by
  // Simpson on 2000 intervals per arc between the returned parameters (error well below 1e-10 L
  // for this smooth speed), tolerance 1e-9 L.
  const BSplineCurve c = closed_loop();
  const ArclengthCurve ac(c);
  const double L = ac.length();
  const int N = 16;
  double prev_u = ac.parameter_at(0.0);
  for (int i = 1; i <= N; ++i) {
    const double u = ac.parameter_at(L * i / N);
    EXPECT_NEAR(simpson_length(c, prev_u, u, 2000), L / N, 1e-9 * L) << "arc " << i;
    const Point x = ac.at_fraction(static_cast<double>(i) / N);
    EXPECT_NEAR(glm::length(x - c.evaluate(u)), 0.0, 1e-12 * L);
    prev_u = u;
  }
}

TEST(Arclength, ZeroLengthRefusedQuickly) {
  // All control points at one place, 2 m from the origin: the speed is rounding noise, never a
  // length. It must throw, not recurse (the old recursion halved such a curve to 2^30 pieces,
  // which ctest's timeout catches).
  const Point P(2000.0, -1500.0, 1600.0);
  const BSplineCurve c(bsolid::clamped_knots({0, 0, 0, 0.5, 1, 1, 1}, 2), {P, P, P, P});
  EXPECT_THROW(ArclengthCurve{c}, bsolid::Error);
  const BSplineCurve loop =
      BSplineCurve::from_distinct(bsolid::periodic_uniform_knots(5, 2), {P, P, P, P, P});
  EXPECT_THROW(ArclengthCurve{loop}, bsolid::Error);
}

TEST(Arclength, CuspBoundedAndAccurate) {
  // A quadratic with its middle control point doubled back: C(u) = (1 - 2u)^2-like motion along x
  // stops and reverses at a cusp, where |C'| has a kink that no polynomial rule resolves. The work
  // must stay bounded (pieces along the kink only) and the length exact: the curve runs from
  // x = 0 out to x = 1/2 and back to 0 (control points 0, 1, 0 on a Bezier: x(u) = 2u(1 - u)),
  // so its length is 2 * 1/2 = 1. Tolerance 1e-10: the pieces beside the cusp end at depth 30.
  const BSplineCurve c(bsolid::clamped_knots({0, 0, 0, 1, 1, 1}, 2),
                       {Point(0, 0, 0), Point(1, 0, 0), Point(0, 0, 0)});
  const ArclengthCurve ac(c);
  EXPECT_NEAR(ac.length(), 1.0, 1e-10);
  EXPECT_LE(ac.pieces(), 2u * ArclengthCurve::kMaxDepth + 2);
  EXPECT_NEAR(glm::length(ac.at_fraction(0.5) - Point(0.5, 0, 0)), 0.0, 1e-9);
}

TEST(Arclength, FarFromOriginLikeNearIt) {
  // The closed loop moved 2 m away: the same length to 1e-12 relative (the speed differences
  // lose ~log10(2000 / 3) digits to rounding, far below that), and few pieces.
  const BSplineCurve c = closed_loop();
  std::vector<Point> moved;
  for (const Point& x : c.control_points()) moved.push_back(x + Point(1200, -900, 1600));
  const ArclengthCurve near(c), far(BSplineCurve(c.knots(), moved));
  EXPECT_NEAR(far.length(), near.length(), 1e-12 * near.length());
  EXPECT_LE(far.pieces(), 4 * near.pieces());
}

TEST(Arclength, KronrodRuleExactOnPolynomials) {
  // Along a straight line at speed s(u) = polynomial >= 0 the length is the polynomial's integral.
  // A cubic x(u) with x'(u) = 1 + u^2 on one Bezier span: length 1 + 1/3 exactly. The 15-point
  // rule integrates degree 22 exactly; 1e-15 relative is the rounding of the sum.
  // x(u) = u + u^3 / 3: Bezier control points 0, 1/3, 2/3, 4/3.
  const BSplineCurve c(
      bsolid::clamped_knots({0, 0, 0, 0, 1, 1, 1, 1}, 3),
      {Point(0, 0, 0), Point(1.0 / 3, 0, 0), Point(2.0 / 3, 0, 0), Point(4.0 / 3, 0, 0)});
  const ArclengthCurve ac(c);
  EXPECT_NEAR(ac.length(), 4.0 / 3, 1e-15);
  EXPECT_EQ(ac.pieces(), 1u);  // the two rules agree at once
  // Partial: integral of 1 + u^2 from 0 to 0.3 = 0.3 + 0.009.
  EXPECT_NEAR(ac.arclength_at(0.3), 0.309, 1e-15);
}

}  // namespace
