// Surface meshes of a muscle (.stl .obj .ply .off .vtp, read as bone meshes are): the long axis
// by principal components of the enclosed volume (or --axis), the mesh sliced by planes across it
// (CGAL Polygon_mesh_slicer), the largest closed curve per plane, then the contour pipeline; the
// fit's fidelity is inputs/surface_fidelity.cpp's, against the mesh itself.
#include "io/inputs/branches.hpp"
#include "io/inputs/fit_block.hpp"
#include "io/inputs/surface_fidelity.hpp"
#include "io/plugins.hpp"

#include <bsolid/io/bone_mesh.hpp>

// GCC 12 flags boost's edge descriptors, copied inside CGAL's slicer, as maybe uninitialised; they
// are set before use. The warning surfaces in inlined library code, so it is silenced file-wide.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_slicer.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>

namespace bsolid::io::detail {

namespace {

// ---- the mesh: read, closed, oriented, a sphere ----

void check_mesh_settings(const FitOptions& options, const std::string& file) {
  for (const auto& [key, value] : options.settings)
    if (key != "smoothing")
      throw DataError(file, "",
                      "unknown setting \"" + key + "\" for a surface mesh (known: smoothing)");
}

// The mesh, refused unless it has an inside: closed, and every edge's two triangles running along
// it in opposite directions.
BoneMesh read_closed_mesh(const std::filesystem::path& path, const std::string& file) {
  BoneMesh m = read_bone_mesh(path);  // throws unless readable and manifold
  if (m.boundary_edges > 0)
    throw DataError(file, "",
                    "the mesh is not closed: " + std::to_string(m.boundary_edges) +
                        " edges lie on one triangle only (holes); a muscle surface must be closed");
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      if (++directed[{t[k], t[(k + 1) % 3]}] > 1)
        throw DataError(file, "",
                        "the mesh's triangles are not consistently oriented (edge from vertex " +
                            std::to_string(t[k]) + " to " + std::to_string(t[(k + 1) % 3]) +
                            " is used twice in the same direction)");
  return m;
}

// The closed pieces of the mesh (connected through its triangles) and the vertices they use.
struct PieceCount {
  long pieces = 0, used_vertices = 0;
};
PieceCount count_pieces(const BoneMesh& m) {
  std::vector<int> parent(m.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const auto& t : m.triangles)
    parent[find(t[1])] = find(t[0]), parent[find(t[2])] = find(t[0]);
  PieceCount c;
  std::vector<char> root(m.vertices.size(), 0), seen(m.vertices.size(), 0);
  for (const auto& t : m.triangles)
    for (int v : t) {
      c.used_vertices += !seen[v];
      seen[v] = 1;
      root[find(v)] = 1;
    }
  c.pieces = std::count(root.begin(), root.end(), 1);
  return c;
}

// A contour solid is a ball, so every closed piece must be a sphere. Separate pieces (e.g. a muscle
// exported with its tendon as another shell) are noted later; a handle (a hole through the
// surface, genus > 0) is refused: V - E + F = 2 - 2 genus per piece.
void check_sphere_topology(const BoneMesh& m, const PieceCount& c, const std::string& file) {
  std::map<std::pair<int, int>, int> undirected;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      undirected.emplace(std::minmax(a, b), 0);
    }
  const long pieces = c.pieces, used = c.used_vertices;
  const long E = static_cast<long>(undirected.size()), F = static_cast<long>(m.triangles.size());
  const long chi = used - E + F;
  if (chi != 2 * pieces) {
    const long genus = (2 * pieces - chi) / 2;
    throw DataError(file, "",
                    "the surface has genus " + std::to_string(genus) +
                        " (Euler characteristic V - E + F = " + std::to_string(used) + " - " +
                        std::to_string(E) + " + " + std::to_string(F) + " = " +
                        std::to_string(chi) + " over " + std::to_string(pieces) + " closed piece" +
                        (pieces > 1 ? "s" : "") +
                        ", a sphere has 2): it has a "
                        "hole through it, and a muscle solid has none");
  }
}

// ---- the long axis: principal components of the enclosed volume, or --axis ----

// The enclosed solid's signed volume and the covariance of its points, by signed tetrahedra from
// `ref` (the vertices' mean).
struct EnclosedVolume {
  double volume = 0;  // negative when the triangles face inwards
  Eigen::Matrix3d covariance;
};
EnclosedVolume enclosed_volume(const BoneMesh& m, const Point& ref, const std::string& file) {
  double V = 0;
  Vector first(0.0);
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& t : m.triangles) {
    const Vector a = m.vertices[t[0]] - ref, b = m.vertices[t[1]] - ref, c = m.vertices[t[2]] - ref;
    const double v = glm::dot(a, glm::cross(b, c)) / 6;
    V += v;
    first += v * (a + b + c) / 4.0;
    // The second moment of a tetrahedron with one vertex at 0: v/20 (sum p p^T + s s^T).
    const Eigen::Vector3d ea(a.x, a.y, a.z), eb(b.x, b.y, b.z), ec(c.x, c.y, c.z), s = ea + eb + ec;
    second += v / 20 *
              (ea * ea.transpose() + eb * eb.transpose() + ec * ec.transpose() + s * s.transpose());
  }
  if (!(std::abs(V) > 0)) throw DataError(file, "", "the mesh encloses no volume");
  const Vector centre = first / V;
  const Eigen::Vector3d ec(centre.x, centre.y, centre.z);
  return {V, second / V - ec * ec.transpose()};
}

