#pragma once
// Sparse LU (Eigen's SparseLU, COLAMD ordering) behind a plain function: the mean-value systems of
// the section maps (section_map.hpp). Defined in sparse_lu.ipp: in this header when header-only,
// once in bsolid::core_compiled otherwise (detail/form.hpp), so that only the files that need it
// parse and instantiate SparseLU, and with the compiled core none.
#include <bsolid/detail/form.hpp>
#include <bsolid/detail/linear_algebra.hpp>

#include <span>

namespace bsolid::detail {
inline namespace BSOLID_CORE_FORM {

/// X solving A X = B, A the n x n matrix of `entries`, by sparse LU with COLAMD ordering. False
/// when A is singular or X is not finite (X is then unspecified).
BSOLID_CORE_INLINE bool sparse_lu_solve(int n, std::span<const SparseEntry> entries,
                                        const DenseColumns& B, DenseColumns& X);

}  // namespace BSOLID_CORE_FORM
}  // namespace bsolid::detail

#if !defined(BSOLID_COMPILED_CORE)
#include <bsolid/detail/sparse_lu.ipp>
#endif
