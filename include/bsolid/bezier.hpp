#pragma once
// Bezier extraction (The NURBS Book, Sect. 5.2-5.4): a B-spline curve or solid rewritten exactly as
// one Bezier piece per non-empty knot span, for viewers that draw Bezier cells
// (VTK_BEZIER_HEXAHEDRON, VTK_BEZIER_CURVE) and for per-span algorithms.
//
// The Bezier points of span [a, b] of a degree-p spline are its blossom values f(a^(p-j), b^j),
// j = 0..p (Ramshaw), each computed by de Boor's algorithm taking one blossom argument per level.
// That is what inserting a and b until each has multiplicity p produces (A5.1 repeated; A5.6 for a
// whole clamped curve), done span by span. Only the 2p knots t_{s-p+1} .. t_{s+p} around span s are
// read, so a periodic direction, whose stored knots and wrapped control points reach past the
// domain, is extracted as stored. Every step is a convex combination (the blossom arguments lie in
// the span), so a Bezier point carries a few rounding errors of the control points' magnitude.
#include <bsolid/basis.hpp>
#include <bsolid/curve.hpp>
#include <bsolid/knots.hpp>
#include <bsolid/solid.hpp>
#include <bsolid/types.hpp>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <span>
#include <utility>
#include <vector>

namespace bsolid {

/// The Bezier form of one direction: for every non-empty knot span e of the domain, its p + 1
/// Bezier points as combinations of p + 1 consecutive control points:
///   bezier_j = sum_r coefficient(e, j, r) * P[first[e] + r],  j, r = 0..p.
struct BezierExtraction {
  int degree = 1;
  std::vector<double> breaks;        ///< spans() + 1 distinct knots, the ends of the spans
  std::vector<int> first;            ///< per span: index of its first control point (s - p)
  std::vector<double> coefficients;  ///< per span a (p + 1) x (p + 1) matrix, row j, column r

