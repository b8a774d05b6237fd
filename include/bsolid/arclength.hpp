#pragma once
// Arclength of a B-spline curve and its inverse, for arclength reparameterisation.
//
// The speed |C'(u)| is integrated by adaptive Gauss-Kronrod (7-point Gauss inside 15-point
// Kronrod) on each knot span. A piece is accepted when the two rules agree to 1e-13 of the whole
// curve's length, shared out by parameter width, or to 1e-12 of the piece itself. The work is
// bounded: pieces are halved at most kMaxDepth times, and a curve needing more than kMaxPieces
// pieces in all throws Error instead of growing without end. Why the tolerance is relative to the
// curve and not to each piece: a piece's own error estimate stops shrinking at rounding level (far
// from the origin, or where the speed vanishes), and a per-piece relative test then halves every
// piece to the depth limit (2^30 pieces per span, the old hang). Inversion finds the piece by
// binary search and finishes with safeguarded Newton steps on s(u) - s.
#include <bsolid/curve.hpp>
#include <bsolid/errors.hpp>

#include <algorithm>
#include <cmath>
#include <new>
#include <string>
#include <vector>

namespace bsolid {

class ArclengthCurve {
 public:
  /// Halvings of a knot span at most; a piece 2^-30 of its span is accepted as it is.
  static constexpr int kMaxDepth = 30;
  /// Pieces in all at most, per knot span and at least: beyond, construction throws Error.
  static constexpr int kPiecesPerSpan = 256;

  ArclengthCurve() = default;

  /// Throws Error for a curve of zero length (all control points together, or a curve that
  /// doubles back onto a point) and when the budget of pieces runs out.
  explicit ArclengthCurve(BSplineCurve curve) : curve_(std::move(curve)) { init(false); }

  /// The same, but a curve that stands still is kept with length 0 (parameter_at gives its start)
  /// instead of refused: for callers to whom "no length" is an answer (a fibre of no length).
  ArclengthCurve(BSplineCurve curve, std::nothrow_t) : curve_(std::move(curve)) { init(true); }

  const BSplineCurve& curve() const { return curve_; }
  double length() const { return s_.back(); }
  /// Pieces the integration used (for tests of the bounded work).
  std::size_t pieces() const { return u_.size() - 1; }

 private:
  void init(bool allow_still) {
    const auto& t = curve_.knots().knots;
    const int p = curve_.degree(), n = curve_.knots().size();
    const auto& P = curve_.control_points();
    double extent = 0, reach = 0;
    for (const Point& x : P) {
      extent = std::max(extent, glm::length(x - P.front()));
      reach = std::max(reach, glm::length(x));
    }
    std::vector<std::pair<double, double>> spans;
    double rough = 0;
    for (int i = p; i < n; ++i)
      if (t[i + 1] > t[i]) {
        spans.emplace_back(t[i], t[i + 1]);
        rough += kronrod(t[i], t[i + 1]).first;
      }
    // Rounding of the control points' coordinates leaves a speed of ~1e-16 of their reach where
    // the curve stands still: below 1e-12 of the extent (or of the reach) there is no curve.
    const bool still =
        spans.empty() || !(rough > 1e-12 * std::max(extent, 1e-3 * reach)) || !std::isfinite(rough);
    if (still && allow_still) {
      u_ = {t[p], t[n]}, s_ = {0.0, 0.0};
      return;
    }
    if (still)
      throw Error("arclength: the curve has zero length (its " + std::to_string(P.size()) +
                  " control points span " + std::to_string(extent) +
                  "): a curve that stands still has no arclength parameter");
    const double width = t[n] - t[p];
    const double tol = 1e-13 * rough;
    const std::size_t budget = kPiecesPerSpan * std::max<std::size_t>(spans.size(), 4);
    u_.push_back(t[p]);
    s_.push_back(0.0);
    struct Piece {
      double a, b;
      int depth;
    };
    std::vector<Piece> todo;
    for (const auto& [a0, b0] : spans) {
      todo.push_back({a0, b0, 0});
      while (!todo.empty()) {
        const Piece q = todo.back();
        todo.pop_back();
        const auto [k, g] = kronrod(q.a, q.b);
        const double err = std::abs(k - g);
        if (err <= tol * (q.b - q.a) / width || err <= 1e-12 * k || q.depth >= kMaxDepth) {
          u_.push_back(q.b);
          s_.push_back(s_.back() + k);
          continue;
        }
        if (u_.size() + todo.size() + 2 > budget)
          throw Error("arclength: the curve's length did not converge in " +
                      std::to_string(budget) + " pieces (" + std::to_string(spans.size()) +
                      " knot spans); its speed is not integrable to 1e-13 of its length");
        const double m = 0.5 * (q.a + q.b);
        todo.push_back({m, q.b, q.depth + 1});  // the right half waits: pieces stay in order
        todo.push_back({q.a, m, q.depth + 1});
      }
    }
  }