struct LongAxis {
  Vector axis;
  std::string from;  // for the notes
};
LongAxis long_axis(const Eigen::Matrix3d& covariance, const FitOptions& options,
                   const std::string& file) {
  if (options.axis) {
    if (!(glm::length(*options.axis) > 0))
      throw DataError(file, "", options.option_name("axis") + " must not be zero");
    return {glm::normalize(*options.axis), options.option_name("axis")};
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(covariance);
  const Eigen::Vector3d e = es.eigenvectors().col(2);  // the largest spread
  Vector axis = glm::normalize(Vector(e.x(), e.y(), e.z()));
  // The sign of an eigenvector is arbitrary: point it along its largest component.
  int big = 0;
  for (int d = 1; d < 3; ++d)
    if (std::abs(axis[d]) > std::abs(axis[big])) big = d;
  if (axis[big] < 0) axis = -axis;
  return {axis, "the principal axis of the enclosed volume"};
}

// What the later stages need of the mesh and its axis, found before it is sliced.
struct MeshSurvey {
  BoneMesh mesh;
  long pieces = 0;
  double volume = 0;  // signed: negative when the triangles face inwards
  Point ref;          // the vertices' mean: positions along the axis are measured from it
  Vector axis;
  std::string axis_from;
  double t0 = 0, t1 = 0;  // the vertices' extent along the axis
  int planes = 0;
  double spacing = 0;  // between planes
};

MeshSurvey survey_mesh(const std::filesystem::path& path, const FitOptions& options,
                       const std::string& file) {
  MeshSurvey s;
  s.mesh = read_closed_mesh(path, file);
  const BoneMesh& m = s.mesh;
  const PieceCount pieces = count_pieces(m);
  check_sphere_topology(m, pieces, file);
  s.pieces = pieces.pieces;
  s.ref = Point(0.0);
  for (const Point& p : m.vertices) s.ref += p;
  s.ref /= static_cast<double>(m.vertices.size());
  const EnclosedVolume enclosed = enclosed_volume(m, s.ref, file);
  s.volume = enclosed.volume;
  const LongAxis axis = long_axis(enclosed.covariance, options, file);
  s.axis = axis.axis, s.axis_from = axis.from;
  s.t0 = INFINITY, s.t1 = -INFINITY;
  for (const Point& p : m.vertices) {
    const double t = glm::dot(p - s.ref, s.axis);
    s.t0 = std::min(s.t0, t), s.t1 = std::max(s.t1, t);
  }
  s.planes = options.slices.value_or(40);
  if (s.planes < kMinSlicingPlanes)
    throw DataError(
        file, "",
        options.option_name("slices") + " must be at least " + std::to_string(kMinSlicingPlanes));
  s.spacing = (s.t1 - s.t0) / s.planes;
  return s;
}

// Where a blunt end is closed: a plane just inside the mesh's start (end 0) or end (end 1), 2% of
// a spacing in.
double blunt_end_plane(const MeshSurvey& s, int end) {
  return end == 0 ? s.t0 + 0.02 * s.spacing : s.t1 - 0.02 * s.spacing;
}

// ---- slicing: the curves where planes across the axis meet the mesh ----

using P2 = std::array<double, 2>;

// The closed curves where one plane meets the mesh: the largest (by area in the plane), and all.
struct Cut {
  std::vector<Point> kept;
  double area = -1;
  int closed = 0;
  std::vector<std::vector<Point>> all;  // every closed curve, for branching
  std::vector<double> areas;
};

using CgalKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<CgalKernel::Point_3>;

CgalMesh cgal_surface(const BoneMesh& m, const std::string& file) {
  CgalMesh sm;
  std::vector<CgalMesh::Vertex_index> vi;
  vi.reserve(m.vertices.size());
  for (const Point& p : m.vertices) vi.push_back(sm.add_vertex(CgalKernel::Point_3(p.x, p.y, p.z)));
  for (const auto& t : m.triangles)
    if (sm.add_face(vi[t[0]], vi[t[1]], vi[t[2]]) == CgalMesh::null_face())
      throw DataError(file, "", "the mesh cannot be stored as a surface (CGAL refused a triangle)");
  return sm;
}

// The mesh as CGAL slices it, and the planes' own axes (e1, e2), in which curves are compared.
// The slicer holds a reference to the mesh beside it, so this is neither copied nor moved.
class MeshSlicer {
 public:
  MeshSlicer(const MeshSurvey& s, const std::string& file)
      : mesh_(cgal_surface(s.mesh, file)),
        slicer_(mesh_),
        ref_(s.ref),
        axis_(s.axis),
        e1_(glm::normalize(
            glm::cross(axis_, std::abs(axis_.x) < 0.9 ? Vector(1, 0, 0) : Vector(0, 1, 0)))),
        e2_(glm::cross(axis_, e1_)) {}
  MeshSlicer(const MeshSlicer&) = delete;
  MeshSlicer& operator=(const MeshSlicer&) = delete;

  // The curves of the plane at t along the axis (from the vertices' mean).
  Cut cut_at(double t) const {
    const Point o = ref_ + t * axis_;
    std::vector<std::vector<CgalKernel::Point_3>> polylines;
    slicer_(CgalKernel::Plane_3(CgalKernel::Point_3(o.x, o.y, o.z),
                                CgalKernel::Vector_3(axis_.x, axis_.y, axis_.z)),
            std::back_inserter(polylines));
    Cut c;
    for (const auto& pl : polylines) {
      if (pl.size() < 4 || pl.front() != pl.back()) continue;
      ++c.closed;
      std::vector<Point> pts;
      for (std::size_t j = 0; j + 1 < pl.size(); ++j)
        pts.push_back(Point(CGAL::to_double(pl[j].x()), CGAL::to_double(pl[j].y()),
                            CGAL::to_double(pl[j].z())));
      double area = 0;
      for (std::size_t j = 0; j < pts.size(); ++j) {
        const Vector p = pts[j] - o, q = pts[(j + 1) % pts.size()] - o;
        area += 0.5 * (glm::dot(p, e1_) * glm::dot(q, e2_) - glm::dot(q, e1_) * glm::dot(p, e2_));
      }
      c.all.push_back(pts);
      c.areas.push_back(std::abs(area));
      if (std::abs(area) > c.area) c.area = std::abs(area), c.kept = std::move(pts);
    }
    return c;
  }

  // A curve's 2-D coordinates in its plane.
  std::vector<P2> flat(const std::vector<Point>& c) const {
    std::vector<P2> out;
    for (const Point& p : c) out.push_back({glm::dot(p - ref_, e1_), glm::dot(p - ref_, e2_)});
    return out;
  }

 private:
  CgalMesh mesh_;
  CGAL::Polygon_mesh_slicer<CgalMesh, CgalKernel> slicer_;
  Point ref_;
  Vector axis_, e1_, e2_;
};

// The mesh's planes, half a spacing in from the ends, as voxel centres sit in their slabs.
struct Slices {
  std::vector<double> at;                   // each plane's position along the axis
  std::vector<std::vector<Point>> largest;  // each plane's largest closed curve
  std::vector<double> areas;                // and its area
  std::vector<int> several;                 // the planes that meet the mesh in several curves
  std::vector<Cut> cuts;                    // every plane's curves, kept for branching only
};

Slices slice_mesh(const MeshSlicer& slicer, const MeshSurvey& s, bool for_branching,
                  const std::string& file) {
  Slices out;
  out.at.resize(s.planes);
  for (int i = 0; i < s.planes; ++i) {
    out.at[i] = s.t0 + (i + 0.5) * s.spacing;
    Cut c = slicer.cut_at(out.at[i]);
    if (for_branching) out.cuts.push_back(c);
    if (c.kept.empty())
      throw DataError(file, "",
                      "plane " + std::to_string(i) + " (" + fixed(out.at[i] - s.t0, 2) +
                          " mm along the axis) meets the mesh in no closed curve");
    if (c.closed > 1) out.several.push_back(i);
    out.areas.push_back(c.area);
    out.largest.push_back(std::move(c.kept));
  }
  return out;
}

// ---- the fit and the report ----

// A stack of the mesh's curves (the whole mesh's, or one branch's) through the contour pipeline.
// The outlines' resolution is the slices' own mean edge: the mesh's edges along the axis (a long
// prism side, say) say nothing of the detail around a section.
FitResult fit_slices(ContourStack& st, const FitOptions& options, const std::string& file) {
  FitBlock block;
  st.shape = choose_shape(block, options, kAxialDefaultDegrees, file);
  st.smoothing = contour_smoothing(options, file);
  double edge = 0;
  std::size_t edges = 0;
  for (const auto& c : st.contours)
    for (std::size_t j = 0; j < c.size(); ++j, ++edges)
      edge += glm::length(c[(j + 1) % c.size()] - c[j]);
  edge /= static_cast<double>(std::max<std::size_t>(edges, 1));
  st.outline_scale = edge;
  st.outline_what = "the slices' mean edge";
  st.tolerance = 0.2 * edge;
  st.tolerance_what = "a fifth of the slices' mean edge";
  return fit_contour_stack(st, options);
}

// The notes on the mesh and its slicing, first in either report.
std::vector<std::string> mesh_notes(const MeshSurvey& s, const FitOptions& options) {
  const BoneMesh& m = s.mesh;
  std::vector<std::string> ours;
  ours.push_back("mesh: " + std::to_string(m.vertices.size()) + " vertices, " +
                 std::to_string(m.triangles.size()) + " triangles, closed; long axis (" +
                 fixed(s.axis.x, 4) + ", " + fixed(s.axis.y, 4) + ", " + fixed(s.axis.z, 4) +
                 ") from " + s.axis_from + ", " + fixed(s.t1 - s.t0, 2) + " mm long");
  ours.push_back("sliced by " + std::to_string(s.planes) + " planes " + fixed(s.spacing, 3) +
                 " mm apart, the outer ones half a spacing in from the ends (" +
                 options.option_name("slices") + ")");
  if (m.dropped_degenerate)
    ours.push_back("left out " + std::to_string(m.dropped_degenerate) + " triangles without area");
  if (s.volume < 0)
    ours.push_back("the mesh's triangles face inwards; its volume is taken unsigned");
  if (s.pieces > 1)
    ours.push_back("WARNING: the mesh has " + std::to_string(s.pieces) +
                   " separate pieces; each plane keeps its largest curve, while the mesh volume "
                   "counts every piece");
  return ours;
}

// What the report says of the source, for the one solid or the branches' union.
void describe_source(FitReport& report, const MeshSurvey& s, const std::filesystem::path& path) {
  report.type = "surface mesh";
  report.name = path.filename().string();
  report.source_volume = std::abs(s.volume);
  report.source_volume_what = "the mesh's volume";
}

// ---- branching: several curves on a run of planes (a Y-shaped muscle) ----

// Whether q is inside the polygon (even-odd rule).
bool inside(const std::vector<P2>& poly, const P2& q) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i][1] > q[1]) != (poly[j][1] > q[1]) &&
        q[0] < (poly[j][0] - poly[i][0]) * (q[1] - poly[i][1]) / (poly[j][1] - poly[i][1]) +
                   poly[i][0])
      in = !in;
  return in;
}

