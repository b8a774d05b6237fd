// BSplineSolid (solid.hpp), Eq. 1: evaluate against a naive triple sum over every basis function
// (Cox-de Boor recursion written out here), derivatives and the Jacobian determinant against
// central differences, evaluate_grid and evaluate_points against pointwise evaluation, closed
// directions across the seam, set_control_point with wrapped copies, stored_count against
// distinct, uniform_parameters.
#include <bsolid/solid.hpp>

#include <gtest/gtest.h>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace {

using bsolid::BSplineSolid;
using bsolid::KnotVector;
using bsolid::MaterialCoords;
using bsolid::Point;
using bsolid::Vector;

// ---- independent reference ----

// Eq. 2.5 (0/0 = 0), right-continuous or, with from_left, the left limit.
double naive_basis(const std::vector<double>& t, int i, int p, double u, bool from_left) {
  if (p == 0)
    return from_left ? (t[i] < u && u <= t[i + 1] ? 1.0 : 0.0)
                     : (t[i] <= u && u < t[i + 1] ? 1.0 : 0.0);
  double v = 0;
  const double d1 = t[i + p] - t[i], d2 = t[i + p + 1] - t[i + 1];
  if (d1 > 0) v += (u - t[i]) / d1 * naive_basis(t, i, p - 1, u, from_left);
  if (d2 > 0) v += (t[i + p + 1] - u) / d2 * naive_basis(t, i + 1, p - 1, u, from_left);
  return v;
}

// Eq. 2.7.
double naive_derivative(const std::vector<double>& t, int i, int p, double u, bool from_left) {
  double v = 0;
  const double d1 = t[i + p] - t[i], d2 = t[i + p + 1] - t[i + 1];
  if (d1 > 0) v += p / d1 * naive_basis(t, i, p - 1, u, from_left);
  if (d2 > 0) v -= p / d2 * naive_basis(t, i + 1, p - 1, u, from_left);
  return v;
}

// Every basis function (or its derivative) of a direction at u, u already in the domain; the end of
// a clamped domain takes the left limit.
std::vector<double> all_basis(const KnotVector& kv, double u, bool derivative, bool from_left) {
  std::vector<double> N(kv.size());
  for (int i = 0; i < kv.size(); ++i)
    N[i] = derivative ? naive_derivative(kv.knots, i, kv.degree, u, from_left)
                      : naive_basis(kv.knots, i, kv.degree, u, from_left);
  return N;
}

double wrap(const KnotVector& kv, double u) {
  if (!kv.periodic) return std::clamp(u, kv.lower(), kv.upper());
  const double T = kv.period();
  double x = std::fmod(u - kv.lower(), T);
  if (x < 0) x += T;
  return kv.lower() + x;
}

// sum_ijk B_i(u) B_j(v) B_k(w) q_ijk over all basis functions; `which` selects a derivative
// direction (-1: none) and `left` takes left limits per direction.
Point naive_eval(const BSplineSolid& s, double u, double v, double w, int which = -1,
                 std::array<bool, 3> left = {false, false, false}) {
  const double uvw[3] = {u, v, w};
  std::array<std::vector<double>, 3> N;
  for (int d = 0; d < 3; ++d) {
    const double x = left[d] ? uvw[d] : wrap(s.knots(d), uvw[d]);
    const bool from_left = left[d] || (!s.closed(d) && x == s.knots(d).upper());
    N[d] = all_basis(s.knots(d), x, which == d, from_left);
  }
  Point x(0.0);
  for (int k = 0; k < s.stored_count(2); ++k)
    for (int j = 0; j < s.stored_count(1); ++j)
      for (int i = 0; i < s.stored_count(0); ++i)
        x += N[0][i] * N[1][j] * N[2][k] * s.control_point(i, j, k);
  return x;
}

// ---- solids exercised ----

struct Dir {
  int degree, distinct;
  bool closed, uniform;
};

KnotVector make_knots(const Dir& d, std::mt19937_64& rng) {
  if (d.uniform)
    return d.closed ? bsolid::periodic_uniform_knots(d.distinct, d.degree)
                    : bsolid::clamped_uniform_knots(d.distinct, d.degree);
  std::uniform_real_distribution<double> gap(0.5, 1.5);
  if (d.closed) {
    std::vector<double> b{0.0};
    for (int i = 1; i < d.distinct; ++i) b.push_back(b.back() + gap(rng));
    const double T = b.back() + gap(rng);
    for (double& x : b) x /= T;
    return bsolid::periodic_knots(b, 1.0, d.degree);
  }
  const int interior = d.distinct - d.degree - 1;
  std::vector<double> b{0.0};
  for (int i = 0; i <= interior; ++i) b.push_back(b.back() + gap(rng));
  std::vector<double> t(d.degree + 1, 0.0);
  for (int i = 1; i <= interior; ++i) t.push_back(b[i] / b.back());
  t.insert(t.end(), d.degree + 1, 1.0);
  return bsolid::clamped_knots(t, d.degree);
}

