// The Ceres point inversion (io/invert.hpp) against the core solver (inversion.hpp): the same
// material coordinates inside (to 1e-10) and the same points flagged outside.
#include <bsolid/fit.hpp>
#include <bsolid/io/invert.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace {

using bsolid::Point;

struct Tube {  // radius 1 + 2u, v closed, w along a gentle bend
  bsolid::Axes3 closed() const { return {false, true, false}; }
  Point operator()(double u, double v, double w) const {
    const double t = 2 * std::numbers::pi * v, r = 1 + 2 * u;
    return {r * std::cos(t) + 2 * w * w, r * std::sin(t), 15 * w};
  }
};

TEST(InvertCeres, AgreesWithTheCoreSolver) {
  const auto s = bsolid::fit_solid(Tube{}, {{4, 10, 5}, {2, 2, 2}});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(0, 1), N(-6, 6);
  std::vector<Point> params, x;
  for (int i = 0; i < 100; ++i) params.push_back(Point(U(rng), U(rng), U(rng)));
  for (const Point& p : params) x.push_back(s.evaluate(p.x, p.y, p.z));
  // Points anywhere in a box around the tube: many outside (in the hole, beyond the wall or ends).
  for (int i = 0; i < 60; ++i) x.push_back(Point(N(rng), N(rng), 1.5 * N(rng) + 7.5));
  const auto core = bsolid::invert_points(s, x);
  const auto ceres = bsolid::io::invert_points_ceres(s, x);
  int outside = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(core[i].inside, ceres[i].inside) << i;
    if (i < params.size()) {
      EXPECT_TRUE(ceres[i].inside);
      // 1e-10 in the parameters: both solve to rounding on a well-conditioned tube.
      const double dv = std::abs(ceres[i].material.v - params[i].y);
      EXPECT_LT(std::abs(ceres[i].material.u - params[i].x), 1e-10) << i;
      EXPECT_LT(std::min(dv, 1 - dv), 1e-10) << i;
      EXPECT_LT(std::abs(ceres[i].material.w - params[i].z), 1e-10) << i;
    } else if (!core[i].inside) {
      ++outside;
      // Outside, both end on the boundary near a local minimum of the distance. Which one, and
      // how close to it, differs (Ceres' trust region and stopping rules stop a non-zero-residual
      // problem earlier), so only the flag and a distance well above the tolerance are compared.
      EXPECT_GT(ceres[i].residual, 1e-6);
    }
  }
  EXPECT_GT(outside, 20);  // the box is mostly outside the tube
}

}  // namespace
