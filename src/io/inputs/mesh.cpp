// Surface meshes of a muscle (.stl .obj .ply .off .vtp, read as bone meshes are): the long axis
// by principal components of the enclosed volume (or --axis), the mesh sliced by planes across it
// (CGAL Polygon_mesh_slicer), the largest closed curve per plane, then the contour pipeline. And
// the fidelity measure shared with label volumes: the two-sided distance between the solid's
// boundary and a source surface, through CGAL AABB trees.
#include "io/cgal_triangles.hpp"
#include "io/inputs/branches.hpp"
#include "io/inputs/fit_block.hpp"
#include "io/plugins.hpp"

#include <bsolid/io/bone_mesh.hpp>
#include <bsolid/tessellate.hpp>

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

FitResult fit_mesh_input(const std::filesystem::path& path, const FitOptions& options) {
  const std::string file = path.string();
  for (const auto& [key, value] : options.settings)
    if (key != "smoothing")
      throw DataError(file, "",
                      "unknown setting \"" + key + "\" for a surface mesh (known: smoothing)");
  BoneMesh m = read_bone_mesh(path);  // throws unless readable and manifold
  if (m.boundary_edges > 0)
    throw DataError(file, "",
                    "the mesh is not closed: " + std::to_string(m.boundary_edges) +
                        " edges lie on one triangle only (holes); a muscle surface must be closed");
  // Closed and manifold: every edge has two triangles, which must run along it in opposite
  // directions for the mesh to have an inside.
  {
    std::map<std::pair<int, int>, int> directed;
    for (const auto& t : m.triangles)
      for (int k = 0; k < 3; ++k)
        if (++directed[{t[k], t[(k + 1) % 3]}] > 1)
          throw DataError(file, "",
                          "the mesh's triangles are not consistently oriented (edge from vertex " +
                              std::to_string(t[k]) + " to " + std::to_string(t[(k + 1) % 3]) +
                              " is used twice in the same direction)");
  }

  // ---- topology: a contour solid is a ball, so every closed piece must be a sphere ----
  // Separate closed pieces (e.g. a muscle exported with its tendon as another shell) are noted
  // below; a handle (a hole through the surface, genus > 0) is refused: V - E + F = 2 - 2 genus
  // per piece.
  std::vector<int> parent(m.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const auto& t : m.triangles)
    parent[find(t[1])] = find(t[0]), parent[find(t[2])] = find(t[0]);
  long pieces = 0, used = 0;
  {
    std::vector<char> root(m.vertices.size(), 0), seen(m.vertices.size(), 0);
    for (const auto& t : m.triangles)
      for (int v : t) {
        used += !seen[v];
        seen[v] = 1;
        root[find(v)] = 1;
      }
    pieces = std::count(root.begin(), root.end(), 1);
  }
  {
    std::map<std::pair<int, int>, int> undirected;
    for (const auto& t : m.triangles)
      for (int k = 0; k < 3; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        undirected.emplace(std::minmax(a, b), 0);
      }
    const long E = static_cast<long>(undirected.size()), F = static_cast<long>(m.triangles.size());
    const long chi = used - E + F;
    if (chi != 2 * pieces) {
      const long genus = (2 * pieces - chi) / 2;
      throw DataError(file, "",
                      "the surface has genus " + std::to_string(genus) +
                          " (Euler characteristic V - E + F = " + std::to_string(used) + " - " +
                          std::to_string(E) + " + " + std::to_string(F) + " = " +
                          std::to_string(chi) + " over " + std::to_string(pieces) +
                          " closed piece" + (pieces > 1 ? "s" : "") +
                          ", a sphere has 2): it has a "
                          "hole through it, and a muscle solid has none");
    }
  }

  // ---- volume and principal axes of the enclosed solid (signed tetrahedra from the centroid) ----
  Point ref(0.0);
  for (const Point& p : m.vertices) ref += p;
  ref /= static_cast<double>(m.vertices.size());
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
  const Eigen::Matrix3d cov = second / V - ec * ec.transpose();
  Vector axis;
  std::string axis_from;
  if (options.axis) {
    if (!(glm::length(*options.axis) > 0))
      throw DataError(file, "", options.option_name("axis") + " must not be zero");
    axis = glm::normalize(*options.axis), axis_from = options.option_name("axis");
  } else {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    const Eigen::Vector3d e = es.eigenvectors().col(2);  // the largest spread
    axis = glm::normalize(Vector(e.x(), e.y(), e.z()));
    // The sign of an eigenvector is arbitrary: point it along its largest component.
    int big = 0;
    for (int d = 1; d < 3; ++d)
      if (std::abs(axis[d]) > std::abs(axis[big])) big = d;
    if (axis[big] < 0) axis = -axis;
    axis_from = "the principal axis of the enclosed volume";
  }
  double t0 = INFINITY, t1 = -INFINITY;
  for (const Point& p : m.vertices) {
    const double t = glm::dot(p - ref, axis);
    t0 = std::min(t0, t), t1 = std::max(t1, t);
  }
  const int N = options.slices.value_or(40);
  if (N < 3) throw DataError(file, "", options.option_name("slices") + " must be at least 3");

  // ---- slicing: planes half a spacing in from the ends, as voxel centres sit in their slabs ----
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  Mesh sm;
  std::vector<Mesh::Vertex_index> vi;
  vi.reserve(m.vertices.size());
  for (const Point& p : m.vertices) vi.push_back(sm.add_vertex(K::Point_3(p.x, p.y, p.z)));
  for (const auto& t : m.triangles)
    if (sm.add_face(vi[t[0]], vi[t[1]], vi[t[2]]) == Mesh::null_face())
      throw DataError(file, "", "the mesh cannot be stored as a surface (CGAL refused a triangle)");
  CGAL::Polygon_mesh_slicer<Mesh, K> slicer(sm);
  const double h = (t1 - t0) / N;
  ContourStack stack;
  stack.file = file;
  std::vector<int> extra;
  std::vector<double> at(N);
  // The largest closed curve (by area in the plane) where the plane at t along the axis meets the
  // mesh, its area, and how many closed curves there were.
  struct Cut {
    std::vector<Point> kept;
    double area = -1;
    int closed = 0;
    std::vector<std::vector<Point>> all;  // every closed curve, for branching
    std::vector<double> areas;
  };
  // The planes' own axes: curves are compared in (e1, e2).
  const Vector e1 =
      glm::normalize(glm::cross(axis, std::abs(axis.x) < 0.9 ? Vector(1, 0, 0) : Vector(0, 1, 0)));
  const Vector e2 = glm::cross(axis, e1);
  const auto cut_at = [&](double t) {
    const Point o = ref + t * axis;
    std::vector<std::vector<K::Point_3>> polylines;
    slicer(K::Plane_3(K::Point_3(o.x, o.y, o.z), K::Vector_3(axis.x, axis.y, axis.z)),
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
        area += 0.5 * (glm::dot(p, e1) * glm::dot(q, e2) - glm::dot(q, e1) * glm::dot(p, e2));
      }
      c.all.push_back(pts);
      c.areas.push_back(std::abs(area));
      if (std::abs(area) > c.area) c.area = std::abs(area), c.kept = std::move(pts);
    }
    return c;
  };
  std::vector<double> areas;
  std::vector<Cut> cuts;  // every plane's curves, for branching
  for (int i = 0; i < N; ++i) {
    at[i] = t0 + (i + 0.5) * h;
    Cut c = cut_at(at[i]);
    if (options.branches) cuts.push_back(c);
    if (c.kept.empty())
      throw DataError(file, "",
                      "plane " + std::to_string(i) + " (" + fixed(at[i] - t0, 2) +
                          " mm along the axis) meets the mesh in no closed curve");
    if (c.closed > 1) extra.push_back(i);
    areas.push_back(c.area);
    stack.contours.push_back(std::move(c.kept));
  }
  // A stack of the mesh's curves (the whole mesh's, or one branch's) through the contour
  // pipeline. The outlines' resolution is the slices' own mean edge: the mesh's edges along the
  // axis (a long prism side, say) say nothing of the detail around a section.
  const auto fit_stack = [&](ContourStack& st) {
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
  };
  const auto common_notes = [&] {
    std::vector<std::string> ours;
    ours.push_back("mesh: " + std::to_string(m.vertices.size()) + " vertices, " +
                   std::to_string(m.triangles.size()) + " triangles, closed; long axis (" +
                   fixed(axis.x, 4) + ", " + fixed(axis.y, 4) + ", " + fixed(axis.z, 4) +
                   ") from " + axis_from + ", " + fixed(t1 - t0, 2) + " mm long");
    ours.push_back("sliced by " + std::to_string(N) + " planes " + fixed(h, 3) +
                   " mm apart, the outer ones half a spacing in from the ends (" +
                   options.option_name("slices") + ")");
    if (m.dropped_degenerate)
      ours.push_back("left out " + std::to_string(m.dropped_degenerate) +
                     " triangles without area");
    if (V < 0) ours.push_back("the mesh's triangles face inwards; its volume is taken unsigned");
    {
      if (pieces > 1)
        ours.push_back(
            "WARNING: the mesh has " + std::to_string(pieces) +
            " separate pieces; each plane keeps its largest curve, while the mesh volume "
            "counts every piece");
    }
    return ours;
  };

  // ---- branching: several curves on a run of planes (a Y-shaped muscle) ----
  if (options.branches && !extra.empty()) {
    // 2-D coordinates of a curve in its plane, and whether two curves of neighbouring planes
    // overlap (a vertex of either inside the other).
    using P2 = std::array<double, 2>;
    const auto flat = [&](const std::vector<Point>& c) {
      std::vector<P2> out;
      for (const Point& p : c) out.push_back({glm::dot(p - ref, e1), glm::dot(p - ref, e2)});
      return out;
    };
    const auto inside = [](const std::vector<P2>& poly, const P2& q) {
      bool in = false;
      for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
        if ((poly[i][1] > q[1]) != (poly[j][1] > q[1]) &&
            q[0] < (poly[j][0] - poly[i][0]) * (q[1] - poly[i][1]) / (poly[j][1] - poly[i][1]) +
                       poly[i][0])
          in = !in;
      return in;
    };
    const auto overlap = [&](const std::vector<P2>& a, const std::vector<P2>& b) {
      return std::any_of(a.begin(), a.end(), [&](const P2& q) { return inside(b, q); }) ||
             std::any_of(b.begin(), b.end(), [&](const P2& q) { return inside(a, q); });
    };
    PieceGraph g;
    std::vector<std::pair<int, int>> where;  // piece -> (plane, curve)
    std::vector<std::vector<P2>> flats;
    std::vector<int> first_of(N + 1, 0);
    double whole = 0;
    for (int i = 0; i < N; ++i) {
      first_of[i] = static_cast<int>(g.pieces.size());
      for (std::size_t q = 0; q < cuts[i].all.size(); ++q) {
        g.pieces.push_back({i, cuts[i].areas[q] * h, {}, {}, true});
        where.push_back({i, static_cast<int>(q)});
        flats.push_back(flat(cuts[i].all[q]));
        whole += cuts[i].areas[q] * h;
        if (i > 0)
          for (int d = first_of[i - 1]; d < first_of[i]; ++d)
            if (overlap(flats[d], flats.back())) g.link(d, static_cast<int>(g.pieces.size()) - 1);
      }
    }
    g.prune(whole);
    if (g.branches.size() > 1) {
      FitResult all;
      std::vector<std::string> notes = common_notes();
      std::vector<std::string> branch_notes;
      std::vector<const BSplineSolid*> solids;
      std::vector<std::array<bool, 2>> inner;
      double snapped = 0;
      bool unsnapped = false;
      std::vector<std::string> blunt;
      for (std::size_t k = 0; k < g.branches.size(); ++k) {
        const auto& run = g.branches[k];
        const std::string name = "branch " + std::to_string(k + 1);
        const auto [from, into] = g.neighbours(k);
        ContourStack st;
        st.file = file;
        for (int n : run) st.contours.push_back(cuts[where[n].first].all[where[n].second]);
        // Where branches meet, each runs on to the plane halfway between its end plane and the
        // next, by a copy of its end curve there: neighbours meet on that plane. A free end at
        // the mesh's end is closed as the single-solid fit closes it (a blunt end's curve 2% of
        // a spacing inside, when it overlaps the branch's).
        for (int end = 0; end < 2; ++end) {
          const int n = end == 0 ? run.front() : run.back();
          const bool joined = !(end == 0 ? from : into).empty();
          std::vector<Point> c = cuts[where[n].first].all[where[n].second];
          if (joined) {
            for (Point& p : c) p += (end == 0 ? -0.5 : 0.5) * h * axis;
          } else {
            if (where[n].first != (end == 0 ? 0 : N - 1)) continue;
            const Cut cap = cut_at(end == 0 ? t0 + 0.02 * h : t1 - 0.02 * h);
            std::vector<Point> best;
            for (std::size_t q = 0; q < cap.all.size(); ++q)
              if (cap.areas[q] >= 0.25 * cuts[where[n].first].areas[where[n].second] &&
                  overlap(flat(cap.all[q]), flats[n]))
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
        st.fail_contour = [&, name](int i, const std::string& why) {
          throw DataError(file, "", name + ", contour " + std::to_string(i) + ": " + why);
        };
        st.fail_stack = [&, name](const std::string& why) {
          throw DataError(file, "", name + ": " + why);
        };
        FitResult r = fit_stack(st);
        std::array<bool, 2> caps{false, false};
        for (int end = 0; end < 2; ++end) {
          if ((end == 0 ? from : into).empty()) continue;
          const int plane = where[end == 0 ? run.front() : run.back()].first;
          const Point o = ref + (at[plane] + (end == 0 ? -0.5 : 0.5) * h) * axis;
          const auto [w, moved] = snap_junction(r.solid, o, axis);
          caps[w] = true;
          if (moved)
            snapped = std::max(snapped, *moved);
          else
            unsnapped = true;
        }
        for (const auto& note : r.report.notes) branch_notes.push_back(name + ": " + note);
        merge_branch_report(all.report, r.report, k == 0);
        all.untangle_policy = r.untangle_policy;  // each branch is a contour stack
        inner.push_back(caps);
        all.regions.push_back({name, std::move(r.solid)});
      }
      std::size_t dropped = 0;
      std::vector<int> dropped_planes;
      for (const auto& piece : g.pieces)
        if (!piece.kept) {
          ++dropped;
          if (dropped_planes.empty() || dropped_planes.back() != piece.slice)
            dropped_planes.push_back(piece.slice);
        }
      notes.push_back("branches: planes " + join_numbers(extra) +
                      " cut the mesh in several closed curves, tracked from plane to plane by "
                      "overlap into " +
                      std::to_string(g.branches.size()) + " branches, each a solid (" +
                      g.layout("planes") +
                      "); where branches meet they run on to the plane halfway between their "
                      "planes, so the solids' union covers the mesh once");
      notes.push_back(unsnapped ? std::string("WARNING: an end face where branches meet is not a "
                                              "clamped layer; it lies near, not on, the plane")
                                : "where branches meet, each one's end layer of control points "
                                  "was moved onto that plane (at most " +
                                      fixed(snapped, 4) +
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
      notes.insert(notes.end(), branch_notes.begin(), branch_notes.end());
      for (const auto& reg : all.regions) solids.push_back(&reg.solid);
      surface_fidelity(solids, inner, m.vertices, m.triangles, all.report);
      all.report.surface_what =
          "the mesh (the caps where branches meet, inside the union, left out)";
      if (all.report.data_distance_max)
        all.report.data_distance_what += " (largest over the branches)";
      all.report.notes = std::move(notes);
      all.report.type = "surface mesh";
      all.report.name = path.filename().string();
      all.report.source_volume = std::abs(V);
      all.report.source_volume_what = "the mesh's volume";
      all.solid = all.regions.front().solid;
      return all;
    }
  }

  // Where the mesh ends in a flat or blunt face, the half spacing beyond the outer planes holds
  // real volume: a plane just inside each end (2% of a spacing) closes the solid there when its
  // curve is still a quarter of the next plane's area or more. A tapering tip has no such curve
  // and is left as it is (the volume beyond the outer plane is then small).
  std::vector<std::string> end_notes;
  for (int end = 0; end < 2; ++end) {
    const double t = end == 0 ? t0 + 0.02 * h : t1 - 0.02 * h;
    Cut c = cut_at(t);
    const double next = end == 0 ? areas.front() : areas.back();
    if (c.kept.size() < 3 || !(c.area >= 0.25 * next)) continue;
    end_notes.push_back(std::string(end == 0 ? "start" : "end"));
    if (end == 0)
      stack.contours.insert(stack.contours.begin(), std::move(c.kept));
    else
      stack.contours.push_back(std::move(c.kept));
  }
  stack.fail_contour = [&](int i, const std::string& why) {
    throw DataError(file, "", "plane " + std::to_string(i) + ": " + why);
  };
  stack.fail_stack = [&](const std::string& why) { throw DataError(file, "", why); };
  FitResult r = fit_stack(stack);

  std::vector<std::string> ours = common_notes();
  if (!end_notes.empty())
    ours.push_back("the mesh ends bluntly at its " + end_notes.front() +
                   (end_notes.size() > 1 ? " and " + end_notes.back() : std::string()) +
                   ": a plane 2% of a spacing inside closes the solid there");
  if (!extra.empty())
    ours.push_back(
        "WARNING: kept the largest closed curve of each plane; left out others on planes " +
        join_numbers(extra));
  r.report.notes.insert(r.report.notes.begin(), ours.begin(), ours.end());
  r.report.type = "surface mesh";
  r.report.name = path.filename().string();
  r.report.source_volume = std::abs(V);
  r.report.source_volume_what = "the mesh's volume";
  surface_fidelity(r.solid, m.vertices, m.triangles, r.report);
  r.report.surface_what = "the mesh";
  return r;
}

}  // namespace bsolid::io::detail