// Random distinct control points in [-1, 1]^3, wrapped copies written out in closed directions.
BSplineSolid make_solid(const std::array<Dir, 3>& dirs, std::mt19937_64& rng) {
  std::array<KnotVector, 3> kv;
  for (int d = 0; d < 3; ++d) kv[d] = make_knots(dirs[d], rng);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Point> distinct(static_cast<std::size_t>(dirs[0].distinct) * dirs[1].distinct *
                              dirs[2].distinct);
  for (auto& q : distinct) q = Point(U(rng), U(rng), U(rng));
  std::vector<Point> ctrl;
  for (int k = 0; k < kv[2].size(); ++k)
    for (int j = 0; j < kv[1].size(); ++j)
      for (int i = 0; i < kv[0].size(); ++i) {
        const int a = i % dirs[0].distinct, b = j % dirs[1].distinct, c = k % dirs[2].distinct;
        ctrl.push_back(
            distinct[(static_cast<std::size_t>(c) * dirs[1].distinct + b) * dirs[0].distinct + a]);
      }
  return BSplineSolid(kv, ctrl);
}

std::vector<std::array<Dir, 3>> solid_family() {
  return {
      {Dir{1, 3, false, true}, Dir{2, 6, true, true}, Dir{2, 4, false, true}},
      {Dir{3, 5, false, false}, Dir{3, 7, true, false}, Dir{1, 2, false, true}},
      {Dir{2, 4, true, true}, Dir{4, 6, false, false}, Dir{3, 5, true, true}},
      {Dir{4, 6, false, true}, Dir{1, 5, true, false}, Dir{4, 7, true, false}},
      {Dir{2, 5, false, false}, Dir{2, 5, false, false}, Dir{2, 5, false, false}},
  };
}

std::string describe(const BSplineSolid& s) {
  std::string r;
  for (int d = 0; d < 3; ++d)
    r += "p" + std::to_string(s.degree(d)) + (s.closed(d) ? "c" : "o") +
         std::to_string(s.distinct(d)) + " ";
  return r;
}

double min_gap(const KnotVector& kv) {
  double g = INFINITY;
  for (std::size_t i = 0; i + 1 < kv.knots.size(); ++i)
    if (kv.knots[i + 1] > kv.knots[i]) g = std::min(g, kv.knots[i + 1] - kv.knots[i]);
  return g;
}

// A random parameter at least a tenth of a span away from every knot.
double inside_span(const KnotVector& kv, std::mt19937_64& rng) {
  std::vector<int> spans;
  for (int s = kv.degree; s < kv.size(); ++s)
    if (kv.knots[s + 1] > kv.knots[s]) spans.push_back(s);
  const int s = spans[std::uniform_int_distribution<std::size_t>(0, spans.size() - 1)(rng)];
  const double a = kv.knots[s], b = kv.knots[s + 1];
  return std::uniform_real_distribution<double>(a + 0.1 * (b - a), b - 0.1 * (b - a))(rng);
}

