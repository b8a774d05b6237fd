#pragma once
// Eq. 2 for arbitrary material coordinates: x = B(u) q with B assembled as a sparse matrix (rows:
// samples; columns: distinct control points), solved by SparseLU when square and by sparse QR in
// the least-squares sense when there are more samples than control points. The general path that
// the tensor-grid fit (fit.hpp, TensorFit) is checked and timed against; it lives apart from
// fit.hpp because Eigen's sparse solvers cost every includer several seconds of compile time.
#include <bsolid/errors.hpp>
#include <bsolid/fit.hpp>
#include <bsolid/solid.hpp>

#include <Eigen/Core>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <Eigen/SparseQR>

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string>
#include <vector>

namespace bsolid {

namespace detail {
// Writes the distinct control lattice out with the wrapped copies of closed directions.
inline std::vector<Point> expand_wrapped(const std::vector<Point>& q, const std::array<int, 3>& m,
                                         const std::array<int, 3>& n) {
  if (m == n) return q;
  std::vector<Point> out(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        out[(static_cast<std::size_t>(k) * n[1] + j) * n[0] + i] =
            q[(static_cast<std::size_t>(k % m[2]) * m[1] + j % m[1]) * m[0] + i % m[0]];
  return out;
}
}  // namespace detail

/// Eq. 2 for arbitrary material coordinates: assembles the sparse B (rows: samples; columns:
/// distinct control points) and solves it by SparseLU when square, by sparse QR in the
/// least-squares sense when there are more samples than control points.
inline BSplineSolid fit_scattered(const FitSpec& spec, std::span<const MaterialCoords> params,
                                  std::span<const Point> points) {
  std::array<KnotVector, 3> kv{fit_knots(spec, 0), fit_knots(spec, 1), fit_knots(spec, 2)};
  const int mu = kv[0].distinct(), mv = kv[1].distinct(), mw = kv[2].distinct();
  const Eigen::Index cols = static_cast<Eigen::Index>(mu) * mv * mw;
  const Eigen::Index rows = static_cast<Eigen::Index>(params.size());
  if (points.size() != params.size())
    throw Error("scattered fit: " + std::to_string(params.size()) + " parameters but " +
                std::to_string(points.size()) + " points");
  if (rows < cols)
    throw Error("scattered fit: " + std::to_string(rows) + " samples cannot determine " +
                std::to_string(cols) + " control points");
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<std::size_t>(rows) * (spec.degrees[0] + 1) * (spec.degrees[1] + 1) *
               (spec.degrees[2] + 1));
  Eigen::MatrixXd rhs(rows, 3);
  for (Eigen::Index r = 0; r < rows; ++r) {
    double N[3][kMaxDegree + 1];
    int first[3];
    const double uvw[3] = {params[r].u, params[r].v, params[r].w};
    for (int d = 0; d < 3; ++d) {
      const std::span<const double> t(kv[d].knots);
      // Into the domain as BSplineSolid::to_domain does: a closed direction wraps (clamping
      // would fit a point given at v = 1.2 to v = 1 while the solid puts it at v = 0.2).
      double u = std::clamp(uvw[d], kv[d].lower(), kv[d].upper());
      if (kv[d].periodic) {
        const double T = kv[d].period();
        double x = uvw[d] - kv[d].lower();
        x -= std::floor(x / T) * T;
        u = kv[d].lower() + (x >= T ? 0.0 : x);
      }
      const int s = find_span(t, kv[d].degree, u);
      basis_functions(s, u, kv[d].degree, t, N[d]);
      first[d] = s - kv[d].degree;
    }
    for (int c = 0; c <= spec.degrees[2]; ++c)
      for (int b = 0; b <= spec.degrees[1]; ++b)
        for (int a = 0; a <= spec.degrees[0]; ++a) {
          const double val = N[0][a] * N[1][b] * N[2][c];
          if (val == 0.0) continue;
          const Eigen::Index col =
              (static_cast<Eigen::Index>((first[2] + c) % mw) * mv + (first[1] + b) % mv) * mu +
              (first[0] + a) % mu;
          trip.emplace_back(r, col, val);
        }
    rhs(r, 0) = points[r].x, rhs(r, 1) = points[r].y, rhs(r, 2) = points[r].z;
  }
  Eigen::SparseMatrix<double> B(rows, cols);
  B.setFromTriplets(trip.begin(), trip.end());
  B.makeCompressed();
  Eigen::MatrixXd q;
  const std::string shape = std::to_string(rows) + " samples, " + std::to_string(mu) + " x " +
                            std::to_string(mv) + " x " + std::to_string(mw) + " control points";
  if (rows == cols) {
    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
    lu.compute(B);
    if (lu.info() != Eigen::Success)
      throw SingularSystem("scattered fit (" + shape +
                           "): B is singular: " + lu.lastErrorMessage());
    q = lu.solve(rhs);
  } else {
    Eigen::SparseQR<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> qr;
    qr.compute(B);
    if (qr.info() != Eigen::Success || qr.rank() < cols)
      throw SingularSystem("scattered fit (" + shape + "): B has rank " +
                           std::to_string(qr.rank()) + " below the control point count");
    q = qr.solve(rhs);
  }
  std::vector<Point> distinct(static_cast<std::size_t>(cols));
  for (Eigen::Index c = 0; c < cols; ++c) distinct[c] = Point(q(c, 0), q(c, 1), q(c, 2));
  const std::array<int, 3> n{kv[0].size(), kv[1].size(), kv[2].size()};
  return BSplineSolid(kv, detail::expand_wrapped(distinct, {mu, mv, mw}, n));
}

}  // namespace bsolid
