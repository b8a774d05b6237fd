// Eq. 2 fitting (fit.hpp): TensorFit interpolates its samples at u_max for clamped and closed
// directions of degrees 1-4; it agrees with the sparse general path fit_scattered
// (fit_scattered.hpp) on the same square system; least squares reproduces a solid of the spline
// space; fit_solid reproduces CVSFs that the spline space contains; errors for impossible shapes.
#include <bsolid/fit.hpp>
#include <bsolid/fit_scattered.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using bsolid::BSplineSolid;
using bsolid::FitSpec;
using bsolid::KnotVector;
using bsolid::MaterialCoords;
using bsolid::Point;
using bsolid::TensorFit;

std::string describe(const FitSpec& s) {
  std::ostringstream r;
  for (int d = 0; d < 3; ++d)
    r << "p" << s.degrees[d] << (s.closed[d] ? "c" : "o") << s.counts[d] << " ";
  return r.str();
}

// Every combination of degrees 1-4 per direction, with the closed pattern cycling through all
// eight, and counts from p + 1 (the minimum) up.
std::vector<FitSpec> all_specs() {
  std::vector<FitSpec> out;
  int n = 0;
  for (int pu = 1; pu <= 4; ++pu)
    for (int pv = 1; pv <= 4; ++pv)
      for (int pw = 1; pw <= 4; ++pw)
        for (int pattern = 0; pattern < 8; ++pattern, ++n) {
          FitSpec s;
          s.degrees = {pu, pv, pw};
          s.closed = {(pattern & 1) != 0, (pattern & 2) != 0, (pattern & 4) != 0};
          for (int d = 0; d < 3; ++d) s.counts[d] = s.degrees[d] + 1 + (n + d) % 4;
          out.push_back(s);
        }
  return out;
}

std::vector<Point> random_points(std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Point> x(n);
  for (auto& q : x) q = Point(U(rng), U(rng), U(rng));
  return x;
}

double size_of(const std::vector<Point>& P) {
  Point lo = P[0], hi = P[0];
  for (const auto& q : P) lo = glm::min(lo, q), hi = glm::max(hi, q);
  return glm::length(hi - lo);
}

// The solid with these distinct control points (u fastest) in the spec's spline space, wrapped
// copies written out by hand.
BSplineSolid solid_from_distinct(const FitSpec& spec, const std::vector<Point>& q) {
  std::array<KnotVector, 3> kv;
  for (int d = 0; d < 3; ++d) kv[d] = bsolid::fit_knots(spec, d);
  const auto& m = spec.counts;
  std::vector<Point> ctrl;
  for (int k = 0; k < kv[2].size(); ++k)
    for (int j = 0; j < kv[1].size(); ++j)
      for (int i = 0; i < kv[0].size(); ++i)
        ctrl.push_back(q[(static_cast<std::size_t>(k % m[2]) * m[1] + j % m[1]) * m[0] + i % m[0]]);
  return BSplineSolid(kv, ctrl);
}

TEST(Fit, KnotsAndParameters) {
  // Clamped: u_max of every basis function; closed: the count maxima inside [0, 1), which for
  // uniform periodic knots are (i - p + (p + 1) / 2) / m (test_basis), so k / m (odd p) or
  // (k + 1/2) / m (even p), k = 0..m-1 (1e-14: Newton's rounding).
  for (int p = 1; p <= 4; ++p)
    for (int m = p + 1; m <= p + 6; ++m) {
      FitSpec spec{{m, m, m}, {p, p, p}, {false, true, false}};
      const KnotVector open = bsolid::fit_knots(spec, 0), closed = bsolid::fit_knots(spec, 1);
      EXPECT_FALSE(open.periodic);
      EXPECT_TRUE(closed.periodic);
      EXPECT_EQ(open.distinct(), m);
      EXPECT_EQ(closed.distinct(), m);
      const std::vector<double> uc = bsolid::collocation_parameters(closed);
      ASSERT_EQ(static_cast<int>(uc.size()), m) << "p " << p << " m " << m;
      for (int k = 0; k < m; ++k) {
        EXPECT_NEAR(uc[k], (k + (p % 2 ? 0.0 : 0.5)) / m, 1e-14);
      }
      const std::vector<double> uo = bsolid::collocation_parameters(open);
      EXPECT_EQ(uo, bsolid::basis_maxima(open));
      EXPECT_EQ(uo.front(), 0.0);
      EXPECT_EQ(uo.back(), 1.0);
    }
}

