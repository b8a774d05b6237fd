// Knot vectors (knots.hpp): the constructors' layouts against their definitions, and every
// validation error validate_knots documents.
#include <bsolid/knots.hpp>

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using bsolid::InvalidKnots;
using bsolid::KnotVector;

// All comparisons below are of knots computed as k / n (one division, correctly rounded), so they
// are compared with the same expression or with a 1e-15 tolerance for sums (one rounding each).

TEST(Knots, ClampedUniformLayout) {
  for (int p = 1; p <= 5; ++p)
    for (int n = p + 1; n <= p + 7; ++n) {
      const KnotVector kv = bsolid::clamped_uniform_knots(n, p);
      ASSERT_EQ(kv.degree, p);
      ASSERT_FALSE(kv.periodic);
      ASSERT_EQ(static_cast<int>(kv.knots.size()), n + p + 1);
      EXPECT_EQ(kv.size(), n);
      EXPECT_EQ(kv.distinct(), n);
      // Clamped (open) uniform: p + 1 zeros, p + 1 ones, interior knots i / (n - p).
      for (int i = 0; i <= p; ++i) {
        EXPECT_EQ(kv.knots[i], 0.0);
        EXPECT_EQ(kv.knots[n + i], 1.0);
      }
      for (int i = 1; i < n - p; ++i) EXPECT_EQ(kv.knots[p + i], static_cast<double>(i) / (n - p));
      EXPECT_EQ(kv.lower(), 0.0);
      EXPECT_EQ(kv.upper(), 1.0);
      EXPECT_NO_THROW(bsolid::validate_knots(kv));
    }
}

TEST(Knots, PeriodicUniformLayout) {
  for (int p = 1; p <= 5; ++p)
    for (int m = p + 1; m <= p + 7; ++m) {
      const KnotVector kv = bsolid::periodic_uniform_knots(m, p);
      ASSERT_TRUE(kv.periodic);
      ASSERT_EQ(static_cast<int>(kv.knots.size()), m + 2 * p + 1);
      EXPECT_EQ(kv.size(), m + p);  // m distinct control points plus p wrapped ones
      EXPECT_EQ(kv.distinct(), m);
      for (int i = 0; i < m + 2 * p + 1; ++i)
        EXPECT_EQ(kv.knots[i], static_cast<double>(i - p) / m);
      EXPECT_EQ(kv.lower(), 0.0);
      EXPECT_EQ(kv.upper(), 1.0);
      EXPECT_EQ(kv.period(), 1.0);
      EXPECT_NO_THROW(bsolid::validate_knots(kv));
    }
}

TEST(Knots, PeriodicFromBreaks) {
  // Non-uniform breaks on a period of 2 starting at 0.5: the extension repeats the spacing, so
  // t_{i + m} - t_i = period for every i. Each knot is a break plus a multiple of the period (one
  // rounding of numbers below 4.5), so 4e-15 absolute.
  const std::vector<double> breaks{0.5, 0.6, 1.0, 1.7, 2.1};
  const double T = 2.0;
  for (int p = 1; p <= 4; ++p) {
    const KnotVector kv = bsolid::periodic_knots(breaks, T, p);
    const int m = static_cast<int>(breaks.size());
    ASSERT_EQ(static_cast<int>(kv.knots.size()), m + 2 * p + 1);
    EXPECT_EQ(kv.distinct(), m);
    EXPECT_DOUBLE_EQ(kv.lower(), 0.5);
    EXPECT_DOUBLE_EQ(kv.upper(), 2.5);
    for (int j = 0; j < m; ++j) EXPECT_DOUBLE_EQ(kv.knots[p + j], breaks[j]);
    for (int i = 0; i + m < static_cast<int>(kv.knots.size()); ++i)
      EXPECT_NEAR(kv.knots[i + m] - kv.knots[i], T, 1e-15 * 4);
    // The knots before the domain are the last breaks shifted down by one period.
    for (int i = 1; i <= p; ++i) EXPECT_NEAR(kv.knots[p - i], breaks[m - i] - T, 1e-15 * 4);
  }
}

TEST(Knots, ClampedKnotsAcceptsAndRejects) {
  // The NURBS Book Ex. 2.3 vector is clamped.
  const std::vector<double> ex23{0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5};
  const KnotVector kv = bsolid::clamped_knots(ex23, 2);
  EXPECT_EQ(kv.size(), 8);
  EXPECT_EQ(kv.lower(), 0.0);
  EXPECT_EQ(kv.upper(), 5.0);
  // Not clamped at the start or the end: rejected.
  EXPECT_THROW(bsolid::clamped_knots({0, 0, 0.5, 1, 2, 3, 3, 3}, 2), InvalidKnots);
  EXPECT_THROW(bsolid::clamped_knots({0, 0, 0, 1, 2, 3, 3, 3.5}, 2), InvalidKnots);
}

