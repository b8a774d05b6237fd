// The .obj output: tessellate.hpp's boundary surface with vertex normals, written by OpenMesh.
#include <bsolid/tessellate.hpp>

#include "io/plugins.hpp"

// MeshIO.hh must come before the mesh type so that the readers and writers are registered.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace bsolid::io::detail {

namespace {
struct ObjTraits : OpenMesh::DefaultTraits {
  // Double in memory like the rest of bsolid; the OBJ writer rounds to float (see write_obj).
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using ObjMesh = OpenMesh::TriMesh_ArrayKernelT<ObjTraits>;

OpenMesh::Vec3d vec(const glm::dvec3& p) {
  return {p.x, p.y, p.z};
}

// OpenMesh logs "[OBJWriter] : write file" on every write, which reads as a problem in a
// command-line tool, and prints its errors to stderr, where they would only repeat our exception.
// While one lives, the log is off and errors go to `text` instead (OpenMesh's streams are
// process-wide, so writes from several threads at once would share this).
class CapturedErrors {
 public:
  CapturedErrors()
      : log_was_on_(omlog().is_enabled()), err_to_cerr_(omerr().disconnect(std::cerr)) {
    omlog().disable();
    omerr().connect(buffer_);
  }
  ~CapturedErrors() {
    omerr().disconnect(buffer_);
    if (err_to_cerr_) omerr().connect(std::cerr);
    if (log_was_on_) omlog().enable();
  }
  CapturedErrors(const CapturedErrors&) = delete;
  CapturedErrors& operator=(const CapturedErrors&) = delete;

  std::string text() {
    omerr().flush();
    std::string t = buffer_.str();
    while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
    return t;
  }

 private:
  bool log_was_on_, err_to_cerr_;
  std::ostringstream buffer_;
};
// For each point, the first point that coincides with it (within eps): the boundary faces are
// tessellated one by one, so their seams (the closed v, the edges of the end caps, the collapsed
// axis) repeat points. Sharing them makes the surface watertight, so bsfit reads its own .obj back
// as a closed mesh.
std::vector<std::size_t> weld(const std::vector<Point>& p, double eps) {
  std::vector<std::size_t> order(p.size()), rep(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) order[i] = rep[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return p[a].x < p[b].x || (p[a].x == p[b].x && a < b);
  });
  for (std::size_t a = 0; a < order.size(); ++a) {
    const std::size_t i = order[a];
    for (std::size_t b = a + 1; b < order.size() && p[order[b]].x - p[i].x <= eps; ++b) {
      const std::size_t j = order[b];
      if (rep[j] == j && glm::length(p[j] - p[i]) <= eps) rep[j] = rep[i];
    }
  }
  // Representatives first in index order, so each point's representative is its smallest twin.
  for (std::size_t i = 0; i < p.size(); ++i) rep[i] = std::min(rep[i], rep[rep[i]]);
  return rep;
}

// Gives face `fh`, made of vertices `corner`, the texture coordinates `st` of its corners (a
// half-edge's texture coordinate belongs to the vertex it points to).
void set_corner_texcoords(ObjMesh& mesh, ObjMesh::FaceHandle fh,
                          const std::array<ObjMesh::VertexHandle, 3>& corner,
                          const std::array<std::array<double, 2>, 3>& st) {
  for (const auto heh : mesh.fh_range(fh)) {
    const auto to = mesh.to_vertex_handle(heh);
    for (int r = 0; r < 3; ++r)
      if (corner[r] == to)
        mesh.set_texcoord2D(
            heh, ObjMesh::TexCoord2D(static_cast<float>(st[r][0]), static_cast<float>(st[r][1])));
  }
}
}  // namespace

