// fibre_cvsf.hpp: the fibre-set CVSF equals the fibre curves at the layer/fibre nodes, blends
// layers of different fibre counts as documented (also at u = 1, v = 1), orients reversed fibres
// and reordered layers without changing the function, keeps the solid right-handed, and finds a
// layer that crosses another.
#include <bsolid/fibre_cvsf.hpp>
#include <bsolid/fit.hpp>
#include <bsolid/measures.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace bsolid;

namespace {

using Layers = std::vector<FibreCvsf::LayerPoints>;

// Layers at x = 3 i (superficial to deep along +x), fibres across y, each a gentle curve along z
// of 2 to 6 points; layers hold 3, 5, 2 and 4 fibres. `mirror` flips x (deep along -x).
Layers sheet(bool mirror = false) {
  const int counts[4] = {3, 5, 2, 4};
  Layers layers;
  for (int i = 0; i < 4; ++i) {
    FibreCvsf::LayerPoints layer;
    for (int j = 0; j < counts[i]; ++j) {
      const int m = 2 + (i + j) % 5;
      FibreCvsf::FibrePoints f;
      for (int k = 0; k < m; ++k) {
        const double s = 40.0 * k / (m - 1);
        const double x = 3.0 * i + 0.5 * std::sin(s / 10 + j);
        f.push_back(Point(mirror ? -x : x, 10.0 * j / (counts[i] - 1) + 0.02 * s, s));
      }
      layer.push_back(f);
    }
    layers.push_back(layer);
  }
  return layers;
}

constexpr double kSize = 45;  // the sheet's extent, for tolerances

// Independent of the CVSF's own blending: fibre curves looked up by input index.
Point by_hand(const FibreCvsf& c, double u, double v, double w) {
  const int L = c.layer_count();
  const auto layer = [&](int i) {
    const int F = c.fibre_count(i);
    if (F == 1) return c.fibre(i, 0).curve.at_fraction(w);
    const double b = v * (F - 1);
    const int j = std::min(static_cast<int>(std::floor(b)), F - 2);
    const double t = b - j;
    return (1 - t) * c.fibre(i, j).curve.at_fraction(w) +
           t * c.fibre(i, j + 1).curve.at_fraction(w);
  };
  const double a = u * (L - 1);
  const int i = std::min(static_cast<int>(std::floor(a)), L - 2);
  const double t = a - i;
  return (1 - t) * layer(i) + t * layer(i + 1);
}

}  // namespace

TEST(FibreCvsf, EqualsTheFibreCurvesAtTheNodes) {
  const FibreCvsf c(sheet());
  ASSERT_EQ(c.layer_count(), 4);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < c.fibre_count(i); ++j)
      for (double w : {0.0, 0.13, 0.5, 0.77, 1.0}) {
        const Point want = c.fibre(i, j).curve.at_fraction(w);
        // u_i (L - 1) rounds to within an ulp of i, so the other layer may weigh in at 1e-16.
        EXPECT_LT(glm::length(c(c.layer_parameter(i), c.fibre_parameter(i, j), w) - want),
                  1e-12 * kSize)
            << i << " " << j << " " << w;
      }
}

TEST(FibreCvsf, FibresInterpolateTheirPointsByArclength) {
  const Layers in = sheet();
  const FibreCvsf c(in);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < c.fibre_count(i); ++j) {
      const auto& f = c.fibre(i, j);
      EXPECT_EQ(f.curve.curve().degree(), f.points.size() == 2 ? 1 : 2);
      ASSERT_EQ(f.point_fractions.size(), f.points.size());
      EXPECT_EQ(f.point_fractions.front(), 0.0);
      EXPECT_EQ(f.point_fractions.back(), 1.0);
      for (std::size_t k = 0; k < f.points.size(); ++k)
        // Arclength inversion to ~1e-13 of the length, times the speed.
        EXPECT_LT(glm::length(f.curve.at_fraction(f.point_fractions[k]) - f.points[k]),
                  1e-10 * kSize);
      // Arclength parameterised: half the length at w = 1/2.
      const double half = f.curve.arclength_at(f.curve.parameter_at(0.5 * f.curve.length()));
      EXPECT_NEAR(half, 0.5 * f.curve.length(), 1e-12 * kSize);
    }
}

