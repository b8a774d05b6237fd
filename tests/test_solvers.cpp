// The core's solvers (detail/sparse_lu.hpp, sparse_ldlt.hpp, symmetric_eigen3.hpp): the sparse LU,
// the sparse LDL^T (with and without a rank-one term) and the 3 x 3 symmetric eigen decomposition
// behind which the headers keep Eigen's solvers. References: systems built from a chosen solution
// (B = A X, so X is known exactly) and an eigen decomposition built from a chosen rotation. The
// header-only form (this file) and the compiled form (solvers/compiled_form.cpp,
// bsolid::core_compiled) run in one program and must agree bit for bit, evaluate_points too.
#include <bsolid/detail/sparse_ldlt.hpp>
#include <bsolid/detail/sparse_lu.hpp>
#include <bsolid/detail/symmetric_eigen3.hpp>
#include <bsolid/fit.hpp>

#include "solvers/compiled_form.hpp"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

using bsolid::detail::DenseColumns;
using bsolid::detail::Ordering;
using bsolid::detail::SparseEntry;

// The dense product A X of the n x n matrix given by `entries` (duplicates summed).
DenseColumns multiply(int n, const std::vector<SparseEntry>& entries, const DenseColumns& X) {
  DenseColumns B(n, X.cols());
  for (const SparseEntry& e : entries)
    for (int c = 0; c < X.cols(); ++c) B(e.row(), c) += e.value() * X(e.col(), c);
  return B;
}

DenseColumns known_solution(int n, int cols) {
  DenseColumns X(n, cols);
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < n; ++r) X(r, c) = std::sin(1.0 + r + 7.0 * c) * (c + 1);
  return X;
}

double max_difference(const DenseColumns& a, const DenseColumns& b) {
  double worst = 0;
  for (int c = 0; c < a.cols(); ++c)
    for (int r = 0; r < a.rows(); ++r) worst = std::max(worst, std::abs(a(r, c) - b(r, c)));
  return worst;
}

// A non-symmetric, diagonally dominant sparse matrix; its (0, 0) entry is given as two entries
// that must be summed.
std::vector<SparseEntry> unsymmetric(int n) {
  std::vector<SparseEntry> e;
  for (int i = 0; i < n; ++i) {
    e.emplace_back(i, i, 4.0 + 0.1 * i);
    if (i + 1 < n) e.emplace_back(i, i + 1, -1.0);
    if (i >= 2) e.emplace_back(i, i - 2, 0.5 + 0.01 * i);
  }
  e.emplace_back(0, 0, 1.5);
  return e;
}

// Symmetric positive definite: the second-difference matrix plus 0.01 I, lower triangle and, when
// `both`, the upper one as well.
std::vector<SparseEntry> second_difference(int n, bool both) {
  std::vector<SparseEntry> e;
  for (int i = 0; i < n; ++i) {
    e.emplace_back(i, i, 2.01);
    if (i + 1 < n) {
      e.emplace_back(i + 1, i, -1.0);
      if (both) e.emplace_back(i, i + 1, -1.0);
    }
  }
  return e;
}

TEST(Solvers, SparseLuSolvesAndSumsDuplicates) {
  const int n = 40;
  const auto A = unsymmetric(n);
  const DenseColumns X = known_solution(n, 2), B = multiply(n, A, X);
  DenseColumns x;
  ASSERT_TRUE(bsolid::detail::sparse_lu_solve(n, A, B, x));
  ASSERT_EQ(x.rows(), n);
  ASSERT_EQ(x.cols(), 2);
  // Condition number below 10 (diagonally dominant by 2): the error stays near rounding.
  EXPECT_LT(max_difference(x, X), 1e-13);
}

TEST(Solvers, SparseLuReportsSingular) {
  std::vector<SparseEntry> A{{0, 0, 1.0}, {1, 0, 2.0}, {2, 2, 3.0}};  // row and column 1 empty
  DenseColumns B(3, 1), x;
  B(0, 0) = 1;
  EXPECT_FALSE(bsolid::detail::sparse_lu_solve(3, A, B, x));
}

TEST(Solvers, SparseLdltReadsTheLowerTriangleInEitherOrdering) {
  const int n = 60;
  const auto lower = second_difference(n, false), full = second_difference(n, true);
  const DenseColumns X = known_solution(n, 3), B = multiply(n, full, X);
  for (const Ordering ordering : {Ordering::Natural, Ordering::Amd})
    for (const auto* entries : {&lower, &full}) {
      DenseColumns x;
      ASSERT_TRUE(bsolid::detail::sparse_ldlt_solve(n, *entries, B, x, ordering, true));
      // Condition number about 400 (eigenvalues 0.01 to 4.01): 1e-11 is rounding times 100.
      EXPECT_LT(max_difference(x, X), 1e-11);
    }
}