void expect_near(const Point& a, const Point& b, double tol, const std::string& what = "") {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

// ---- tests ----

TEST(Solid, EvaluateMatchesNaiveTripleSum) {
  // Both sums have at most 5^3 non-zero terms of size <= |q| <= sqrt 3 with basis products
  // accurate to ~1e-15: 1e-13 absolute.
  std::mt19937_64 rng(51);
  for (const auto& dirs : solid_family()) {
    const BSplineSolid s = make_solid(dirs, rng);
    SCOPED_TRACE(describe(s));
    std::vector<Point> params;
    std::uniform_real_distribution<double> U(0, 1);
    for (int i = 0; i < 150; ++i) params.push_back(Point(U(rng), U(rng), U(rng)));
    // Corners, faces and every knot value in every direction (span boundaries).
    for (double a : {0.0, 1.0})
      for (double b : {0.0, 1.0})
        for (double c : {0.0, 1.0}) params.push_back(Point(a, b, c));
    for (int d = 0; d < 3; ++d)
      for (double t : s.knots(d).knots) {
        if (t < 0 || t > 1) continue;
        Point p(U(rng), U(rng), U(rng));
        p[d] = t;
        params.push_back(p);
      }
    for (const Point& q : params)
      expect_near(
          s.evaluate(q.x, q.y, q.z), naive_eval(s, q.x, q.y, q.z), 1e-13,
          "at " + std::to_string(q.x) + " " + std::to_string(q.y) + " " + std::to_string(q.z));
    // Outside the domain: closed directions wrap (whole periods away is the same point), open
    // ones clamp; the reference does the same by its own arithmetic.
    for (const Point& q : {Point(-0.3, 1.7, 2.2), Point(1.25, -0.6, -1.0)})
      expect_near(s.evaluate(q.x, q.y, q.z), naive_eval(s, q.x, q.y, q.z), 1e-13);
  }
}

TEST(Solid, DerivativesAgainstFiniteDifferences) {
  // Central differences of evaluate() with h_d = 1e-5 g_d / (2 p_d) (g_d the smallest knot gap),
  // at points a tenth of a span from any knot so that u +- h stays on one polynomial piece.
  // With S_d = 2 p_d / g_d: |x_d| <= S_d sqrt 3, truncation h^2 |x_ddd| / 6 ~ 2e-11 S_d and
  // rounding ~1e-16 / h ~ 2e-11 S_d: tolerance 1e-8 S_d.
  std::mt19937_64 rng(52);
  for (const auto& dirs : solid_family()) {
    const BSplineSolid s = make_solid(dirs, rng);
    SCOPED_TRACE(describe(s));
    double S[3], h[3];
    for (int d = 0; d < 3; ++d) {
      const double g = min_gap(s.knots(d));
      S[d] = 2 * s.degree(d) / g;
      h[d] = 1e-5 * g / (2 * s.degree(d));
    }
    for (int trial = 0; trial < 60; ++trial) {
      const double uvw[3] = {inside_span(s.knots(0), rng), inside_span(s.knots(1), rng),
                             inside_span(s.knots(2), rng)};
      const bsolid::SolidDerivatives D = s.derivatives(uvw[0], uvw[1], uvw[2]);
      expect_near(D.x, s.evaluate(uvw[0], uvw[1], uvw[2]), 1e-14);
      Vector fd[3];
      for (int d = 0; d < 3; ++d) {
        double a[3] = {uvw[0], uvw[1], uvw[2]}, b[3] = {uvw[0], uvw[1], uvw[2]};
        a[d] += h[d];
        b[d] -= h[d];
        fd[d] = (s.evaluate(a[0], a[1], a[2]) - s.evaluate(b[0], b[1], b[2])) / (2 * h[d]);
      }
      expect_near(D.xu, fd[0], 1e-8 * S[0], "x_u");
      expect_near(D.xv, fd[1], 1e-8 * S[1], "x_v");
      expect_near(D.xw, fd[2], 1e-8 * S[2], "x_w");
      // Against the naive derivative sums too (Eq. 2.7 in the direction, Eq. 2.5 in the others):
      // rounding only, 1e-13 S_d.
      expect_near(D.xu, naive_eval(s, uvw[0], uvw[1], uvw[2], 0), 1e-13 * S[0]);
      expect_near(D.xv, naive_eval(s, uvw[0], uvw[1], uvw[2], 1), 1e-13 * S[1]);
      expect_near(D.xw, naive_eval(s, uvw[0], uvw[1], uvw[2], 2), 1e-13 * S[2]);
      // det J against the determinant of the difference quotients: each column is off by at most
      // 1e-8 S_d sqrt 3 and the others are bounded by S sqrt 3 (so each product by 3 S^2), so
      // the determinant by 3 * 1e-8 * 3 sqrt 3 S_u S_v S_w < 2e-7 S_u S_v S_w.
      const double Jfd = glm::dot(fd[0], glm::cross(fd[1], fd[2]));
      EXPECT_NEAR(s.jacobian_determinant(uvw[0], uvw[1], uvw[2]), Jfd, 2e-7 * S[0] * S[1] * S[2]);
      EXPECT_EQ(s.jacobian_determinant(uvw[0], uvw[1], uvw[2]), D.jacobian());
    }
  }
}

TEST(Solid, JacobianOfAnAffineMap) {
  // x = A u + b on a trilinear solid (corners A c + b): x_u, x_v, x_w are the columns of A
  // everywhere, det J = det A; the 8 products are exact up to a few roundings: 1e-14.
  const glm::dmat3 A(2, 0.5, 0, -0.3, 1.5, 0.2, 0.1, -0.4, 3);  // columns
  const Point b(1, 2, 3);
  std::vector<Point> ctrl;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) ctrl.push_back(A * Point(i, j, k) + b);
  const KnotVector kv = bsolid::clamped_uniform_knots(2, 1);
  const BSplineSolid s({kv, kv, kv}, ctrl);
  for (const Point& q :
       {Point(0.2, 0.3, 0.9), Point(0, 0, 0), Point(1, 1, 1), Point(0.5, 0.1, 0.7)}) {
    const auto D = s.derivatives(q.x, q.y, q.z);
    expect_near(D.x, A * q + b, 1e-14);
    expect_near(D.xu, A[0], 1e-14);
    expect_near(D.xv, A[1], 1e-14);
    expect_near(D.xw, A[2], 1e-14);
    EXPECT_NEAR(D.jacobian(), glm::determinant(A), 1e-14);
  }
}

