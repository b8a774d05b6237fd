#pragma once
// LU factorisation without pivoting that keeps a matrix's envelope (skyline): fill stays inside the
// first non-zero of each row (for L) and column (for U). A banded matrix keeps its band; a cyclic
// banded one (a closed direction) gains only its last `bandwidth` rows and columns: O(n p) storage
// and O(n p) work per right-hand side either way.
//
// No pivoting is safe for the collocation matrices bsolid builds: clamped ones are totally positive
// (de Boor), periodic uniform ones diagonally dominant. A pivot that collapses is reported.
#include <bsolid/errors.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace bsolid {

class EnvelopeLU {
 public:
  struct Entry {
    int row, col;
    double value;
  };

  EnvelopeLU() = default;

  /// Factors the n x n matrix given by its non-zero entries (duplicates are summed). Throws
  /// SingularSystem when a pivot falls below `rel_tol` times the largest entry; `what` names the
  /// system in that message.
  EnvelopeLU(int n, const std::vector<Entry>& entries, const std::string& what = "system",
             double rel_tol = 1e-13)
      : n_(n), first_col_(n), first_row_(n), row_start_(n + 1), col_start_(n + 1) {
    for (int i = 0; i < n; ++i) first_col_[i] = first_row_[i] = i;
    for (const auto& e : entries) {
      first_col_[e.row] = std::min(first_col_[e.row], e.col);
      first_row_[e.col] = std::min(first_row_[e.col], e.row);
    }
    // L row i holds columns first_col_[i] .. i-1; U column j holds rows first_row_[j] .. j.
    for (int i = 0; i < n; ++i) {
      row_start_[i + 1] = row_start_[i] + (i - first_col_[i]);
      col_start_[i + 1] = col_start_[i] + (i - first_row_[i] + 1);
    }
    lower_.assign(row_start_[n], 0.0);
    upper_.assign(col_start_[n], 0.0);
    double scale = 0.0;
    for (const auto& e : entries) {
      if (e.col < e.row)
        lower_[row_start_[e.row] + e.col - first_col_[e.row]] += e.value;
      else
        upper_[col_start_[e.col] + e.row - first_row_[e.col]] += e.value;
      scale = std::max(scale, std::abs(e.value));
    }
    // Crout order: row i of L, then column i of U, each from already finished rows and columns.
    for (int i = 0; i < n; ++i) {
      for (int c = first_col_[i]; c < i; ++c) {
        double sum = L(i, c);
        for (int m = std::max(first_col_[i], first_row_[c]); m < c; ++m) sum -= L(i, m) * U(m, c);
        L(i, c) = sum / U(c, c);
      }
      for (int r = first_row_[i]; r <= i; ++r) {
        double sum = U(r, i);
        for (int m = std::max(first_col_[r], first_row_[i]); m < r; ++m) sum -= L(r, m) * U(m, i);
        U(r, i) = sum;
      }
      if (!(std::abs(U(i, i)) > rel_tol * scale))
        throw SingularSystem(what + " (" + std::to_string(n) + " x " + std::to_string(n) +
                             ") is singular or ill-conditioned: pivot " + std::to_string(i) +
                             " is " + std::to_string(U(i, i)) + " against entries up to " +
                             std::to_string(scale));
    }
  }

  int size() const { return n_; }

  /// Solves A X = B in place. Row r of B is `width` contiguous doubles at data + r * row_stride.
  void solve_in_place(double* data, std::ptrdiff_t row_stride, std::ptrdiff_t width) const {
    for (int i = 0; i < n_; ++i) {
      double* yi = data + i * row_stride;
      for (int c = first_col_[i]; c < i; ++c) {
        const double l = lower_[row_start_[i] + c - first_col_[i]];
        const double* yc = data + c * row_stride;
        for (std::ptrdiff_t k = 0; k < width; ++k) yi[k] -= l * yc[k];
      }
    }
    for (int j = n_ - 1; j >= 0; --j) {
      double* xj = data + j * row_stride;
      const double* col = upper_.data() + col_start_[j] - first_row_[j];
      const double inv = 1.0 / col[j];
      for (std::ptrdiff_t k = 0; k < width; ++k) xj[k] *= inv;
      for (int r = first_row_[j]; r < j; ++r) {
        const double u = col[r];
        double* yr = data + r * row_stride;
        for (std::ptrdiff_t k = 0; k < width; ++k) yr[k] -= u * xj[k];
      }
    }
  }

  /// Solves for a single vector right-hand side.
  std::vector<double> solve(std::vector<double> b) const {
    solve_in_place(b.data(), 1, 1);
    return b;
  }

  /// Stored factor entries (L strictly below and U on and above the diagonal).
  std::size_t stored_entries() const { return lower_.size() + upper_.size(); }

 private:
  double& L(int i, int c) { return lower_[row_start_[i] + c - first_col_[i]]; }
  double& U(int r, int j) { return upper_[col_start_[j] + r - first_row_[j]]; }

  int n_ = 0;
  std::vector<int> first_col_, first_row_;
  std::vector<std::ptrdiff_t> row_start_, col_start_;
  std::vector<double> lower_, upper_;
};

}  // namespace bsolid
