// interpolate_curve_with_legs (interpolate_legs.hpp, The NURBS Book Sect. 9.2.2): the curve passes
// through every point at its chord-length parameter, its second (second-to-last) control point is
// the first (last) point plus the leg, so it leaves (arrives) along the leg; without legs it is
// interpolate_curve's curve; and the errors.
#include <bsolid/interpolate_legs.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

namespace {

using bsolid::BSplineCurve;
using bsolid::Point;
using bsolid::Vector;

// A bent path 40 mm long with uneven spacing, like a muscle's path points.
std::vector<Point> path() {
  return {Point(0, 0, 0), Point(3, 1, 8), Point(5, 4, 15), Point(6, 9, 27), Point(4, 12, 40)};
}

// Chord-length parameters by their definition (The NURBS Book Eq. 9.5).
std::vector<double> chord_parameters(const std::vector<Point>& P) {
  std::vector<double> s(P.size(), 0.0);
  for (std::size_t j = 1; j < P.size(); ++j) s[j] = s[j - 1] + glm::length(P[j] - P[j - 1]);
  for (double& x : s) x /= s.back();
  return s;
}

// The collocation system is solved in double precision for coordinates of tens of mm: residuals
// of 1e-13 relative, so 1e-10 mm leaves a wide margin and still fails any wrong row.
constexpr double kTol = 1e-10;

TEST(InterpolateLegs, PassesThroughEveryPointAndLeavesAlongTheLegs) {
  const std::vector<Point> P = path();
  const Vector start(-2, 0, 3), end(0, -1, -4);
  for (int p : {2, 3}) {
    const BSplineCurve c = bsolid::interpolate_curve_with_legs(P, p, start, end);
    ASSERT_EQ(c.degree(), p);
    const std::vector<double> s = chord_parameters(P);
    for (std::size_t j = 0; j < P.size(); ++j)
      EXPECT_LT(glm::length(c.evaluate(s[j]) - P[j]), kTol) << "degree " << p << ", point " << j;
    const auto& q = c.control_points();
    ASSERT_EQ(q.size(), P.size() + 2);
    EXPECT_LT(glm::length(q[1] - (P.front() + start)), kTol);
    EXPECT_LT(glm::length(q[q.size() - 2] - (P.back() + end)), kTol);
    // C'(0) is a positive multiple of Q1 - Q0 (A3.3): the curve leaves along the leg, and
    // arrives along -end.
    const Vector t0 = glm::normalize(c.tangent(0.0)), t1 = glm::normalize(c.tangent(1.0));
    EXPECT_GT(glm::dot(t0, glm::normalize(start)), 1 - 1e-12);
    EXPECT_GT(glm::dot(t1, -glm::normalize(end)), 1 - 1e-12);
  }
}

TEST(InterpolateLegs, OneLegLeavesTheOtherEndFree) {
  const std::vector<Point> P = path();
  const Vector start(0, 0, 5);
  const BSplineCurve c = bsolid::interpolate_curve_with_legs(P, 3, start, std::nullopt);
  EXPECT_EQ(c.control_points().size(), P.size() + 1);
  EXPECT_LT(glm::length(c.control_points()[1] - (P.front() + start)), kTol);
  const std::vector<double> s = chord_parameters(P);
  for (std::size_t j = 0; j < P.size(); ++j) EXPECT_LT(glm::length(c.evaluate(s[j]) - P[j]), kTol);
  EXPECT_LT(glm::length(c.evaluate(1.0) - P.back()), kTol);
}

TEST(InterpolateLegs, WithoutLegsItIsInterpolateCurve) {
  const std::vector<Point> P = path();
  const BSplineCurve a = bsolid::interpolate_curve_with_legs(P, 3, std::nullopt, std::nullopt);
  const BSplineCurve b = bsolid::interpolate_curve(P, 3, false);
  ASSERT_EQ(a.control_points().size(), b.control_points().size());
  for (std::size_t i = 0; i < a.control_points().size(); ++i)
    EXPECT_EQ(a.control_points()[i], b.control_points()[i]);
  EXPECT_EQ(a.knots().knots, b.knots().knots);
}

TEST(InterpolateLegs, Errors) {
  const std::vector<Point> P = path();
  // A line cannot bend after its leg.
  EXPECT_THROW(bsolid::interpolate_curve_with_legs(P, 1, Vector(0, 0, 1), std::nullopt),
               bsolid::Error);
  // Two points and one leg are 3 control points: too few for degree 3.
  EXPECT_THROW(bsolid::interpolate_curve_with_legs({P[0], P[1]}, 3, Vector(0, 0, 1), std::nullopt),
               bsolid::Error);
  // Two points and two legs carry degree 3.
  EXPECT_NO_THROW(
      bsolid::interpolate_curve_with_legs({P[0], P[1]}, 3, Vector(0, 0, 1), Vector(0, 1, 0)));
}

}  // namespace
