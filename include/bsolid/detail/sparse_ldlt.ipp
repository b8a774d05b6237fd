#pragma once
// Definitions of detail/sparse_ldlt.hpp: included by that header when header-only, and compiled
// once into bsolid::core_compiled (src/core/solvers.cpp) otherwise.
#include <bsolid/detail/eigen_interop.ipp>
#include <bsolid/detail/sparse_ldlt.hpp>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>

namespace bsolid::detail {

namespace ldlt_detail {
template <class Solver>
bool solve(const Eigen::SparseMatrix<double>& A, const DenseColumns& B, DenseColumns& X,
           bool positive_pivots) {
  const Solver ldlt(A);
  if (ldlt.info() != Eigen::Success) return false;
  if (positive_pivots && !(ldlt.vectorD().minCoeff() > 0)) return false;
  const Eigen::MatrixXd x = ldlt.solve(eigen_interop::view(B));
  if (ldlt.info() != Eigen::Success) return false;
  eigen_interop::store(x, X);
  return true;
}

}  // namespace ldlt_detail

inline namespace BSOLID_CORE_FORM {

BSOLID_CORE_INLINE bool sparse_ldlt_solve(int n, std::span<const SparseEntry> entries,
                                          const DenseColumns& B, DenseColumns& X, Ordering ordering,
                                          bool positive_pivots) {
  using Sparse = Eigen::SparseMatrix<double>;
  const Sparse A = eigen_interop::assemble(n, entries);
  if (ordering == Ordering::Natural)
    return ldlt_detail::solve<
        Eigen::SimplicialLDLT<Sparse, Eigen::Lower, Eigen::NaturalOrdering<int>>>(A, B, X,
                                                                                  positive_pivots);
  return ldlt_detail::solve<Eigen::SimplicialLDLT<Sparse>>(A, B, X, positive_pivots);
}

BSOLID_CORE_INLINE bool sparse_ldlt_solve_rank_one(int n, std::span<const SparseEntry> entries,
                                                   std::span<const double> b,
                                                   std::span<const double> u,
                                                   std::vector<double>& x) {
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(
      eigen_interop::assemble(n, entries));
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::Map<const Eigen::VectorXd> B(b.data(), n), U(u.data(), n);
  const Eigen::VectorXd y = ldlt.solve(B), z = ldlt.solve(U);
  x.resize(static_cast<std::size_t>(n));
  Eigen::Map<Eigen::VectorXd>(x.data(), n) = y - z * (U.dot(y) / (1 + U.dot(z)));
  return true;
}

}  // namespace BSOLID_CORE_FORM
}  // namespace bsolid::detail
