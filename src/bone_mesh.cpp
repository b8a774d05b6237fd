// Bone meshes: OpenMesh and VTK readers into one triangle soup, a manifold check of our own (the
// readers repair or drop what they cannot store, and a silent repair would hide a broken file),
// and CGAL's AABB tree for closest points and ray hits.
#include <bsolid/errors.hpp>
#include <bsolid/io/bone_mesh.hpp>
#include "cgal_triangles.hpp"
#include "path_util.hpp"
#include "vtk_util.hpp"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <tuple>
#include <utility>

namespace bsolid::io {

using detail::lower_extension;

namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

// Keeps every face the file names, as the file names it, before OpenMesh's topology decides
// whether (and how) to store it.
class RecordingImporter : public OpenMesh::IO::ImporterT<PolyMesh> {
 public:
  using ImporterT::ImporterT;
  std::vector<std::vector<int>> faces;
  OpenMesh::FaceHandle add_face(const VHandles& idx) override {
    std::vector<int> f;
    f.reserve(idx.size());
    for (const auto& h : idx) f.push_back(h.idx());
    faces.push_back(std::move(f));
    return ImporterT::add_face(idx);
  }
};

// Fans polygons into triangles; drops triangles with a repeated or invalid vertex or no area.
void add_polygons(BoneMesh& m, const std::vector<std::vector<int>>& faces,
                  const std::string& file) {
  const int nv = static_cast<int>(m.vertices.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& p = faces[f];
    for (int v : p)
      if (v < 0 || v >= nv)
        throw DataError(file, "",
                        "face " + std::to_string(f) + " names vertex " + std::to_string(v) +
                            ", but the file has " + std::to_string(nv) + " vertices");
    for (std::size_t k = 1; k + 1 < p.size(); ++k) {
      const std::array<int, 3> t{p[0], p[k], p[k + 1]};
      const Vector n =
          glm::cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]);
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !(glm::length(n) > 0)) {
        ++m.dropped_degenerate;
        continue;
      }
      m.triangles.push_back(t);
    }
  }
}

BoneMesh read_openmesh(const std::filesystem::path& path) {
  PolyMesh mesh;
  RecordingImporter importer(mesh);
  OpenMesh::IO::Options opt;
  // OpenMesh reports the faces it had to duplicate on its error stream; the manifold check below
  // says the same with indices, so its messages are not shown.
  const bool was = ::omerr().is_enabled();
  ::omerr().disable();
  const bool ok = OpenMesh::IO::IOManager().read(path.string(), importer, opt);
  if (was) ::omerr().enable();
  if (!ok) throw DataError(path.string(), "", "OpenMesh cannot read this file as a mesh");
  BoneMesh m;
  // Vertices the importer added for faces it had to duplicate come after the file's own; the
  // recorded faces refer to the file's alone.
  const int n = static_cast<int>(mesh.n_vertices());
  m.vertices.reserve(n);
  for (int i = 0; i < n; ++i) {
    const auto& p = mesh.point(PolyMesh::VertexHandle(i));
    m.vertices.push_back(Point(p[0], p[1], p[2]));
  }
  add_polygons(m, importer.faces, path.string());
  return m;
}