TEST(Solid, GridMatchesPointwise) {
  // Sum factorisation adds the same terms in another order: 1e-13 for values, 1e-13 S_d for the
  // first derivatives (S_d as above).
  std::mt19937_64 rng(53);
  for (const auto& dirs : solid_family()) {
    const BSplineSolid s = make_solid(dirs, rng);
    SCOPED_TRACE(describe(s));
    std::array<std::vector<double>, 3> t;
    std::uniform_real_distribution<double> U(0, 1);
    for (int d = 0; d < 3; ++d) {
      t[d] = {0.0, 1.0};
      for (int i = 0; i < 5 + d; ++i) t[d].push_back(U(rng));
      t[d].push_back(s.knots(d).knots[s.degree(d) + 1]);  // a knot
    }
    double S[3];
    for (int d = 0; d < 3; ++d) S[d] = 2 * s.degree(d) / min_gap(s.knots(d));
    const bsolid::GridSamples g = bsolid::evaluate_grid(s, t[0], t[1], t[2], true);
    const bsolid::GridSamples g0 = bsolid::evaluate_grid(s, t[0], t[1], t[2]);
    ASSERT_EQ(g.x.size(), t[0].size() * t[1].size() * t[2].size());
    ASSERT_EQ(g.xu.size(), g.x.size());
    EXPECT_TRUE(g0.xu.empty());
    for (std::size_t k = 0; k < t[2].size(); ++k)
      for (std::size_t j = 0; j < t[1].size(); ++j)
        for (std::size_t i = 0; i < t[0].size(); ++i) {
          const std::size_t n = g.index(i, j, k);
          ASSERT_EQ(n, (k * t[1].size() + j) * t[0].size() + i);  // u fastest
          const auto D = s.derivatives(t[0][i], t[1][j], t[2][k]);
          expect_near(g.x[n], s.evaluate(t[0][i], t[1][j], t[2][k]), 1e-13);
          expect_near(g0.x[n], g.x[n], 1e-13);
          expect_near(g.xu[n], D.xu, 1e-13 * S[0]);
          expect_near(g.xv[n], D.xv, 1e-13 * S[1]);
          expect_near(g.xw[n], D.xw, 1e-13 * S[2]);
          EXPECT_NEAR(g.jacobian(n), D.jacobian(), 1e-12 * S[0] * S[1] * S[2]);
        }
  }
}

TEST(Solid, GridInParallelMatchesPointwise) {
  // Enough w values to split the work over threads: the result must not depend on the split.
  std::mt19937_64 rng(54);
  const BSplineSolid s =
      make_solid({Dir{2, 5, false, true}, Dir{3, 8, true, true}, Dir{2, 6, false, true}}, rng);
  const std::vector<double> us = bsolid::uniform_parameters(s.knots(0), 7);
  const std::vector<double> vs = bsolid::uniform_parameters(s.knots(1), 9, false);
  const std::vector<double> ws = bsolid::uniform_parameters(s.knots(2), 64);
  const bsolid::GridSamples g = bsolid::evaluate_grid(s, us, vs, ws);
  for (std::size_t k = 0; k < ws.size(); ++k)
    for (std::size_t j = 0; j < vs.size(); ++j)
      for (std::size_t i = 0; i < us.size(); ++i)
        expect_near(g.x[g.index(i, j, k)], s.evaluate(us[i], vs[j], ws[k]), 1e-13);
}