  int spans() const { return static_cast<int>(first.size()); }
  double coefficient(int e, int j, int r) const {
    const int w = degree + 1;
    return coefficients[(static_cast<std::size_t>(e) * w + j) * w + r];
  }
};

/// Extraction matrices of every non-empty span in the domain [t_p, t_n] of `kv` (clamped, unclamped
/// or periodic: see the file comment).
inline BezierExtraction bezier_extraction(const KnotVector& kv) {
  const auto& t = kv.knots;
  const int p = kv.degree, n = kv.size(), w = p + 1;
  assert(p <= kMaxDegree);
  BezierExtraction x;
  x.degree = p;
  for (int s = p; s < n; ++s) {
    const double a = t[s], b = t[s + 1];
    if (!(b > a)) continue;
    if (x.breaks.empty()) x.breaks.push_back(a);
    x.breaks.push_back(b);
    x.first.push_back(s - p);
    const std::size_t at = x.coefficients.size();
    x.coefficients.resize(at + static_cast<std::size_t>(w) * w, 0.0);
    for (int j = 0; j <= p; ++j) {
      // de Boor on unit coefficient vectors: d[r] starts as e_r (control point s - p + r) and ends,
      // after p levels with arguments a (p - j times) then b (j times), as row j of the matrix.
      double d[kMaxDegree + 1][kMaxDegree + 1] = {};
      for (int r = 0; r <= p; ++r) d[r][r] = 1.0;
      for (int level = 1; level <= p; ++level) {
        const double arg = level <= p - j ? a : b;
        for (int r = p; r >= level; --r) {
          const int i = s - p + r;
          const double alpha = (arg - t[i]) / (t[i + p + 1 - level] - t[i]);
          for (int c = 0; c <= p; ++c) d[r][c] = (1 - alpha) * d[r - 1][c] + alpha * d[r][c];
        }
      }
      for (int r = 0; r <= p; ++r)
        x.coefficients[at + static_cast<std::size_t>(j) * w + r] = d[p][r];
    }
  }
  return x;
}

/// de Casteljau's algorithm (A1.5): the Bezier curve of points b_0..b_p at tau in [0, 1].
inline Point de_casteljau(std::span<const Point> b, double tau) {
  const int p = static_cast<int>(b.size()) - 1;
  assert(p >= 0 && p <= kMaxDegree);
  Point q[kMaxDegree + 1];
  std::copy(b.begin(), b.end(), q);
  for (int k = 1; k <= p; ++k)
    for (int i = 0; i <= p - k; ++i) q[i] = (1 - tau) * q[i] + tau * q[i + 1];
  return q[0];
}

/// A tensor-product Bezier volume: a (p0 + 1)(p1 + 1)(p2 + 1) net, first index fastest, at tau in
/// [0, 1]^3, by de Casteljau along the first, then the second, then the third direction.
inline Point de_casteljau(std::span<const Point> net, std::array<int, 3> p,
                          std::array<double, 3> tau) {
  const int w0 = p[0] + 1, w1 = p[1] + 1, w2 = p[2] + 1;
  assert(net.size() == static_cast<std::size_t>(w0) * w1 * w2);
  std::vector<Point> along_v(static_cast<std::size_t>(w1) * w2), along_w(w2);
  for (int c = 0; c < w2; ++c)
    for (int b = 0; b < w1; ++b)
      along_v[c * w1 + b] =
          de_casteljau(net.subspan((static_cast<std::size_t>(c) * w1 + b) * w0, w0), tau[0]);
  for (int c = 0; c < w2; ++c)
    along_w[c] = de_casteljau(std::span<const Point>(along_v).subspan(c * w1, w1), tau[1]);
  return de_casteljau(along_w, tau[2]);
}

namespace detail {
// Index of the span of `breaks` holding u (u clamped to the ends; the last span holds the end).
inline int bezier_span(const std::vector<double>& breaks, double u) {
  const int spans = static_cast<int>(breaks.size()) - 1;
  const auto it = std::upper_bound(breaks.begin(), breaks.end(), u);
  return std::clamp(static_cast<int>(it - breaks.begin()) - 1, 0, spans - 1);
}
}  // namespace detail

/// A curve in Bezier form: spans() pieces of degree p; piece e has points[e p .. e p + p] and
/// covers [breaks[e], breaks[e + 1]]. Neighbouring pieces share their end point (stored once; a
/// closed curve's seam point is stored at both ends).
struct BezierCurve {
  int degree = 1;
  bool closed = false;
  std::vector<double> breaks;
  std::vector<Point> points;  ///< spans() * degree + 1

  int spans() const { return static_cast<int>(breaks.size()) - 1; }
  std::span<const Point> piece(int e) const {
    return std::span<const Point>(points).subspan(static_cast<std::size_t>(e) * degree, degree + 1);
  }
  /// The curve at u (wrapped when closed, clamped otherwise), by de Casteljau on its piece.
  Point evaluate(double u) const {
    const double a = breaks.front(), b = breaks.back();
    if (closed && (u < a || u > b)) u = a + (u - a) - std::floor((u - a) / (b - a)) * (b - a);
    u = std::clamp(u, a, b);
    const int e = detail::bezier_span(breaks, u);
    return de_casteljau(piece(e), (u - breaks[e]) / (breaks[e + 1] - breaks[e]));
  }
};

namespace detail {
// Applies a direction's extraction to `lines` sequences of control points: in(l, i) is control
// point i of line l, out(l, j) receives Bezier point j (of spans * p + 1) of line l.
template <class In, class Out>
void extract_lines(const BezierExtraction& x, int lines, In in, Out out) {
  const int p = x.degree, spans = x.spans();
  for (int l = 0; l < lines; ++l)
    for (int e = 0; e < spans; ++e)
      for (int j = (e == 0 ? 0 : 1); j <= p; ++j) {
        // Point e p of a later span is its own point 0; the previous span's point p is the same
        // point (C0 at the knot) and stands for both.
        Point q(0.0);
        for (int r = 0; r <= p; ++r) q += x.coefficient(e, j, r) * in(l, x.first[e] + r);
        out(l, e * p + j) = q;
      }
}
}  // namespace detail

/// The Bezier form of a B-spline curve (open or closed), exactly.
inline BezierCurve bezier_curve(const BSplineCurve& c) {
  const BezierExtraction x = bezier_extraction(c.knots());
  BezierCurve b;
  b.degree = c.degree();
  b.closed = c.closed();
  b.breaks = x.breaks;
  b.points.resize(static_cast<std::size_t>(x.spans()) * b.degree + 1);
  const auto& q = c.control_points();
  detail::extract_lines(
      x, 1, [&](int, int i) -> const Point& { return q[i]; },
      [&](int, int j) -> Point& { return b.points[j]; });
  return b;
}

/// A solid in Bezier form: one Bezier box per non-empty knot-span box, of degrees (pu, pv, pw). The
/// boxes' control nets are windows of one lattice of dims() = spans * p + 1 points per direction
/// (u fastest), so neighbouring boxes share their common face. A closed direction's seam is stored
/// on both sides, like the solid's wrapped control points.
struct BezierSolid {
  std::array<int, 3> degree{1, 1, 1};
  std::array<bool, 3> closed{false, false, false};
  std::array<std::vector<double>, 3> breaks;
  std::vector<Point> points;

