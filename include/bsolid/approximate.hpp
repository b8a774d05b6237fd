#pragma once
// Smoothing B-spline curves: penalised least squares through noisy points, a P-spline (Eilers &
// Marx 1996) whose difference penalty is taken over the Greville abscissae so that it also holds
// for the non-uniform knots of chord-length parameters.
//
// The contour CVSF uses it for its profile and axis curves: interpolating curves through
// pixel-jagged contours overshoot between slices, and a solid fitted to many samples of them folds.
//
// Closed outlines (fit_closed_curve, approximate_closed_curve) are fitted, not interpolated: the
// outline a label map or a mesh slice gives is a staircase or a polygon with edges of very uneven
// length, and interpolating its vertices is ill-conditioned (near-coincident vertices) and follows
// every pixel step. A least-squares spline on evenly spaced periodic knots with a second-difference
// penalty is well posed for any closed polygon with some length.
#include <bsolid/detail/sparse_ldlt.hpp>
#include <bsolid/interpolate.hpp>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <numeric>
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
/// itself. `params`, when given, receives the t_i in [0, 1]. `given`, when not null, are the t_i
/// to use instead of the chord-length ones (increasing, from 0 to 1): curves through different
/// points with the same `given` are the same linear combination of their points. Throws Error for
/// fewer than p + 1 points or coincident consecutive points.
inline BSplineCurve smooth_curve(const std::vector<Point>& points, int degree, double lambda,
                                 std::vector<double>* params = nullptr,
                                 Parameterization kind = Parameterization::ChordLength,
                                 const std::vector<double>* given = nullptr) {
  const int n = static_cast<int>(points.size()), p = degree;
  if (p < 1 || p > kMaxDegree || n < p + 1)
    throw Error("smoothing curve: degree " + std::to_string(p) + " needs at least " +
                std::to_string(p + 1) + " points, got " + std::to_string(n));
  if (!(lambda >= 0) || !std::isfinite(lambda))
    throw Error("smoothing curve: the smoothing weight must be finite and >= 0");
  const std::vector<double> t = given ? *given : detail::curve_parameters(points, false, kind);
  assert(t.size() == points.size() && t.front() == 0 && t.back() == 1);
  if (params) *params = t;
  if (lambda == 0 && !given) return interpolate_curve(points, degree, false, kind);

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

  // Normal equations (B^T B + lambda D^T D) c = B^T P: banded (half-bandwidth max(p, k)), so
  // assembled sparse and factored in their natural order, O(n) for n points (a dense LDLT of 2,000
  // contours' centroids took minutes).
  std::vector<detail::SparseEntry> entries;
  detail::DenseColumns rhs(n, 3);
  for (int i = 0; i < n; ++i) {
    const int s = find_span(knots, p, t[i]);
    double N[kMaxDegree + 1];
    basis_functions(s, t[i], p, knots, N);
    for (int a = 0; a <= p; ++a) {
      const int ia = s - p + a;
      for (int b = 0; b <= p; ++b) entries.emplace_back(ia, s - p + b, N[a] * N[b]);
      rhs(ia, 0) += N[a] * points[i].x;
      rhs(ia, 1) += N[a] * points[i].y;
      rhs(ia, 2) += N[a] * points[i].z;
    }
  }
  const int k = std::min(p + 1, 3);
  if (n > k && lambda > 0) {
    std::vector<double> xi(n);  // Greville abscissae in mean point spacings
    for (int j = 0; j < n; ++j) {
      double acc = 0;
      for (int q = 1; q <= p; ++q) acc += kv.knots[j + q];
      xi[j] = (n - 1) * acc / p;
    }
    // Row j of k! times the k-th divided difference has weights on columns j .. j + k, built by
    // the recurrence D_o[j] = o (D_{o-1}[j + 1] - D_{o-1}[j]) / (xi[j + o] - xi[j]) from D_0 = I.
    std::vector<std::array<double, 4>> rows(n, std::array<double, 4>{1, 0, 0, 0});
    for (int order = 1; order <= k; ++order)
      for (int j = 0; j < n - order; ++j) {
        std::array<double, 4> next{};
        const double scale = order / (xi[j + order] - xi[j]);
        for (int m = 0; m <= order; ++m)
          next[m] = scale * ((m > 0 ? rows[j + 1][m - 1] : 0.0) - (m < order ? rows[j][m] : 0.0));
        rows[j] = next;
      }
    for (int j = 0; j < n - k; ++j)
      for (int a = 0; a <= k; ++a)
        for (int b = 0; b <= k; ++b)
          entries.emplace_back(j + a, j + b, lambda * rows[j][a] * rows[j][b]);
  }
  detail::DenseColumns c;
  if (!detail::sparse_ldlt_solve(n, entries, rhs, c, detail::Ordering::Natural,
                                 /*positive_pivots=*/true))
    throw SingularSystem("smoothing curve: the normal equations of " + std::to_string(n) +
                         " points are singular");
  std::vector<Point> ctrl(n);
  for (int i = 0; i < n; ++i) ctrl[i] = Point(c(i, 0), c(i, 1), c(i, 2));
  return BSplineCurve(std::move(kv), std::move(ctrl));
}

