#pragma once
// Definitions of detail/solvers.hpp: included by that header when header-only, and compiled once
// into bsolid::core_compiled (src/core/solvers.cpp) otherwise.
#include <bsolid/detail/solvers.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

namespace bsolid::detail {
inline namespace BSOLID_CORE_FORM {

namespace solvers {

inline Eigen::SparseMatrix<double> assemble(int n, std::span<const SparseEntry> entries) {
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  return A;
}

inline Eigen::Map<const Eigen::MatrixXd> view(const DenseColumns& M) {
  return Eigen::Map<const Eigen::MatrixXd>(M.data(), M.rows(), M.cols());
}

inline void store(const Eigen::MatrixXd& from, DenseColumns& to) {
  to = DenseColumns(static_cast<int>(from.rows()), static_cast<int>(from.cols()));
  Eigen::Map<Eigen::MatrixXd>(to.data(), to.rows(), to.cols()) = from;
}

template <class Solver>
bool ldlt_solve(const Eigen::SparseMatrix<double>& A, const DenseColumns& B, DenseColumns& X,
                bool positive_pivots) {
  const Solver ldlt(A);
  if (ldlt.info() != Eigen::Success) return false;
  if (positive_pivots && !(ldlt.vectorD().minCoeff() > 0)) return false;
  const Eigen::MatrixXd x = ldlt.solve(view(B));
  if (ldlt.info() != Eigen::Success) return false;
  store(x, X);
  return true;
}

}  // namespace solvers

BSOLID_CORE_INLINE bool sparse_lu_solve(int n, std::span<const SparseEntry> entries,
                                        const DenseColumns& B, DenseColumns& X) {
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(solvers::assemble(n, entries));
  if (lu.info() != Eigen::Success) return false;
  const Eigen::MatrixXd x = lu.solve(solvers::view(B));
  if (lu.info() != Eigen::Success || !x.allFinite()) return false;
  solvers::store(x, X);
  return true;
}

BSOLID_CORE_INLINE bool sparse_ldlt_solve(int n, std::span<const SparseEntry> entries,
                                          const DenseColumns& B, DenseColumns& X, Ordering ordering,
                                          bool positive_pivots) {
  using Sparse = Eigen::SparseMatrix<double>;
  const Sparse A = solvers::assemble(n, entries);
  if (ordering == Ordering::Natural)
    return solvers::ldlt_solve<
        Eigen::SimplicialLDLT<Sparse, Eigen::Lower, Eigen::NaturalOrdering<int>>>(A, B, X,
                                                                                  positive_pivots);
  return solvers::ldlt_solve<Eigen::SimplicialLDLT<Sparse>>(A, B, X, positive_pivots);
}

BSOLID_CORE_INLINE bool sparse_ldlt_solve_rank_one(int n, std::span<const SparseEntry> entries,
                                                   std::span<const double> b,
                                                   std::span<const double> u,
                                                   std::vector<double>& x) {
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(solvers::assemble(n, entries));
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::Map<const Eigen::VectorXd> B(b.data(), n), U(u.data(), n);
  const Eigen::VectorXd y = ldlt.solve(B), z = ldlt.solve(U);
  x.resize(static_cast<std::size_t>(n));
  Eigen::Map<Eigen::VectorXd>(x.data(), n) = y - z * (U.dot(y) / (1 + U.dot(z)));
  return true;
}

BSOLID_CORE_INLINE void symmetric_eigen3(const glm::dmat3& A, glm::dvec3& values,
                                         glm::dmat3& vectors) {
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = A[c][r];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M);
  for (int i = 0; i < 3; ++i) {
    values[i] = es.eigenvalues()[i];
    for (int r = 0; r < 3; ++r) vectors[i][r] = es.eigenvectors()(r, i);
  }
}

}  // namespace BSOLID_CORE_FORM
}  // namespace bsolid::detail
