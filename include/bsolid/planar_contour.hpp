#pragma once
// A closed polygon in space seen in its least-squares plane: normal (oriented by Newell's sign),
// in-plane frame, area, area centroid, perimeter and flatness. What the contour CVSF (Sect. 4.1)
// and the profile CVSF (Sect. 6.3) know of each input loop.
#include <bsolid/detail/symmetric_eigen3.hpp>
#include <bsolid/types.hpp>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>

namespace bsolid {

/// A closed polygon seen in its least-squares plane.
struct PlanarContour {
  Point mean{0.0};     ///< vertex mean, a point of the plane
  Vector normal{0.0};  ///< unit normal; the polygon runs counter-clockwise about it (Newell's sign)
  Vector e1{0.0}, e2{0.0};  ///< in-plane frame, e1 x e2 = normal
  double area = 0;          ///< enclosed area in the plane (>= 0; 0 for a degenerate polygon)
  /// Area centroid in the plane (the vertex mean is biased by uneven spacing).
  Point centroid{0.0};
  double perimeter = 0;
  double off_plane = 0;  ///< largest distance of a vertex from the plane
  /// In-plane coordinates of a point.
  std::array<double, 2> project(const Point& x) const {
    return {glm::dot(x - mean, e1), glm::dot(x - mean, e2)};
  }
};

/// Plane (least squares: the covariance's smallest eigenvector), area and area centroid of a
/// closed polygon given by its vertices in order (not repeating the first).
inline PlanarContour analyse_contour(std::span<const Point> pts) {
  PlanarContour c;
  const std::size_t n = pts.size();
  if (n == 0) return c;
  for (const Point& p : pts) c.mean += p;
  c.mean /= static_cast<double>(n);
  glm::dmat3 cov(0.0);
  Vector newell(0.0);
  for (std::size_t j = 0; j < n; ++j) {
    const Vector d = pts[j] - c.mean, e = pts[(j + 1) % n] - c.mean;
    cov += glm::outerProduct(d, d);
    newell += glm::cross(d, e);
    c.perimeter += glm::length(e - d);
  }
  glm::dvec3 moments;
  glm::dmat3 axes;
  detail::symmetric_eigen3(cov, moments, axes);
  c.normal = glm::normalize(axes[0]);
  if (glm::dot(c.normal, newell) < 0) c.normal = -c.normal;
  c.e1 = glm::normalize(axes[2]);
  c.e2 = glm::cross(c.normal, c.e1);
  double A2 = 0, cx = 0, cy = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const auto a = c.project(pts[j]), b = c.project(pts[(j + 1) % n]);
    const double cr = a[0] * b[1] - b[0] * a[1];
    A2 += cr;
    cx += (a[0] + b[0]) * cr;
    cy += (a[1] + b[1]) * cr;
    c.off_plane = std::max(c.off_plane, std::abs(glm::dot(pts[j] - c.mean, c.normal)));
  }
  c.area = 0.5 * A2;
  c.centroid = A2 != 0 ? c.mean + (cx / (3 * A2)) * c.e1 + (cy / (3 * A2)) * c.e2 : c.mean;
  return c;
}

}  // namespace bsolid
