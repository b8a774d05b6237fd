// bezier.hpp: Bezier extraction against The NURBS Book's knot-insertion example (Ex. 5.1), against
// a second algorithm (A5.1 repeated to full multiplicity), and the Bezier pieces evaluated by de
// Casteljau against the B-spline's own evaluation (A2.2 basis functions) at random points.
//
// Tolerances: the extraction and de Casteljau are convex combinations, and the B-spline evaluation
// sums p + 1 non-negative basis values per direction, so both sides are within a few (degree-many)
// rounding errors of the control points' magnitude, ~1e-15 of the model size; 1e-12 leaves room for
// the division of each step without hiding a wrong coefficient (any error in the matrices is O(1)).
#include <bsolid/bezier.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace bsolid;

namespace {

std::vector<Point> random_points(int n, std::mt19937& rng, double scale = 10) {
  std::uniform_real_distribution<double> d(-scale, scale);
  std::vector<Point> q(n);
  for (auto& x : q) x = Point(d(rng), d(rng), d(rng));
  return q;
}

double size_of(const std::vector<Point>& q) {
  double m = 0;
  for (const auto& x : q) m = std::max(m, glm::length(x));
  return m;
}

// Non-uniform clamped knots on [0, 1] with a double interior knot (when there is room).
KnotVector uneven_clamped(int count, int p) {
  std::vector<double> t(count + p + 1);
  const int spans = count - p;
  for (int i = 0; i <= p; ++i) t[i] = 0, t[count + i] = 1;
  for (int i = 1; i < spans; ++i) t[p + i] = std::pow(static_cast<double>(i) / spans, 1.3);
  if (spans >= 3 && p >= 2) t[p + 2] = t[p + 1];  // multiplicity 2 inside
  return clamped_knots(t, p);
}

// Periodic knots with uneven breakpoints.
KnotVector uneven_periodic(int m, int p) {
  std::vector<double> b(m);
  for (int i = 0; i < m; ++i) b[i] = (i + 0.35 * std::sin(1.7 * i) * (i > 0)) / m;
  return periodic_knots(b, 1.0, p);
}

}  // namespace

// The NURBS Book, Ex. 5.1: p = 3, U = {0,0,0,0,1,2,3,4,5,5,5,5}, u = 5/2 inserted once. The new
// u lies in span k = 5, and the new control points are Q_3 = 5/6 P_3 + 1/6 P_2,
// Q_4 = 1/2 P_4 + 1/2 P_3, Q_5 = 1/6 P_5 + 5/6 P_4 (alpha_i = (u - u_i) / (u_{i+3} - u_i)); the
// others are kept (shifted by one after Q_5).
TEST(Bezier, NurbsBookExample51KnotInsertion) {
  const KnotVector kv = clamped_knots({0, 0, 0, 0, 1, 2, 3, 4, 5, 5, 5, 5}, 3);
  std::mt19937 rng(51);
  const std::vector<Point> P = random_points(8, rng);
  const auto [U, Q] = insert_knot(kv, P, 2.5);
  const std::vector<double> expected_knots{0, 0, 0, 0, 1, 2, 2.5, 3, 4, 5, 5, 5, 5};
  EXPECT_EQ(U.knots, expected_knots);
  ASSERT_EQ(Q.size(), 9u);
  const Point expected[9] = {P[0],
                             P[1],
                             P[2],
                             5.0 / 6 * P[3] + 1.0 / 6 * P[2],
                             0.5 * P[4] + 0.5 * P[3],
                             1.0 / 6 * P[5] + 5.0 / 6 * P[4],
                             P[5],
                             P[6],
                             P[7]};
  // One convex combination each: rounding of ~10-size numbers.
  for (int i = 0; i < 9; ++i) EXPECT_LT(glm::length(Q[i] - expected[i]), 1e-14) << i;
  // And the curve is unchanged (two evaluations of the same curve on different knots).
  const BSplineCurve a(kv, P), b(U, Q);
  for (int i = 0; i <= 50; ++i) {
    const double u = 5.0 * i / 50;
    EXPECT_LT(glm::length(a.evaluate(u) - b.evaluate(u)), 1e-12 * 10) << u;
  }
}

// A clamped single-span vector is a Bernstein basis: extraction is the identity, exactly.
TEST(Bezier, SingleSpanIsIdentity) {
  for (int p = 1; p <= 5; ++p) {
    const BezierExtraction x = bezier_extraction(clamped_uniform_knots(p + 1, p));
    ASSERT_EQ(x.spans(), 1);
    for (int j = 0; j <= p; ++j)
      for (int r = 0; r <= p; ++r) EXPECT_EQ(x.coefficient(0, j, r), j == r ? 1.0 : 0.0);
  }
}

