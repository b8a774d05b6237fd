// EnvelopeLU (envelope_lu.hpp) against Eigen's dense partial-pivoting LU on random banded and
// cyclic-banded diagonally dominant matrices, several right-hand sides with a row stride; and the
// SingularSystem report.
#include <bsolid/envelope_lu.hpp>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

namespace {

using bsolid::EnvelopeLU;

struct Problem {
  std::vector<EnvelopeLU::Entry> entries;
  Eigen::MatrixXd dense;
};

// Band lower/upper widths kl, ku; cyclic wraps the band around the corners. Off-diagonal entries in
// [-1, 1], diagonal = 1 + sum of |off-diagonal| of its row (strictly diagonally dominant, so the
// unpivoted LU exists and is stable, and the condition number stays small).
Problem random_banded(int n, int kl, int ku, bool cyclic, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  Problem P{{}, Eigen::MatrixXd::Zero(n, n)};
  for (int i = 0; i < n; ++i) {
    double off = 0;
    for (int k = -kl; k <= ku; ++k) {
      if (k == 0) continue;
      int j = i + k;
      if (cyclic) j = (j + n) % n;
      if (j < 0 || j >= n) continue;
      const double v = U(rng);
      P.dense(i, j) += v;
      off += std::abs(v);
    }
    P.dense(i, i) = 1.0 + off;
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (P.dense(i, j) != 0.0) P.entries.push_back({i, j, P.dense(i, j)});
    }
  std::shuffle(P.entries.begin(), P.entries.end(), rng);  // order must not matter
  return P;
}

void check_against_eigen(const Problem& P, int nrhs, int stride, std::mt19937_64& rng) {
  const int n = static_cast<int>(P.dense.rows());
  const EnvelopeLU lu(n, P.entries, "test");
  ASSERT_EQ(lu.size(), n);
  std::uniform_real_distribution<double> U(-1, 1);
  Eigen::MatrixXd B(n, nrhs);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < nrhs; ++k) B(i, k) = U(rng);
  // Rows of width nrhs at a stride of `stride` doubles; the padding holds a sentinel that must
  // survive untouched.
  const double sentinel = -777.25;
  std::vector<double> data(static_cast<std::size_t>(n) * stride, sentinel);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < nrhs; ++k) data[i * stride + k] = B(i, k);
  lu.solve_in_place(data.data(), stride, nrhs);
  const Eigen::MatrixXd X = P.dense.partialPivLu().solve(B);
  // Both solvers are backward stable; with this diagonal dominance ||A^-1||_inf <= 1 and ||A||_inf
  // <= 14, so the forward error is a few hundred eps for n up to 200: 1e-12 relative to the
  // solution's size.
  const double scale = X.cwiseAbs().maxCoeff();
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < nrhs; ++k) {
      EXPECT_NEAR(data[i * stride + k], X(i, k), 1e-12 * scale);
    }
    for (int k = nrhs; k < stride; ++k) {
      EXPECT_EQ(data[i * stride + k], sentinel);
    }
  }
  // The residual A x - b in the same layout, independently of Eigen's solution.
  Eigen::MatrixXd Xe(n, nrhs);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < nrhs; ++k) Xe(i, k) = data[i * stride + k];
  EXPECT_LE((P.dense * Xe - B).cwiseAbs().maxCoeff(),
            1e-12 * P.dense.cwiseAbs().maxCoeff() * scale);
}

TEST(EnvelopeLU, BandedAgainstEigen) {
  std::mt19937_64 rng(21);
  for (int n : {1, 2, 5, 17, 120})
    for (int kl : {0, 1, 2, 4})
      for (int ku : {0, 1, 3}) {
        SCOPED_TRACE("n " + std::to_string(n) + " kl " + std::to_string(kl) + " ku " +
                     std::to_string(ku));
        const Problem P = random_banded(n, kl, ku, false, rng);
        check_against_eigen(P, 1, 1, rng);
        check_against_eigen(P, 3, 3, rng);  // the layout of a vector of glm::dvec3
        check_against_eigen(P, 7, 11, rng);
        // A banded matrix keeps its band: at most n (kl + ku + 1) stored entries.
        EXPECT_LE(EnvelopeLU(n, P.entries).stored_entries(),
                  static_cast<std::size_t>(n) * (kl + ku + 1));
      }
}

TEST(EnvelopeLU, CyclicBandedAgainstEigen) {
  std::mt19937_64 rng(22);
  for (int n : {6, 9, 40, 200})
    for (int bw : {1, 2, 3}) {
      SCOPED_TRACE("n " + std::to_string(n) + " bandwidth " + std::to_string(bw));
      const Problem P = random_banded(n, bw, bw, true, rng);
      check_against_eigen(P, 1, 1, rng);
      check_against_eigen(P, 3, 3, rng);
      check_against_eigen(P, 5, 9, rng);
      // The corners add only the last bw rows of L and columns of U: O(n p), not O(n^2).
      EXPECT_LE(EnvelopeLU(n, P.entries).stored_entries(),
                static_cast<std::size_t>(n) * (2 * bw + 1) + 2 * static_cast<std::size_t>(bw) * n);
    }
}

TEST(EnvelopeLU, DuplicatesAreSummed) {
  // [[4, 1], [1, 3]] with the (0, 0) entry given as 1 + 3 and (1, 0) as 0.25 + 0.75.
  const std::vector<EnvelopeLU::Entry> e{{0, 0, 1}, {0, 1, 1}, {1, 0, 0.25},
                                         {0, 0, 3}, {1, 1, 3}, {1, 0, 0.75}};
  const EnvelopeLU lu(2, e);
  // Solution of [[4, 1], [1, 3]] x = (1, 2): x = (1/11, 7/11) by Cramer's rule; a handful of
  // roundings.
  const std::vector<double> x = lu.solve({1, 2});
  EXPECT_NEAR(x[0], 1.0 / 11, 1e-15);
  EXPECT_NEAR(x[1], 7.0 / 11, 1e-15);
}

TEST(EnvelopeLU, SingularSystemThrows) {
  // Rows 0 and 1 proportional: the second pivot is 4 - 2 * 2 = 0 exactly.
  const std::vector<EnvelopeLU::Entry> e{{0, 0, 1}, {0, 1, 2}, {1, 0, 2}, {1, 1, 4}, {2, 2, 1}};
  try {
    EnvelopeLU lu(3, e, "my little system");
    FAIL() << "no exception";
  } catch (const bsolid::SingularSystem& ex) {
    EXPECT_NE(std::string(ex.what()).find("my little system"), std::string::npos) << ex.what();
  }
  // A zero row.
  EXPECT_THROW(EnvelopeLU(3, {{0, 0, 1}, {1, 1, 1}, {1, 2, 0.0}, {2, 1, 0.0}}),
               bsolid::SingularSystem);
  // A random banded matrix whose last row is the sum of the two before: singular up to rounding
  // (a pivot of order n eps times the entries, far below the 1e-13 relative threshold).
  std::mt19937_64 rng(23);
  Problem P = random_banded(30, 2, 2, false, rng);
  Eigen::MatrixXd A = P.dense;
  A.row(29) = A.row(28) + A.row(27);
  std::vector<EnvelopeLU::Entry> es;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) {
      if (A(i, j) != 0.0) es.push_back({i, j, A(i, j)});
    }
  EXPECT_THROW(EnvelopeLU(30, es), bsolid::SingularSystem);
  // A singular matrix is one that Eigen also finds rank deficient (sanity of the construction).
  EXPECT_LT(A.fullPivLu().rank(), 30);
}

}  // namespace