  int spans(int d) const { return static_cast<int>(breaks[d].size()) - 1; }
  int dim(int d) const { return spans(d) * degree[d] + 1; }
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * dim(1) + j) * dim(0) + i;
  }
  /// Lattice index of point (a, b, c) of box (eu, ev, ew), a = 0..pu etc.
  std::size_t index(std::array<int, 3> box, int a, int b, int c) const {
    return index(box[0] * degree[0] + a, box[1] * degree[1] + b, box[2] * degree[2] + c);
  }
  /// The (pu + 1)(pv + 1)(pw + 1) control net of a box, u fastest.
  std::vector<Point> net(std::array<int, 3> box) const {
    std::vector<Point> out;
    out.reserve(static_cast<std::size_t>(degree[0] + 1) * (degree[1] + 1) * (degree[2] + 1));
    for (int c = 0; c <= degree[2]; ++c)
      for (int b = 0; b <= degree[1]; ++b)
        for (int a = 0; a <= degree[0]; ++a) out.push_back(points[index(box, a, b, c)]);
    return out;
  }
  /// The box holding material point (u, v, w) (wrapped when closed, clamped otherwise) and the
  /// point's local coordinates in it, in [0, 1]^3.
  std::pair<std::array<int, 3>, std::array<double, 3>> locate(double u, double v, double w) const {
    const double in[3] = {u, v, w};
    std::array<int, 3> box{};
    std::array<double, 3> tau{};
    for (int d = 0; d < 3; ++d) {
      const double a = breaks[d].front(), b = breaks[d].back();
      double x = in[d];
      if (closed[d] && (x < a || x > b)) x = a + (x - a) - std::floor((x - a) / (b - a)) * (b - a);
      x = std::clamp(x, a, b);
      box[d] = detail::bezier_span(breaks[d], x);
      tau[d] = (x - breaks[d][box[d]]) / (breaks[d][box[d] + 1] - breaks[d][box[d]]);
    }
    return {box, tau};
  }
  /// x(u, v, w) by de Casteljau on the box's net.
  Point evaluate(double u, double v, double w) const {
    const auto [box, tau] = locate(u, v, w);
    const std::vector<Point> q = net(box);
    return de_casteljau(q, degree, tau);
  }
};