 public:
  /// Arclength from the start of the domain to parameter u (u inside the domain).
  double arclength_at(double u) const {
    u = std::clamp(u, u_.front(), u_.back());
    const auto k = piece_of_parameter(u);
    return s_[k] + gauss(u_[k], u);
  }

  /// Curve parameter at arclength s in [0, length()], accurate to ~1e-13 of the length.
  double parameter_at(double s) const {
    if (s <= 0) return u_.front();
    if (s >= length()) return u_.back();
    const std::size_t k = std::min<std::size_t>(
        std::upper_bound(s_.begin(), s_.end(), s) - s_.begin() - 1, s_.size() - 2);
    double lo = u_[k], hi = u_[k + 1];
    double u = lo + (hi - lo) * (s - s_[k]) / (s_[k + 1] - s_[k]);
    for (int it = 0; it < 50; ++it) {
      const double f = s_[k] + gauss(u_[k], u) - s;
      if (f > 0)
        hi = u;
      else
        lo = u;
      const double speed = glm::length(curve_.tangent(u));
      double next = speed > 0 ? u - f / speed : 0.5 * (lo + hi);
      if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - u) <= 1e-15 * (std::abs(u) + 1.0)) return next;
      u = next;
    }
    return u;
  }

  /// The point at a fraction f in [0, 1] of the length: the arclength-parameterised curve.
  Point at_fraction(double f) const { return curve_.evaluate(parameter_at(f * length())); }

  /// Unit tangent at a fraction of the length.
  Vector tangent_at_fraction(double f) const {
    return glm::normalize(curve_.tangent(parameter_at(f * length())));
  }

 private:
  // 15-point Kronrod and embedded 7-point Gauss integrals of the speed on [a, b].
  std::pair<double, double> kronrod(double a, double b) const {
    // Nodes on [0, 1) of the symmetric rule (0 last) and their Kronrod and Gauss weights; the
    // Gauss nodes are the odd-indexed ones.
    static constexpr double x[8] = {
        0.991455371120812639, 0.949107912342758525, 0.864864423359769073, 0.741531185599394440,
        0.586087235467691130, 0.405845151377397167, 0.207784955007898468, 0.0};
    static constexpr double wk[8] = {
        0.022935322010529225, 0.063092092629978553, 0.104790010322250184, 0.140653259715525919,
        0.169004726639267903, 0.190350578064785410, 0.204432940075298892, 0.209482141084727828};
    static constexpr double wg[4] = {0.129484966168869693, 0.279705391489276668,
                                     0.381830050505118945, 0.417959183673469388};
    const double h = 0.5 * (b - a), c = 0.5 * (a + b);
    double k = 0, g = 0;
    for (int q = 0; q < 8; ++q) {
      const double f = q < 7 ? glm::length(curve_.tangent(c - h * x[q])) +
                                   glm::length(curve_.tangent(c + h * x[q]))
                             : glm::length(curve_.tangent(c));
      k += wk[q] * f;
      if (q % 2 == 1) g += wg[q / 2] * f;
    }
    return {k * h, g * h};
  }
  // The 7-point Gauss rule alone, within part of an accepted piece: there it agrees with the
  // Kronrod rule to the tolerance, at half the evaluations (inversion calls it in a loop).
  double gauss(double a, double b) const {
    static constexpr double x[4] = {0.949107912342758525, 0.741531185599394440,
                                    0.405845151377397167, 0.0};
    static constexpr double wg[4] = {0.129484966168869693, 0.279705391489276668,
                                     0.381830050505118945, 0.417959183673469388};
    const double h = 0.5 * (b - a), c = 0.5 * (a + b);
    double g = wg[3] * glm::length(curve_.tangent(c));
    for (int q = 0; q < 3; ++q)
      g += wg[q] *
           (glm::length(curve_.tangent(c - h * x[q])) + glm::length(curve_.tangent(c + h * x[q])));
    return g * h;
  }
  std::size_t piece_of_parameter(double u) const {
    const auto it = std::upper_bound(u_.begin(), u_.end(), u);
    return std::min<std::size_t>(std::max<std::ptrdiff_t>(it - u_.begin() - 1, 0), u_.size() - 2);
  }

  BSplineCurve curve_;
  std::vector<double> u_, s_;  // breakpoints of the pieces and arclength at them
};

}  // namespace bsolid