TEST(Fit, CollocationMatrixPeaksOnTheDiagonal) {
  // The unpivoted envelope LU relies on each row's largest entry sitting on the diagonal once the
  // closed columns are numbered from periodic_column_shift; and each row is a partition of unity
  // (p + 1 values: 1e-15).
  for (int p = 1; p <= 4; ++p)
    for (int m = p + 1; m <= p + 6; ++m)
      for (bool closed : {false, true}) {
        const FitSpec spec{{m, m, m}, {p, p, p}, {closed, closed, closed}};
        const KnotVector kv = bsolid::fit_knots(spec, 0);
        const std::vector<double> u = bsolid::collocation_parameters(kv);
        const int shift = closed ? bsolid::periodic_column_shift(kv, u[0]) : 0;
        const auto e = bsolid::collocation_entries(kv, u, shift);
        std::vector<std::vector<double>> A(m, std::vector<double>(m, 0.0));
        for (const auto& x : e) {
          ASSERT_GE(x.col, 0);
          ASSERT_LT(x.col, m);
          A[x.row][x.col] += x.value;
        }
        for (int r = 0; r < m; ++r) {
          double sum = 0;
          for (int c = 0; c < m; ++c) sum += A[r][c];
          EXPECT_NEAR(sum, 1.0, 1e-15);
          for (int c = 0; c < m; ++c) {
            EXPECT_LE(A[r][c], A[r][r]) << "p " << p << " m " << m << " row " << r;
          }
        }
      }
}

TEST(Fit, TensorFitInterpolatesAtMaxima) {
  // x(u_max_i, v_max_j, w_max_k) = sample ijk. The 1-D collocation matrices are well conditioned
  // (2-norm condition numbers at most ~12 for degrees 1-4 and these counts), so the control points
  // carry a few 1e-16 of error and the evaluation adds as much: 1e-10 of the model size leaves a
  // wide margin.
  std::mt19937_64 rng(61);
  for (const FitSpec& spec : all_specs()) {
    SCOPED_TRACE(describe(spec));
    const TensorFit fit(spec);
    const std::vector<Point> x = random_points(fit.sample_count(), rng);
    const BSplineSolid s = fit.solve(x);
    for (int d = 0; d < 3; ++d) {
      ASSERT_EQ(s.distinct(d), spec.counts[d]);
      ASSERT_EQ(s.closed(d), spec.closed[d]);
      ASSERT_EQ(s.degree(d), spec.degrees[d]);
      ASSERT_EQ(static_cast<int>(fit.parameters(d).size()), spec.counts[d]);
    }
    const double tol = 1e-10 * size_of(x);
    const auto& pu = fit.parameters(0);
    const auto& pv = fit.parameters(1);
    const auto& pw = fit.parameters(2);
    for (int k = 0; k < spec.counts[2]; ++k)
      for (int j = 0; j < spec.counts[1]; ++j)
        for (int i = 0; i < spec.counts[0]; ++i) {
          const Point y = s.evaluate(pu[i], pv[j], pw[k]);
          const Point& want =
              x[(static_cast<std::size_t>(k) * spec.counts[1] + j) * spec.counts[0] + i];
          ASSERT_NEAR(glm::length(y - want), 0.0, tol) << i << " " << j << " " << k;
        }
  }
}

TEST(Fit, TensorFitAgreesWithScattered) {
  // The same square system B q = x solved two ways: three 1-D envelope LUs versus one sparse LU
  // of the full tensor matrix. Both are backward stable on a well-conditioned B: 1e-10 of the
  // control points' size.
  std::mt19937_64 rng(62);
  const auto specs = all_specs();
  for (std::size_t n = 0; n < specs.size(); n += 3) {
    const FitSpec& spec = specs[n];
    SCOPED_TRACE(describe(spec));
    const TensorFit fit(spec);
    const std::vector<Point> x = random_points(fit.sample_count(), rng);
    std::vector<MaterialCoords> params;
    for (double w : fit.parameters(2))
      for (double v : fit.parameters(1))
        for (double u : fit.parameters(0)) params.emplace_back(u, v, w);
    const BSplineSolid a = fit.solve(x);
    const BSplineSolid b = bsolid::fit_scattered(spec, params, x);
    ASSERT_EQ(a.control_points().size(), b.control_points().size());
    const double tol = 1e-10 * std::max(1.0, a.model_size());
    for (std::size_t i = 0; i < a.control_points().size(); ++i)
      ASSERT_NEAR(glm::length(a.control_points()[i] - b.control_points()[i]), 0.0, tol) << i;
  }
}

