// Activation fields (activation.hpp): constants and linear functions are reproduced exactly
// (partition of unity, linear precision at the Greville abscissae), a box field is 1 well inside
// its box and 0 well outside, closed directions wrap, and bad sizes are refused.
#include <bsolid/activation.hpp>
#include <bsolid/knots.hpp>

#include <gtest/gtest.h>

namespace {

using namespace bsolid;

BSplineSolid lattice(bool closed_v) {
  std::array<KnotVector, 3> kv = {
      clamped_uniform_knots(5, 2),
      closed_v ? periodic_uniform_knots(8, 2) : clamped_uniform_knots(8, 2),
      clamped_uniform_knots(9, 3)};
  std::vector<Point> q;
  for (int k = 0; k < kv[2].size(); ++k)
    for (int j = 0; j < kv[1].size(); ++j)
      for (int i = 0; i < kv[0].size(); ++i) q.push_back(Point(i, j, k));
  return BSplineSolid(kv, q);
}

TEST(Activation, ConstantsAndLinearFunctionsAreExact) {
  const BSplineSolid s = lattice(false);
  const ScalarField c = uniform_field(s, 0.7);
  // 1e-15: the basis sums to one to rounding.
  EXPECT_NEAR(c(0.3, 0.2, 0.9), 0.7, 1e-15);
  const auto g = greville_abscissae(s, 2);
  std::vector<double> vals;
  for (int k = 0; k < s.stored_count(2); ++k)
    for (int j = 0; j < s.stored_count(1); ++j)
      for (int i = 0; i < s.stored_count(0); ++i) vals.push_back(g[k]);
  const ScalarField w(s, vals);
  for (double t : {0.0, 0.13, 0.5, 0.77, 1.0}) EXPECT_NEAR(w(0.4, 0.6, t), t, 1e-14);
}

TEST(Activation, BoxFieldIsRegional) {
  const BSplineSolid s = lattice(true);
  const ScalarField f = box_field(s, {0, 0, 0}, {1, 1, 0.5}, 1.0);
  EXPECT_NEAR(f(0.5, 0.3, 0.1), 1.0, 1e-14);   // deep inside the box (w < 0.5 by > one span)
  EXPECT_NEAR(f(0.5, 0.3, 0.95), 0.0, 1e-14);  // far outside
  const double mid = f(0.5, 0.3, 0.5);
  EXPECT_GT(mid, 0.0);
  EXPECT_LT(mid, 1.0);
  // v closed: the field is periodic in v.
  EXPECT_NEAR(f(0.5, 0.0, 0.3), f(0.5, 1.0, 0.3), 1e-14);
  // Values in [0, 1] keep the field in [0, 1].
  for (double t = 0; t <= 1; t += 0.01) {
    EXPECT_GE(f(0.2, 0.7, t), -1e-15);
    EXPECT_LE(f(0.2, 0.7, t), 1 + 1e-15);
  }
}

TEST(Activation, RegionFieldsAndBadSizes) {
  const BSplineSolid a = lattice(false), b = lattice(true);
  const BSplineSolid* r[] = {&a, &b};
  const double levels[] = {0.25, 1.0};
  const auto f = region_fields(r, levels);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_NEAR(f[1](0.1, 0.9, 0.4), 1.0, 1e-15);
  EXPECT_THROW(region_fields(r, std::span<const double>(levels, 1)), Error);
  EXPECT_THROW(ScalarField(a, std::vector<double>(3, 0.0)), Error);
}

}  // namespace