// Expects InvalidKnots whose message names the defect (so the test sees this defect and not
// another).
void expect_invalid(const KnotVector& kv, const std::string& why) {
  try {
    bsolid::validate_knots(kv);
    ADD_FAILURE() << "no exception; expected: " << why;
  } catch (const InvalidKnots& e) {
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
  }
}

// One knot vector per documented failure, next to a valid neighbour that differs only there.
TEST(Knots, ValidationErrors) {
  const auto kv = [](int p, std::vector<double> t, bool periodic = false) {
    return KnotVector{p, std::move(t), periodic};
  };
  EXPECT_NO_THROW(bsolid::validate_knots(kv(2, {0, 0, 0, 0.5, 1, 1, 1})));

  expect_invalid(kv(2, {0, 0, 0, 0.6, 0.5, 1, 1, 1}), "decrease");
  // Multiplicity above degree + 1: four equal knots for p = 2, at an end or inside.
  expect_invalid(kv(2, {0, 0, 0, 0, 0.5, 1, 1, 1}), "multiplicity");
  expect_invalid(kv(2, {0, 0, 0, 0.5, 0.5, 0.5, 0.5, 1, 1, 1}), "multiplicity");
  EXPECT_NO_THROW(bsolid::validate_knots(kv(2, {0, 0, 0, 0.5, 0.5, 0.5, 1, 1, 1})));
  // Too few knots: 2p + 1 for p = 2.
  expect_invalid(kv(2, {0, 0, 0, 1, 1}), "too few knots");
  EXPECT_NO_THROW(bsolid::validate_knots(kv(2, {0, 0, 0, 1, 1, 1})));
  // Degree 0 and a negative degree.
  expect_invalid(kv(0, {0, 0.5, 1}), "below 1");
  expect_invalid(kv(-1, {0, 0.5, 1}), "below 1");
  // Empty domain [t_p, t_n]: p = 1, knots {0, 1, 1, 2} have t_1 = t_2 = 1 (multiplicities fine).
  expect_invalid(kv(1, {0, 1, 1, 2}), "empty domain");
  // Non-finite knots.
  expect_invalid(kv(1, {0, 0, NAN, 1, 1}), "not finite");
  expect_invalid(kv(1, {0, 0, 0.5, 1, INFINITY}), "not finite");

  // Periodic: uniform knots are valid; moving one knot of either extension, or the first or the
  // last knot, by 0.01 (a twentieth of the spacing, so the knots still increase) breaks the period.
  const KnotVector per = bsolid::periodic_uniform_knots(5, 2);
  EXPECT_NO_THROW(bsolid::validate_knots(per));
  const int last = static_cast<int>(per.knots.size()) - 1;
  for (const int i : {0, 1, last - 1, last}) {
    KnotVector bad = per;
    bad.knots[i] += 0.01;
    SCOPED_TRACE(i);
    expect_invalid(bad, "period");
  }
  // A clamped vector flagged periodic does not repeat its period.
  expect_invalid(kv(2, {0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1}, true), "period");
  // Too few distinct control points for a periodic vector (m = p = 2).
  expect_invalid(kv(2, {-1, -0.5, 0, 0.5, 1, 1.5, 2}, true), "distinct control points");
}

TEST(Knots, TooFewControlPointsForDegree) {
  for (int p = 1; p <= 5; ++p) {
    EXPECT_THROW(bsolid::clamped_uniform_knots(p, p), InvalidKnots);
    EXPECT_NO_THROW(bsolid::clamped_uniform_knots(p + 1, p));
    EXPECT_THROW(bsolid::periodic_uniform_knots(p, p), InvalidKnots);
    EXPECT_NO_THROW(bsolid::periodic_uniform_knots(p + 1, p));
    std::vector<double> b(p);
    for (int i = 0; i < p; ++i) b[i] = static_cast<double>(i) / p;
    EXPECT_THROW(bsolid::periodic_knots(b, 1.0, p), InvalidKnots);
  }
  EXPECT_THROW(bsolid::clamped_uniform_knots(4, 0), InvalidKnots);
  EXPECT_THROW(bsolid::periodic_uniform_knots(4, 0), InvalidKnots);
  // Repeated breaks beyond the degree are caught by validation inside periodic_knots.
  EXPECT_THROW(bsolid::periodic_knots(std::vector<double>{0.0, 0.5, 0.5, 0.5, 0.5, 0.75}, 1.0, 2),
               InvalidKnots);
  // Decreasing breaks.
  EXPECT_THROW(bsolid::periodic_knots(std::vector<double>{0.0, 0.5, 0.4, 0.75}, 1.0, 2),
               InvalidKnots);
}

}  // namespace
