#pragma once
// Implemented in src/io/section_mesh.cpp.
//
// Triangulating a cross-section for its section map (section_map.hpp): CGAL's constrained
// Delaunay triangulation of the polygon, refined by Mesh_2 (Delaunay refinement). This header
// includes none of CGAL.
#include <bsolid/section_map.hpp>

#include <vector>

namespace bsolid::io {

struct SectionMeshOptions {
  /// Longest triangle edge as a fraction of sqrt(polygon area): 1/20 gives about a thousand
  /// triangles inside the polygon's own boundary vertices, enough that the piecewise-linear
  /// mean-value map is smooth on the scale of the solid's control net.
  double size = 1.0 / 20;
  /// Mesh_2's shape bound B = 1 / (4 sin^2 theta) for the smallest angle theta; 0.125 is about
  /// 20.7 degrees, the largest bound Mesh_2 is guaranteed to terminate with.
  double shape = 0.125;
};

/// A triangulation of a simple counter-clockwise polygon (no repeated closing vertex) in the
/// SectionMesh layout: the polygon's vertices first, in order, then the points refinement added
/// (inside, or on polygon edges where an edge was split); triangles counter-clockwise. Throws
/// Error for a polygon that crosses itself, runs clockwise or repeats a vertex.
SectionMesh triangulate_section(const std::vector<Point2>& polygon,
                                const SectionMeshOptions& options = {});

}  // namespace bsolid::io