/// A closed curve fitted to a closed polygon, and how well.
struct ClosedCurveFit {
  BSplineCurve curve;
  /// The curve parameter of each polygon vertex (its arclength fraction along the polygon), in
  /// [0, 1): the curve's domain.
  std::vector<double> params;
  /// Distance of the vertices from the curve at their own parameters (an upper bound of the
  /// distance to the curve): RMS weighted by the polygon length each vertex stands for, and max.
  double rms = 0, max = 0;
  int count = 0;  ///< distinct control points
};

/// The closed B-spline of degree p with `count` distinct control points on uniform periodic knots
/// that minimises
///
///     sum_i w_i |C(t_i) - X_i|^2  +  lambda * sum_j |c_{j-1} - 2 c_j + c_{j+1}|^2
///
/// over data X_i with weights w_i (sum 1) taken from the polygon: every vertex at its arclength
/// fraction t_i, weighted by half its two edges, and on an edge longer than two knot spans also
/// evenly spaced points inside it (where a vertex-only fit would be held by the penalty alone).
/// lambda = l^4 m^3 / L^4 for a smoothing length l (m controls, polygon length L): the discrete
/// form of (1/L) int |C - X|^2 ds + (l^4 / L) int |C''|^2 ds, a smoothing spline that damps a
/// wave of length 2 pi l to a half and shorter ones as (l k)^-4. Solved in the polygon's local
/// frame (about its vertex mean), so far from the origin the fit is the same, translated.
/// Throws Error for fewer than 3 vertices, a polygon without length, or count < p + 1.
inline ClosedCurveFit fit_closed_curve(const std::vector<Point>& polygon, int degree, int count,
                                       double smoothing_length) {
  const int n = static_cast<int>(polygon.size()), p = degree, m = count;
  if (n < 3) throw Error("closed curve fit: needs at least 3 points, got " + std::to_string(n));
  if (p < 1 || p > kMaxDegree || m < p + 1)
    throw Error("closed curve fit: degree " + std::to_string(p) + " needs at least " +
                std::to_string(p + 1) + " control points, got " + std::to_string(m));
  if (!(smoothing_length >= 0) || !std::isfinite(smoothing_length))
    throw Error("closed curve fit: the smoothing length must be finite and >= 0");
  Point centre(0.0);
  for (const Point& x : polygon) centre += x;
  centre /= static_cast<double>(n);
  std::vector<double> len(n);
  double L = 0;
  for (int j = 0; j < n; ++j) L += len[j] = glm::length(polygon[(j + 1) % n] - polygon[j]);
  double reach = 0;
  for (const Point& x : polygon) reach = std::max(reach, glm::length(x - centre));
  if (!(L > 1e-12 * reach) || !(reach > 0) || !std::isfinite(L))
    throw Error("closed curve fit: the " + std::to_string(n) + " points have no length");

  // Trapezoid weights along each edge: its end vertices and inner points (when it is longer
  // than a knot span) share its length, so the data stand for the polygon evenly however unevenly
  // its vertices are spaced.
  const double span = L / m;
  std::vector<int> inner(n);
  std::vector<double> vertex_w(n, 0.0);
  for (int j = 0; j < n; ++j) {
    // An edge up to two spans long is held by its end vertices and the penalty; a longer one gets
    // a point per span inside (vertices on a smooth outline lie on it, chords do not: keeping
    // inner points off ordinary edges keeps the fit's area that of the outline, not the polygon).
    inner[j] = len[j] > 2 * span ? static_cast<int>(std::min(std::floor(len[j] / span), 64.0)) : 0;
    const double piece = len[j] / (inner[j] + 1) / L;
    vertex_w[j] += 0.5 * piece;
    vertex_w[(j + 1) % n] += 0.5 * piece;
  }
  struct Datum {
    double t, w;
    Vector x;  // about the centre
  };
  std::vector<Datum> data;
  data.reserve(static_cast<std::size_t>(2 * n));
  ClosedCurveFit out;
  out.count = m;
  out.params.resize(n);
  double s = 0;
  for (int j = 0; j < n; ++j) {
    out.params[j] = s / L;
    data.push_back({s / L, vertex_w[j], polygon[j] - centre});
    const double piece = len[j] / (inner[j] + 1);
    for (int k = 1; k <= inner[j]; ++k)
      data.push_back(
          {(s + k * piece) / L, piece / L,
           polygon[j] + (k * piece / len[j]) * (polygon[(j + 1) % n] - polygon[j]) - centre});
    s += len[j];
  }

  // Normal equations (B^T W B + lambda D^T D) c = B^T W X, cyclic and sparse.
  KnotVector kv = periodic_uniform_knots(m, p);
  const std::span<const double> knots(kv.knots);
  std::vector<detail::SparseEntry> entries;
  entries.reserve(data.size() * (p + 1) * (p + 1) + 9 * static_cast<std::size_t>(m));
  detail::DenseColumns rhs(m, 3);
  for (const Datum& d : data) {
    const double t = std::min(d.t, std::nextafter(1.0, 0.0));
    const int sp = find_span(knots, p, t);
    double N[kMaxDegree + 1];
    basis_functions(sp, t, p, knots, N);
    for (int a = 0; a <= p; ++a) {
      const int ia = (sp - p + a) % m;
      for (int b = 0; b <= p; ++b) entries.emplace_back(ia, (sp - p + b) % m, d.w * N[a] * N[b]);
      rhs(ia, 0) += d.w * N[a] * d.x.x;
      rhs(ia, 1) += d.w * N[a] * d.x.y;
      rhs(ia, 2) += d.w * N[a] * d.x.z;
    }
  }
  const double lambda = std::pow(smoothing_length / L, 4) * std::pow(static_cast<double>(m), 3);
  // A floor of 1e-9 of the data's weight per control point: conditioning only, far below any
  // smoothing that shows (a 1e-9 change of the highest-frequency wiggle).
  const double lam = std::max(lambda, 1e-9 / m);
  for (int j = 0; j < m; ++j) {
    const int a = (j + m - 1) % m, c = (j + 1) % m;
    const int idx[3] = {a, j, c};
    const double coef[3] = {1, -2, 1};
    for (int x = 0; x < 3; ++x)
      for (int y = 0; y < 3; ++y) entries.emplace_back(idx[x], idx[y], lam * coef[x] * coef[y]);
  }
  detail::DenseColumns c;
  if (!detail::sparse_ldlt_solve(m, entries, rhs, c, detail::Ordering::Amd))
    throw SingularSystem("closed curve fit: the normal equations of " + std::to_string(n) +
                         " points and " + std::to_string(m) + " control points are singular");
  std::vector<Point> ctrl(m);
  for (int j = 0; j < m; ++j) ctrl[j] = centre + Vector(c(j, 0), c(j, 1), c(j, 2));
  out.curve = BSplineCurve::from_distinct(std::move(kv), std::move(ctrl));
  double sum2 = 0;
  for (int j = 0; j < n; ++j) {
    const double d = glm::length(out.curve.evaluate(out.params[j]) - polygon[j]);
    sum2 += vertex_w[j] * d * d;
    out.max = std::max(out.max, d);
  }
  out.rms = std::sqrt(sum2 / std::accumulate(vertex_w.begin(), vertex_w.end(), 0.0));
  return out;
}

