// Nesting as free-form deformation (nesting.hpp): an inner solid embedded in an envelope is
// reproduced by the unchanged envelope (to 1e-9) and moved by an affine change of the envelope's
// lattice by the same affine map (affine invariance, to 1e-9); a non-affine change bends it.
#include <bsolid/fit.hpp>
#include <bsolid/nesting.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using bsolid::BSplineSolid;
using bsolid::Point;

struct Box {  // the envelope: a slightly curved box 10 x 8 x 30
  bsolid::Axes3 closed() const { return {false, false, false}; }
  Point operator()(double u, double v, double w) const {
    return {10 * u - 5 + 0.5 * std::sin(3 * w), 8 * v - 4, 30 * w + 0.3 * u * v};
  }
};
struct Spindle {  // the inner solid: a spindle inside the box
  bsolid::Axes3 closed() const { return {false, true, false}; }
  Point operator()(double u, double v, double w) const {
    const double t = 2 * std::numbers::pi * v,
                 r = (0.5 + 2 * u) * (0.6 + std::sin(std::numbers::pi * w) * 0.4);
    return {r * std::cos(t), r * std::sin(t), 4 + 22 * w};
  }
};

double max_distance(const BSplineSolid& a, const BSplineSolid& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.control_points().size(); ++i)
    d = std::max(d, glm::length(a.control_points()[i] - b.control_points()[i]));
  return d;
}

TEST(Nesting, IdentityAndAffineDeformations) {
  const BSplineSolid outer = bsolid::fit_solid(Box{}, {{5, 4, 8}, {2, 2, 3}});
  const BSplineSolid inner = bsolid::fit_solid(Spindle{}, {{3, 8, 6}, {2, 2, 2}});
  const bsolid::Embedding e = bsolid::embed_points(outer, inner.control_points());
  ASSERT_TRUE(e.outside.empty());
  // Identity: the inversion's residuals (~1e-14) are all that separates the two; 1e-9 of 30 mm.
  EXPECT_LT(max_distance(bsolid::deform_solid(inner, e.material, outer), inner), 1e-9);

  const glm::dmat3 A(1.1, 0.2, -0.1, 0.05, 0.9, 0.3, 0.0, -0.2, 1.3);  // columns
  const bsolid::Vector b(3, -2, 7);
  const BSplineSolid moved =
      bsolid::deform_solid(inner, e.material, bsolid::affine_image(outer, A, b));
  const BSplineSolid expected = bsolid::affine_image(inner, A, b);
  // Affine invariance (partition of unity): exact up to the inversion residual times |A| (~1.5).
  EXPECT_LT(max_distance(moved, expected), 1e-9);
  // And so every point of it, not only its control points.
  const Point x = moved.evaluate(0.3, 0.6, 0.7), y = expected.evaluate(0.3, 0.6, 0.7);
  EXPECT_LT(glm::length(x - y), 1e-9);

  // A non-affine change (one control point pulled) moves the inner solid, and only near it.
  BSplineSolid bent = outer;
  bent.set_control_point(4, 2, 4, outer.control_point(4, 2, 4) + Point(5, 0, 0));
  const BSplineSolid b2 = bsolid::deform_solid(inner, e.material, bent);
  EXPECT_GT(max_distance(b2, inner), 0.05);
}

TEST(Nesting, OutsidePointsAreListed) {
  const BSplineSolid outer = bsolid::fit_solid(Box{}, {{5, 4, 8}, {2, 2, 3}});
  const std::vector<Point> pts = {{0, 0, 15}, {0, 0, 40}, {20, 0, 10}};
  const bsolid::Embedding e = bsolid::embed_points(outer, pts);
  ASSERT_EQ(e.outside.size(), 2u);
  EXPECT_EQ(e.outside[0], 1u);
  EXPECT_EQ(e.outside[1], 2u);
  EXPECT_NEAR(e.residual[1], 10.0,
              0.2);  // the end face w = 1 is z = 30 + 0.3 u v, bent by sin(3 w)
}

}  // namespace
