#pragma once
// Private: the CGAL AABB tree over triangles that bone snapping (bone_mesh.cpp) and the surface
// fidelity measure (inputs/surface_fidelity.cpp) share, with conversions to and from points.
#include <bsolid/types.hpp>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <vector>

namespace bsolid::io::detail::aabb {

using Kernel = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

inline Kernel::Point_3 cgal(const Point& p) {
  return Kernel::Point_3(p.x, p.y, p.z);
}
inline Point ours(const Kernel::Point_3& p) {
  return Point(p.x(), p.y(), p.z());
}

}  // namespace bsolid::io::detail::aabb