TEST(Solid, EvaluatePoints) {
  // A thin parallel wrapper around evaluate(): identical results, in order, for more points than
  // one grain (4096) so the parallel path runs.
  std::mt19937_64 rng(55);
  const BSplineSolid s = make_solid(solid_family()[1], rng);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<MaterialCoords> params(10000);
  for (auto& q : params) q = MaterialCoords(U(rng), U(rng), U(rng));
  const std::vector<Point> x = bsolid::evaluate_points(s, params);
  ASSERT_EQ(x.size(), params.size());
  for (std::size_t i = 0; i < params.size(); ++i)
    ASSERT_EQ(x[i], s.evaluate(params[i].u, params[i].v, params[i].w)) << i;
  EXPECT_TRUE(bsolid::evaluate_points(s, std::span<const MaterialCoords>()).empty());
}

TEST(Solid, MaterialCoords) {
  MaterialCoords m(0.25, 0.5, 0.75);
  EXPECT_EQ(m[0], 0.25);
  EXPECT_EQ(m[1], 0.5);
  EXPECT_EQ(m[2], 0.75);
  m[1] = 0.125;
  EXPECT_EQ(m.v, 0.125);
  EXPECT_EQ(MaterialCoords(m.as_vec()), m);
  EXPECT_EQ(m.as_vec(), glm::dvec3(0.25, 0.125, 0.75));
  EXPECT_FALSE(m == MaterialCoords());
  EXPECT_EQ(MaterialCoords(), MaterialCoords(0, 0, 0));
  // An array of them is n x 3 doubles, as the point kernels and the Python bindings read it.
  const std::vector<MaterialCoords> a{{1, 2, 3}, {4, 5, 6}};
  const double* d = reinterpret_cast<const double*>(a.data());
  for (int i = 0; i < 6; ++i) EXPECT_EQ(d[i], i + 1.0);
  // No implicit conversion either way.
  static_assert(!std::is_convertible_v<glm::dvec3, MaterialCoords>);
  static_assert(!std::is_convertible_v<MaterialCoords, glm::dvec3>);
  static_assert(std::is_constructible_v<MaterialCoords, glm::dvec3>);
}

TEST(Solid, EvaluatePointsDeprecatedPointOverload) {
  // The former overload (material coordinates in Points) still gives the same values.
  std::mt19937_64 rng(62);
  const BSplineSolid s = make_solid(solid_family()[0], rng);
  std::uniform_real_distribution<double> U(-0.25, 1.25);
  std::vector<Point> old(5000);
  std::vector<MaterialCoords> params;
  for (auto& q : old) {
    q = Point(U(rng), U(rng), U(rng));
    params.emplace_back(q);
  }
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
  const std::vector<Point> a = bsolid::evaluate_points(s, old);
#pragma GCC diagnostic pop
  EXPECT_EQ(a, bsolid::evaluate_points(s, params));
}

// The point kernels to test: the baseline, and the AVX2 ones when this CPU runs them.
std::vector<bsolid::PointsKernel> point_kernels() {
  std::vector<bsolid::PointsKernel> k{bsolid::PointsKernel::baseline};
  if (bsolid::points_avx2_available()) k.push_back(bsolid::PointsKernel::avx2);
  return k;
}

