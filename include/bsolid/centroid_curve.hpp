#pragma once
// The centroid curve of a solid (Sect. 4 of the paper: "If the axial curve connects the centroids
// of the cross-sections of the muscle, biomechanists can use this curve to calculate the moment
// arm of the muscle about a joint"). A cross-section is the parametric surface w = const, the
// surface the contour input fits each contour to; its centroid is the area-weighted mean
//   c(w) = integral x |x_u x x_v| du dv / integral |x_u x x_v| du dv,
// by Gauss-Legendre quadrature on every knot span of u and v. Where the section is planar (and
// not folded) the integrand x |x_u x x_v| is a polynomial of degree 3p - 1 in each direction, and
// the default p + 3 points per span integrate it exactly for p <= 6; a curved section's area
// element is a square root, integrated approximately (tests/test_centroid_curve.cpp measures it).
#include <bsolid/errors.hpp>
#include <bsolid/quadrature.hpp>
#include <bsolid/solid.hpp>
#include <bsolid/types.hpp>

#include <algorithm>
#include <vector>

namespace bsolid {

namespace detail {
// The distinct knots of direction d inside its domain: the span ends.
inline std::vector<double> span_ends(const BSplineSolid& s, int d) {
  const KnotVector& k = s.knots(d);
  std::vector<double> out;
  for (double t : k.knots)
    if (t >= k.lower() && t <= k.upper() && (out.empty() || t > out.back())) out.push_back(t);
  return out;
}
}  // namespace detail

/// The centroid of the cross-section w (area-weighted), and its area, in model units.
struct SectionCentroid {
  Point centroid{0.0};
  double area = 0;
};

/// `points_per_span` 0 chooses max(p_u, p_v) + 3. Throws Error for a section without area.
inline SectionCentroid section_centroid(const BSplineSolid& s, double w, int points_per_span = 0) {
  const int n = points_per_span > 0 ? points_per_span : std::max(s.degree(0), s.degree(1)) + 3;
  const GaussRule g = gauss_legendre(n);
  const auto ue = detail::span_ends(s, 0), ve = detail::span_ends(s, 1);
  Point first(0.0);
  double area = 0;
  for (std::size_t a = 0; a + 1 < ue.size(); ++a)
    for (std::size_t b = 0; b + 1 < ve.size(); ++b) {
      const double hu = (ue[a + 1] - ue[a]) / 2, hv = (ve[b + 1] - ve[b]) / 2;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const double u = ue[a] + hu * (g.nodes[i] + 1), v = ve[b] + hv * (g.nodes[j] + 1);
          const SolidDerivatives d = s.derivatives(u, v, w);
          const double dA =
              glm::length(glm::cross(d.xu, d.xv)) * g.weights[i] * g.weights[j] * hu * hv;
          first += dA * d.x;
          area += dA;
        }
    }
  if (!(area > 0))
    throw Error("centroid curve: the cross-section at w = " + std::to_string(w) + " has no area");
  return {first / area, area};
}

/// The centroids of `count` >= 2 cross-sections at evenly spaced w over the w domain, origin
/// (w = lower) first.
inline std::vector<Point> centroid_curve(const BSplineSolid& s, int count,
                                         int points_per_span = 0) {
  if (count < 2) throw Error("centroid curve: need at least 2 cross-sections");
  const KnotVector& k = s.knots(2);
  std::vector<Point> out;
  for (int i = 0; i < count; ++i) {
    const double w = k.lower() + (k.upper() - k.lower()) * i / (count - 1);
    out.push_back(section_centroid(s, w, points_per_span).centroid);
  }
  return out;
}

}  // namespace bsolid
