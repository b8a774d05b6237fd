#pragma once
// Sparse LDL^T (Eigen's SimplicialLDLT) behind plain functions: the normal equations of the
// smoothing curves (approximate.hpp) and the implicit step of a contraction, with its volume
// penalty's rank-one term (contraction/volume_constraint.hpp). Defined in sparse_ldlt.ipp: in this
// header when header-only, once in bsolid::core_compiled otherwise (detail/form.hpp).
#include <bsolid/detail/form.hpp>
#include <bsolid/detail/linear_algebra.hpp>

#include <span>
#include <vector>

namespace bsolid::detail {

/// Fill-reducing order of a sparse Cholesky factorisation.
enum class Ordering {
  Natural,  ///< as given: best for banded systems (no permutation to compute)
  Amd       ///< approximate minimum degree: general sparsity patterns
};

inline namespace BSOLID_CORE_FORM {

/// X solving A X = B for the symmetric n x n matrix of `entries` (only its lower triangle is read)
/// by sparse LDL^T. False when the factorisation fails, or when `positive_pivots` and a pivot is
/// not > 0 (A not positive definite to rounding).
BSOLID_CORE_INLINE bool sparse_ldlt_solve(int n, std::span<const SparseEntry> entries,
                                          const DenseColumns& B, DenseColumns& X, Ordering ordering,
                                          bool positive_pivots = false);

/// x solving (A + u u^T) x = b, A the symmetric n x n matrix of `entries` (lower triangle read), by
/// one sparse LDL^T of A (AMD ordering) and Sherman-Morrison: x = y - z (u.y) / (1 + u.z) with
/// A y = b, A z = u. False when the factorisation fails.
BSOLID_CORE_INLINE bool sparse_ldlt_solve_rank_one(int n, std::span<const SparseEntry> entries,
                                                   std::span<const double> b,
                                                   std::span<const double> u,
                                                   std::vector<double>& x);

}  // namespace BSOLID_CORE_FORM
}  // namespace bsolid::detail

#if !defined(BSOLID_COMPILED_CORE)
#include <bsolid/detail/sparse_ldlt.ipp>
#endif
