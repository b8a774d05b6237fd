#pragma once
// The library's few heavy linear-algebra calls behind plain functions that take no Eigen type: the
// sparse LU of the mean-value section maps, the sparse LDL^T of the smoothing curves and of the
// contraction step, and the 3 x 3 symmetric eigen decomposition of contour planes, fibre chords
// and inertia tensors.
//
// Eigen's solvers are templates that cost every file instantiating them about a second each to
// parse and instantiate (bench/compile_cost.sh). Header-only (bsolid::core), this header includes
// their definitions (solvers.ipp), and every file that includes a header using them compiles them.
// With the compiled core (bsolid::core_compiled, which defines BSOLID_COMPILED_CORE for the files
// that link it), they are compiled once in that library and this header only declares them: a file
// that includes <bsolid/bsolid.hpp> then parses no Eigen at all.
// The forms' functions have different names (detail/form.hpp), so files of one program may mix
// them.
#include <bsolid/detail/form.hpp>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <span>
#include <vector>

namespace bsolid::detail {

/// One entry (row, col, value) of a sparse matrix given as a list of entries, duplicates summed in
/// the order given. The accessor names are those Eigen's setFromTriplets reads.
class SparseEntry {
 public:
  SparseEntry(int row, int col, double value) : row_(row), col_(col), value_(value) {}
  int row() const { return row_; }
  int col() const { return col_; }
  double value() const { return value_; }

 private:
  int row_, col_;
  double value_;
};

/// A dense rows x cols matrix stored by columns: the right-hand sides and solutions of the solvers.
class DenseColumns {
 public:
  DenseColumns() = default;
  DenseColumns(int rows, int cols)
      : rows_(rows), cols_(cols), values_(static_cast<std::size_t>(rows) * cols, 0.0) {}
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  double& operator()(int r, int c) { return values_[static_cast<std::size_t>(c) * rows_ + r]; }
  double operator()(int r, int c) const { return values_[static_cast<std::size_t>(c) * rows_ + r]; }
  double* data() { return values_.data(); }
  const double* data() const { return values_.data(); }

 private:
  int rows_ = 0, cols_ = 0;
  std::vector<double> values_;
};

/// Fill-reducing order of a sparse Cholesky factorisation.
enum class Ordering {
  Natural,  ///< as given: best for banded systems (no permutation to compute)
  Amd       ///< approximate minimum degree: general sparsity patterns
};

inline namespace BSOLID_CORE_FORM {

/// X solving A X = B, A the n x n matrix of `entries`, by sparse LU with COLAMD ordering. False
/// when A is singular or X is not finite (X is then unspecified).
BSOLID_CORE_INLINE bool sparse_lu_solve(int n, std::span<const SparseEntry> entries,
                                        const DenseColumns& B, DenseColumns& X);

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

/// Eigen decomposition of a symmetric 3 x 3 matrix (A[c][r], GLM's column-major order; read as
/// symmetric from its lower triangle): eigenvalues ascending, and the unit eigenvectors as the
/// columns of `vectors` in the same order (vectors[i] belongs to values[i]).
BSOLID_CORE_INLINE void symmetric_eigen3(const glm::dmat3& A, glm::dvec3& values,
                                         glm::dmat3& vectors);

}  // namespace BSOLID_CORE_FORM
}  // namespace bsolid::detail

#if !defined(BSOLID_COMPILED_CORE)
#include <bsolid/detail/solvers.ipp>
#endif
