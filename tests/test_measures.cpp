// Mass properties (measures.hpp) of solids whose volume, centroid and inertia are known in closed
// form: affine images of the unit cube (any degree), a trilinear map, cubic and quartic maps whose
// moments are integrated exactly here as polynomials; jacobian_range on folded and clean solids;
// and the volume of solids fitted to an elliptic cylinder converging to pi a b h.
#include <bsolid/fit.hpp>
#include <bsolid/measures.hpp>

#include <gtest/gtest.h>
#include <glm/matrix.hpp>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace {

using bsolid::BSplineSolid;
using bsolid::KnotVector;
using bsolid::Point;

// Greville abscissae (t_{i+1} + ... + t_{i+p}) / p: a linear map sampled there gives the control
// points of that map in the spline space (linear precision).
std::vector<double> greville(const KnotVector& kv) {
  std::vector<double> g(kv.size());
  for (int i = 0; i < kv.size(); ++i) {
    double s = 0;
    for (int r = 1; r <= kv.degree; ++r) s += kv.knots[i + r];
    g[i] = s / kv.degree;
  }
  return g;
}

// x = A u + b on [0, 1]^3 with the given degrees and counts (clamped uniform knots).
BSplineSolid affine_solid(const glm::dmat3& A, const Point& b, std::array<int, 3> degrees,
                          std::array<int, 3> counts) {
  std::array<KnotVector, 3> kv;
  std::array<std::vector<double>, 3> g;
  for (int d = 0; d < 3; ++d) {
    kv[d] = bsolid::clamped_uniform_knots(counts[d], degrees[d]);
    g[d] = greville(kv[d]);
  }
  std::vector<Point> ctrl;
  for (double w : g[2])
    for (double v : g[1])
      for (double u : g[0]) ctrl.push_back(A * Point(u, v, w) + b);
  return BSplineSolid(kv, ctrl);
}

void expect_mat_near(const glm::dmat3& a, const glm::dmat3& b, double tol) {
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(a[c][r], b[c][r], tol) << "entry " << r << "," << c;
    }
}

void expect_near(const Point& a, const Point& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Measures, BoxClosedForm) {
  // A box a x b x c at an offset: V = abc, centroid at the centre, inertia about the centroid
  // diag(m (b^2 + c^2), m (a^2 + c^2), m (a^2 + b^2)) / 12. The quadrature is exact (det J is
  // constant), so only rounding of a few hundred terms remains: 1e-13 relative.
  const double a = 2, b = 3, c = 5, rho = 1.056e-3;
  const Point off(-1, 4, 10);
  const glm::dmat3 A(a, 0, 0, 0, b, 0, 0, 0, c);
  for (const auto& [deg, cnt] : {std::pair{std::array{1, 1, 1}, std::array{2, 2, 2}},
                                 std::pair{std::array{2, 3, 2}, std::array{4, 6, 5}},
                                 std::pair{std::array{4, 1, 3}, std::array{7, 3, 4}}}) {
    const BSplineSolid s = affine_solid(A, off, deg, cnt);
    const bsolid::MassProperties m = bsolid::mass_properties(s, rho);
    const double V = a * b * c, M = rho * V;
    EXPECT_NEAR(m.volume, V, 1e-13 * V);
    EXPECT_NEAR(bsolid::volume(s), V, 1e-13 * V);
    EXPECT_NEAR(m.mass, M, 1e-13 * M);
    expect_near(m.centroid, off + Point(a, b, c) / 2.0, 1e-13 * 10);
    const glm::dmat3 I(M * (b * b + c * c) / 12, 0, 0, 0, M * (a * a + c * c) / 12, 0, 0, 0,
                       M * (a * a + b * b) / 12);
    // The inertia is S - V c c^T with S the second moment about the origin: that difference
    // cancels digits in proportion to M |c|^2 against the inertia's own size, so the rounding
    // tolerance is 1e-13 (tr I + M |c|^2).
    const Point cen = off + Point(a, b, c) / 2.0;
    expect_mat_near(m.inertia, I, 1e-13 * (I[0][0] + I[1][1] + I[2][2] + M * glm::dot(cen, cen)));
  }
}

