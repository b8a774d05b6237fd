#pragma once
// Nested solids as free-form deformation (Sect. 7): a model (a solid's control points, a mesh's
// vertices, fibre polylines) embedded in an enveloping solid is stored as the material coordinates
// of its points in that solid; when the enveloping solid's control points move, the points are
// re-evaluated there, x'_i = x'(u_i, v_i, w_i).
//
// An embedded solid is deformed through its control points, so it stays a B-spline solid of the
// same knots; its surface then follows the envelope approximately (exactly for an affine change).
// Affine invariance: the basis functions sum to one, so moving every control point of the envelope
// by x -> A x + b moves every point of it, hence every embedded point, by the same map (to
// rounding).
#include <bsolid/inversion.hpp>
#include <bsolid/solid.hpp>

#include <glm/mat3x3.hpp>

#include <algorithm>
#include <span>
#include <vector>

namespace bsolid {

/// Material coordinates of embedded points in an enveloping solid.
struct Embedding {
  std::vector<MaterialCoords> material;  ///< (u, v, w) per point, in the envelope's domain
  std::vector<double> residual;          ///< |x(material) - point| per point, model units
  std::vector<std::size_t> outside;      ///< indices of the points farther than `tolerance` from it
  double max_residual = 0;               ///< model units
  double tolerance = 0;                  ///< model units
};

/// Inverts every point in `outer` (inversion.hpp). A point outside keeps the material coordinates
/// of its nearest point found on the envelope's boundary and is listed in `outside`.
inline Embedding embed_points(const BSplineSolid& outer, std::span<const Point> points,
                              const InversionOptions& options = {}) {
  Embedding e;
  e.tolerance = inversion_tolerance(outer, options);
  const std::vector<MaterialPoint> m = invert_points(outer, points, options);
  e.material.reserve(m.size());
  e.residual.reserve(m.size());
  for (std::size_t i = 0; i < m.size(); ++i) {
    e.material.push_back(m[i].material);
    e.residual.push_back(m[i].residual);
    e.max_residual = std::max(e.max_residual, m[i].residual);
    if (!m[i].inside) e.outside.push_back(i);
  }
  return e;
}

/// The embedded points in the (changed) envelope: x'(material_i).
inline std::vector<Point> deform_points(const BSplineSolid& outer,
                                        std::span<const MaterialCoords> material) {
  return evaluate_points(outer, material);
}

/// An embedded solid in the (changed) envelope: `inner`'s knots, control points at x'(material_i)
/// (`material` holds one entry per stored control point of `inner`, wrapped copies included).
inline BSplineSolid deform_solid(const BSplineSolid& inner,
                                 std::span<const MaterialCoords> material,
                                 const BSplineSolid& outer) {
  return BSplineSolid(inner.knot_vectors(), evaluate_points(outer, material));
}

/// The solid whose control points are A q + b: by affine invariance, x -> A x + b of the solid.
inline BSplineSolid affine_image(const BSplineSolid& solid, const glm::dmat3& A, const Vector& b) {
  std::vector<Point> q = solid.control_points();
  for (Point& p : q) p = A * p + b;
  return BSplineSolid(solid.knot_vectors(), std::move(q));
}

}  // namespace bsolid
