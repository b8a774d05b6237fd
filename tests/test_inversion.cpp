// Point inversion (inversion.hpp): round trips x(u) -> u on open and closed solids, points outside
// flagged with their distance, the collapsed axis of a contour-like solid, and the coarse grid
// (its bucketed nearest-sample search against a scan of every sample).
#include <bsolid/fit.hpp>
#include <bsolid/inversion.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace {

using bsolid::BSplineSolid;
using bsolid::Point;

// A bent thick tube: radius 1 + 2u (so u = 0 is an inner wall, not an axis), v around (closed),
// w along a quarter circle of radius 20.
struct BentTube {
  bsolid::Axes3 closed() const { return {false, true, false}; }
  Point operator()(double u, double v, double w) const {
    const double t = 2 * std::numbers::pi * v, a = 0.5 * std::numbers::pi * w;
    const double r = 1 + 2 * u, R = 20 + r * std::cos(t);
    return {R * std::cos(a), r * std::sin(t), R * std::sin(a)};
  }
};

// A solid tube whose u = 0 face collapses to its axis, as a contour solid's does.
struct AxisTube {
  bsolid::Axes3 closed() const { return {false, true, false}; }
  Point operator()(double u, double v, double w) const {
    const double t = 2 * std::numbers::pi * v;
    return {3 * u * std::cos(t), 2 * u * std::sin(t), 10 * w};
  }
};

BSplineSolid bent() {
  return bsolid::fit_solid(BentTube{}, {{4, 12, 6}, {2, 2, 3}});
}

// Distance in v, a closed direction of period 1.
double dv(double a, double b) {
  const double d = std::abs(a - b);
  return std::min(d, 1 - d);
}

TEST(Inversion, RoundTripRecoversMaterialCoordinates) {
  const BSplineSolid s = bent();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<Point> params, x;
  for (int i = 0; i < 300; ++i) params.push_back(Point(U(rng), U(rng), U(rng)));
  // The faces and corners of the open directions, where the bounds are active.
  params.push_back(Point(0, 0.3, 0)), params.push_back(Point(1, 0.99, 1)),
      params.push_back(Point(0, 0, 0.5));
  for (const Point& p : params) x.push_back(s.evaluate(p.x, p.y, p.z));
  const auto m = bsolid::invert_points(s, x);
  double worst = 0;
  for (std::size_t i = 0; i < params.size(); ++i) {
    EXPECT_TRUE(m[i].inside) << i;
    worst = std::max({worst, std::abs(m[i].material.u - params[i].x),
                      dv(m[i].material.v, params[i].y), std::abs(m[i].material.w - params[i].z)});
  }
  // 1e-10: Newton converges quadratically to rounding (~1e-15 of a unit domain); the solid's
  // Jacobian is well conditioned (thick tube), so the parameters are as accurate as the points.
  EXPECT_LT(worst, 1e-10);
}

TEST(Inversion, PointsOutsideAreFlaggedWithTheirDistance) {
  const BSplineSolid s = bent();
  bsolid::InversionOptions o;
  // Outside radially: 1 unit beyond the outer wall at mid-length (the surface is within the fit's
  // error of the generator, ~1e-2 here), beyond the end face, and inside the hole (r < 1).
  const double a = 0.25 * std::numbers::pi;
  const Point beyond(24 * std::cos(a), 0, 24 * std::sin(a));
  const auto m = bsolid::invert_point(s, beyond, o);
  EXPECT_FALSE(m.inside);
  EXPECT_NEAR(m.residual, 1.0, 0.05);  // 0.05: the fitted wall differs from r = 3 by the fit error
  EXPECT_NEAR(m.material.u, 1.0, 1e-12);  // held on the bound u = 1
  const Point hole(20 * std::cos(a), 0, 20 * std::sin(a));
  EXPECT_FALSE(bsolid::invert_point(s, hole, o).inside);
  const Point past_end = s.evaluate(0.5, 0.25, 0) + Point(0, 0, -2);
  const auto e = bsolid::invert_point(s, past_end, o);
  EXPECT_FALSE(e.inside);
  EXPECT_NEAR(e.material.w, 0.0, 1e-12);
  EXPECT_NEAR(e.residual, 2.0, 1e-6);  // the end face is the plane z = 0 (w = 0 of a plane arc)
}