TEST(Measures, AffineCubeClosedForm) {
  // x = A u + b: V = det A, centroid A (1/2, 1/2, 1/2) + b, and the covariance of the uniform unit
  // cube (1/12) 1 maps to C = rho |det A| A A^T / 12; inertia tr(C) 1 - C. A left-handed A gives a
  // negative volume but the same mass and inertia. Rounding: 1e-13 relative.
  const glm::dmat3 A(2, 0.5, 0, -0.3, 1.5, 0.2, 0.1, -0.4, 3);  // columns
  const Point off(1, 2, 3);
  const double rho = 2.5;
  for (const bool mirror : {false, true}) {
    glm::dmat3 B = A;
    if (mirror) B[0] = -B[0];
    const double det = glm::determinant(B);
    ASSERT_EQ(det < 0, mirror);
    for (const auto& [deg, cnt] : {std::pair{std::array{1, 1, 1}, std::array{2, 2, 2}},
                                   std::pair{std::array{3, 2, 4}, std::array{5, 4, 6}}}) {
      const BSplineSolid s = affine_solid(B, off, deg, cnt);
      const bsolid::MassProperties m = bsolid::mass_properties(s, rho);
      EXPECT_NEAR(m.volume, det, 1e-13 * std::abs(det));
      EXPECT_NEAR(bsolid::volume(s), det, 1e-13 * std::abs(det));
      EXPECT_NEAR(m.mass, rho * std::abs(det), 1e-13 * rho * std::abs(det));
      expect_near(m.centroid, B * Point(0.5) + off, 1e-13 * 5);
      const glm::dmat3 C = rho * std::abs(det) / 12.0 * (B * glm::transpose(B));
      const double tr = C[0][0] + C[1][1] + C[2][2];
      // Cancellation in S - V c c^T as in BoxClosedForm: 1e-13 (tr I + rho |V| |c|^2).
      const Point cen = B * Point(0.5) + off;
      expect_mat_near(m.inertia, glm::dmat3(tr) - C,
                      1e-13 * (2 * tr + rho * std::abs(det) * glm::dot(cen, cen)));
    }
  }
}

TEST(Measures, TrilinearMapClosedForm) {
  // x = (u, v, w (1 + u + v)), trilinear with corners (i, j, k (1 + i + j)). By hand:
  // det J = 1 + u + v, V = 1 + 1/2 + 1/2 = 2; integral of x det J:
  //   x: int u (1 + u + v) = 1/2 + 1/3 + 1/4 = 13/12   -> centroid 13/24 (y likewise)
  //   z: int w (1 + u + v)^2 = (1/2)(1 + 1/3 + 1/3 + 1 + 1 + 1/2) = 25/12 -> centroid 25/24.
  std::vector<Point> ctrl;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) ctrl.push_back(Point(i, j, k * (1.0 + i + j)));
  const KnotVector kv = bsolid::clamped_uniform_knots(2, 1);
  const BSplineSolid s({kv, kv, kv}, ctrl);
  const bsolid::MassProperties m = bsolid::mass_properties(s, 3.0);
  EXPECT_NEAR(m.volume, 2.0, 1e-14);
  EXPECT_NEAR(bsolid::volume(s), 2.0, 1e-14);
  EXPECT_NEAR(m.mass, 6.0, 1e-14);
  expect_near(m.centroid, Point(13.0 / 24, 13.0 / 24, 25.0 / 24), 1e-14);
}

// ---- polynomials, exactly ----

using Poly = std::vector<double>;  // coefficients of 1, u, u^2, ...

Poly mul(const Poly& a, const Poly& b) {
  Poly r(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}
double integral01(const Poly& a) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] / (i + 1);
  return s;
}
Poly derivative(const Poly& a) {
  Poly r(std::max<std::size_t>(a.size() - 1, 1), 0.0);
  for (std::size_t i = 1; i < a.size(); ++i) r[i - 1] = i * a[i];
  return r;
}
// Bernstein coefficients of degree p: u^k = sum_i C(i, k) / C(p, k) B_{i,p}(u).
std::vector<double> bernstein(const Poly& a, int p) {
  const auto binom = [](int n, int k) {
    double r = 1;
    for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
    return k < 0 || k > n ? 0.0 : r;
  };
  std::vector<double> c(p + 1, 0.0);
  for (int i = 0; i <= p; ++i)
    for (int k = 0; k < static_cast<int>(a.size()); ++k) c[i] += a[k] * binom(i, k) / binom(p, k);
  return c;
}