BoneMesh read_vtp(const std::filesystem::path& path) {
  vtkNew<vtkXMLPolyDataReader> reader;
  if (!reader->CanReadFile(path.string().c_str()))
    throw DataError(path.string(), "", "not a VTK XML PolyData file");
  reader->SetFileName(path.string().c_str());
  const bool failed = detail::update_quietly(reader);  // the DataError below says it once
  vtkPolyData* pd = reader->GetOutput();
  if (failed || !pd || !pd->GetPoints())
    throw DataError(path.string(), "", "VTK cannot read this PolyData file");
  BoneMesh m;
  const vtkIdType n = pd->GetNumberOfPoints();
  m.vertices.reserve(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    pd->GetPoint(i, p);
    m.vertices.push_back(Point(p[0], p[1], p[2]));
  }
  std::vector<std::vector<int>> faces;
  vtkNew<vtkIdList> ids;
  vtkCellArray* polys = pd->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(ids);) {
    std::vector<int> f(static_cast<std::size_t>(ids->GetNumberOfIds()));
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) f[k] = static_cast<int>(ids->GetId(k));
    faces.push_back(std::move(f));
  }
  // Strips: triangle k is (k, k + 1, k + 2), every other one flipped to keep the orientation.
  vtkCellArray* strips = pd->GetStrips();
  for (strips->InitTraversal(); strips->GetNextCell(ids);)
    for (vtkIdType k = 0; k + 2 < ids->GetNumberOfIds(); ++k) {
      const int a = static_cast<int>(ids->GetId(k)), b = static_cast<int>(ids->GetId(k + 1)),
                c = static_cast<int>(ids->GetId(k + 2));
      faces.push_back(k % 2 == 0 ? std::vector<int>{a, b, c} : std::vector<int>{b, a, c});
    }
  add_polygons(m, faces, path.string());
  return m;
}

}  // namespace

std::vector<std::string> bone_mesh_extensions() {
  return {".obj", ".off", ".ply", ".stl", ".vtp"};
}

void check_manifold(BoneMesh& m, const std::string& file) {
  // Edge -> the triangles on it.
  std::map<std::pair<int, int>, std::vector<int>> edges;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
      if (a > b) std::swap(a, b);
      edges[{a, b}].push_back(static_cast<int>(t));
    }
  m.boundary_edges = 0;
  for (const auto& [e, tris] : edges) {
    if (tris.size() > 2)
      throw DataError(file, "",
                      "not a manifold surface: the edge between vertices " +
                          std::to_string(e.first) + " and " + std::to_string(e.second) +
                          " (0-based) lies on " + std::to_string(tris.size()) + " triangles");
    if (tris.size() == 1) ++m.boundary_edges;
  }
  // Around each vertex: its triangles, joined when they share an edge through the vertex, must
  // form one connected fan (two cones meeting at a vertex do not).
  std::vector<std::vector<int>> around(m.vertices.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int v : m.triangles[t]) around[v].push_back(static_cast<int>(t));
  for (std::size_t v = 0; v < around.size(); ++v) {
    const auto& tris = around[v];
    if (tris.size() < 2) continue;
    std::vector<int> parent(tris.size());
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&](int i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    std::map<int, int> first_on;  // other vertex of an edge through v -> first triangle index
    for (std::size_t i = 0; i < tris.size(); ++i)
      for (int w : m.triangles[tris[i]]) {
        if (w == static_cast<int>(v)) continue;
        const auto [it, inserted] = first_on.emplace(w, static_cast<int>(i));
        if (!inserted) parent[find(static_cast<int>(i))] = find(it->second);
      }
    int groups = 0;
    for (std::size_t i = 0; i < tris.size(); ++i)
      groups += find(static_cast<int>(i)) == static_cast<int>(i);
    if (groups > 1)
      throw DataError(file, "",
                      "not a manifold surface: " + std::to_string(groups) +
                          " separate fans of triangles meet at vertex " + std::to_string(v) +
                          " (0-based)");
  }
}

BoneMesh read_bone_mesh(const std::filesystem::path& path, double scale) {
  const std::string file = path.string(), ext = lower_extension(path);
  if (!std::filesystem::is_regular_file(path)) throw DataError(file, "", "no such file");
  if (!(scale > 0) || !std::isfinite(scale))
    throw DataError(file, "", "the scale must be a finite number > 0");
  BoneMesh m;
  if (ext == ".vtp") {
    m = read_vtp(path);
  } else if (ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl") {
    m = read_openmesh(path);
  } else {
    throw DataError(file, "",
                    "unknown bone mesh format \"" + ext + "\" (known: .obj .off .ply .stl .vtp)");
  }
  m.name = path.filename().string();
  if (m.triangles.empty()) throw DataError(file, "", "the mesh has no triangles");
  for (Point& p : m.vertices) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw DataError(file, "", "the mesh has a vertex that is not a finite point");
    p *= scale;
  }
  check_manifold(m, file);
  return m;
}