// Whether two curves of neighbouring planes overlap: a vertex of either inside the other.
bool overlap(const std::vector<P2>& a, const std::vector<P2>& b) {
  return std::any_of(a.begin(), a.end(), [&](const P2& q) { return inside(b, q); }) ||
         std::any_of(b.begin(), b.end(), [&](const P2& q) { return inside(a, q); });
}

// Every closed curve of every plane as a piece, linked to the curves it overlaps on the plane
// below, and the stray pieces pruned (branches.hpp).
struct TrackedCurves {
  PieceGraph graph;
  std::vector<std::pair<int, int>> where;  // piece -> (plane, curve)
  std::vector<std::vector<P2>> flats;      // each piece's curve in its plane
};

TrackedCurves track_curves(const MeshSlicer& slicer, const Slices& slices, double h) {
  TrackedCurves tc;
  PieceGraph& g = tc.graph;
  const int N = static_cast<int>(slices.cuts.size());
  std::vector<int> first_of(N + 1, 0);
  double whole = 0;
  for (int i = 0; i < N; ++i) {
    first_of[i] = static_cast<int>(g.pieces.size());
    for (std::size_t q = 0; q < slices.cuts[i].all.size(); ++q) {
      g.pieces.push_back({i, slices.cuts[i].areas[q] * h, {}, {}, true});
      tc.where.push_back({i, static_cast<int>(q)});
      tc.flats.push_back(slicer.flat(slices.cuts[i].all[q]));
      whole += slices.cuts[i].areas[q] * h;
      if (i > 0)
        for (int d = first_of[i - 1]; d < first_of[i]; ++d)
          if (overlap(tc.flats[d], tc.flats.back()))
            g.link(d, static_cast<int>(g.pieces.size()) - 1);
    }
  }
  g.prune(whole);
  return tc;
}