TEST(Measures, PolynomialMapInertiaExact) {
  // x = (g(u), v h(u), w h(u)) with g = u + u^p, h = 1 + u^p on [0, 1]^3, as a Bezier solid of
  // degree p in u and 1 in v, w (control points: Bernstein coefficients of g and h, times v_j, w_k
  // in {0, 1}). J is lower triangular: det J = g' h^2, a polynomial of degree 3p - 1 in u. The
  // moments reduce to 1-D integrals (int v = 1/2, int v^2 = 1/3, int v w = 1/4):
  //   V = int g' h^2                       M_x = int g g' h^2         M_y = M_z = 1/2 int g' h^3
  //   S_xx = int g^2 g' h^2                S_yy = S_zz = 1/3 int g' h^4 (degree 5p - 1)
  //   S_xy = S_xz = 1/2 int g g' h^3       S_yz = 1/4 int g' h^4
  // integrated exactly here term by term. For p = 3, V = int (1 + 3u^2)(1 + u^3)^2 = 167/42 by
  // hand. Inertia about the centroid: C = S - V c c^T, I = tr(C) 1 - C (density 1). The
  // quadrature must be exact for degree 5p - 1 for the second moments: tolerance 1e-13 relative
  // (rounding), whereas a rule one point short errs by ~1e-8 relative for p = 3.
  for (int p = 2; p <= 5; ++p) {
    SCOPED_TRACE("p = " + std::to_string(p));
    Poly g(p + 1, 0.0), h(p + 1, 0.0);
    g[1] = 1, g[p] += 1;
    h[0] = 1, h[p] += 1;
    const Poly gp = derivative(g), h2 = mul(h, h), h3 = mul(h2, h), h4 = mul(h3, h);
    const double V = integral01(mul(gp, h2));
    if (p == 3) {
      EXPECT_NEAR(V, 167.0 / 42, 1e-15 * 4);
    }
    const double Mx = integral01(mul(mul(g, gp), h2)), My = 0.5 * integral01(mul(gp, h3));
    const double Sxx = integral01(mul(mul(mul(g, g), gp), h2));
    const double Syy = integral01(mul(gp, h4)) / 3, Syz = integral01(mul(gp, h4)) / 4;
    const double Sxy = 0.5 * integral01(mul(mul(g, gp), h3));
    const Point c(Mx / V, My / V, My / V);
    glm::dmat3 S(Sxx, Sxy, Sxy, Sxy, Syy, Syz, Sxy, Syz, Syy), C;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) C[a][b] = S[a][b] - V * c[a] * c[b];
    const double tr = C[0][0] + C[1][1] + C[2][2];

    const std::vector<double> gb = bernstein(g, p), hb = bernstein(h, p);
    std::vector<Point> ctrl;
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i <= p; ++i) ctrl.push_back(Point(gb[i], j * hb[i], k * hb[i]));
    const KnotVector ku = bsolid::clamped_uniform_knots(p + 1, p),
                     kl = bsolid::clamped_uniform_knots(2, 1);
    const BSplineSolid s({ku, kl, kl}, ctrl);
    // The control points do represent the map (Bernstein conversion and evaluation both round).
    for (double u : {0.0, 0.3, 0.8, 1.0}) {
      const double gu = u + std::pow(u, p), hu = 1 + std::pow(u, p);
      expect_near(s.evaluate(u, 0.7, 0.4), Point(gu, 0.7 * hu, 0.4 * hu), 1e-14);
    }
    const bsolid::MassProperties m = bsolid::mass_properties(s);
    EXPECT_NEAR(m.volume, V, 1e-13 * V);
    EXPECT_NEAR(bsolid::volume(s), V, 1e-13 * V);
    expect_near(m.centroid, c, 1e-13 * glm::length(c));
    expect_mat_near(m.inertia, glm::dmat3(tr) - C, 1e-13 * tr);
  }
}

