// streamlines.hpp: the fibre through (u, v) is the solid's w-isocurve, exactly; its length and
// end tangents against closed forms.
#include <bsolid/streamlines.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace bsolid;

namespace {

// A degree-(1, 1, 2) solid whose w-curves are the parabola x = w, z = a w^2 (Bezier control points
// (0, 0, 0), (1/2, 0, 0), (1, 0, a)) translated by (v / 2, 2 u, 3 v).
BSplineSolid parabola_sheet(double a) {
  std::array<KnotVector, 3> kv{clamped_uniform_knots(2, 1), clamped_uniform_knots(2, 1),
                               clamped_uniform_knots(3, 2)};
  std::vector<Point> q;
  const Point c[3] = {{0, 0, 0}, {0.5, 0, 0}, {1, 0, a}};
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) q.push_back(c[k] + Point(0.5 * j, 2.0 * i, 3.0 * j));
  return BSplineSolid(kv, q);
}

// Arclength of (w, 0, a w^2) for w in [0, 1].
double parabola_length(double a) {
  const double b = 2 * a;
  return 0.5 * std::sqrt(1 + b * b) + std::asinh(b) / (2 * b);
}

// A cubic solid with interior knots, for the isocurve identity.
BSplineSolid wobbly() {
  std::array<KnotVector, 3> kv{clamped_uniform_knots(4, 2), clamped_uniform_knots(5, 3),
                               clamped_uniform_knots(7, 3)};
  std::vector<Point> q;
  for (int k = 0; k < 7; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 4; ++i)
        q.push_back(Point(i + 0.3 * std::sin(k + j), j + 0.2 * std::cos(3.0 * i + k),
                          4.0 * k + 0.5 * i * j));
  return BSplineSolid(kv, q);
}

}  // namespace

TEST(Streamlines, IsocurveIsTheSolidAlongW) {
  const BSplineSolid s = wobbly();
  for (double u : {0.0, 0.31, 1.0})
    for (double v : {0.0, 0.77, 1.0}) {
      const BSplineCurve c = w_isocurve(s, u, v);
      EXPECT_EQ(c.degree(), s.degree(2));
      for (int k = 0; k <= 20; ++k) {
        const double w = k / 20.0;
        // Same sums in another order: rounding of model-size (~30) numbers.
        EXPECT_LT(glm::length(c.evaluate(w) - s.evaluate(u, v, w)), 1e-12 * 30)
            << u << " " << v << " " << w;
        EXPECT_LT(glm::length(c.tangent(w) - s.derivatives(u, v, w).xw), 1e-11 * 30);
      }
    }
}

TEST(Streamlines, LengthAndTangentsOfAParabola) {
  for (double a : {0.25, 1.0, 3.0}) {
    const BSplineSolid s = parabola_sheet(a);
    const TracedFibre f = trace_fibre(s, 0.4, 0.6, 33);
    // Adaptive Gauss-Legendre to 1e-14 per piece: 1e-12 relative is far above its error.
    EXPECT_NEAR(f.length, parabola_length(a), 1e-12 * parabola_length(a)) << a;
    // dx/dw at w = 0 is (1, 0, 0); at w = 1 it is (1, 0, 2a).
    EXPECT_LT(glm::length(f.start_tangent - Vector(1, 0, 0)), 1e-14);
    EXPECT_LT(glm::length(f.end_tangent - glm::normalize(Vector(1, 0, 2 * a))), 1e-14);
    ASSERT_EQ(f.points.size(), 33u);
    EXPECT_EQ(f.w.front(), 0.0);
    EXPECT_EQ(f.w.back(), 1.0);
    // Evenly along the length: arclength to each sample is k / 32 of the whole (parameter_at is
    // accurate to ~1e-13 of the length).
    for (std::size_t k = 0; k < f.points.size(); ++k)
      EXPECT_NEAR(f.curve.arclength_at(f.w[k]), f.length * k / 32.0, 1e-12 * f.length);
    // Material coordinates u and v stay put along the streamline: the points are the solid's.
    for (std::size_t k = 0; k < f.points.size(); ++k)
      EXPECT_LT(glm::length(f.points[k] - s.evaluate(0.4, 0.6, f.w[k])), 1e-13);
  }
}

TEST(Streamlines, TraceFibresKeepsSeedOrder) {
  const BSplineSolid s = wobbly();
  const std::vector<Seed2> seeds = {{0.1, 0.2}, {0.9, 0.4}, {0.5, 0.5}, {0.0, 1.0}};
  const auto fs = trace_fibres(s, seeds, 8);
  ASSERT_EQ(fs.size(), seeds.size());
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    EXPECT_EQ(fs[i].u, seeds[i][0]);
    EXPECT_EQ(fs[i].v, seeds[i][1]);
    // The isocurve sums the same terms in another order: rounding of ~30-unit numbers.
    EXPECT_LT(glm::length(fs[i].points.front() - s.evaluate(seeds[i][0], seeds[i][1], 0.0)),
              1e-12 * 30);
  }
}

TEST(Streamlines, AFibreOfNoLengthHasNoTangent) {
  // Every control point of the w = const layers equal: x does not depend on w.
  std::array<KnotVector, 3> kv{clamped_uniform_knots(2, 1), clamped_uniform_knots(2, 1),
                               clamped_uniform_knots(2, 1)};
  std::vector<Point> q;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) q.push_back(Point(i, j, 0));
  const TracedFibre f = trace_fibre(BSplineSolid(kv, q), 0.5, 0.5, 4);
  EXPECT_EQ(f.length, 0.0);
  EXPECT_EQ(f.start_tangent, Vector(0.0));
  EXPECT_EQ(f.points.size(), 4u);
}
