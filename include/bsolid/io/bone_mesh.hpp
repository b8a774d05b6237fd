#pragma once
// Implemented in src/io/bone_mesh.cpp.
//
// Bone surface meshes (Sect. 6): reading them, and the two queries the profile input needs on
// them: the closest surface point (snapping origin and insertion points onto the bones) and the
// first hit along a ray (picking without a depth buffer). Both go through a CGAL AABB tree over
// all the meshes' triangles; this header includes none of CGAL, OpenMesh or VTK.
#include <bsolid/picking.hpp>
#include <bsolid/types.hpp>

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace bsolid::io {

/// A triangulated surface. Polygons of the file are fanned into triangles; triangles with a
/// repeated vertex or no area are dropped and counted.
struct BoneMesh {
  std::string name;  ///< the file's name, for messages
  std::vector<Point> vertices;
  std::vector<std::array<int, 3>> triangles;
  int dropped_degenerate = 0;  ///< triangles without area left out
  int boundary_edges = 0;      ///< edges of one triangle only (holes; allowed)
};

/// The file extensions read_bone_mesh understands (".obj", ".off", ".ply", ".stl", ".vtp").
std::vector<std::string> bone_mesh_extensions();

/// Reads a bone mesh: OBJ, OFF, PLY or STL through OpenMesh, VTP (VTK XML PolyData, as OpenSim
/// ships its bones) through VTK; coordinates are multiplied by `scale` (e.g. 1000 for OpenSim's
/// metres to millimetres). Throws DataError(file, "", reason) for a file that cannot be read,
/// has no triangles, or is not a manifold surface (see check_manifold).
BoneMesh read_bone_mesh(const std::filesystem::path& path, double scale = 1.0);

/// Throws DataError(file, "", reason) unless the mesh is a manifold surface, possibly with
/// boundary: every edge lies on at most two triangles, and the triangles around each vertex form
/// one fan (one disc or half-disc), so a closest point has one well-defined side. Sets
/// boundary_edges.
void check_manifold(BoneMesh& mesh, const std::string& file);

/// A point on one of a BoneSet's meshes.
struct SurfacePoint {
  Point point{0.0};
  double distance = 0;  ///< from the query point (closest) or along the ray (intersect)
  int mesh = -1;        ///< index into BoneSet::meshes()
  int triangle = -1;    ///< index into that mesh's triangles
};

/// The union of some bone meshes with an AABB tree over their triangles.
class BoneSet {
 public:
  BoneSet();
  explicit BoneSet(std::vector<BoneMesh> meshes);
  BoneSet(BoneSet&&) noexcept;
  BoneSet& operator=(BoneSet&&) noexcept;
  ~BoneSet();

  bool empty() const;
  const std::vector<BoneMesh>& meshes() const;

  /// The closest point of any mesh to p. Requires !empty().
  SurfacePoint closest(const Point& p) const;
  /// The first point where the ray meets a mesh; nullopt when it meets none.
  std::optional<SurfacePoint> intersect(const Ray& ray) const;
  /// Unit normal of a surface point's triangle (by the triangle's vertex order).
  Vector normal(const SurfacePoint& s) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bsolid::io
