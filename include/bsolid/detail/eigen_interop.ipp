#pragma once
// Between the plain types of linear_algebra.hpp and Eigen's, for the solvers' definitions
// (sparse_lu.ipp, sparse_ldlt.ipp) only.
#include <bsolid/detail/linear_algebra.hpp>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <span>

namespace bsolid::detail::eigen_interop {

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

}  // namespace bsolid::detail::eigen_interop
