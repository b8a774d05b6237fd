#pragma once
// Volume, mass, centroid and inertia of a solid, and the range of its Jacobian determinant.
//
// On each knot-span box det J is a polynomial of degree 3p - 1 per direction (x_u has degree p - 1
// in u, x_v and x_w degree p), so ceil(3p / 2) Gauss-Legendre points per direction integrate the
// volume exactly. The centroid needs x det J (degree 4p - 1) and the inertia x x^T det J (degree
// 5p - 1), so mass_properties takes ceil(5p / 2) points.
#include <bsolid/quadrature.hpp>
#include <bsolid/solid.hpp>

#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace bsolid {

struct MassProperties {
  double volume = 0;        ///< model units^3 (signed: negative for a left-handed parameterisation)
  double mass = 0;          ///< density * |volume|, in the density's mass unit
  Point centroid{0.0};      ///< model units
  glm::dmat3 inertia{0.0};  ///< about the centroid, density * integral, mass unit * units^2
};

namespace detail {
/// Calls f(g, k0) on the grid us x vs x ws evaluated a slab of w values at a time (g's k indexes
/// ws[k0 + k]), so that at most ~2^21 points with derivatives (~200 MB) are held at once: a
/// 100^3-control-point solid's quadrature grid (490^3 points) needed 11 GB in one piece. Each
/// w-plane is evaluated on its own either way, so the values are the same bit for bit.
template <class F>
void for_grid_slabs(const BSplineSolid& solid, const std::vector<double>& us,
                    const std::vector<double>& vs, const std::vector<double>& ws, F&& f) {
  const std::size_t plane = std::max<std::size_t>(1, us.size() * vs.size());
  const std::size_t slab = std::max<std::size_t>(1, (std::size_t{1} << 21) / plane);
  for (std::size_t k0 = 0; k0 < ws.size(); k0 += slab) {
    const std::size_t k1 = std::min(ws.size(), k0 + slab);
    const GridSamples g =
        evaluate_grid(solid, us, vs,
                      std::vector<double>(ws.begin() + static_cast<std::ptrdiff_t>(k0),
                                          ws.begin() + static_cast<std::ptrdiff_t>(k1)),
                      true);
    f(g, k0);
  }
}

}  // namespace detail

/// Exact volume and mass properties (to rounding) by Gauss-Legendre on every knot-span box.
/// `density` is mass per model unit^3 (e.g. 1.056e-3 g/mm^3 for muscle).
inline MassProperties mass_properties(const BSplineSolid& solid, double density = 1.0) {
  std::array<std::vector<double>, 3> x, w;
  for (int d = 0; d < 3; ++d)
    // ceil(5p / 2): exact for x x^T det J (degree 5p - 1). (4p + 1) / 2 + 1 fell short for p >= 3.
    span_rule(solid.knots(d), (5 * solid.degree(d) + 1) / 2, x[d], w[d]);
  double V = 0;
  Point first(0.0);
  glm::dmat3 second(0.0);  // integral of x x^T det J
  detail::for_grid_slabs(solid, x[0], x[1], x[2], [&](const GridSamples& g, std::size_t k0) {
    for (std::size_t k = 0; k < g.params[2].size(); ++k)
      for (std::size_t j = 0; j < x[1].size(); ++j)
        for (std::size_t i = 0; i < x[0].size(); ++i) {
          const std::size_t n = g.index(i, j, k);
          const double dv = w[0][i] * w[1][j] * w[2][k0 + k] * g.jacobian(n);
          const Point& p = g.x[n];
          V += dv;
          first += dv * p;
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) second[a][b] += dv * p[a] * p[b];
        }
  });
  MassProperties m;
  m.volume = V;
  m.mass = density * std::abs(V);
  if (V == 0) return m;
  m.centroid = first / V;
  // Covariance about the centroid, then the inertia tensor I = tr(C) 1 - C.
  glm::dmat3 C(0.0);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      C[a][b] = density * (second[a][b] - V * m.centroid[a] * m.centroid[b]);
  if (V < 0) C = -C;
  const double tr = C[0][0] + C[1][1] + C[2][2];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) m.inertia[a][b] = (a == b ? tr : 0.0) - C[a][b];
  return m;
}

/// Volume alone (signed), exact to rounding.
inline double volume(const BSplineSolid& solid) {
  std::array<std::vector<double>, 3> x, w;
  for (int d = 0; d < 3; ++d) span_rule(solid.knots(d), (3 * solid.degree(d) + 1) / 2, x[d], w[d]);
  double V = 0;
  detail::for_grid_slabs(solid, x[0], x[1], x[2], [&](const GridSamples& g, std::size_t k0) {
    for (std::size_t k = 0; k < g.params[2].size(); ++k)
      for (std::size_t j = 0; j < x[1].size(); ++j)
        for (std::size_t i = 0; i < x[0].size(); ++i)
          V += w[0][i] * w[1][j] * w[2][k0 + k] * g.jacobian(g.index(i, j, k));
  });
  return V;
}

struct JacobianRange {
  double min = 0, max = 0;
  MaterialCoords argmin;  ///< material coordinates (u, v, w) of the smallest value
};

/// Smallest and largest det J at the centres of a grid of `per_span` cells per knot span in every
/// direction: a fold shows as min <= 0. Cell centres leave out the faces, where a collapsed face
/// (the axis u = 0 of a contour solid) has det J = 0 by construction. A sampled bound, not a
/// certificate.
inline JacobianRange jacobian_range(const BSplineSolid& solid, int per_span = 4) {
  std::array<std::vector<double>, 3> t;
  for (int d = 0; d < 3; ++d) {
    const auto& kv = solid.knots(d);
    for (int s = kv.degree; s < kv.size(); ++s) {
      const double a = kv.knots[s], b = kv.knots[s + 1];
      if (!(b > a)) continue;
      for (int i = 0; i < per_span; ++i) t[d].push_back(a + (b - a) * (i + 0.5) / per_span);
    }
  }
  JacobianRange r{INFINITY, -INFINITY, MaterialCoords()};
  detail::for_grid_slabs(solid, t[0], t[1], t[2], [&](const GridSamples& g, std::size_t k0) {
    for (std::size_t k = 0; k < g.params[2].size(); ++k)
      for (std::size_t j = 0; j < t[1].size(); ++j)
        for (std::size_t i = 0; i < t[0].size(); ++i) {
          const double J = g.jacobian(g.index(i, j, k));
          if (J < r.min) r.min = J, r.argmin = MaterialCoords(t[0][i], t[1][j], t[2][k0 + k]);
          r.max = std::max(r.max, J);
        }
  });
  return r;
}

}  // namespace bsolid
