// io/untangle.hpp: a solid folded on purpose (one interior control point of a 10 mm cube pushed
// past its neighbour, as test_fold_certificate plants a fold) is moved until the fold certificate
// proves it fold-free, and the certificate of the result agrees with certifying it afresh; a
// fold-free solid is left alone; a fold the work budget cannot remove is reported as not proven
// fold-free, with the solid it could not fix.
#include <bsolid/fold_certificate.hpp>
#include <bsolid/io/untangle.hpp>
#include <bsolid/knots.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace bsolid;

namespace {

// The cube [0, 10]^3 mm exactly: control points at the Greville abscissae reproduce x = 10 (u, v,
// w).
BSplineSolid cube(int p, int n) {
  const KnotVector kv = clamped_uniform_knots(n, p);
  std::vector<double> g(n);
  for (int i = 0; i < n; ++i) {
    double s = 0;
    for (int r = 1; r <= p; ++r) s += kv.knots[i + r];
    g[i] = s / p;
  }
  std::vector<Point> q;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) q.push_back(10.0 * Point(g[i], g[j], g[k]));
  return BSplineSolid({kv, kv, kv}, q);
}

// Interior control point (2, 2, 2) pushed past its +u neighbour (4, 2, 2): x_u < 0 near it.
BSplineSolid folded_cube() {
  BSplineSolid s = cube(2, 7);
  const Point q = s.control_point(2, 2, 2), r = s.control_point(4, 2, 2);
  s.set_control_point(2, 2, 2, q + 2.0 * (r - q));
  return s;
}

double largest_move(const BSplineSolid& a, const BSplineSolid& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.control_points().size(); ++i)
    m = std::max(m, glm::length(a.control_points()[i] - b.control_points()[i]));
  return m;
}

}  // namespace

TEST(Untangle, APlantedFoldIsRemovedAsTheCertificateProves) {
  const BSplineSolid folded = folded_cube();
  const FoldCertificate given = certify_jacobian(folded);
  ASSERT_EQ(given.sign, JacobianSign::Folded);  // the fold is there to begin with
  const io::UntangleResult r = io::untangle(folded, {}, &given);
  EXPECT_EQ(r.before.sign, JacobianSign::Folded);
  EXPECT_EQ(r.after.sign, JacobianSign::Positive) << describe(r.after, "mm");
  EXPECT_TRUE(r.changed);
  EXPECT_GE(r.rounds, 1);
  // The certificate it reports is the one of the solid it returns: certified afresh, the same
  // verdict and the same bounds (the certificate is deterministic: compared exactly).
  const FoldCertificate again = certify_jacobian(r.solid);
  EXPECT_EQ(again.sign, r.after.sign);
  EXPECT_EQ(again.lower, r.after.lower);
  EXPECT_EQ(again.upper, r.after.upper);
  // The movement it reports is the movement there is (exact: the same subtraction).
  EXPECT_EQ(r.control_max, largest_move(folded, r.solid));
  // Moved as little as it must: less than the planted push (2 x 2 knot spans of 2 mm = 8 mm away
  // from where the point was, 4 mm past its neighbour), which putting it back would undo.
  const double push = largest_move(folded, cube(2, 7));
  EXPECT_GT(r.control_max, 0);
  EXPECT_LT(r.control_max, push);
  // A boundary point is a convex combination of control points, so it moves at most as far as the
  // farthest control point (1e-12 relative: the sampling's rounding).
  EXPECT_LE(r.boundary_max, r.control_max * (1 + 1e-12));
  EXPECT_LE(r.boundary_rms, r.boundary_max * (1 + 1e-12));
}

TEST(Untangle, AFoldFreeSolidIsLeftAsItIs) {
  const BSplineSolid s = cube(2, 5);
  const io::UntangleResult r = io::untangle(s);
  EXPECT_TRUE(r.before.fold_free());
  EXPECT_TRUE(r.after.fold_free());
  EXPECT_FALSE(r.changed);
  EXPECT_EQ(r.rounds, 0);
  EXPECT_EQ(r.control_max, 0);
  EXPECT_EQ(r.boundary_max, 0);
  EXPECT_EQ(largest_move(s, r.solid), 0);  // bit for bit
}

TEST(Untangle, AFoldItCannotRemoveIsReportedAsSuch) {
  // A budget of 10 block products (the floor of 5 iterations) cannot move anything far enough: the
  // result says so (the certificate of the solid returned is not fold-free), rather than claiming a
  // fix.
  const BSplineSolid folded = folded_cube();
  io::UntangleOptions o;
  o.work = 10;
  o.rounds = 1;
  const io::UntangleResult r = io::untangle(folded, o);
  EXPECT_EQ(r.before.sign, JacobianSign::Folded);
  EXPECT_FALSE(r.after.fold_free()) << describe(r.after, "mm");
  const FoldCertificate again = certify_jacobian(r.solid);
  EXPECT_EQ(again.sign, r.after.sign);
  EXPECT_LE(r.rounds, 1);
}
