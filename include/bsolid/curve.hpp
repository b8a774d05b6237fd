#pragma once
// B-spline curves in 3-D, open (clamped) or closed (periodic), with derivatives (A3.2).
#include <bsolid/basis.hpp>
#include <bsolid/knots.hpp>
#include <bsolid/types.hpp>

#include <cassert>
#include <cmath>
#include <span>
#include <vector>

namespace bsolid {

class BSplineCurve {
 public:
  BSplineCurve() = default;

  /// `control` holds knots.size() points; for a periodic vector the last `degree` of them must
  /// equal the first `degree` (use from_distinct() to have them written out).
  BSplineCurve(KnotVector knots, std::vector<Point> control)
      : knots_(std::move(knots)), control_(std::move(control)) {
    validate_knots(knots_);
    if (static_cast<int>(control_.size()) != knots_.size())
      throw Error("curve: " + std::to_string(control_.size()) + " control points for " +
                  std::to_string(knots_.size()) + " basis functions");
  }

  /// A closed curve from its distinct control points; the wrapped ones are appended.
  static BSplineCurve from_distinct(KnotVector periodic_knots, std::vector<Point> distinct) {
    assert(periodic_knots.periodic);
    const int p = periodic_knots.degree;
    for (int i = 0; i < p; ++i) distinct.push_back(distinct[i]);
    return BSplineCurve(std::move(periodic_knots), std::move(distinct));
  }

  int degree() const { return knots_.degree; }
  bool closed() const { return knots_.periodic; }
  const KnotVector& knots() const { return knots_; }
  const std::vector<Point>& control_points() const { return control_; }
  double lower() const { return knots_.lower(); }
  double upper() const { return knots_.upper(); }

  /// Maps u into the domain: wrapped for a closed curve, clamped for an open one.
  double to_domain(double u) const {
    const double a = lower(), b = upper();
    if (closed()) {
      const double T = b - a;
      double x = u - a;
      x -= std::floor(x / T) * T;
      if (x >= T) x = 0;  // rounding of the floor
      return a + x;
    }
    return std::clamp(u, a, b);
  }

  Point evaluate(double u) const {
    u = to_domain(u);
    const std::span<const double> t(knots_.knots);
    const int p = degree(), s = find_span(t, p, u);
    double N[kMaxDegree + 1];
    basis_functions(s, u, p, t, N);
    Point x(0.0);
    for (int r = 0; r <= p; ++r) x += N[r] * control_[s - p + r];
    return x;
  }

  /// Derivatives C^(k)(u), k = 0..order, written to out[0..order] (order <= degree gives non-zero
  /// ones).
  void derivatives(double u, int order, Point* out) const {
    u = to_domain(u);
    const std::span<const double> t(knots_.knots);
    const int p = degree(), s = find_span(t, p, u);
    double d[(kMaxDegree + 1) * (kMaxDegree + 1)];
    const int nd = std::min(order, p);
    basis_derivatives(s, u, p, nd, t, d);
    for (int k = 0; k <= order; ++k) {
      out[k] = Point(0.0);
      if (k > nd) continue;
      for (int r = 0; r <= p; ++r) out[k] += d[k * (p + 1) + r] * control_[s - p + r];
    }
  }

  Vector tangent(double u) const {
    Point d[2];
    derivatives(u, 1, d);
    return d[1];
  }

 private:
  KnotVector knots_;
  std::vector<Point> control_;
};

}  // namespace bsolid
