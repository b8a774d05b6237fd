// detail/nearest_point.hpp: the bucket grid's nearest point against a scan of every point (the
// reference: the first strictly nearer point, i.e. the lowest index among the nearest), on point
// sets with exact ties (a lattice, queried at its points and halfway between them), clusters,
// a flat set, far from the origin, and queries outside the set's box. Exact equality: both compare
// the same rounded squared distances.
#include <bsolid/detail/nearest_point.hpp>

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace {

using bsolid::Point;

std::size_t scan(const std::vector<Point>& pts, const Point& m) {
  std::size_t best = 0;
  double bd = INFINITY;
  for (std::size_t f = 0; f < pts.size(); ++f) {
    const bsolid::Vector d = pts[f] - m;
    const double dd = glm::dot(d, d);
    if (dd < bd) bd = dd, best = f;
  }
  return best;
}

void expect_same_as_scan(const std::vector<Point>& pts, const std::vector<Point>& queries) {
  const bsolid::detail::NearestPoint grid(pts);
  for (const Point& m : queries)
    ASSERT_EQ(grid.nearest(m), scan(pts, m)) << m.x << " " << m.y << " " << m.z;
}

TEST(NearestPoint, LatticeWithTies) {
  // Link midpoints of a 4 x 9 x 6 lattice, as a contraction's fibres lie, listed twice (ties).
  std::vector<Point> pts;
  for (int rep = 0; rep < 2; ++rep)
    for (int k = 0; k < 5; ++k)
      for (int j = 0; j < 9; ++j)
        for (int i = 0; i < 4; ++i) pts.emplace_back(i / 3.0, j / 8.0, (k + 0.5) / 5.0);
  std::vector<Point> queries(pts.begin(), pts.end());
  for (int k = 0; k <= 10; ++k)
    for (int j = 0; j <= 16; ++j)
      for (int i = 0; i <= 6; ++i)
        queries.emplace_back(i / 6.0, j / 16.0, k / 10.0);  // halfway too
  expect_same_as_scan(pts, queries);
}

TEST(NearestPoint, RandomClustersFarFromTheOrigin) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Point> pts;
  const Point far(1.2e3, -840.0, 2.5e3);
  for (int c = 0; c < 5; ++c) {
    const Point centre = far + 10.0 * Point(u(rng), u(rng), u(rng));
    for (int i = 0; i < 60; ++i) pts.push_back(centre + 0.3 * Point(n(rng), n(rng), n(rng)));
  }
  std::vector<Point> queries;
  for (int i = 0; i < 3000; ++i) queries.push_back(far + 14.0 * Point(u(rng), u(rng), u(rng)));
  for (int i = 0; i < 200; ++i) queries.push_back(far + 200.0 * Point(u(rng), u(rng), u(rng)));
  expect_same_as_scan(pts, queries);
}

TEST(NearestPoint, FlatSetAndSinglePoint) {
  std::vector<Point> flat;
  for (int i = 0; i < 50; ++i) flat.emplace_back(0.02 * i * i, 0.5, 0.3 * (i % 7));  // y constant
  std::vector<Point> queries;
  for (int i = 0; i < 500; ++i) queries.emplace_back(0.1 * i - 5, 0.5 + 0.01 * (i % 13), 0.01 * i);
  expect_same_as_scan(flat, queries);
  expect_same_as_scan({Point(1, 2, 3)}, queries);
}

}  // namespace