// Branch k's curves as a contour stack. Where branches meet, each runs on to the plane halfway
// between its end plane and the next, by a copy of its end curve there: neighbours meet on that
// plane. A free end at the mesh's end is closed as the single-solid fit closes it (a blunt end's
// curve 2% of a spacing inside, when it overlaps the branch's); those ends go into `blunt`.
ContourStack branch_stack(const TrackedCurves& tc, std::size_t k, const std::string& name,
                          const Slices& slices, const MeshSlicer& slicer, const MeshSurvey& s,
                          std::vector<std::string>& blunt) {
  const auto& run = tc.graph.branches[k];
  const auto [from, into] = tc.graph.neighbours(k);
  const auto curve = [&](int n) -> const std::vector<Point>& {
    return slices.cuts[tc.where[n].first].all[tc.where[n].second];
  };
  ContourStack st;
  for (int n : run) st.contours.push_back(curve(n));
  for (int end = 0; end < 2; ++end) {
    const int n = end == 0 ? run.front() : run.back();
    const bool joined = !(end == 0 ? from : into).empty();
    std::vector<Point> c = curve(n);
    if (joined) {
      for (Point& p : c) p += (end == 0 ? -0.5 : 0.5) * s.spacing * s.axis;
    } else {
      const int plane = tc.where[n].first;
      if (plane != (end == 0 ? 0 : s.planes - 1)) continue;
      const Cut cap = slicer.cut_at(blunt_end_plane(s, end));
      std::vector<Point> best;
      for (std::size_t q = 0; q < cap.all.size(); ++q)
        if (cap.areas[q] >= 0.25 * slices.cuts[plane].areas[tc.where[n].second] &&
            overlap(slicer.flat(cap.all[q]), tc.flats[n]))
          best = cap.all[q];
      if (best.empty()) continue;
      c = std::move(best);
      blunt.push_back(name + (end == 0 ? " start" : " end"));
    }
    if (end == 0)
      st.contours.insert(st.contours.begin(), std::move(c));
    else
      st.contours.push_back(std::move(c));
  }
  return st;
}