TEST(Fit, ScatteredClosedParametersWrap) {
  // A closed direction is periodic: material coordinates a whole period away are the same point of
  // the solid, so they must give the same fit (the solid itself wraps them).
  std::mt19937_64 rng(63);
  const FitSpec spec{{3, 6, 4}, {2, 3, 2}, {false, true, true}};
  const TensorFit fit(spec);
  const std::vector<Point> x = random_points(fit.sample_count(), rng);
  std::vector<MaterialCoords> params, shifted;
  for (double w : fit.parameters(2))
    for (double v : fit.parameters(1))
      for (double u : fit.parameters(0)) {
        params.emplace_back(u, v, w);
        shifted.emplace_back(u, v < 0.5 ? v + 1.0 : v - 2.0, w + 3.0);
      }
  const BSplineSolid a = bsolid::fit_scattered(spec, params, x);
  const BSplineSolid b = bsolid::fit_scattered(spec, shifted, x);
  for (std::size_t i = 0; i < a.control_points().size(); ++i)
    EXPECT_NEAR(glm::length(a.control_points()[i] - b.control_points()[i]), 0.0,
                1e-10 * a.model_size())
        << i;
  // And the fitted solid passes through the points at the shifted coordinates too.
  for (std::size_t i = 0; i < x.size(); ++i)
    EXPECT_NEAR(glm::length(b.evaluate(shifted[i].u, shifted[i].v, shifted[i].w) - x[i]), 0.0,
                1e-10 * size_of(x));
}

TEST(Fit, LeastSquaresReproducesSplineSpace) {
  // Samples of a solid S of the spline space at more material coordinates than control points: the
  // least-squares solution is S itself (zero residual), to rounding amplified by the condition of
  // B (below ~1e2 here): 1e-10 of the size.
  std::mt19937_64 rng(64);
  for (const FitSpec& spec : {FitSpec{{4, 8, 5}, {1, 2, 2}, {false, true, false}},
                              FitSpec{{5, 5, 6}, {3, 2, 4}, {true, false, true}},
                              FitSpec{{4, 4, 4}, {2, 3, 1}, {false, false, false}}}) {
    SCOPED_TRACE(describe(spec));
    const std::size_t cols =
        static_cast<std::size_t>(spec.counts[0]) * spec.counts[1] * spec.counts[2];
    const std::vector<Point> q = random_points(cols, rng);
    const BSplineSolid S = solid_from_distinct(spec, q);
    // A jittered grid of 2m + 1 coordinates per direction: every basis function is sampled.
    std::uniform_real_distribution<double> J(-0.2, 0.2);
    std::vector<MaterialCoords> params;
    std::vector<Point> x;
    const int n0 = 2 * spec.counts[0] + 1, n1 = 2 * spec.counts[1] + 1, n2 = 2 * spec.counts[2] + 1;
    for (int k = 0; k < n2; ++k)
      for (int j = 0; j < n1; ++j)
        for (int i = 0; i < n0; ++i) {
          const MaterialCoords p(std::clamp((i + J(rng)) / (n0 - 1), 0.0, 1.0),
                                 std::clamp((j + J(rng)) / (n1 - 1), 0.0, 1.0),
                                 std::clamp((k + J(rng)) / (n2 - 1), 0.0, 1.0));
          params.push_back(p);
          x.push_back(S.evaluate(p.u, p.v, p.w));
        }
    ASSERT_GT(params.size(), cols);
    const BSplineSolid F = bsolid::fit_scattered(spec, params, x);
    const double tol = 1e-10 * S.model_size();
    ASSERT_EQ(F.control_points().size(), S.control_points().size());
    for (std::size_t i = 0; i < S.control_points().size(); ++i)
      EXPECT_NEAR(glm::length(F.control_points()[i] - S.control_points()[i]), 0.0, tol) << i;
  }
}

