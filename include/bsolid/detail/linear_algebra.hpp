#pragma once
// The plain types the solvers of the core take (detail/sparse_lu.hpp, detail/sparse_ldlt.hpp): a
// sparse matrix as a list of entries and dense columns, so that the headers that assemble systems
// include no Eigen. Which solver modules a header pays for to compile is then its own choice, and
// with the compiled core (detail/form.hpp) none.
#include <cstddef>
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

}  // namespace bsolid::detail