// How far the branches' end layers were moved onto the planes where they meet, over all branches.
struct JunctionMoves {
  double largest = 0;
  bool unsnapped = false;  // some end face there is not a clamped layer
};

// Snaps branch k's ends where it meets others onto the plane between; returns which of its caps
// (w = 0, w = 1) lie there, inside the union.
std::array<bool, 2> snap_branch_ends(BSplineSolid& solid, const TrackedCurves& tc, std::size_t k,
                                     const Slices& slices, const MeshSurvey& s,
                                     JunctionMoves& moves) {
  const auto& run = tc.graph.branches[k];
  const auto [from, into] = tc.graph.neighbours(k);
  std::array<bool, 2> caps{false, false};
  for (int end = 0; end < 2; ++end) {
    if ((end == 0 ? from : into).empty()) continue;
    const int plane = tc.where[end == 0 ? run.front() : run.back()].first;
    const Point o = s.ref + (slices.at[plane] + (end == 0 ? -0.5 : 0.5) * s.spacing) * s.axis;
    const auto [w, moved] = snap_junction(solid, o, s.axis);
    caps[w] = true;
    if (moved)
      moves.largest = std::max(moves.largest, *moved);
    else
      moves.unsnapped = true;
  }
  return caps;
}

// The notes on how the mesh was split into branches and how they were joined.
std::vector<std::string> branching_notes(const TrackedCurves& tc, const Slices& slices,
                                         const JunctionMoves& moves,
                                         const std::vector<std::string>& blunt) {
  const PieceGraph& g = tc.graph;
  std::vector<std::string> notes;
  std::size_t dropped = 0;
  std::vector<int> dropped_planes;
  for (const auto& piece : g.pieces)
    if (!piece.kept) {
      ++dropped;
      if (dropped_planes.empty() || dropped_planes.back() != piece.slice)
        dropped_planes.push_back(piece.slice);
    }
  notes.push_back("branches: planes " + join_numbers(slices.several) +
                  " cut the mesh in several closed curves, tracked from plane to plane by "
                  "overlap into " +
                  std::to_string(g.branches.size()) + " branches, each a solid (" +
                  g.layout("planes") +
                  "); where branches meet they run on to the plane halfway between their "
                  "planes, so the solids' union covers the mesh once");
  notes.push_back(moves.unsnapped ? std::string("WARNING: an end face where branches meet is not a "
                                                "clamped layer; it lies near, not on, the plane")
                                  : "where branches meet, each one's end layer of control points "
                                    "was moved onto that plane (at most " +
                                        fixed(moves.largest, 4) +
                                        " mm), so their end faces lie in that one plane");
  if (dropped)
    notes.push_back("WARNING: left out " + std::to_string(dropped) + " curves on planes " +
                    join_numbers(dropped_planes) + " that form no branch (fewer than " +
                    std::to_string(kBranchMinSlices) + " planes or under " +
                    fixed(100 * kBranchMinFraction, 0) + "% of the volume)");
  if (!blunt.empty()) {
    std::string ends;
    for (const auto& e : blunt) ends += (ends.empty() ? "" : ", ") + e;
    notes.push_back("the mesh ends bluntly at " + ends +
                    ": a plane 2% of a spacing inside closes the solid there");
  }
  return notes;
}

