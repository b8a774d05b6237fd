#pragma once
// Definition of detail/sparse_lu.hpp: included by that header when header-only, and compiled once
// into bsolid::core_compiled (src/core/solvers.cpp) otherwise.
#include <bsolid/detail/eigen_interop.ipp>
#include <bsolid/detail/sparse_lu.hpp>

#include <Eigen/SparseLU>

namespace bsolid::detail {
inline namespace BSOLID_CORE_FORM {

BSOLID_CORE_INLINE bool sparse_lu_solve(int n, std::span<const SparseEntry> entries,
                                        const DenseColumns& B, DenseColumns& X) {
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(eigen_interop::assemble(n, entries));
  if (lu.info() != Eigen::Success) return false;
  const Eigen::MatrixXd x = lu.solve(eigen_interop::view(B));
  if (lu.info() != Eigen::Success || !x.allFinite()) return false;
  eigen_interop::store(x, X);
  return true;
}

}  // namespace BSOLID_CORE_FORM
}  // namespace bsolid::detail