/// The Bezier form of a B-spline solid, exactly: the extraction of each direction applied in turn
/// to the control lattice (sum factorisation: u lines, then v lines, then w lines).
inline BezierSolid bezier_solid(const BSplineSolid& s) {
  const BezierExtraction x[3] = {bezier_extraction(s.knots(0)), bezier_extraction(s.knots(1)),
                                 bezier_extraction(s.knots(2))};
  BezierSolid b;
  for (int d = 0; d < 3; ++d) {
    b.degree[d] = s.degree(d);
    b.closed[d] = s.closed(d);
    b.breaks[d] = x[d].breaks;
  }
  const int n0 = s.stored_count(0), n1 = s.stored_count(1), n2 = s.stored_count(2);
  const int m0 = b.dim(0), m1 = b.dim(1), m2 = b.dim(2);
  const auto& q = s.control_points();
  // u: n0 x n1 x n2 -> m0 x n1 x n2
  std::vector<Point> a(static_cast<std::size_t>(m0) * n1 * n2);
  detail::extract_lines(
      x[0], n1 * n2,
      [&](int l, int i) -> const Point& { return q[static_cast<std::size_t>(l) * n0 + i]; },
      [&](int l, int j) -> Point& { return a[static_cast<std::size_t>(l) * m0 + j]; });
  // v: m0 x n1 x n2 -> m0 x m1 x n2 (line l = (i, k))
  std::vector<Point> c(static_cast<std::size_t>(m0) * m1 * n2);
  detail::extract_lines(
      x[1], m0 * n2,
      [&](int l, int j) -> const Point& {
        const int i = l % m0, k = l / m0;
        return a[(static_cast<std::size_t>(k) * n1 + j) * m0 + i];
      },
      [&](int l, int j) -> Point& {
        const int i = l % m0, k = l / m0;
        return c[(static_cast<std::size_t>(k) * m1 + j) * m0 + i];
      });
  // w: m0 x m1 x n2 -> m0 x m1 x m2 (line l = (i, j))
  b.points.resize(static_cast<std::size_t>(m0) * m1 * m2);
  const std::size_t plane = static_cast<std::size_t>(m0) * m1;
  detail::extract_lines(
      x[2], m0 * m1, [&](int l, int k) -> const Point& { return c[k * plane + l]; },
      [&](int l, int k) -> Point& { return b.points[k * plane + l]; });
  return b;
}

/// Knot insertion (A5.1): `u` inserted r times into a curve of knots `kv` and control points `q`
/// (u in the domain; its multiplicity plus r at most p). The result describes the same curve on
/// the domain; it is returned as an open knot vector, since the wrap of a periodic one no longer
/// holds after a single insertion.
inline std::pair<KnotVector, std::vector<Point>> insert_knot(const KnotVector& kv,
                                                             std::span<const Point> q, double u,
                                                             int r = 1) {
  const auto& U = kv.knots;
  const int p = kv.degree, np = kv.size() - 1;  // np: the book's n (last control index)
  assert(static_cast<int>(q.size()) == kv.size());
  const int k = find_span(std::span<const double>(U), p, u);
  int s = 0;
  for (double t : U) s += t == u;
  if (r < 1 || s + r > p) throw Error("insert_knot: multiplicity above the degree");
  KnotVector out{p, std::vector<double>(U.size() + r), false};
  for (int i = 0; i <= k; ++i) out.knots[i] = U[i];
  for (int i = 1; i <= r; ++i) out.knots[k + i] = u;
  for (int i = k + 1; i < static_cast<int>(U.size()); ++i) out.knots[i + r] = U[i];
  std::vector<Point> Q(q.size() + r);
  for (int i = 0; i <= k - p; ++i) Q[i] = q[i];
  for (int i = k - s; i <= np; ++i) Q[i + r] = q[i];
  Point R[kMaxDegree + 1];
  for (int i = 0; i <= p - s; ++i) R[i] = q[k - p + i];
  int L = 0;
  for (int j = 1; j <= r; ++j) {
    L = k - p + j;
    for (int i = 0; i <= p - j - s; ++i) {
      const double alpha = (u - U[L + i]) / (U[i + k + 1] - U[L + i]);
      R[i] = alpha * R[i + 1] + (1 - alpha) * R[i];
    }
    Q[L] = R[0];
    Q[k + r - j - s] = R[p - j - s];
  }
  for (int i = L + 1; i < k - s; ++i) Q[i] = R[i - L];
  return {std::move(out), std::move(Q)};
}

}  // namespace bsolid
