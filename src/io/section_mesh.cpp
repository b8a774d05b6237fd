// CGAL constrained Delaunay triangulation + Mesh_2 refinement of a section polygon.
#include <bsolid/io/section_mesh.hpp>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <cmath>
#include <map>
#include <string>

namespace bsolid::io {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
}  // namespace

SectionMesh triangulate_section(const std::vector<Point2>& polygon,
                                const SectionMeshOptions& options) {
  const std::size_t n = polygon.size();
  if (n < 3) throw Error("section mesh: a polygon needs at least 3 vertices");
  if (!(options.size > 0) || !(options.shape > 0) || options.shape > 0.125)
    throw Error("section mesh: size must be > 0 and shape in (0, 0.125]");
  std::vector<K::Point_2> pts;
  for (const Point2& p : polygon) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
      throw Error("section mesh: a polygon vertex is not finite");
    pts.emplace_back(p[0], p[1]);
  }
  // is_simple also refuses repeated vertices; the constraints of a crossing polygon would meet
  // at constructed points this kernel cannot represent exactly.
  const K kernel;
  if (!CGAL::is_simple_2(pts.begin(), pts.end(), kernel))
    throw Error("section mesh: the polygon crosses or touches itself");
  if (CGAL::orientation_2(pts.begin(), pts.end(), kernel) != CGAL::COUNTERCLOCKWISE)
    throw Error("section mesh: the polygon runs clockwise");

  CDT cdt;
  std::vector<CDT::Vertex_handle> vh(n);
  for (std::size_t k = 0; k < n; ++k) vh[k] = cdt.insert(K::Point_2(polygon[k][0], polygon[k][1]));
  for (std::size_t k = 0; k < n; ++k) cdt.insert_constraint(vh[k], vh[(k + 1) % n]);
  const double size = options.size * std::sqrt(detail::section::signed_area(polygon));
  // Without seeds Mesh_2 meshes every bounded component: here the polygon's inside.
  CGAL::refine_Delaunay_mesh_2(cdt, Criteria(options.shape, size));

  SectionMesh mesh;
  std::map<CDT::Vertex_handle, int> index;
  for (std::size_t k = 0; k < n; ++k) {
    index.emplace(vh[k], static_cast<int>(k));
    mesh.vertices.push_back(polygon[k]);
  }
  const auto id = [&](CDT::Vertex_handle v) {
    const auto [it, added] = index.emplace(v, static_cast<int>(mesh.vertices.size()));
    if (added) mesh.vertices.push_back({v->point().x(), v->point().y()});
    return it->second;
  };
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->is_in_domain())
      mesh.triangles.push_back({id(f->vertex(0)), id(f->vertex(1)), id(f->vertex(2))});
  if (mesh.triangles.empty()) throw Error("section mesh: no triangle inside the polygon");
  return mesh;
}

}  // namespace bsolid::io
