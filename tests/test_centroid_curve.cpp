// Centroid curve (centroid_curve.hpp) against closed forms: an affine solid's sections are
// parallelograms centred at the image of (1/2, 1/2, w); a bilinear trapezoid section has the
// textbook trapezoid centroid; a section curved as z = c u^2 against an independent composite
// Simpson integration of its area-weighted mean.
#include <bsolid/centroid_curve.hpp>
#include <bsolid/knots.hpp>

#include <gtest/gtest.h>
#include <glm/matrix.hpp>

#include <cmath>
#include <vector>

namespace {

using namespace bsolid;

std::vector<double> greville(const KnotVector& kv) {
  std::vector<double> g(kv.size());
  for (int i = 0; i < kv.size(); ++i) {
    double s = 0;
    for (int r = 1; r <= kv.degree; ++r) s += kv.knots[i + r];
    g[i] = s / kv.degree;
  }
  return g;
}

TEST(CentroidCurve, AffineSolidSectionsAreCentredOnTheImageOfTheMiddle) {
  const glm::dmat3 A(glm::dvec3(10, 0, 1), glm::dvec3(2, 8, 0), glm::dvec3(3, -1, 40));
  const Point b(1, 2, 3);
  std::array<KnotVector, 3> kv;
  std::array<std::vector<double>, 3> g;
  const std::array<int, 3> counts{4, 5, 6}, degrees{2, 3, 2};
  for (int d = 0; d < 3; ++d) {
    kv[d] = clamped_uniform_knots(counts[d], degrees[d]);
    g[d] = greville(kv[d]);
  }
  std::vector<Point> ctrl;
  for (double w : g[2])
    for (double v : g[1])
      for (double u : g[0]) ctrl.push_back(A * Point(u, v, w) + b);
  const BSplineSolid s(kv, ctrl);
  const auto curve = centroid_curve(s, 7);
  ASSERT_EQ(curve.size(), 7u);
  for (int i = 0; i < 7; ++i) {
    // 1e-12 of a 40-unit solid: quadrature exact for these polynomials, rounding only.
    const Point expected = A * Point(0.5, 0.5, i / 6.0) + b;
    EXPECT_NEAR(glm::distance(curve[i], expected), 0, 1e-12) << i;
  }
  // The area of the parallelogram: |A e_u x A e_v|.
  EXPECT_NEAR(section_centroid(s, 0.3).area, glm::length(glm::cross(A[0], A[1])), 1e-12);
}

TEST(CentroidCurve, TrapezoidSection) {
  // Corners (0, 0), (a, 0), (a, h2), (0, h1) at every z: bilinear in u, v, linear in w.
  const double a = 6, h1 = 2, h2 = 5;
  std::array<KnotVector, 3> kv{clamped_uniform_knots(2, 1), clamped_uniform_knots(2, 1),
                               clamped_uniform_knots(2, 1)};
  std::vector<Point> ctrl;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) ctrl.push_back({a * i, j * (i ? h2 : h1), 10.0 * k});
  const BSplineSolid s(kv, ctrl);
  const SectionCentroid c = section_centroid(s, 0.25);
  // 1e-13: exact quadrature of cubic integrands, rounding only.
  EXPECT_NEAR(c.centroid.x, a * (h1 + 2 * h2) / (3 * (h1 + h2)), 1e-13);
  EXPECT_NEAR(c.centroid.y, (h1 * h1 + h1 * h2 + h2 * h2) / (3 * (h1 + h2)), 1e-13);
  EXPECT_NEAR(c.centroid.z, 2.5, 1e-13);
  EXPECT_NEAR(c.area, a * (h1 + h2) / 2, 1e-13);
}

TEST(CentroidCurve, CurvedSectionAgainstSimpson) {
  // x = u, y = v, z = 20 w + c u^2 (one quadratic Bezier span in u): dA = sqrt(1 + 4 c^2 u^2).
  const double c = 3;
  std::array<KnotVector, 3> kv{clamped_uniform_knots(3, 2), clamped_uniform_knots(2, 1),
                               clamped_uniform_knots(2, 1)};
  const double bump[3] = {0, 0, 1};  // u^2's Bezier ordinates
  std::vector<Point> ctrl;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) ctrl.push_back({0.5 * i, j, 20.0 * k + c * bump[i]});
  const BSplineSolid s(kv, ctrl);
  // Composite Simpson on 20000 intervals: error ~ h^4 f'''' ~ 1e-16 here.
  const int m = 20000;
  double I0 = 0, Iu = 0, Iuu = 0;
  for (int i = 0; i <= m; ++i) {
    const double u = static_cast<double>(i) / m, wt = (i == 0 || i == m) ? 1 : (i % 2 ? 4 : 2);
    const double dA = std::sqrt(1 + 4 * c * c * u * u) * wt / (3.0 * m);
    I0 += dA, Iu += u * dA, Iuu += u * u * dA;
  }
  const SectionCentroid sc = section_centroid(s, 0.5);
  const SectionCentroid fine = section_centroid(s, 0.5, 40);
  // 40 points: converged to rounding (1e-13); the default 5 points: measured 2.6e-5 (x) and
  // 7.1e-5 (z) on this strongly curved section (slope 6 at u = 1), so 1e-4.
  EXPECT_NEAR(fine.centroid.x, Iu / I0, 1e-13);
  EXPECT_NEAR(fine.centroid.y, 0.5, 1e-13);
  EXPECT_NEAR(fine.centroid.z, 10 + c * Iuu / I0, 1e-12);
  EXPECT_NEAR(fine.area, I0, 1e-12);
  EXPECT_NEAR(sc.centroid.x, Iu / I0, 1e-4);
  EXPECT_NEAR(sc.centroid.z, 10 + c * Iuu / I0, 1e-4);
  EXPECT_THROW(centroid_curve(s, 1), Error);
}

}  // namespace
