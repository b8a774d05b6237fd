// The fidelity measure of the fits from a surface (label volumes, inputs/volume.cpp, against their
// marching-cubes surface; surface meshes, inputs/mesh.cpp, against the mesh): the two-sided
// distance between the solid's boundary and the source surface, through CGAL AABB trees.
#include "io/inputs/surface_fidelity.hpp"

#include "io/cgal_triangles.hpp"

#include <bsolid/tessellate.hpp>

#include <algorithm>
#include <cmath>

namespace bsolid::io::detail {

namespace {

using namespace aabb;

// One side of the two-sided distance: from points spread over `from` (each triangle's centroid,
// weighted by its area, and every vertex for the largest distance) to the surface in `to`.
struct OneSide {
  double largest = 0, weighted_sq = 0, area = 0;
};
OneSide one_side(const std::vector<Point>& v, const std::vector<std::array<int, 3>>& t,
                 const Tree& to) {
  OneSide s;
  for (const Point& p : v) s.largest = std::max(s.largest, std::sqrt(to.squared_distance(cgal(p))));
  for (const auto& tri : t) {
    const Point c = (v[tri[0]] + v[tri[1]] + v[tri[2]]) / 3.0;
    const double a = 0.5 * glm::length(glm::cross(v[tri[1]] - v[tri[0]], v[tri[2]] - v[tri[0]]));
    const double d2 = to.squared_distance(cgal(c));
    s.largest = std::max(s.largest, std::sqrt(d2));
    s.weighted_sq += a * d2;
    s.area += a;
  }
  return s;
}

Triangles cgal_triangles(const std::vector<Point>& v, const std::vector<std::array<int, 3>>& t) {
  Triangles out;
  out.reserve(t.size());
  for (const auto& tri : t) out.emplace_back(cgal(v[tri[0]]), cgal(v[tri[1]]), cgal(v[tri[2]]));
  return out;
}

}  // namespace

void surface_fidelity(const BSplineSolid& solid, const std::vector<Point>& vertices,
                      const std::vector<std::array<int, 3>>& triangles, FitReport& report) {
  surface_fidelity({&solid}, {{false, false}}, vertices, triangles, report);
}

void surface_fidelity(const std::vector<const BSplineSolid*>& solids,
                      const std::vector<std::array<bool, 2>>& inner_caps,
                      const std::vector<Point>& vertices,
                      const std::vector<std::array<int, 3>>& triangles, FitReport& report) {
  std::vector<Point> points;
  std::vector<std::array<int, 3>> bt;
  for (std::size_t r = 0; r < solids.size(); ++r) {
    const BSplineSolid& solid = *solids[r];
    // The boundary sampled at 4 samples per knot span along v and w (at least 32), 8 across the
    // end caps: the chords then stay within ~1e-3 of a span's length of the surface.
    std::array<int, 3> res{};
    for (int d = 0; d < 3; ++d) {
      const KnotVector& kv = solid.knots(d);
      int spans = 0;
      for (int i = kv.degree; i < kv.size(); ++i) spans += kv.knots[i + 1] > kv.knots[i];
      res[d] = std::max(d == 0 ? 8 : 32, 4 * std::max(spans, 1) + (solid.closed(d) ? 0 : 1));
    }
    const SurfaceTessellation b = tessellate_surface(solid, res);
    // Only the points of the triangles kept: every point counts for the largest distance.
    std::vector<int> index(b.points.size(), -1);
    const auto point = [&](std::size_t i) {
      if (index[i] < 0) index[i] = static_cast<int>(points.size()), points.push_back(b.points[i]);
      return index[i];
    };
    for (std::size_t n = 0; n < b.triangles.size(); ++n) {
      // A cap where branches meet (face w = 0 or w = 1) is inside their union: not part of its
      // boundary.
      bool inner = false;
      for (int end = 0; end < 2; ++end) {
        const BoundaryFace& cap = b.faces[4 + end];
        inner = inner || (inner_caps[r][end] && n >= cap.first_triangle &&
                          n < cap.first_triangle + cap.triangle_count);
      }
      const auto& t = b.triangles[n];
      if (!inner) bt.push_back({point(t[0]), point(t[1]), point(t[2])});
    }
  }
  const Triangles st = cgal_triangles(vertices, triangles), sb = cgal_triangles(points, bt);
  Tree source(st.cbegin(), st.cend()), boundary(sb.cbegin(), sb.cend());
  source.accelerate_distance_queries();
  boundary.accelerate_distance_queries();
  const OneSide a = one_side(points, bt, source), c = one_side(vertices, triangles, boundary);
  report.surface_hausdorff = std::max(a.largest, c.largest);
  // Each surface's own area-weighted mean square, then the mean of the two.
  report.surface_rms = std::sqrt(0.5 * (a.weighted_sq / a.area + c.weighted_sq / c.area));
}

}  // namespace bsolid::io::detail
