#pragma once
// Smoothing B-spline curves: penalised least squares through noisy points, a P-spline (Eilers &
// Marx 1996) whose difference penalty is taken over the Greville abscissae so that it also holds
// for the non-uniform knots of chord-length parameters.
//
// The contour CVSF uses it for its profile and axis curves: interpolating curves through
// pixel-jagged contours overshoot between slices, and a solid fitted to many samples of them folds.
#include <bsolid/interpolate.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

namespace bsolid {

/// The open B-spline curve of degree p that minimises
///
///     sum_i |C(t_i) - P_i|^2  +  lambda * sum_k |k! D^k[c_j .. c_{j+k}]|^2,   k = min(p + 1, 3),
///
/// over the curve space interpolate_curve uses (one control point c_j per point, knots averaged
/// from the chord-length parameters t_i). D^k is the k-th divided difference of the control points
/// over their Greville abscissae, measured in mean point spacings (t scaled to [0, n - 1]); with
/// evenly spaced points it is the plain k-th difference. Why this penalty: it is zero on straight
/// lines (exactly) and nearly so on quadratics, so tapers, arcs and bends keep their shape while
/// the point-to-point zig-zag of noise (the highest frequency, where a k-th difference is 2^k times
/// the amplitude) is damped as 1 / (1 + 4^k lambda) roughly. lambda = 0 is interpolate_curve
/// itself. `params`, when given, receives the t_i in [0, 1]. Throws Error for fewer than p + 1
/// points or coincident consecutive points.
inline BSplineCurve smooth_curve(const std::vector<Point>& points, int degree, double lambda,
                                 std::vector<double>* params = nullptr,
                                 Parameterization kind = Parameterization::ChordLength) {
  const int n = static_cast<int>(points.size()), p = degree;
  if (p < 1 || p > kMaxDegree || n < p + 1)
    throw Error("smoothing curve: degree " + std::to_string(p) + " needs at least " +
                std::to_string(p + 1) + " points, got " + std::to_string(n));
  if (!(lambda >= 0) || !std::isfinite(lambda))
    throw Error("smoothing curve: the smoothing weight must be finite and >= 0");
  const std::vector<double> t = detail::curve_parameters(points, false, kind);
  if (params) *params = t;
  if (lambda == 0) return interpolate_curve(points, degree, false, kind);

  // The knots interpolate_curve builds (The NURBS Book Eq. 9.8), so lambda -> 0 tends to it.
  KnotVector kv;
  kv.degree = p;
  kv.knots.assign(n + p + 1, 0.0);
  for (int j = 1; j <= n - 1 - p; ++j) {
    double acc = 0;
    for (int i = j; i < j + p; ++i) acc += t[i];
    kv.knots[j + p] = acc / p;
  }
  for (int i = n; i <= n + p; ++i) kv.knots[i] = 1.0;
  validate_knots(kv);
  const std::span<const double> knots(kv.knots);

  // Normal equations (B^T B + lambda D^T D) c = B^T P.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), rhs = Eigen::MatrixXd::Zero(n, 3);
  for (int i = 0; i < n; ++i) {
    const int s = find_span(knots, p, t[i]);
    double N[kMaxDegree + 1];
    basis_functions(s, t[i], p, knots, N);
    for (int a = 0; a <= p; ++a) {
      const int ia = s - p + a;
      for (int b = 0; b <= p; ++b) A(ia, s - p + b) += N[a] * N[b];
      rhs(ia, 0) += N[a] * points[i].x;
      rhs(ia, 1) += N[a] * points[i].y;
      rhs(ia, 2) += N[a] * points[i].z;
    }
  }
  const int k = std::min(p + 1, 3);
  if (n > k) {
    std::vector<double> xi(n);  // Greville abscissae in mean point spacings
    for (int j = 0; j < n; ++j) {
      double acc = 0;
      for (int q = 1; q <= p; ++q) acc += kv.knots[j + q];
      xi[j] = (n - 1) * acc / p;
    }
    // Rows of k! times the k-th divided difference, built by the recurrence from the identity.
    Eigen::MatrixXd D = Eigen::MatrixXd::Identity(n, n);
    for (int order = 1; order <= k; ++order) {
      Eigen::MatrixXd next(n - order, n);
      for (int j = 0; j < n - order; ++j)
        next.row(j) = order * (D.row(j + 1) - D.row(j)) / (xi[j + order] - xi[j]);
      D = std::move(next);
    }
    A += lambda * D.transpose() * D;
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive())
    throw SingularSystem("smoothing curve: the normal equations of " + std::to_string(n) +
                         " points are singular");
  const Eigen::MatrixXd c = ldlt.solve(rhs);
  std::vector<Point> ctrl(n);
  for (int i = 0; i < n; ++i) ctrl[i] = Point(c(i, 0), c(i, 1), c(i, 2));
  return BSplineCurve(std::move(kv), std::move(ctrl));
}

}  // namespace bsolid