TEST(Solid, EvaluatePointsKernelsMatchNaiveSum) {
  // evaluate_points runs kernels compiled for each degree combination 1..3 per direction. Every
  // combination, each direction both open and closed, uniform and not: the values must be those of
  // evaluate() exactly (the kernels do the same operations in the same order), and those of the
  // naive sum of Eq. 1 to rounding. Tolerance: at most 4^3 non-zero terms of size <= |q| <= sqrt 3
  // with basis products accurate to ~1e-15 give 1e-13; a parameter wrapped into a closed domain
  // (floor there, fmod in the reference) may differ by an ulp (<= 4.5e-16 for |u| < 4), which moves
  // x by at most sqrt 3 * 4.5e-16 * S_d, S_d = 2 p / (smallest knot gap) bounding |dB/du|.
  std::mt19937_64 rng(58);
  std::uniform_real_distribution<double> U(0, 1);
  const double outside[] = {-2.25, -1.0, -0.5, -1e-300, 1.0 + 1e-15, 1.5, 2.0, 3.75};
  int combo = 0;
  for (int pu = 1; pu <= 3; ++pu)
    for (int pv = 1; pv <= 3; ++pv)
      for (int pw = 1; pw <= 3; ++pw, ++combo)
        for (int flip = 0; flip < 2; ++flip) {
          const int p[3] = {pu, pv, pw};
          std::array<Dir, 3> dirs;
          for (int d = 0; d < 3; ++d) {
            const bool closed = (((combo >> d) & 1) != 0) != (flip != 0);
            const bool uniform = ((combo + d + flip) % 3) != 0;
            dirs[d] = Dir{p[d], p[d] + 2 + (combo + d) % 3, closed, uniform};
          }
          const BSplineSolid s = make_solid(dirs, rng);
          SCOPED_TRACE(describe(s));
          std::vector<MaterialCoords> params;
          for (int i = 0; i < 40; ++i) params.emplace_back(U(rng), U(rng), U(rng));
          for (int d = 0; d < 3; ++d) {
            // Every knot of the domain (and 0 and 1, its ends), the other coordinates random.
            const KnotVector& kv = s.knots(d);
            for (int i = kv.degree; i <= kv.size(); ++i) {
              MaterialCoords q(U(rng), U(rng), U(rng));
              q[d] = kv.knots[i];
              params.push_back(q);
            }
            // Outside the domain: wrapped when closed, clamped when open.
            for (double u : outside) {
              MaterialCoords q(U(rng), U(rng), U(rng));
              q[d] = u;
              params.push_back(q);
            }
          }
          for (int c = 0; c < 8; ++c) params.emplace_back(c & 1, (c >> 1) & 1, (c >> 2) & 1);
          double S = 0;
          for (int d = 0; d < 3; ++d) S += 2 * s.degree(d) / min_gap(s.knots(d));
          const double tol = 1e-13 + std::sqrt(3.0) * 4.5e-16 * S;
          for (const bsolid::PointsKernel kernel : point_kernels()) {
            SCOPED_TRACE("kernel " + std::to_string(int(kernel)));
            const std::vector<Point> x = bsolid::evaluate_points(s, params, kernel);
            ASSERT_EQ(x.size(), params.size());
            for (std::size_t i = 0; i < params.size(); ++i) {
              const MaterialCoords& q = params[i];
              const std::string at = "at (" + std::to_string(q.u) + ", " + std::to_string(q.v) +
                                     ", " + std::to_string(q.w) + ")";
              ASSERT_EQ(x[i], s.evaluate(q.u, q.v, q.w)) << at;
              expect_near(x[i], naive_eval(s, q.u, q.v, q.w), tol, at);
            }
          }
        }
}

TEST(Solid, EvaluatePointsLargeLatticeMatchesEvaluate) {
  // A lattice larger than evaluate_points' cache slab (512 KB), so that points are visited out of
  // order (grouped by (w, v) cell) and their results scattered back, and an odd number of points.
  // Kernel (2, 2, 2) with v closed, as fitted muscles, and (3, 1, 2) non-uniform; identical values
  // to evaluate(), in input order. Points on every knot (also shifted by whole periods in closed
  // directions): with 44 and 43 uniform spans, (u - a) / h rounds below the span index at some
  // knots, which the span lookup must correct.
  std::mt19937_64 rng(59);
  const std::array<Dir, 3> shapes[] = {
      {Dir{2, 46, false, true}, Dir{2, 43, true, true}, Dir{2, 40, false, true}},
      {Dir{3, 36, false, false}, Dir{1, 44, true, false}, Dir{2, 38, false, true}}};
  for (const auto& dirs : shapes) {
    const BSplineSolid s = make_solid(dirs, rng);
    SCOPED_TRACE(describe(s));
    std::uniform_real_distribution<double> U(-0.25, 1.25);
    std::vector<MaterialCoords> params(30001);
    for (auto& q : params) q = MaterialCoords(U(rng), U(rng), U(rng));
    for (int d = 0; d < 3; ++d) {
      const KnotVector& kv = s.knots(d);
      for (int i = kv.degree; i <= kv.size(); ++i)
        for (double shift : {0.0, -1.0, 2.0}) {
          if (shift != 0 && !kv.periodic) continue;
          MaterialCoords q(U(rng), U(rng), U(rng));
          q[d] = kv.knots[i] + shift;
          params.push_back(q);
        }
    }
    if (params.size() % 2 == 0) params.emplace_back(U(rng), U(rng), U(rng));
    for (const bsolid::PointsKernel kernel : point_kernels()) {
      SCOPED_TRACE("kernel " + std::to_string(int(kernel)));
      const std::vector<Point> x = bsolid::evaluate_points(s, params, kernel);
      ASSERT_EQ(x.size(), params.size());
      for (std::size_t i = 0; i < params.size(); ++i)
        ASSERT_EQ(x[i], s.evaluate(params[i].u, params[i].v, params[i].w)) << i;
    }
  }
}