// One solid per branch when the planes' curves form more than one; nothing when they form one.
std::optional<FitResult> fit_branches(const MeshSurvey& s, const MeshSlicer& slicer,
                                      const Slices& slices, const FitOptions& options,
                                      const std::filesystem::path& path) {
  const std::string file = path.string();
  TrackedCurves tc = track_curves(slicer, slices, s.spacing);
  const PieceGraph& g = tc.graph;
  if (g.branches.size() <= 1) return std::nullopt;
  FitResult all;
  std::vector<std::string> branch_notes, blunt;
  std::vector<std::array<bool, 2>> inner;
  JunctionMoves moves;
  for (std::size_t k = 0; k < g.branches.size(); ++k) {
    const std::string name = "branch " + std::to_string(k + 1);
    ContourStack st = branch_stack(tc, k, name, slices, slicer, s, blunt);
    st.file = file;
    st.fail_contour = [&, name](int i, const std::string& why) {
      throw DataError(file, "", name + ", contour " + std::to_string(i) + ": " + why);
    };
    st.fail_stack = [&, name](const std::string& why) {
      throw DataError(file, "", name + ": " + why);
    };
    FitResult r = fit_slices(st, options, file);
    const std::array<bool, 2> caps = snap_branch_ends(r.solid, tc, k, slices, s, moves);
    for (const auto& note : r.report.notes) branch_notes.push_back(name + ": " + note);
    merge_branch_report(all.report, r.report, k == 0);
    all.untangle_policy = r.untangle_policy;  // each branch is a contour stack
    inner.push_back(caps);
    all.regions.push_back({name, std::move(r.solid)});
  }
  std::vector<std::string> notes = mesh_notes(s, options);
  for (auto& note : branching_notes(tc, slices, moves, blunt)) notes.push_back(std::move(note));
  notes.insert(notes.end(), branch_notes.begin(), branch_notes.end());
  std::vector<const BSplineSolid*> solids;
  for (const auto& reg : all.regions) solids.push_back(&reg.solid);
  surface_fidelity(solids, inner, s.mesh.vertices, s.mesh.triangles, all.report);
  all.report.surface_what = "the mesh (the caps where branches meet, inside the union, left out)";
  if (all.report.data_distance_max) all.report.data_distance_what += " (largest over the branches)";
  all.report.notes = std::move(notes);
  describe_source(all.report, s, path);
  all.solid = all.regions.front().solid;
  return all;
}

