// Smoothing B-spline curves (approximate.hpp): lambda = 0 is interpolation, straight lines are
// kept, large lambda tends to the least-squares line, and noise is taken out.
#include <bsolid/approximate.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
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

// Given parameters: the curve is a linear map of its points, the same map for every point set
// with those parameters (what the contour CVSF's shared slice parameters rely on), and with
// lambda = 0 it interpolates them at those parameters. 1e-12 of the size: one banded solve.
TEST(SmoothCurve, GivenParametersMakeOneLinearMap) {
  const auto p = noisy_arc(11);
  std::vector<Point> q;
  for (int i = 0; i < 11; ++i) q.push_back(Point(std::sin(i), 0.3 * i * i, -2.0 * i));
  std::vector<double> t{0, 0.05, 0.15, 0.2, 0.3, 0.45, 0.5, 0.7, 0.8, 0.95, 1};
  std::vector<Point> mix(11);
  for (int i = 0; i < 11; ++i) mix[i] = 2.0 * p[i] - 0.5 * q[i];
  for (double lambda : {0.0, 3.0}) {
    const BSplineCurve a = smooth_curve(p, 2, lambda, nullptr, Parameterization::ChordLength, &t),
                       b = smooth_curve(q, 2, lambda, nullptr, Parameterization::ChordLength, &t),
                       c = smooth_curve(mix, 2, lambda, nullptr, Parameterization::ChordLength, &t);
    for (std::size_t i = 0; i < c.control_points().size(); ++i)
      EXPECT_LT(glm::length(c.control_points()[i] -
                            (2.0 * a.control_points()[i] - 0.5 * b.control_points()[i])),
                1e-12 * 20)
          << "lambda " << lambda << " control point " << i;
    if (lambda == 0) {
      for (int i = 0; i < 11; ++i) EXPECT_LT(glm::length(a.evaluate(t[i]) - p[i]), 1e-12 * 20);
    }
  }
  // Chord-length parameters of p itself give interpolate_curve's curve (to rounding: a different
  // solve of the same system).
  const std::vector<double> own = detail::curve_parameters(p, false, Parameterization::ChordLength);
  const BSplineCurve d = smooth_curve(p, 2, 0.0, nullptr, Parameterization::ChordLength, &own),
                     e = interpolate_curve(p, 2, false);
  for (std::size_t i = 0; i < d.control_points().size(); ++i)
    EXPECT_LT(glm::length(d.control_points()[i] - e.control_points()[i]), 1e-12 * 20);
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

// A pixel staircase: the outline marching squares gives of an ellipse (a = 20, b = 11 pixels,
// centre off the grid) on a binary mask, i.e. the midpoints of the pixel edges where the mask
// changes, in order. Built here by walking the mask's boundary cells.
std::vector<Point> staircase_ellipse(double a, double b, double pixel, Point shift) {
  const double cx = 0.37, cy = -0.21;
  const auto in = [&](int i, int j) {
    const double x = i + 0.5 - cx, y = j + 0.5 - cy;  // pixel centres, in pixels
    return x * x / (a * a) + y * y / (b * b) <= 1;
  };
  // The boundary of the union of pixels as a polygon of pixel corners, counter-clockwise: for each
  // column, the top and bottom of its run (an ellipse's columns are single runs).
  const int I = static_cast<int>(a) + 2;
  std::vector<Point> lower, upper;
  for (int i = -I; i <= I; ++i) {
    int lo = 1 << 20, hi = -(1 << 20);
    for (int j = -I; j <= I; ++j)
      if (in(i, j)) lo = std::min(lo, j), hi = std::max(hi, j + 1);
    if (lo > hi) continue;
    lower.push_back(Point(i, lo, 0)), lower.push_back(Point(i + 1, lo, 0));
    upper.push_back(Point(i + 1, hi, 0)), upper.push_back(Point(i, hi, 0));
  }
  std::vector<Point> loop = lower;
  loop.insert(loop.end(), upper.rbegin(), upper.rend());
  // Corners to edge midpoints (what marching squares at 0.5 returns), without repeats.
  std::vector<Point> out;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const Point m = 0.5 * (loop[k] + loop[(k + 1) % loop.size()]);
    if (out.empty() || glm::length(m - out.back()) > 1e-12) out.push_back(m);
  }
  if (glm::length(out.front() - out.back()) < 1e-12) out.pop_back();
  for (Point& p : out) p = shift + pixel * p;
  return out;
}

double area_in_plane(const BSplineCurve& c, int dense) {
  double A2 = 0;
  Point prev = c.evaluate(c.lower());
  for (int k = 1; k <= dense; ++k) {
    const Point cur = c.evaluate(c.lower() + (c.upper() - c.lower()) * k / dense);
    A2 += prev.x * cur.y - cur.x * prev.y;
    prev = cur;
  }
  return 0.5 * A2;
}