TEST(Solid, EvaluatePointsAvx2MatchesBaseline) {
  // The AVX2 kernels (one point per register) and the baseline ones (two points per SSE2
  // register) do the same operations in the same order: bit-identical results, for every degree
  // combination 1..3, open and closed, uniform and not, point counts not a multiple of 4 (the
  // padded lanes), parameters inside, outside, on the ends of the domain and on every knot.
  if (!bsolid::points_avx2_available()) GTEST_SKIP() << "no AVX2 on this CPU or build";
  std::mt19937_64 rng(60);
  std::uniform_real_distribution<double> U(-0.5, 1.5);
  int combo = 0;
  for (int pu = 1; pu <= 3; ++pu)
    for (int pv = 1; pv <= 3; ++pv)
      for (int pw = 1; pw <= 3; ++pw, ++combo) {
        const int p[3] = {pu, pv, pw};
        std::array<Dir, 3> dirs;
        for (int d = 0; d < 3; ++d)
          dirs[d] = Dir{p[d], p[d] + 3 + (combo + 2 * d) % 5, ((combo >> d) & 1) != 0,
                        ((combo + d) % 4) != 0};
        const BSplineSolid s = make_solid(dirs, rng);
        SCOPED_TRACE(describe(s));
        std::vector<MaterialCoords> params(200 + combo % 4);
        for (auto& q : params) q = MaterialCoords(U(rng), U(rng), U(rng));
        for (int c = 0; c < 8; ++c) params.emplace_back(c & 1, (c >> 1) & 1, (c >> 2) & 1);
        for (int d = 0; d < 3; ++d)  // every knot, where the span lookup corrects its guess
          for (int i = s.degree(d); i <= s.stored_count(d); ++i) {
            MaterialCoords q(U(rng), U(rng), U(rng));
            q[d] = s.knots(d).knots[i];
            params.push_back(q);
          }
        const std::vector<Point> a = bsolid::evaluate_points(s, params, bsolid::PointsKernel::avx2);
        const std::vector<Point> b =
            bsolid::evaluate_points(s, params, bsolid::PointsKernel::baseline);
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
      }
}

TEST(Solid, ClosedDirectionContinuousAcrossSeam) {
  // In a closed direction the left limit at the end of the domain (Eq. 2.5 / 2.7 with left-closed
  // spans, on the stored wrapped lattice) must equal the value and first derivatives at the start.
  // Rounding only: 1e-13 for values, 1e-12 S_d for derivatives.
  std::mt19937_64 rng(56);
  for (const auto& dirs : solid_family()) {
    const BSplineSolid s = make_solid(dirs, rng);
    SCOPED_TRACE(describe(s));
    double S[3];
    for (int d = 0; d < 3; ++d) S[d] = 2 * s.degree(d) / min_gap(s.knots(d));
    for (int d = 0; d < 3; ++d) {
      if (!s.closed(d)) continue;
      std::uniform_real_distribution<double> U(0, 1);
      for (int trial = 0; trial < 10; ++trial) {
        double end[3] = {U(rng), U(rng), U(rng)}, start[3] = {end[0], end[1], end[2]};
        end[d] = s.knots(d).upper();
        start[d] = s.knots(d).lower();
        std::array<bool, 3> left{false, false, false};
        left[d] = true;
        const auto D = s.derivatives(start[0], start[1], start[2]);
        expect_near(naive_eval(s, end[0], end[1], end[2], -1, left), D.x, 1e-13, "value");
        const Vector* got[3] = {&D.xu, &D.xv, &D.xw};
        for (int e = 0; e < 3; ++e) {
          // Degree 1 is only C^0: its own derivative jumps at the seam (as at any knot).
          if (e == d && s.degree(d) == 1) continue;
          expect_near(naive_eval(s, end[0], end[1], end[2], e, left), *got[e], 1e-12 * S[e],
                      "derivative " + std::to_string(e));
        }
        // And just either side of the seam, through the library alone: |x(1 - d) - x(0 + d)| is at
        // most 2 d max |x_d| <= 2 d S_d sqrt 3.
        const double delta = 1e-9;
        double a[3] = {start[0], start[1], start[2]}, b[3] = {start[0], start[1], start[2]};
        a[d] = s.knots(d).upper() - delta;
        b[d] = s.knots(d).lower() + delta;
        EXPECT_LE(glm::length(s.evaluate(a[0], a[1], a[2]) - s.evaluate(b[0], b[1], b[2])),
                  2 * delta * S[d] * std::sqrt(3.0) + 1e-14);
      }
    }
  }
}