TEST(Fit, TooFewControlPointsThrow) {
  for (int p = 1; p <= 4; ++p)
    for (int d = 0; d < 3; ++d)
      for (bool closed : {false, true}) {
        FitSpec spec{{p + 1, p + 1, p + 1}, {p, p, p}, {closed, closed, closed}};
        EXPECT_NO_THROW(TensorFit{spec});
        spec.counts[d] = p;
        try {
          const TensorFit fit(spec);
          ADD_FAILURE() << "no exception for " << describe(spec);
        } catch (const bsolid::Error& e) {
          // The message names the direction.
          EXPECT_NE(
              std::string(e.what()).find(std::string("direction ") + bsolid::direction_name(d)),
              std::string::npos)
              << e.what();
        }
        EXPECT_THROW(bsolid::fit_scattered(spec, {}, {}), bsolid::Error);
      }
  // Degree 0 and a degree above the buffers.
  EXPECT_THROW(TensorFit(FitSpec{{4, 4, 4}, {0, 1, 1}, {false, false, false}}), bsolid::Error);
  EXPECT_THROW(
      TensorFit(FitSpec{{40, 4, 4}, {bsolid::kMaxDegree + 1, 1, 1}, {false, false, false}}),
      bsolid::Error);
  // Fewer samples than control points, mismatched sizes, a wrong sample count for TensorFit.
  const FitSpec spec{{3, 3, 3}, {1, 1, 1}, {false, false, false}};
  const std::vector<Point> few(20, Point(0.0)), many(27, Point(0.0)), more(28, Point(0.0));
  const std::vector<MaterialCoords> at_few(20), at_many(27), at_more(28);  // all (0, 0, 0)
  EXPECT_THROW(bsolid::fit_scattered(spec, at_few, few), bsolid::Error);
  EXPECT_THROW(bsolid::fit_scattered(spec, at_many, more), bsolid::Error);
  std::vector<Point> wrong(26);
  EXPECT_THROW(TensorFit(spec).solve(wrong), bsolid::Error);
  // A rank-deficient scattered system (every sample at one material point) is singular.
  EXPECT_THROW(bsolid::fit_scattered(spec, at_many, many), bsolid::SingularSystem);
  EXPECT_THROW(bsolid::fit_scattered(spec, at_more, more), bsolid::SingularSystem);
}

// ---- fit_solid on CVSFs the spline space contains ----

// A polynomial map of degree <= (2, 3, 1) in (u, v, w), no closed direction.
struct PolynomialCvsf {
  Point operator()(double u, double v, double w) const {
    return Point(1 + 2 * u - u * u * v, 3 * v + 0.5 * u * v * v * v - w,
                 4 * w + u * u * w + v * v * w);
  }
  bsolid::Axes3 closed() const { return {false, false, false}; }
};

// A solid of the spline space sampled as a CVSF, with its closed directions.
struct SolidCvsf {
  BSplineSolid s;
  Point operator()(double u, double v, double w) const { return s.evaluate(u, v, w); }
  bsolid::Axes3 closed() const { return {s.closed(0), s.closed(1), s.closed(2)}; }
};

TEST(Fit, FitSolidReproducesPolynomialCvsf) {
  // The clamped spline space of degree (pu, pv, pw) >= (2, 3, 1) contains the polynomial, and the
  // interpolant at u_max is unique, so the fit is the polynomial everywhere (not only at the
  // samples): 1e-10 of the size.
  const PolynomialCvsf f;
  std::mt19937_64 rng(65);
  std::uniform_real_distribution<double> U(0, 1);
  for (const auto& shape :
       {bsolid::SolidShape{{3, 4, 2}, {2, 3, 1}}, bsolid::SolidShape{{5, 6, 4}, {2, 3, 1}},
        bsolid::SolidShape{{6, 5, 5}, {3, 4, 2}}}) {
    const BSplineSolid s = bsolid::fit_solid(f, shape, bsolid::CvsfSampling::AtMaxima);
    const double tol = 1e-10 * s.model_size();
    for (int t = 0; t < 200; ++t) {
      const double u = U(rng), v = U(rng), w = U(rng);
      EXPECT_NEAR(glm::length(s.evaluate(u, v, w) - f(u, v, w)), 0.0, tol);
    }
  }
  // Uniform sampling (the paper's Stage 3) pairs f(i / (m - 1)) with u_max, which differ unless the
  // degree is 1 (u_max = knots = i / (m - 1)): a trilinear map is then reproduced exactly.
  struct Trilinear {
    Point operator()(double u, double v, double w) const {
      return Point(u + 0.2 * v * w, v - 0.3 * u * w, w + 0.5 * u * v * w);
    }
    bsolid::Axes3 closed() const { return {false, false, false}; }
  } g;
  const BSplineSolid s = bsolid::fit_solid(g, bsolid::SolidShape{{3, 5, 4}, {1, 1, 1}});
  for (int t = 0; t < 100; ++t) {
    const double u = U(rng), v = U(rng), w = U(rng);
    EXPECT_NEAR(glm::length(s.evaluate(u, v, w) - g(u, v, w)), 0.0, 1e-12);
  }
  // Whereas a quadratic fit of the polynomial from uniform samples is not the polynomial (the test
  // above would catch sampling at the wrong place).
  const BSplineSolid q = bsolid::fit_solid(f, bsolid::SolidShape{{5, 6, 4}, {2, 3, 1}});
  double worst = 0;
  for (int t = 0; t < 100; ++t) {
    const double u = U(rng), v = U(rng), w = U(rng);
    worst = std::max(worst, glm::length(q.evaluate(u, v, w) - f(u, v, w)));
  }
  EXPECT_GT(worst, 1e-6);
}