/// A closed outline fitted within `tolerance`: fit_closed_curve with the smallest control count
/// of the sequence m0, 2 m0, 4 m0, ... whose vertex RMS is within the tolerance, where m0 = one
/// control point per smoothing length along the outline, clamped to [min(n, 8), n] (n vertices;
/// a count above n would invent detail). At most `max_count` (and n); where even that misses the
/// tolerance the last fit is returned and its rms says by how much.
inline ClosedCurveFit approximate_closed_curve(const std::vector<Point>& polygon, int degree,
                                               double smoothing_length, double tolerance,
                                               int max_count = 1024) {
  const int n = static_cast<int>(polygon.size());
  double L = 0;
  for (int j = 0; j < n; ++j) L += glm::length(polygon[(j + 1) % n] - polygon[j]);
  const int hi = std::max(degree + 1, std::min(n, max_count));
  const int lo = std::max(degree + 1, std::min(n, 8));
  const double per = smoothing_length > 0 ? L / smoothing_length : n;
  int m = std::clamp(static_cast<int>(std::ceil(std::min(per, 1e9))), lo, hi);
  ClosedCurveFit fit = fit_closed_curve(polygon, degree, m, smoothing_length);
  while (!(fit.rms <= tolerance) && m < hi) {
    m = std::min(2 * m, hi);
    fit = fit_closed_curve(polygon, degree, m, smoothing_length);
  }
  return fit;
}

}  // namespace bsolid