TEST(FibreCvsf, LayersOfDifferentCountsBlendEachWithItsOwn) {
  const FibreCvsf c(sheet());
  // Off the nodes, between layers of 3 and 5, 5 and 2, 2 and 4 fibres, and on the edges u = 1,
  // v = 1 (the last interval is closed) and beyond them (clamped).
  for (double u : {0.1, 0.4, 0.62, 0.9, 1.0})
    for (double v : {0.0, 0.21, 0.5, 0.93, 1.0})
      for (double w : {0.0, 0.35, 1.0})
        EXPECT_LT(glm::length(c(u, v, w) - by_hand(c, u, v, w)), 1e-12 * kSize)
            << u << " " << v << " " << w;
  const int last = c.layer_count() - 1;
  EXPECT_LT(
      glm::length(c(1, 1, 0.4) - c.fibre(last, c.fibre_count(last) - 1).curve.at_fraction(0.4)),
      1e-12 * kSize);
  EXPECT_EQ(c(1.5, -0.5, 2.0), c(1.0, 0.0, 1.0));
  // Layer 2 holds two fibres: at its u, v = 1/2 is their midpoint.
  const Point mid =
      0.5 * (c.fibre(2, 0).curve.at_fraction(0.3) + c.fibre(2, 1).curve.at_fraction(0.3));
  EXPECT_LT(glm::length(c(c.layer_parameter(2), 0.5, 0.3) - mid), 1e-12 * kSize);
}

TEST(FibreCvsf, GridSamplesAreThePointwiseOnes) {
  const FibreCvsf c(sheet());
  const std::vector<double> us{0, 0.2, 0.55, 1}, vs{0, 0.3, 1}, ws{0, 0.25, 0.6, 1};
  const auto g = c.sample_grid(us, vs, ws);
  for (std::size_t k = 0; k < ws.size(); ++k)
    for (std::size_t j = 0; j < vs.size(); ++j)
      for (std::size_t i = 0; i < us.size(); ++i)
        EXPECT_LT(glm::length(g[(k * vs.size() + j) * us.size() + i] - c(us[i], vs[j], ws[k])),
                  1e-13 * kSize);
}

TEST(FibreCvsf, ReversedFibresAreTurnedRound) {
  const Layers in = sheet();
  Layers flipped = in;
  std::reverse(flipped[1][2].begin(), flipped[1][2].end());
  std::reverse(flipped[3][0].begin(), flipped[3][0].end());
  const FibreCvsf a(in), b(flipped);
  EXPECT_EQ(a.reversed_fibres(), 0);
  EXPECT_EQ(b.reversed_fibres(), 2);
  EXPECT_TRUE(b.fibre(1, b.fibre_by_input(1, 2)).reversed);
  EXPECT_TRUE(b.fibre(3, b.fibre_by_input(3, 0)).reversed);
  EXPECT_FALSE(b.fibre(3, b.fibre_by_input(3, 1)).reversed);
  // Same points, same curves: the same function (interpolation of reversed points is the reversed
  // curve up to rounding of the knot averages).
  for (double u : {0.0, 0.3, 0.7, 1.0})
    for (double v : {0.0, 0.45, 1.0})
      for (double w : {0.0, 0.5, 1.0})
        EXPECT_LT(glm::length(a(u, v, w) - b(u, v, w)), 1e-10 * kSize);
}

TEST(FibreCvsf, ALayerGivenTheOtherWaySideToSideIsReordered) {
  const Layers in = sheet();
  Layers swapped = in;
  std::reverse(swapped[1].begin(), swapped[1].end());
  const FibreCvsf a(in), b(swapped);
  EXPECT_FALSE(a.layer(1).order_reversed);
  EXPECT_TRUE(b.layer(1).order_reversed);
  EXPECT_FALSE(b.layer(2).order_reversed);
  for (double u : {0.2, 0.34, 0.5})
    for (double v : {0.1, 0.6}) EXPECT_LT(glm::length(a(u, v, 0.5) - b(u, v, 0.5)), 1e-12 * kSize);
}