TEST(Solvers, SparseLdltPositivePivotsRefusesAnIndefiniteMatrix) {
  const std::vector<SparseEntry> A{{0, 0, 1.0}, {1, 1, -2.0}};
  DenseColumns B(2, 1), x;
  B(0, 0) = 1, B(1, 0) = 4;
  EXPECT_FALSE(bsolid::detail::sparse_ldlt_solve(2, A, B, x, Ordering::Natural, true));
  ASSERT_TRUE(bsolid::detail::sparse_ldlt_solve(2, A, B, x, Ordering::Natural, false));
  EXPECT_DOUBLE_EQ(x(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(x(1, 0), -2.0);
}

TEST(Solvers, RankOneTermByShermanMorrison) {
  const int n = 50;
  const auto full = second_difference(n, true);
  std::vector<double> u(n), xs(n), b(n, 0.0);
  for (int i = 0; i < n; ++i) u[i] = 0.3 * std::cos(0.2 * i), xs[i] = std::sin(0.5 * i);
  // b = (A + u u^T) xs.
  double uxs = 0;
  for (int i = 0; i < n; ++i) uxs += u[i] * xs[i];
  for (const SparseEntry& e : full) b[e.row()] += e.value() * xs[e.col()];
  for (int i = 0; i < n; ++i) b[i] += u[i] * uxs;
  std::vector<double> x;
  ASSERT_TRUE(bsolid::detail::sparse_ldlt_solve_rank_one(n, second_difference(n, false), b, u, x));
  ASSERT_EQ(x.size(), std::size_t(n));
  for (int i = 0; i < n; ++i) EXPECT_NEAR(x[i], xs[i], 1e-11) << i;  // as the LDL^T test
}

TEST(Solvers, SymmetricEigen3OfAChosenRotation) {
  const glm::dmat3 R(glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(glm::dvec3(1, -2, 0.5))));
  const glm::dmat3 A = R *
                       glm::dmat3(glm::dvec3(3, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 2)) *
                       glm::transpose(R);
  glm::dvec3 values;
  glm::dmat3 vectors;
  bsolid::detail::symmetric_eigen3(A, values, vectors);
  // Ascending 1, 2, 3, and eigenvector i along R's column for that value (up to sign).
  const int column_of[3] = {1, 2, 0};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(values[i], i + 1.0, 1e-14);  // a few ulps of the largest eigenvalue
    EXPECT_NEAR(std::abs(glm::dot(vectors[i], R[column_of[i]])), 1.0, 1e-14);
    EXPECT_NEAR(glm::length(A * vectors[i] - values[i] * vectors[i]), 0.0, 1e-14);
  }
}

TEST(Solvers, SymmetricEigen3WithARepeatedEigenvalue) {
  const glm::dmat3 A(glm::dvec3(2, 0, 0), glm::dvec3(0, 5, 0), glm::dvec3(0, 0, 2));
  glm::dvec3 values;
  glm::dmat3 vectors;
  bsolid::detail::symmetric_eigen3(A, values, vectors);
  EXPECT_DOUBLE_EQ(values[0], 2.0);
  EXPECT_DOUBLE_EQ(values[1], 2.0);
  EXPECT_DOUBLE_EQ(values[2], 5.0);
  EXPECT_NEAR(std::abs(vectors[2].y), 1.0, 1e-15);
  // Any orthonormal pair spans the repeated eigenspace: orthogonal to e_y and to each other.
  EXPECT_NEAR(glm::dot(vectors[0], vectors[1]), 0.0, 1e-15);
  EXPECT_NEAR(vectors[0].y, 0.0, 1e-15);
  EXPECT_NEAR(vectors[1].y, 0.0, 1e-15);
}

// The header-only and compiled forms run the same code on the same data: identical bits.
TEST(Solvers, HeaderOnlyAndCompiledFormsAgreeBitForBit) {
  const int n = 40;
  const auto A = unsymmetric(n), S = second_difference(n, false);
  const DenseColumns B = multiply(n, A, known_solution(n, 2));
  DenseColumns h, c;
  ASSERT_TRUE(bsolid::detail::sparse_lu_solve(n, A, B, h));
  ASSERT_TRUE(solvers_test::compiled_lu(n, A, B, c));
  EXPECT_EQ(max_difference(h, c), 0.0);
  for (const bool natural : {true, false}) {
    ASSERT_TRUE(
        bsolid::detail::sparse_ldlt_solve(n, S, B, h, natural ? Ordering::Natural : Ordering::Amd));
    ASSERT_TRUE(solvers_test::compiled_ldlt(n, S, B, c, natural));
    EXPECT_EQ(max_difference(h, c), 0.0);
  }
  const glm::dmat3 M(glm::dvec3(4, 1, 0.5), glm::dvec3(1, 3, -0.2), glm::dvec3(0.5, -0.2, 1));
  glm::dvec3 vh, vc;
  glm::dmat3 Eh, Ec;
  bsolid::detail::symmetric_eigen3(M, vh, Eh);
  solvers_test::compiled_eigen3(M, vc, Ec);
  EXPECT_EQ(vh, vc);
  EXPECT_EQ(Eh, Ec);
}

// evaluate_points is the other function the compiled core defines: its kernels (degrees 1-3 and
// the general path, here degrees 2, 3 and 4) give the same bits in both forms.
TEST(Solvers, HeaderOnlyAndCompiledEvaluatePointsAgreeBitForBit) {
  struct Tube {  // closed in v, far from the origin
    bsolid::Axes3 closed() const { return {false, true, false}; }
    bsolid::Point operator()(double u, double v, double w) const {
      const double t = 2 * std::numbers::pi * v;
      return {300 + (1 + u) * std::cos(t), -120 + (2 + u) * std::sin(t), 800 + 40 * w + u * w};
    }
  };
  const bsolid::BSplineSolid solid =
      bsolid::fit_solid(Tube{}, bsolid::SolidShape{{5, 8, 6}, {2, 3, 4}});
  std::vector<bsolid::MaterialCoords> params;
  for (int i = 0; i < 1000; ++i)
    params.emplace_back(std::fmod(0.618 * i, 1.0), std::fmod(0.414 * i, 1.0),
                        std::fmod(0.732 * i, 1.0));
  const auto h = bsolid::evaluate_points(solid, params);
  const auto c = solvers_test::compiled_evaluate_points(solid, params);
  ASSERT_EQ(h.size(), c.size());
  for (std::size_t i = 0; i < h.size(); ++i) ASSERT_EQ(h[i], c[i]) << i;
}

}  // namespace