TEST(Fit, FitSolidReproducesSplineCvsf) {
  // A CVSF that is itself a solid of the spline space, closed directions included: sampled at u_max
  // the fit returns its control points. With uniform sampling the samples land on u_max too when
  // open directions have degree 1 (u_max = i / (m - 1)) and closed ones odd degree (u_max = k / m).
  // 1e-10 of the size.
  std::mt19937_64 rng(66);
  struct Case {
    FitSpec spec;
    bool uniform_too;
  };
  for (const Case& c : {Case{{{4, 8, 5}, {2, 3, 2}, {false, true, false}}, false},
                        Case{{{5, 6, 7}, {3, 1, 1}, {true, false, true}}, true},
                        Case{{{5, 6, 7}, {3, 1, 2}, {true, false, true}}, false},
                        Case{{{6, 5, 4}, {4, 2, 3}, {true, true, true}}, false},
                        Case{{{3, 7, 4}, {1, 1, 1}, {false, true, false}}, true}}) {
    SCOPED_TRACE(describe(c.spec));
    const std::size_t cols =
        static_cast<std::size_t>(c.spec.counts[0]) * c.spec.counts[1] * c.spec.counts[2];
    const SolidCvsf f{solid_from_distinct(c.spec, random_points(cols, rng))};
    const bsolid::SolidShape shape{c.spec.counts, c.spec.degrees};
    const double tol = 1e-10 * f.s.model_size();
    for (auto sampling : {bsolid::CvsfSampling::AtMaxima, bsolid::CvsfSampling::Uniform}) {
      if (sampling == bsolid::CvsfSampling::Uniform && !c.uniform_too) continue;
      const BSplineSolid s = bsolid::fit_solid(f, shape, sampling);
      ASSERT_EQ(s.control_points().size(), f.s.control_points().size());
      for (std::size_t i = 0; i < s.control_points().size(); ++i)
        ASSERT_NEAR(glm::length(s.control_points()[i] - f.s.control_points()[i]), 0.0, tol) << i;
    }
  }
}

}  // namespace

namespace {

// A tube about z (closed in v): radius 1 + u, height w; `hole` returns NaN at one material point,
// `slip` opens the seam by turning v = 1 a little past v = 0.
struct Tube {
  enum Fault { None, Hole, Slip } fault = None;
  Point operator()(double u, double v, double w) const {
    if (fault == Hole && u == 1 && w == 0) return Point(std::nan(""), 0, 0);
    const double t = 2 * 3.141592653589793 * v * (fault == Slip ? 1.01 : 1.0);
    return Point((1 + u) * std::cos(t), (1 + u) * std::sin(t), 3 * w);
  }
  bsolid::Axes3 closed() const { return {false, true, false}; }
};

TEST(Fit, FitSolidRefusesBrokenCvsfs) {
  const bsolid::SolidShape shape{{3, 8, 4}, {1, 2, 2}};
  const BSplineSolid ok = bsolid::fit_solid(Tube{}, shape);  // closes to rounding (~1e-16)
  EXPECT_GT(ok.model_size(), 0);
  try {
    bsolid::fit_solid(Tube{Tube::Hole}, shape);
    ADD_FAILURE() << "a NaN sample was fitted";
  } catch (const bsolid::Error& e) {
    // The first non-finite sample: u = 1 (the last of 3), v = 0, w = 0.
    EXPECT_NE(std::string(e.what()).find("non-finite point at (u, v, w) = (1, 0, 0)"),
              std::string::npos)
        << e.what();
  }
  try {
    bsolid::fit_solid(Tube{Tube::Slip}, shape);
    ADD_FAILURE() << "a seam that does not close was fitted";
  } catch (const bsolid::Error& e) {
    // The seam opens by 2 pi 0.01 (1 + u), widest at u = 1: 0.126.
    EXPECT_NE(std::string(e.what()).find("closed in v but does not close"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("(u, v, w) = (1, 0,"), std::string::npos) << e.what();
  }
}

}  // namespace