TEST(Measures, JacobianRangeFoldedAndClean) {
  // Folded: x = (u, v, w (1 - 3u)), det J = 1 - 3u < 0 for u > 1/3. With 4 cell centres per span
  // (one span per direction) u = 1/8, 3/8, 5/8, 7/8: det J = 5/8, -1/8, -7/8, -13/8.
  std::vector<Point> ctrl;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) ctrl.push_back(Point(i, j, k * (1.0 - 3 * i)));
  const KnotVector kv = bsolid::clamped_uniform_knots(2, 1);
  const BSplineSolid folded({kv, kv, kv}, ctrl);
  const bsolid::JacobianRange r = bsolid::jacobian_range(folded);
  EXPECT_LE(r.min, 0.0);
  EXPECT_NEAR(r.min, -13.0 / 8, 1e-14);
  EXPECT_NEAR(r.max, 5.0 / 8, 1e-14);
  EXPECT_NEAR(r.argmin.u, 7.0 / 8, 1e-15);
  // One cell per span: the centre u = 1/2 alone, det J = -1/2.
  const bsolid::JacobianRange r1 = bsolid::jacobian_range(folded, 1);
  EXPECT_NEAR(r1.min, -0.5, 1e-14);
  EXPECT_NEAR(r1.max, -0.5, 1e-14);
  // Its signed volume is int (1 - 3u) = -1/2.
  EXPECT_NEAR(bsolid::volume(folded), -0.5, 1e-14);

  // Clean: an affine map of any degree has det J = det A everywhere.
  const glm::dmat3 A(2, 0.5, 0, -0.3, 1.5, 0.2, 0.1, -0.4, 3);
  const BSplineSolid clean = affine_solid(A, Point(0.0), {2, 3, 2}, {5, 6, 4});
  const bsolid::JacobianRange c = bsolid::jacobian_range(clean);
  EXPECT_GT(c.min, 0.0);
  EXPECT_NEAR(c.min, glm::determinant(A), 1e-13);
  EXPECT_NEAR(c.max, glm::determinant(A), 1e-13);
}

// The CVSF of an elliptic cylinder: radial u, around v (closed), along w.
struct EllipticCylinder {
  double a, b, h;
  Point operator()(double u, double v, double w) const {
    const double t = 2 * std::numbers::pi * v;
    return Point(a * u * std::cos(t), b * u * std::sin(t), h * w);
  }
  bsolid::Axes3 closed() const { return {false, true, false}; }
};

TEST(Measures, FittedEllipticCylinderVolumeConverges) {
  // Degree 1 in u and w reproduces the map's linear dependence exactly, so the volume is h times
  // the area inside the fitted closed cross-section curve. Periodic spline interpolation of degree
  // p has position error O(m^-(p+1)), so the area error falls at least as m^-3 for p = 2, 3 (about
  // m^-4 is observed for both): each doubling of m must cut the error by more than 2^3, and at
  // m = 64 it is below 2e-6 (observed 7e-7 and 3e-7).
  const EllipticCylinder f{3.0, 2.0, 10.0};
  const double exact = std::numbers::pi * f.a * f.b * f.h;
  for (const int p : {2, 3}) {
    double prev = INFINITY;
    for (const int m : {8, 16, 32, 64}) {
      const BSplineSolid s = bsolid::fit_solid(f, bsolid::SolidShape{{2, m, 2}, {1, p, 1}});
      const double V = bsolid::volume(s);
      const double err = std::abs(V - exact) / exact;
      EXPECT_LT(err, prev / 8.0) << "p " << p << " m " << m;
      prev = err;
      // The axis u = 0 is a collapsed face; cell centres stay off it, so the solid is clean.
      EXPECT_GT(bsolid::jacobian_range(s).min, 0.0);
      EXPECT_NEAR(bsolid::mass_properties(s).volume, V, 1e-12 * V);
    }
    EXPECT_LT(prev, 2e-6);
  }
}

}  // namespace