// ---- one solid: the largest curve of each plane ----

// Where the mesh ends in a flat or blunt face, the half spacing beyond the outer planes holds real
// volume: a plane just inside each end closes the solid there when its curve is still a quarter of
// the next plane's area or more. A tapering tip has no such curve and is left as it is (the volume
// beyond the outer plane is then small). Returns the ends closed ("start", "end").
std::vector<std::string> close_blunt_ends(const MeshSlicer& slicer, const MeshSurvey& s,
                                          const Slices& slices,
                                          std::vector<std::vector<Point>>& contours) {
  std::vector<std::string> closed;
  for (int end = 0; end < 2; ++end) {
    Cut c = slicer.cut_at(blunt_end_plane(s, end));
    const double next = end == 0 ? slices.areas.front() : slices.areas.back();
    if (c.kept.size() < 3 || !(c.area >= 0.25 * next)) continue;
    closed.push_back(std::string(end == 0 ? "start" : "end"));
    if (end == 0)
      contours.insert(contours.begin(), std::move(c.kept));
    else
      contours.push_back(std::move(c.kept));
  }
  return closed;
}

FitResult fit_one_solid(const MeshSurvey& s, const MeshSlicer& slicer, Slices slices,
                        const FitOptions& options, const std::filesystem::path& path) {
  const std::string file = path.string();
  ContourStack stack;
  stack.file = file;
  stack.contours = std::move(slices.largest);
  const std::vector<std::string> blunt = close_blunt_ends(slicer, s, slices, stack.contours);
  stack.fail_contour = [&](int i, const std::string& why) {
    throw DataError(file, "", "plane " + std::to_string(i) + ": " + why);
  };
  stack.fail_stack = [&](const std::string& why) { throw DataError(file, "", why); };
  FitResult r = fit_slices(stack, options, file);

  std::vector<std::string> ours = mesh_notes(s, options);
  if (!blunt.empty())
    ours.push_back("the mesh ends bluntly at its " + blunt.front() +
                   (blunt.size() > 1 ? " and " + blunt.back() : std::string()) +
                   ": a plane 2% of a spacing inside closes the solid there");
  if (!slices.several.empty())
    ours.push_back(
        "WARNING: kept the largest closed curve of each plane; left out others on planes " +
        join_numbers(slices.several));
  r.report.notes.insert(r.report.notes.begin(), ours.begin(), ours.end());
  describe_source(r.report, s, path);
  surface_fidelity(r.solid, s.mesh.vertices, s.mesh.triangles, r.report);
  r.report.surface_what = "the mesh";
  return r;
}

}  // namespace

FitResult fit_mesh_input(const std::filesystem::path& path, const FitOptions& options) {
  const std::string file = path.string();
  check_mesh_settings(options, file);
  const MeshSurvey survey = survey_mesh(path, options, file);
  const MeshSlicer slicer(survey, file);
  Slices slices = slice_mesh(slicer, survey, options.branches, file);
  if (options.branches && !slices.several.empty())
    if (auto branched = fit_branches(survey, slicer, slices, options, path))
      return std::move(*branched);
  return fit_one_solid(survey, slicer, std::move(slices), options, path);
}

}  // namespace bsolid::io::detail