// Second algorithm: A5.1 until every interior knot has multiplicity p turns the control polygon of
// a clamped curve into the Bezier points of its pieces (NURBS Book Sect. 5.4, what A5.6 computes).
TEST(Bezier, ExtractionEqualsRepeatedKnotInsertion) {
  std::mt19937 rng(7);
  for (int p = 1; p <= 4; ++p) {
    const KnotVector kv = uneven_clamped(p + 5, p);
    const std::vector<Point> P = random_points(kv.size(), rng);
    KnotVector U = kv;
    std::vector<Point> Q = P;
    std::vector<double> interior;
    for (int i = p + 1; i < kv.size(); ++i)
      if (interior.empty() || kv.knots[i] != interior.back()) interior.push_back(kv.knots[i]);
    for (double u : interior) {
      int mult = 0;
      for (double t : U.knots) mult += t == u;
      if (mult < p) std::tie(U, Q) = insert_knot(U, Q, u, p - mult);
    }
    const BezierCurve b = bezier_curve(BSplineCurve(kv, P));
    ASSERT_EQ(b.points.size(), Q.size()) << p;
    for (std::size_t i = 0; i < Q.size(); ++i)
      EXPECT_LT(glm::length(b.points[i] - Q[i]), 1e-12 * size_of(P)) << p << " " << i;
  }
}

// Bezier pieces of open and closed curves, degrees 1-4, equal the B-spline everywhere.
TEST(Bezier, CurvePiecesEqualTheSpline) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int p = 1; p <= 4; ++p)
    for (bool closed : {false, true}) {
      const BSplineCurve c =
          closed ? BSplineCurve::from_distinct(uneven_periodic(p + 6, p), random_points(p + 6, rng))
                 : BSplineCurve(uneven_clamped(p + 6, p), random_points(p + 6, rng));
      const BezierCurve b = bezier_curve(c);
      EXPECT_EQ(b.degree, p);
      EXPECT_EQ(b.points.size(), static_cast<std::size_t>(b.spans() * p + 1));
      const double L = size_of(c.control_points());
      // The ends of every piece are the curve at the breaks (C0 of the Bezier form).
      for (int e = 0; e < b.spans(); ++e) {
        EXPECT_LT(glm::length(b.piece(e).front() - c.evaluate(b.breaks[e])), 1e-12 * L);
        EXPECT_LT(glm::length(b.piece(e).back() - c.evaluate(b.breaks[e + 1])), 1e-12 * L);
      }
      for (int i = 0; i < 200; ++i) {
        const double u = unit(rng);
        EXPECT_LT(glm::length(b.evaluate(u) - c.evaluate(u)), 1e-12 * L) << p << closed << u;
      }
      if (closed) {
        EXPECT_LT(glm::length(b.points.front() - b.points.back()), 1e-12 * L);
      }
    }
}

// A solid of mixed degrees (1, 2, 3) with a closed v direction and uneven knots, and one of degrees
// (3, 1, 2) with u closed: de Casteljau on the Bezier boxes equals BSplineSolid::evaluate.
TEST(Bezier, SolidBoxesEqualTheSpline) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int variant = 0; variant < 2; ++variant) {
    std::array<KnotVector, 3> kv;
    if (variant == 0)
      kv = {uneven_clamped(3, 1), uneven_periodic(7, 2), uneven_clamped(6, 3)};
    else
      kv = {uneven_periodic(5, 3), clamped_uniform_knots(4, 1), uneven_clamped(5, 2)};
    std::vector<Point> q = random_points(kv[0].size() * kv[1].size() * kv[2].size(), rng);
    BSplineSolid s(kv, q);
    // Write out the wrap of the closed direction (set_control_point moves the copies too).
    for (int k = 0; k < s.stored_count(2); ++k)
      for (int j = 0; j < s.distinct(1); ++j)
        for (int i = 0; i < s.distinct(0); ++i)
          s.set_control_point(i, j, k, s.control_point(i, j, k));
    const BezierSolid b = bezier_solid(s);
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(b.degree[d], s.degree(d));
      EXPECT_EQ(b.spans(d), s.stored_count(d) - s.degree(d) - (d == 2 ? 1 : 0)) << d;
    }
    const double L = s.model_size();
    for (int i = 0; i < 500; ++i) {
      const double u = unit(rng), v = unit(rng), w = unit(rng);
      EXPECT_LT(glm::length(b.evaluate(u, v, w) - s.evaluate(u, v, w)), 1e-12 * L)
          << variant << " " << u << " " << v << " " << w;
    }
    // Box corners and the domain's corners and seam.
    for (double u : {0.0, 1.0})
      for (double v : {0.0, 1.0})
        for (double w : {0.0, 1.0})
          EXPECT_LT(glm::length(b.evaluate(u, v, w) - s.evaluate(u, v, w)), 1e-12 * L);
  }
}

// The solid's net of a box is its own extraction: the box of a single-span solid is the lattice.
TEST(Bezier, SingleBoxSolidIsItsLattice) {
  std::mt19937 rng(5);
  const std::array<KnotVector, 3> kv{clamped_uniform_knots(2, 1), clamped_uniform_knots(3, 2),
                                     clamped_uniform_knots(4, 3)};
  const std::vector<Point> q = random_points(2 * 3 * 4, rng);
  const BezierSolid b = bezier_solid(BSplineSolid(kv, q));
  EXPECT_EQ(b.net({0, 0, 0}), q);
}