TEST(FibreCvsf, TheSolidIsRightHandedEitherWay) {
  for (bool mirror : {false, true}) {
    const FibreCvsf c(sheet(mirror));
    // Deep along +x, across +y, along +z is right-handed as given; deep along -x is not.
    EXPECT_EQ(c.v_flipped(), mirror) << mirror;
    const BSplineSolid s = fit_solid(c, SolidShape{c.default_counts(), {2, 2, 2}});
    EXPECT_GT(volume(s), 0) << mirror;
    EXPECT_GT(jacobian_range(s).min, 0) << mirror;
    EXPECT_NEAR(c.mean_layer_spacing(), 3.0, 0.3) << mirror;  // layers 3 apart, fibres wobbling 0.5
    EXPECT_FALSE(c.crossing().has_value());
  }
}

TEST(FibreCvsf, FindsALayerThatCrossesTheOneAbove) {
  Layers in = sheet(true);
  // Half of layer 2 (x = -6) pulled up to x = -2, between layers 0 and 1: 1 above layer 1.
  for (std::size_t j = 0; j < in[2].size(); ++j)
    if (j >= 1)
      for (auto& p : in[2][j]) p.x += 4;
  const FibreCvsf c(in);
  ASSERT_TRUE(c.crossing().has_value());
  EXPECT_EQ(c.crossing()->layer, 2);
  EXPECT_EQ(c.crossing()->fibre, 1);  // the one that moved, by its input index
  EXPECT_LT(c.crossing()->offset, -c.crossing()->tolerance);
  // Its own layers' wobble (0.5 of a 3 spacing) is no crossing (the previous test).
}

TEST(FibreCvsf, DefaultCountsFollowTheData) {
  const FibreCvsf c(sheet());
  // 4 layers, at most 5 fibres, at most 6 points; at least degree + 1.
  EXPECT_EQ(c.default_counts({2, 2, 2}), (std::array<int, 3>{4, 5, 6}));
  EXPECT_EQ(c.default_counts({3, 5, 2}), (std::array<int, 3>{4, 6, 6}));
}

TEST(FibreCvsf, AParallelepipedOfStraightFibresFitsExactly) {
  // Straight parallel fibres E across a parallelogram of A (layers) and B (width): the CVSF is
  // affine, and a degree-2 fit of affine samples stays inside it, so the volume is exact.
  const Vector A(0, 0, 30), B(0, 20, 0), E(15, 0, 40);
  Layers in(3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) {
      const Point base = (i / 2.0) * A + (j / 3.0) * B;
      in[i].push_back({base, base + E});
    }
  const FibreCvsf c(in);
  const BSplineSolid s = fit_solid(c, SolidShape{c.default_counts(), {2, 2, 2}});
  const double V = std::abs(glm::dot(A, glm::cross(B, E)));
  EXPECT_NEAR(volume(s), V, 1e-10 * V);
}

TEST(FibreCvsf, RefusesWhatHasNoVolume) {
  Layers in = sheet();
  EXPECT_THROW(FibreCvsf(Layers(in.begin(), in.begin() + 1)), Error);  // one layer
  Layers empty = in;
  empty[2].clear();
  EXPECT_THROW(FibreCvsf{empty}, Error);
  Layers one_point = in;
  one_point[0][1].resize(1);
  EXPECT_THROW(FibreCvsf{one_point}, Error);
  Layers narrow = in;
  for (auto& l : narrow) l.resize(1);
  EXPECT_THROW(FibreCvsf{narrow}, Error);
  FibreCvsfOptions o;
  o.degree = 4;
  EXPECT_THROW(FibreCvsf(in, o), Error);
}