TEST(Inversion, CollapsedAxisStillInverts) {
  const BSplineSolid s = bsolid::fit_solid(AxisTube{}, {{3, 10, 4}, {1, 2, 2}});
  // det J = 0 on the axis u = 0: the damping keeps the steps finite. Points on the axis have no
  // unique v, so only the residual and u, w are checked.
  for (double w : {0.0, 0.3, 1.0}) {
    const Point on_axis = s.evaluate(0, 0.4, w);
    const auto m = bsolid::invert_point(s, on_axis);
    EXPECT_TRUE(m.inside) << w;
    EXPECT_LT(m.residual, 1e-9 * s.model_size());
    EXPECT_NEAR(m.material.w, w, 1e-8);
  }
  const Point near_axis = s.evaluate(1e-3, 0.7, 0.5);
  const auto m = bsolid::invert_point(s, near_axis);
  EXPECT_TRUE(m.inside);
  EXPECT_NEAR(m.material.u, 1e-3, 1e-10);
  EXPECT_NEAR(dv(m.material.v, 0.7), 0.0, 1e-7);  // 1e-7: v is ill-conditioned by 1/u near the axis
}

TEST(Inversion, PointsNearACollapsedAxisAreAllFound) {
  // Near u = 0 of a contour-like solid the nearest samples sit on the axis, where x_v = 0: the
  // third round of starts (inversion_starts) comes in from the side. 1e-9 model sizes.
  const BSplineSolid s = bsolid::fit_solid(AxisTube{}, {{3, 10, 4}, {1, 2, 2}});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  int found = 0;
  for (int i = 0; i < 400; ++i) {
    const double u = 0.05 * U(rng) * U(rng);
    found += bsolid::invert_point(s, s.evaluate(u, U(rng), U(rng))).inside;
  }
  EXPECT_EQ(found, 400);
}

TEST(Inversion, GridNearestIsTheClosestSample) {
  const BSplineSolid s = bent();
  const bsolid::InversionGrid g(s, 2);
  const Point p = s.evaluate(0.5, 0.5, 0.5);
  const auto near = g.nearest(p, 4);
  ASSERT_EQ(near.size(), 4u);
  // (0.5, 0.5, 0.5) is a sample of this grid (2 per span, even spans): the nearest is exact.
  const Point q = s.evaluate(near[0].u, near[0].v, near[0].w);
  EXPECT_LT(glm::length(q - p), 1e-12);
  for (std::size_t i = 1; i < near.size(); ++i) {
    const double a = glm::length(s.evaluate(near[i - 1].u, near[i - 1].v, near[i - 1].w) - p);
    const double b = glm::length(s.evaluate(near[i].u, near[i].v, near[i].w) - p);
    EXPECT_LE(a, b + 1e-12);
  }
}

// The bucketed search answers as the scan of every sample in index order did (the code before the
// buckets, written out here over the same samples): the same samples, in the same order, exactly,
// on grids big enough for buckets (> 4096 samples), for points inside, outside and far away, and
// on a collapsed axis, where many samples share a position and only the first counts.
std::vector<bsolid::MaterialCoords> scan_all(const BSplineSolid& s, int per_span, const Point& p,
                                             std::size_t kk) {
  std::array<std::vector<double>, 3> params;
  for (int d = 0; d < 3; ++d) {
    const bsolid::KnotVector& kv = s.knots(d);
    for (int i = kv.degree; i < kv.size(); ++i)
      if (kv.knots[i + 1] > kv.knots[i])
        for (int j = 0; j < per_span; ++j)
          params[d].push_back(kv.knots[i] + (kv.knots[i + 1] - kv.knots[i]) * j / per_span);
    if (!kv.periodic) params[d].push_back(kv.upper());
  }
  const auto x = bsolid::evaluate_grid(s, params[0], params[1], params[2]).x;
  const double eps = 1e-12 * s.model_size();
  std::vector<std::pair<double, std::size_t>> best;
  for (std::size_t n = 0; n < x.size(); ++n) {
    const double d2 = glm::dot(x[n] - p, x[n] - p);
    if (best.size() == kk && d2 >= best.back().first) continue;
    bool repeated = false;
    for (const auto& b : best) repeated = repeated || glm::length(x[b.second] - x[n]) <= eps;
    if (repeated) continue;
    best.insert(std::upper_bound(best.begin(), best.end(), std::make_pair(d2, n)), {d2, n});
    if (best.size() > kk) best.pop_back();
  }
  std::vector<bsolid::MaterialCoords> out;
  const std::size_t nu = params[0].size(), nv = params[1].size();
  for (const auto& [d2, n] : best)
    out.push_back({params[0][n % nu], params[1][n / nu % nv], params[2][n / (nu * nv)]});
  return out;
}

