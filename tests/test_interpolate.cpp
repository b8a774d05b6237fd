// interpolate_curve (interpolate.hpp): the curve passes through the points at their chord-length,
// centripetal or uniform parameters (recomputed here from the definitions, The NURBS Book
// Eq. 9.4-9.6), open and closed, degrees 1-4; knot averaging (Eq. 9.8); and the errors.
#include <bsolid/interpolate.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace {

using bsolid::BSplineCurve;
using bsolid::Parameterization;
using bsolid::Point;

// Points on a wobbly helix-like path with irregular spacing (so chord and uniform parameters
// differ). Closed: one loop around the z axis.
std::vector<Point> sample_path(int m, bool closed, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<Point> P(m);
  for (int j = 0; j < m; ++j) {
    const double s = (j + jitter(rng)) / (closed ? m : m - 1);
    const double a = 2 * std::numbers::pi * (closed ? s : 0.8 * s);
    P[j] = Point(10 * std::cos(a) + jitter(rng), 6 * std::sin(a),
                 closed ? 2 * std::sin(3 * a) : 20 * s);
  }
  return P;
}

// Parameters by definition: cumulative (chord | sqrt chord | 1), normalised to [0, 1]; a closed
// loop includes the segment back to the first point and ends at 1 = the first point again.
std::vector<double> reference_parameters(const std::vector<Point>& P, bool closed,
                                         Parameterization kind) {
  const int m = static_cast<int>(P.size()), segs = closed ? m : m - 1;
  std::vector<double> d(segs), s(m, 0.0);
  double total = 0;
  for (int j = 0; j < segs; ++j) {
    const double len = glm::length(P[(j + 1) % m] - P[j]);
    d[j] = kind == Parameterization::ChordLength   ? len
           : kind == Parameterization::Centripetal ? std::sqrt(len)
                                                   : 1.0;
    total += d[j];
  }
  for (int j = 1; j < m; ++j) s[j] = s[j - 1] + d[j - 1] / total;
  return s;
}

double size_of(const std::vector<Point>& P) {
  Point lo = P[0], hi = P[0];
  for (const auto& q : P) lo = glm::min(lo, q), hi = glm::max(hi, q);
  return glm::length(hi - lo);
}

const char* name(Parameterization k) {
  return k == Parameterization::ChordLength   ? "chord"
         : k == Parameterization::Centripetal ? "centripetal"
                                              : "uniform";
}

TEST(Interpolate, PassesThroughPoints) {
  // Tolerance 1e-12 of the model size: the collocation systems are well conditioned (condition
  // numbers below ~1e2 for these spacings), and the solve and evaluation round at ~1e-16 each.
  std::mt19937_64 rng(41);
  for (bool closed : {false, true})
    for (Parameterization kind :
         {Parameterization::ChordLength, Parameterization::Centripetal, Parameterization::Uniform})
      for (int p = 1; p <= 4; ++p)
        for (int m = p + 1; m <= p + 12; m += (m < p + 4 ? 1 : 4)) {
          SCOPED_TRACE(std::string(closed ? "closed " : "open ") + name(kind) + " p " +
                       std::to_string(p) + " m " + std::to_string(m));
          const std::vector<Point> P = sample_path(m, closed, rng);
          const BSplineCurve c = bsolid::interpolate_curve(P, p, closed, kind);
          ASSERT_EQ(c.degree(), p);
          ASSERT_EQ(c.closed(), closed);
          ASSERT_EQ(c.knots().distinct(), m);
          const std::vector<double> s = reference_parameters(P, closed, kind);
          const double tol = 1e-12 * size_of(P);
          for (int j = 0; j < m; ++j) {
            const Point x = c.evaluate(s[j]);
            EXPECT_NEAR(x.x, P[j].x, tol) << "point " << j;
            EXPECT_NEAR(x.y, P[j].y, tol) << "point " << j;
            EXPECT_NEAR(x.z, P[j].z, tol) << "point " << j;
          }
          if (closed) {
            // The end of a loop is its start again (the seam itself is tested in test_curve).
            const Point a = c.evaluate(c.lower()), b = c.evaluate(c.upper());
            EXPECT_NEAR(glm::length(a - b), 0.0, tol);
          } else {
            // Open: domain [0, 1], knots by averaging p consecutive parameters (Eq. 9.8); sums of
            // p numbers in [0, 1]: 1e-15.
            const auto& t = c.knots().knots;
            ASSERT_EQ(static_cast<int>(t.size()), m + p + 1);
            for (int i = 0; i <= p; ++i) {
              EXPECT_EQ(t[i], 0.0);
              EXPECT_EQ(t[m + i], 1.0);
            }
            for (int j = 1; j <= m - 1 - p; ++j) {
              double avg = 0;
              for (int i = j; i < j + p; ++i) avg += s[i] / p;
              EXPECT_NEAR(t[j + p], avg, 1e-15);
            }
          }
        }
}

TEST(Interpolate, DegreeOneIsThePolyline) {
  // Degree 1 at chord-length parameters is the polyline through the points: midway between two
  // parameters the curve is the midpoint of the segment (linear interpolation, exact to rounding).
  std::mt19937_64 rng(42);
  for (bool closed : {false, true}) {
    const std::vector<Point> P = sample_path(9, closed, rng);
    const BSplineCurve c = bsolid::interpolate_curve(P, 1, closed);
    std::vector<double> s = reference_parameters(P, closed, Parameterization::ChordLength);
    if (closed) s.push_back(1.0);  // the closing segment
    for (int j = 0; j + 1 < static_cast<int>(s.size()); ++j) {
      const Point mid = 0.5 * (P[j] + P[(j + 1) % 9]);
      EXPECT_NEAR(glm::length(c.evaluate(0.5 * (s[j] + s[j + 1])) - mid), 0.0, 1e-12 * size_of(P))
          << "closed " << closed << " j " << j;
    }
  }
}

TEST(Interpolate, Errors) {
  std::mt19937_64 rng(43);
  std::vector<Point> P = sample_path(8, false, rng);
  // Coincident consecutive points.
  std::vector<Point> dup = P;
  dup[4] = dup[3];
  EXPECT_THROW(bsolid::interpolate_curve(dup, 3, false), bsolid::Error);
  EXPECT_THROW(bsolid::interpolate_curve(dup, 3, true), bsolid::Error);
  EXPECT_THROW(bsolid::interpolate_curve(dup, 2, false, Parameterization::Centripetal),
               bsolid::Error);
  // A loop that repeats its first point at the end has a zero closing segment.
  std::vector<Point> loop = sample_path(8, true, rng);
  loop.push_back(loop.front());
  EXPECT_THROW(bsolid::interpolate_curve(loop, 3, true), bsolid::Error);
  // Too few points for the degree, and degree 0.
  EXPECT_THROW(bsolid::interpolate_curve(std::vector<Point>(P.begin(), P.begin() + 3), 3, false),
               bsolid::Error);
  EXPECT_THROW(bsolid::interpolate_curve(std::vector<Point>(P.begin(), P.begin() + 3), 3, true),
               bsolid::Error);
  EXPECT_NO_THROW(
      bsolid::interpolate_curve(std::vector<Point>(P.begin(), P.begin() + 4), 3, false));
  EXPECT_THROW(bsolid::interpolate_curve(P, 0, false), bsolid::Error);
}

}  // namespace
