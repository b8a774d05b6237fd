// Smoothing B-spline curves (approximate.hpp): lambda = 0 is interpolation, straight lines are
// kept, large lambda tends to the least-squares line, and noise is taken out.
#include <bsolid/approximate.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using namespace bsolid;

std::vector<Point> noisy_arc(int n) {
  std::vector<Point> p;
  for (int i = 0; i < n; ++i) {
    const double t = 1.2 * i / (n - 1), e = 0.05 * ((i * 37) % 7 - 3) / 3.0;  // +-0.05
    p.push_back(Point((3 + e) * std::cos(t), (3 + e) * std::sin(t), 0.5 * i));
  }
  return p;
}

// Same knots, same parameters, same solve: equal to rounding.
TEST(SmoothCurve, ZeroLambdaIsInterpolation) {
  const auto p = noisy_arc(12);
  const BSplineCurve a = smooth_curve(p, 2, 0.0), b = interpolate_curve(p, 2, false);
  ASSERT_EQ(a.control_points().size(), b.control_points().size());
  for (std::size_t i = 0; i < a.control_points().size(); ++i)
    EXPECT_EQ(a.control_points()[i], b.control_points()[i]);
}

// The penalty on C'' vanishes on a line, and the line interpolates its points: the minimiser.
// 1e-12: the normal equations square a well-conditioned collocation matrix.
TEST(SmoothCurve, KeepsStraightLines) {
  std::vector<Point> p;
  for (int i = 0; i < 9; ++i)
    p.push_back(Point(1 + 2 * i + 0.3 * i * i, -i - 0.15 * i * i, 0) * 1.0);
  // points on one line, unevenly spaced
  for (auto& q : p) q.y = -0.5 * q.x;
  std::vector<double> t;
  const BSplineCurve c = smooth_curve(p, 2, 100.0, &t);
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_LT(glm::length(c.evaluate(t[i]) - p[i]), 1e-12 * glm::length(p.back() - p.front()));
}

// Smoothing moves the curve off the noisy points by about the noise, not more, and takes out the
// point-to-point wiggle: the second differences of the curve at the parameters shrink.
TEST(SmoothCurve, TakesOutNoise) {
  const auto p = noisy_arc(25);
  std::vector<double> t;
  const BSplineCurve s = smooth_curve(p, 2, 4.0, &t);
  double moved = 0, rough_in = 0, rough_out = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    moved = std::max(moved, glm::length(s.evaluate(t[i]) - p[i]));
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    rough_in += glm::length(p[i - 1] - 2.0 * p[i] + p[i + 1]);
    rough_out += glm::length(s.evaluate(t[i - 1]) - 2.0 * s.evaluate(t[i]) + s.evaluate(t[i + 1]));
  }
  EXPECT_LT(moved, 0.1);  // twice the noise amplitude
  EXPECT_LT(rough_out, 0.5 * rough_in);
}

TEST(SmoothCurve, RejectsBadArguments) {
  const auto p = noisy_arc(5);
  EXPECT_THROW(smooth_curve(p, 2, -1.0), Error);
  EXPECT_THROW(smooth_curve(std::vector<Point>(p.begin(), p.begin() + 2), 2, 1.0), Error);
}

}  // namespace