void write_obj(const std::filesystem::path& path, const Regions& regions,
               const OutputOptions& options) {
  ObjMesh mesh;
  mesh.request_vertex_normals();
  // Texture coordinates per face corner (vt in the f lines), since welded points on the closed v
  // seam and at the collapsed axis carry several.
  mesh.request_halfedge_texcoords2D();
  std::vector<std::size_t> first_face;  // of each region, in the mesh's (and the file's) face order
  std::optional<CapturedErrors> refusals(std::in_place);  // handled below, not worth a message
  for (const auto& region : regions) {
    SurfaceTessellation s;
    try {
      s = with_texture_coordinates(
          region.solid, tessellate_surface(region.solid, output_resolution(region.solid, options)));
    } catch (const Error& e) {
      throw Error(path.string() + ": " + e.what());
    }
    first_face.push_back(mesh.n_faces());
    const std::vector<std::size_t> rep = weld(s.points, 1e-9 * region.solid.model_size());
    std::vector<ObjMesh::VertexHandle> vh(s.points.size());
    for (std::size_t n = 0; n < s.points.size(); ++n) {
      if (rep[n] != n) continue;
      vh[n] = mesh.add_vertex(vec(s.points[n]));
      mesh.set_normal(vh[n], vec(s.normals[n]));
    }
    for (std::size_t n = 0; n < s.points.size(); ++n) vh[n] = vh[rep[n]];
    for (const auto& t : s.triangles) {
      // A triangle whose corners welded together has no area left.
      if (rep[t[0]] == rep[t[1]] || rep[t[1]] == rep[t[2]] || rep[t[0]] == rep[t[2]]) continue;
      const std::array<std::array<double, 2>, 3> st{s.texture[t[0]], s.texture[t[1]],
                                                    s.texture[t[2]]};
      if (const auto fh = mesh.add_face(vh[t[0]], vh[t[1]], vh[t[2]]); fh.is_valid()) {
        set_corner_texcoords(mesh, fh, {vh[t[0]], vh[t[1]], vh[t[2]]}, st);
        continue;
      }
      // The half-edge structure refuses a triangle that would make a vertex or edge non-manifold
      // (possible where slivers were dropped around a collapsed edge); OBJ itself has no such
      // limit, so the triangle gets corners of its own rather than a hole.
      ObjMesh::VertexHandle own[3];
      for (int r = 0; r < 3; ++r) {
        own[r] = mesh.add_vertex(vec(s.points[t[r]]));
        mesh.set_normal(own[r], vec(s.normals[t[r]]));
      }
      const auto fh = mesh.add_face(own[0], own[1], own[2]);
      if (!fh.is_valid())
        throw Error(path.string() + ": OpenMesh refused a surface triangle (" + refusals->text() +
                    ")");
      set_corner_texcoords(mesh, fh, {own[0], own[1], own[2]}, st);
    }
  }
  refusals.reset();
  OpenMesh::IO::Options opt(OpenMesh::IO::Options::VertexNormal);
  opt += OpenMesh::IO::Options::FaceTexCoord;
  // OpenMesh's OBJ writer goes through single precision whatever the mesh holds, in fixed-point
  // notation: 9 decimals are below float rounding for coordinates from 0.01 model units up.
  {
    CapturedErrors errors;
    if (!OpenMesh::IO::write_mesh(mesh, path.string(), opt,
                                  std::numeric_limits<float>::max_digits10)) {
      const std::string why = errors.text();
      throw Error(path.string() + ": cannot write the surface" +
                  (why.empty() ? std::string() : " (OpenMesh: " + why + ")"));
    }
  }
  if (regions.size() == 1 && regions[0].name.empty()) return;
  // OpenMesh has no groups: a "g" line goes before each region's first face, in the order the
  // faces were added (which the writer keeps).
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  in.close();
  std::string out, line;
  std::size_t face = 0, next = 0;
  while (std::getline(text, line)) {
    if (line.rfind("f ", 0) == 0) {
      while (next < regions.size() && first_face[next] == face) {
        std::string g = regions[next++].name;
        for (char& c : g)
          if (std::isspace(static_cast<unsigned char>(c))) c = '_';  // one group name, not several
        out += "g " + g + "\n";
      }
      ++face;
    }
    out += line + "\n";
  }
  std::ofstream o(path, std::ios::binary | std::ios::trunc);
  o << out;
  o.close();
  if (!o) throw Error(path.string() + ": cannot write the surface's region groups");
}

}  // namespace bsolid::io::detail