// Staircase outlines at 1 and 0.25 mm pixels (the same 20 x 11 mm ellipse), and 2 m away: the
// fitted curve's area is the outline's within 0.5%, its vertex RMS within half a pixel, and the
// far one is the near one translated (1e-9 of the size: the fit is solved about the vertex mean).
TEST(ClosedCurveFit, StaircaseEllipse) {
  const double A = std::numbers::pi * 20 * 11;
  for (double pixel : {1.0, 0.25}) {
    const double a = 20 / pixel, b = 11 / pixel;
    const auto near_pts = staircase_ellipse(a, b, pixel, Point(0.0));
    const auto far_pts = staircase_ellipse(a, b, pixel, Point(1200, -900, 1600));
    const ClosedCurveFit near = approximate_closed_curve(near_pts, 2, 0.5 * pixel, 0.5 * pixel);
    const ClosedCurveFit far = approximate_closed_curve(far_pts, 2, 0.5 * pixel, 0.5 * pixel);
    // Against the outline's own polygon area (the data): the staircase's midpoints cut the pixel
    // corners, 0.5% under the ellipse at 1 mm (the exact-volume check of the same shape through
    // a label map is VolumeInput.StaircaseEllipseAnyPixelAnywhere).
    double poly = 0;
    for (std::size_t j = 0; j < near_pts.size(); ++j) {
      const Point &p = near_pts[j], &q = near_pts[(j + 1) % near_pts.size()];
      poly += 0.5 * (p.x * q.y - q.x * p.y);
    }
    EXPECT_NEAR(poly, A, 0.01 * A);  // the staircase is the ellipse to about a pixel's corner
    EXPECT_NEAR(area_in_plane(near.curve, 4000), poly, 0.005 * poly) << "pixel " << pixel;
    EXPECT_LE(near.rms, 0.5 * pixel);
    ASSERT_EQ(near.count, far.count);
    for (std::size_t i = 0; i < near.curve.control_points().size(); ++i)
      EXPECT_LT(glm::length(far.curve.control_points()[i] - Point(1200, -900, 1600) -
                            near.curve.control_points()[i]),
                1e-9 * 2000);
  }
}

// A polygon with edges from 0.3 to 9 (30:1) on an ellipse: interpolating its vertices is badly
// conditioned; the fit is not, and keeps the polygon's area within 0.5% with its vertices within
// a fifth of the mean edge.
TEST(ClosedCurveFit, EdgesSpanning30To1) {
  std::vector<double> step;
  for (int j = 0; j < 36; ++j) step.push_back(std::pow(30.0, j / 35.0));
  for (int j = 34; j >= 1; --j) step.push_back(step[j]);
  double total = 0;
  for (double x : step) total += x;
  std::vector<Point> ring;
  double phi = 0;
  for (double x : step) {
    ring.push_back(Point(15 * std::cos(phi), 9 * std::sin(phi), 0));
    phi += 2 * std::numbers::pi * x / total;
  }
  double area = 0, L = 0, shortest = INFINITY, longest = 0;
  for (std::size_t j = 0; j < ring.size(); ++j) {
    const Point &p = ring[j], &q = ring[(j + 1) % ring.size()];
    area += 0.5 * (p.x * q.y - q.x * p.y), L += glm::length(q - p);
    shortest = std::min(shortest, glm::length(q - p)),
    longest = std::max(longest, glm::length(q - p));
  }
  ASSERT_GT(longest / shortest, 25);
  const double mean = L / ring.size();
  const ClosedCurveFit f = approximate_closed_curve(ring, 2, 0.5 * mean, 0.2 * mean);
  EXPECT_NEAR(area_in_plane(f.curve, 4000), area, 0.005 * area);
  EXPECT_LE(f.rms, 0.2 * mean);
}

// Degenerate outlines are refused, never looped on (a loop would hit ctest's timeout).
TEST(ClosedCurveFit, DegenerateRefusedQuickly) {
  const Point P(1500, 20, -1600);
  EXPECT_THROW(fit_closed_curve({P, P, P, P}, 2, 4, 0.1), Error);              // no length
  EXPECT_THROW(fit_closed_curve({P, P + Vector(1, 0, 0)}, 2, 3, 0.1), Error);  // 2 points
  EXPECT_THROW(fit_closed_curve({P, P + Vector(1, 0, 0), P + Vector(0, 1, 0)}, 2, 2, 0.1),
               Error);  // fewer controls than the degree needs
}

}  // namespace
