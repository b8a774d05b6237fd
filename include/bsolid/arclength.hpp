#pragma once
// Arclength of a B-spline curve and its inverse, for arclength reparameterisation.
//
// The speed |C'(u)| is integrated by 8-point Gauss-Legendre on pieces of each knot span, split
// until halving changes a piece's length by under 1e-14 of the span's. Inversion finds the piece
// by binary search and finishes with safeguarded Newton steps on s(u) - s.
#include <bsolid/curve.hpp>
#include <bsolid/quadrature.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace bsolid {

class ArclengthCurve {
 public:
  ArclengthCurve() = default;

  explicit ArclengthCurve(BSplineCurve curve) : curve_(std::move(curve)) {
    const auto& t = curve_.knots().knots;
    const int p = curve_.degree(), n = curve_.knots().size();
    u_.push_back(t[p]);
    s_.push_back(0.0);
    for (int i = p; i < n; ++i) {
      if (!(t[i + 1] > t[i])) continue;
      subdivide(t[i], t[i + 1], gl(t[i], t[i + 1]), 0);
    }
  }

  const BSplineCurve& curve() const { return curve_; }
  double length() const { return s_.back(); }

  /// Arclength from the start of the domain to parameter u (u inside the domain).
  double arclength_at(double u) const {
    u = std::clamp(u, u_.front(), u_.back());
    const auto k = piece_of_parameter(u);
    return s_[k] + gl(u_[k], u);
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
      const double f = s_[k] + gl(u_[k], u) - s;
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
  static const GaussRule& rule() {
    static const GaussRule g = gauss_legendre(8);
    return g;
  }
  double gl(double a, double b) const {
    const auto& g = rule();
    const double h = 0.5 * (b - a), c = 0.5 * (a + b);
    double sum = 0;
    for (std::size_t q = 0; q < g.nodes.size(); ++q)
      sum += g.weights[q] * glm::length(curve_.tangent(c + h * g.nodes[q]));
    return sum * h;
  }
  void subdivide(double a, double b, double whole, int depth) {
    const double m = 0.5 * (a + b), left = gl(a, m), right = gl(m, b);
    if (depth < 3 ||
        (depth < 30 && std::abs(left + right - whole) > 1e-14 * std::max(whole, 1e-300))) {
      subdivide(a, m, left, depth + 1);
      subdivide(m, b, right, depth + 1);
      return;
    }
    u_.push_back(b);
    s_.push_back(s_.back() + left + right);
  }
  std::size_t piece_of_parameter(double u) const {
    const auto it = std::upper_bound(u_.begin(), u_.end(), u);
    return std::min<std::size_t>(std::max<std::ptrdiff_t>(it - u_.begin() - 1, 0), u_.size() - 2);
  }

  BSplineCurve curve_;
  std::vector<double> u_, s_;  // breakpoints of the pieces and arclength at them
};

}  // namespace bsolid