TEST(Inversion, BucketedNearestIsTheFullScan) {
  const BSplineSolid tube = bsolid::fit_solid(BentTube{}, {{8, 24, 16}, {2, 2, 3}});
  const BSplineSolid axis = bsolid::fit_solid(AxisTube{}, {{8, 24, 16}, {2, 2, 2}});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0, 1);
  for (const BSplineSolid* s : {&tube, &axis}) {
    const bsolid::InversionGrid g(*s, 3);
    ASSERT_GT(g.size(), 4096u);  // bucketed
    std::vector<Point> points;
    for (int i = 0; i < 40; ++i) points.push_back(s->evaluate(U(rng), U(rng), U(rng)));
    for (int i = 0; i < 10; ++i) points.push_back(s->evaluate(0, U(rng), U(rng)));  // u = 0
    points.push_back(Point(0, 0, -30)), points.push_back(Point(500, -400, 900));    // outside
    for (const Point& p : points)
      for (int k : {1, 3, 12}) {
        const auto got = g.nearest(p, k), want = scan_all(*s, 3, p, std::size_t(k));
        ASSERT_EQ(got.size(), want.size());
        for (std::size_t i = 0; i < got.size(); ++i)
          for (int d = 0; d < 3; ++d) EXPECT_EQ(got[i][d], want[i][d]) << p.x << " " << k;
      }
  }
}

// The closest point on the side u = 1, which the contour and profile plug-ins measure fidelity
// with: on a fitted cylinder of radius 2 and height 10, a point at radius 2.5 is 0.5 from the side
// (to the fit's own accuracy, 1e-3 at these counts: a circle by 32 quadratic pieces).
TEST(ClosestBoundaryPoint, CylinderSideAndTopEdge) {
  struct Cylinder {
    bsolid::Axes3 closed() const { return {false, true, false}; }
    Point operator()(double u, double v, double w) const {
      const double t = 2 * std::numbers::pi * v;
      return {2 * u * std::cos(t), 2 * u * std::sin(t), 10 * w};
    }
  };
  const BSplineSolid s = bsolid::fit_solid(Cylinder{}, bsolid::SolidShape{{3, 32, 6}, {1, 2, 2}});
  for (double t : {0.3, 2.0, 4.5}) {
    const Point p(2.5 * std::cos(t), 2.5 * std::sin(t), 4.0);
    // Start a quarter turn and a fifth of the length away: the search must still get there.
    const bsolid::BoundaryPoint bp =
        bsolid::closest_boundary_point(s, p, t / (2 * std::numbers::pi) + 0.1, 0.2);
    EXPECT_NEAR(bp.distance, 0.5, 1e-3) << t;
    EXPECT_NEAR(bp.x.z, 4.0, 1e-3);
  }
  // Beyond the top: the closest point of the side is on its top edge (w clamped to 1).
  const bsolid::BoundaryPoint top = bsolid::closest_boundary_point(s, Point(2, 0, 11), 0, 0.9);
  EXPECT_NEAR(top.w, 1.0, 1e-12);
  EXPECT_NEAR(top.distance, 1.0, 1e-3);
}

}  // namespace