// ---- the AABB tree ----

namespace {
using namespace detail::aabb;
using K = detail::aabb::Kernel;
}  // namespace

struct BoneSet::Impl {
  std::vector<BoneMesh> meshes;
  Triangles triangles;
  std::vector<std::pair<int, int>> owner;  // (mesh, triangle) of each tree triangle
  Tree tree;

  std::pair<int, int> who(Triangles::const_iterator it) const {
    return owner[static_cast<std::size_t>(it - triangles.begin())];
  }
};

BoneSet::BoneSet() : impl_(std::make_unique<Impl>()) {}
BoneSet::BoneSet(std::vector<BoneMesh> meshes) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.meshes = std::move(meshes);
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    const BoneMesh& m = s.meshes[i];
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const auto& tri = m.triangles[t];
      s.triangles.emplace_back(cgal(m.vertices[tri[0]]), cgal(m.vertices[tri[1]]),
                               cgal(m.vertices[tri[2]]));
      s.owner.emplace_back(static_cast<int>(i), static_cast<int>(t));
    }
  }
  if (!s.triangles.empty()) {
    s.tree.insert(s.triangles.cbegin(), s.triangles.cend());
    s.tree.build();
    s.tree.accelerate_distance_queries();
  }
}
BoneSet::BoneSet(BoneSet&&) noexcept = default;
BoneSet& BoneSet::operator=(BoneSet&&) noexcept = default;
BoneSet::~BoneSet() = default;

bool BoneSet::empty() const {
  return impl_->triangles.empty();
}
const std::vector<BoneMesh>& BoneSet::meshes() const {
  return impl_->meshes;
}

SurfacePoint BoneSet::closest(const Point& p) const {
  if (empty()) throw Error("bone set: no triangles to find a closest point on");
  const auto [q, id] = impl_->tree.closest_point_and_primitive(cgal(p));
  SurfacePoint s;
  s.point = ours(q);
  s.distance = glm::length(s.point - p);
  std::tie(s.mesh, s.triangle) = impl_->who(id);
  return s;
}

std::optional<SurfacePoint> BoneSet::intersect(const Ray& ray) const {
  if (empty()) return std::nullopt;
  const K::Ray_3 r(cgal(ray.origin),
                   K::Vector_3(ray.direction.x, ray.direction.y, ray.direction.z));
  const auto hit = impl_->tree.first_intersection(r);
  if (!hit) return std::nullopt;
  SurfacePoint s;
  if (const K::Point_3* p = boost::get<K::Point_3>(&hit->first)) {
    s.point = ours(*p);
  } else if (const K::Segment_3* seg = boost::get<K::Segment_3>(&hit->first)) {
    // The ray runs in the triangle's plane: it first meets the segment's nearer end.
    const Point a = ours(seg->source()), b = ours(seg->target());
    s.point =
        glm::dot(a - ray.origin, ray.direction) <= glm::dot(b - ray.origin, ray.direction) ? a : b;
  } else {
    return std::nullopt;
  }
  s.distance = glm::dot(s.point - ray.origin, ray.direction);
  std::tie(s.mesh, s.triangle) = impl_->who(hit->second);
  return s;
}

Vector BoneSet::normal(const SurfacePoint& s) const {
  const BoneMesh& m = impl_->meshes.at(static_cast<std::size_t>(s.mesh));
  const auto& t = m.triangles.at(static_cast<std::size_t>(s.triangle));
  return glm::normalize(
      glm::cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
}

}  // namespace bsolid::io