TEST(Solid, SetControlPointMovesWrappedCopies) {
  std::mt19937_64 rng(57);
  // u open (4), v closed degree 2 (5 distinct, 7 stored), w closed degree 3 (6 distinct, 9 stored).
  BSplineSolid s =
      make_solid({Dir{2, 4, false, true}, Dir{2, 5, true, true}, Dir{3, 6, true, false}}, rng);
  const Point q(7, 8, 9);
  // (1, 0, 2): v index 0 has a copy at 5, w index 2 has one at 8: four stored points change.
  const std::vector<Point> before = s.control_points();
  s.set_control_point(1, 0, 2, q);
  int changed = 0;
  for (int k = 0; k < s.stored_count(2); ++k)
    for (int j = 0; j < s.stored_count(1); ++j)
      for (int i = 0; i < s.stored_count(0); ++i) {
        const bool target = i == 1 && (j == 0 || j == 5) && (k == 2 || k == 8);
        const Point expected = target ? q : before[s.index(i, j, k)];
        EXPECT_EQ(s.control_point(i, j, k), expected) << i << " " << j << " " << k;
        changed += s.control_point(i, j, k) != before[s.index(i, j, k)];
      }
  EXPECT_EQ(changed, 4);
  // A point without copies (v index 3 >= p, w index 4 >= p) changes alone.
  s.set_control_point(3, 3, 4, q);
  EXPECT_EQ(s.control_point(3, 3, 4), q);
  // The solid stays closed: seam continuity as above.
  for (double u : {0.2, 0.7}) {
    const Point a = naive_eval(s, u, s.knots(1).upper(), 0.4, -1, {false, true, false});
    expect_near(a, s.evaluate(u, 0.0, 0.4), 1e-13);
    const Point b = naive_eval(s, u, 0.6, s.knots(2).upper(), -1, {false, false, true});
    expect_near(b, s.evaluate(u, 0.6, 0.0), 1e-13);
  }
}

TEST(Solid, StoredCountAndDistinct) {
  // A closed direction stores its p wrapped copies after the distinct control points; an open one
  // stores exactly its distinct ones.
  std::mt19937_64 rng(61);
  const BSplineSolid s =
      make_solid({Dir{2, 4, false, true}, Dir{2, 5, true, true}, Dir{3, 6, true, false}}, rng);
  const int distinct[3] = {4, 5, 6};
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(s.distinct(d), distinct[d]) << d;
    EXPECT_EQ(s.stored_count(d) - s.distinct(d), s.closed(d) ? s.degree(d) : 0) << d;
    EXPECT_EQ(s.stored_count(d), s.knots(d).size()) << d;
  }
  EXPECT_EQ(s.control_points().size(), std::size_t(4) * 7 * 9);
  // The deprecated count(d) is stored_count(d), not distinct(d).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
  for (int d = 0; d < 3; ++d) EXPECT_EQ(s.count(d), s.stored_count(d)) << d;
#pragma GCC diagnostic pop
}

TEST(Solid, UniformParameters) {
  // a + (b - a) i / div is one multiplication and one division: within an ulp of i / div.
  const KnotVector open = bsolid::clamped_uniform_knots(5, 2),
                   closed = bsolid::periodic_uniform_knots(5, 2);
  const auto a = bsolid::uniform_parameters(open, 5);
  ASSERT_EQ(a.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(a[i], i / 4.0);
  }
  const auto b = bsolid::uniform_parameters(closed, 5, false);
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(b[i], i / 5.0);
  }
  const auto c = bsolid::uniform_parameters(closed, 5, true);
  EXPECT_DOUBLE_EQ(c.back(), 1.0);
  EXPECT_EQ(bsolid::uniform_parameters(open, 1), std::vector<double>{0.0});
}

TEST(Solid, ConstructionErrorsAndSize) {
  const KnotVector kv = bsolid::clamped_uniform_knots(3, 2);
  EXPECT_THROW(BSplineSolid({kv, kv, kv}, std::vector<Point>(26)), bsolid::Error);
  EXPECT_NO_THROW(BSplineSolid({kv, kv, kv}, std::vector<Point>(27)));
  EXPECT_THROW(
      BSplineSolid({kv, kv, KnotVector{2, {0, 0, 0, 1, 1}, false}}, std::vector<Point>(18)),
      bsolid::InvalidKnots);
  // model_size is the bounding-box diagonal of the control points.
  std::vector<Point> ctrl(27, Point(0.0));
  ctrl[5] = Point(3, 0, 0);
  ctrl[11] = Point(0, -4, 12);
  EXPECT_DOUBLE_EQ(BSplineSolid({kv, kv, kv}, ctrl).model_size(), 13.0);
}

}  // namespace
