#pragma once
// A one-to-one map of the unit disk onto a cross-section (a simple closed polygon in its plane),
// for sections that are not star-shaped about any useful centre: crescents wrapping a bone, L
// shapes, sections whose centroid lies outside them.
//
// The caller triangulates the section (bsolid::io::triangulate_section does it with CGAL); the
// mesh is embedded in the disk by Floater's mean-value coordinates (Floater 2003): boundary
// vertices fixed on the unit circle, at angle 2 pi t for boundary parameter t (arclength fraction
// by default), every interior vertex the mean-value-weighted average of its neighbours. The
// weights are positive on any planar triangulation, so with a strictly convex boundary the
// embedding is one-to-one (Floater's extension of Tutte's theorem); it is checked anyway.
//
// The map M(u, v) sends the disk point at radius u and angle 2 pi v to the section: the ray of
// angle v runs from the disk centre to the chord between the two boundary vertices around it
// (the embedded mesh fills the inscribed polygon, not the disk), then the embedded triangle that
// holds the point gives barycentric weights of the section's triangle. So M(1, v) is the polygon,
// linear in v between its vertices, and M(0, v) is one point, the section's centre: where the
// mean-value map puts the disk centre, always inside the section.
//
// u is not the disk radius but the arclength fraction along the image of the disk's ray: the raw
// map runs unevenly along a ray (it stalls near reflex corners, where the section-to-disk map is
// singular), and a B-spline solid interpolating samples of it at a few u overshoots there and
// folds. Arclength along each ray spaces those samples as the radial map does on a star-shaped
// section; a monotone change of u on each ray keeps the map one-to-one.
#include <bsolid/detail/sparse_lu.hpp>
#include <bsolid/errors.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace bsolid {

using Point2 = std::array<double, 2>;

/// A triangulation of a section: the polygon's vertices first, in order, then any others (inside,
/// or on polygon edges); triangles counter-clockwise.
struct SectionMesh {
  std::vector<Point2> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// How u = 0 .. 1 runs across each slice of a contour CVSF (ContourCvsfOptions::section_map).
enum class SectionMapKind {
  Radial,     ///< centroid + u (C_i(v) - centroid): one-to-one only on star-shaped sections
  MeanValue,  ///< the mean-value map of the unit disk onto the section (section_map.hpp)
  Auto,       ///< Radial on slices star-shaped about their centroid, MeanValue on the others
};

namespace detail::section {
inline double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}
inline double dist(const Point2& a, const Point2& b) {
  return std::hypot(b[0] - a[0], b[1] - a[1]);
}
inline double signed_area(std::span<const Point2> p) {
  double a2 = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Point2 &a = p[k], &b = p[(k + 1) % p.size()];
    a2 += a[0] * b[1] - b[0] * a[1];
  }
  return 0.5 * a2;
}
struct AreaCentroid {
  double area = 0;        ///< signed: > 0 counter-clockwise
  Point2 centroid{0, 0};  ///< of the enclosed area (undefined for area 0)
};
inline AreaCentroid area_centroid(std::span<const Point2> p) {
  AreaCentroid r;
  double cx = 0, cy = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Point2 &a = p[k], &b = p[(k + 1) % p.size()];
    const double c = a[0] * b[1] - b[0] * a[1];
    r.area += 0.5 * c, cx += (a[0] + b[0]) * c, cy += (a[1] + b[1]) * c;
  }
  if (r.area != 0) r.centroid = {cx / (6 * r.area), cy / (6 * r.area)};
  return r;
}
/// Whether x lies inside the closed polygon (even-odd rule; a point on an edge either way).
inline bool contains(std::span<const Point2> p, const Point2& x) {
  bool inside = false;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Point2 &a = p[k], &b = p[(k + 1) % p.size()];
    if ((a[1] > x[1]) != (b[1] > x[1]) &&
        x[0] < a[0] + (x[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]))
      inside = !inside;
  }
  return inside;
}
}  // namespace detail::section

/// Whether every ray from c meets the counter-clockwise polygon exactly once, i.e. c lies strictly
/// inside the polygon's kernel: strictly left of every edge. Exactly on the polygon's vertices, so
/// the radial map c + u (P(v) - c) of this polygon is one-to-one.
inline bool star_shaped_about(std::span<const Point2> polygon, const Point2& c) {
  const std::size_t n = polygon.size();
  if (n < 3) return false;
  for (std::size_t k = 0; k < n; ++k)
    if (!(detail::section::cross(c, polygon[k], polygon[(k + 1) % n]) > 0)) return false;
  return true;
}

/// Arclength fraction of each vertex of a closed polygon from its first vertex.
inline std::vector<double> arclength_fractions(std::span<const Point2> polygon) {
  const std::size_t n = polygon.size();
  std::vector<double> s(n, 0.0);
  double total = 0;
  for (std::size_t k = 0; k < n; ++k) {
    s[k] = total;
    total += detail::section::dist(polygon[k], polygon[(k + 1) % n]);
  }
  if (total > 0)
    for (double& x : s) x /= total;
  return s;
}

class SectionMap {
 public:
  /// `polygon`: counter-clockwise, simple, without a repeated closing vertex. `mesh`: a
  /// triangulation of it (see SectionMesh). `params`: the boundary parameter of each polygon
  /// vertex, strictly increasing within one turn (t_0 <= t_k < t_0 + 1); empty = arclength
  /// fractions. Throws Error for a mesh that is not a triangulated disk bounded by the polygon, or
  /// (numerically) a folded embedding.
  SectionMap(std::vector<Point2> polygon, SectionMesh mesh, std::vector<double> params = {})
      : polygon_(std::move(polygon)), mesh_(std::move(mesh)) {
    using namespace detail::section;
    const int n = static_cast<int>(polygon_.size());
    if (n < 3) throw Error("section map: a polygon needs at least 3 vertices");
    if (!(signed_area(polygon_) > 0))
      throw Error("section map: the polygon does not run counter-clockwise (signed area <= 0)");
    if (params.empty()) params = arclength_fractions(polygon_);
    if (static_cast<int>(params.size()) != n)
      throw Error("section map: " + std::to_string(params.size()) + " parameters for " +
                  std::to_string(n) + " polygon vertices");
    for (int k = 0; k < n; ++k) {
      const double next = k + 1 < n ? params[k + 1] : params[0] + 1;
      if (!std::isfinite(params[k]) || !(next > params[k]) || !(next - params[k] < 0.5))
        throw Error(
            "section map: boundary parameters must increase within one turn, by less "
            "than half a turn per edge (vertex " +
            std::to_string(k) + ")");
    }
    check_mesh();
    boundary_loop(params);
    embed();
    build_grids();
    tabulate_rays();
  }

  /// The section point at u (arclength fraction along the image of the ray at v, clamped to
  /// [0, 1]) and v.
  Point2 operator()(double u, double v) const {
    return from_disk(disk_point(disk_radius(u, v), v));
  }

  /// The disk radius at which the image of the ray at v has covered the fraction u of its
  /// arclength (linear between tabulated rays and radii).
  double disk_radius(double u, double v) const {
    u = std::clamp(u, 0.0, 1.0);
    const int V = kRays, R = kRadii;
    const double x = (v - std::floor(v)) * V;
    const int c0 = std::min(static_cast<int>(x), V - 1), c1 = (c0 + 1) % V;
    const double t = x - c0;
    const auto radius = [&](int c) {
      const double* l = &ray_length_[static_cast<std::size_t>(c) * (R + 1)];
      const int j =
          std::clamp(static_cast<int>(std::upper_bound(l, l + R + 1, u) - l) - 1, 0, R - 1);
      const double d = l[j + 1] - l[j];
      return (j + (d > 0 ? std::clamp((u - l[j]) / d, 0.0, 1.0) : 0.0)) / R;
    };
    return (1 - t) * radius(c0) + t * radius(c1);
  }

  /// Where the disk centre goes (the solid's axis in this slice).
  Point2 centre() const { return from_disk({0.0, 0.0}); }

  /// The point of the embedded mesh (inside the unit disk) that M(u, v) samples.
  Point2 disk_point(double u, double v) const {
    u = std::clamp(u, 0.0, 1.0);
    const double t0 = loop_t_.front();
    double t = v - std::floor(v - t0);  // in [t0, t0 + 1)
    if (t >= t0 + 1) t = t0;
    const std::size_t m = loop_.size();
    // Last boundary vertex with parameter <= t.
    const std::size_t j = static_cast<std::size_t>(
        std::upper_bound(loop_t_.begin(), loop_t_.end(), t) - loop_t_.begin() - 1);
    const double ta = loop_t_[j], tb = j + 1 < m ? loop_t_[j + 1] : t0 + 1;
    const double s = std::clamp((t - ta) / (tb - ta), 0.0, 1.0);
    const Point2 &a = disk_[loop_[j]], &b = disk_[loop_[(j + 1) % m]];
    return {u * ((1 - s) * a[0] + s * b[0]), u * ((1 - s) * a[1] + s * b[1])};
  }

  /// The section point of a point of the embedded mesh (the inverse map).
  Point2 from_disk(const Point2& q) const {
    return interpolate(disk_grid_, disk_, mesh_.vertices, q);
  }
  /// The embedded-mesh point of a section point (the forward map), for checks.
  Point2 to_disk(const Point2& x) const {
    return interpolate(section_grid_, mesh_.vertices, disk_, x);
  }

  const std::vector<Point2>& polygon() const { return polygon_; }
  const SectionMesh& mesh() const { return mesh_; }
  /// Disk position of every mesh vertex.
  const std::vector<Point2>& embedding() const { return disk_; }
  /// Mesh vertices around the boundary (counter-clockwise from polygon vertex 0) and their
  /// parameters (unwrapped: increasing from t_0 to below t_0 + 1).
  const std::vector<int>& boundary() const { return loop_; }
  const std::vector<double>& boundary_parameters() const { return loop_t_; }
  /// The smallest embedded triangle area over the mean one (pi / triangle count): > 0 everywhere
  /// (checked), small values mean strong compression.
  double smallest_embedded_area() const { return smallest_; }

 private:
  static constexpr int kRays = 512, kRadii = 64;  // the arclength table: rays around, radii along

  // Cumulative arclength along each tabulated ray's image, as fractions of its length.
  void tabulate_rays() {
    const int V = kRays, R = kRadii;
    ray_length_.assign(static_cast<std::size_t>(V) * (R + 1), 0.0);
    for (int c = 0; c < V; ++c) {
      double* l = &ray_length_[static_cast<std::size_t>(c) * (R + 1)];
      const double v = double(c) / V;
      Point2 prev = from_disk(disk_point(0.0, v));
      for (int j = 1; j <= R; ++j) {
        const Point2 cur = from_disk(disk_point(double(j) / R, v));
        l[j] = l[j - 1] + detail::section::dist(prev, cur);
        prev = cur;
      }
      // A ray's image always has length (its ends are the centre and a boundary point); guard
      // the division anyway.
      if (l[R] > 0)
        for (int j = 1; j <= R; ++j) l[j] /= l[R];
      else
        for (int j = 1; j <= R; ++j) l[j] = double(j) / R;
    }
  }

  struct Grid {
    double x0 = 0, y0 = 0, h = 1;
    int nx = 1, ny = 1;
    std::vector<std::vector<int>> cells;
  };

  void check_mesh() const {
    using namespace detail::section;
    const int n = static_cast<int>(polygon_.size());
    const int nv = static_cast<int>(mesh_.vertices.size());
    if (nv < n || mesh_.triangles.empty())
      throw Error("section map: the mesh has fewer vertices than the polygon, or no triangle");
    double size = 0;
    for (int k = 0; k < n; ++k) size = std::max(size, dist(polygon_[k], polygon_[(k + 1) % n]));
    for (const Point2& p : polygon_)
      size = std::max(size, std::hypot(p[0] - polygon_[0][0], p[1] - polygon_[0][1]));
    for (int k = 0; k < n; ++k)
      if (!(dist(mesh_.vertices[k], polygon_[k]) <= 1e-9 * size))
        throw Error("section map: mesh vertex " + std::to_string(k) + " is not polygon vertex " +
                    std::to_string(k));
    double area = 0;
    for (std::size_t t = 0; t < mesh_.triangles.size(); ++t) {
      const auto& tr = mesh_.triangles[t];
      for (int c : tr)
        if (c < 0 || c >= nv)
          throw Error("section map: triangle " + std::to_string(t) + " names vertex " +
                      std::to_string(c) + " of " + std::to_string(nv));
      const double a =
          0.5 * cross(mesh_.vertices[tr[0]], mesh_.vertices[tr[1]], mesh_.vertices[tr[2]]);
      if (!(a > 0))
        throw Error("section map: triangle " + std::to_string(t) + " is degenerate or clockwise");
      area += a;
    }
    const double want = signed_area(polygon_);
    if (!(std::abs(area - want) <= 1e-9 * want))
      throw Error("section map: the triangles cover an area of " + std::to_string(area) +
                  ", the polygon " + std::to_string(want) + " (overlapping or missing triangles)");
  }

  // The mesh boundary (edges of one triangle only) must be one loop through polygon vertices
  // 0, 1, ..., n - 1 in order, with any other boundary vertex on the polygon edge it sits in.
  void boundary_loop(const std::vector<double>& params) {
    using namespace detail::section;
    const int n = static_cast<int>(polygon_.size());
    const int nv = static_cast<int>(mesh_.vertices.size());
    std::vector<std::array<int, 2>> edges;
    for (const auto& tr : mesh_.triangles)
      for (int e = 0; e < 3; ++e) edges.push_back({tr[e], tr[(e + 1) % 3]});
    std::sort(edges.begin(), edges.end());
    if (std::adjacent_find(edges.begin(), edges.end()) != edges.end())
      throw Error(
          "section map: an edge is used twice in one direction (the mesh is not a "
          "consistently oriented surface)");
    std::vector<int> next(nv, -1);
    int count = 0;
    for (const auto& e : edges)
      if (!std::binary_search(edges.begin(), edges.end(), std::array<int, 2>{e[1], e[0]})) {
        if (next[e[0]] >= 0)
          throw Error("section map: vertex " + std::to_string(e[0]) +
                      " has two boundary edges out of it (the mesh is not a disk)");
        next[e[0]] = e[1];
        ++count;
      }
    loop_.clear();
    for (int v = 0; loop_.size() <= static_cast<std::size_t>(count);) {
      loop_.push_back(v);
      v = next[v];
      if (v < 0) throw Error("section map: the mesh boundary is not closed");
      if (v == 0) break;
    }
    if (static_cast<int>(loop_.size()) != count)
      throw Error("section map: the mesh boundary is not one loop (holes or pieces)");
    // Euler characteristic of a disk: V - E + F = 1.
    const long E = (static_cast<long>(edges.size()) + count) / 2;
    if (static_cast<long>(nv) - E + static_cast<long>(mesh_.triangles.size()) != 1)
      throw Error(
          "section map: the mesh is not a disk (Euler characteristic != 1), or has "
          "unused vertices");
    loop_t_.assign(loop_.size(), 0.0);
    int k = 0;  // the polygon vertex at or before loop position j
    std::size_t j = 0;
    while (j < loop_.size()) {
      if (loop_[j] != k)
        throw Error("section map: the mesh boundary does not visit polygon vertex " +
                    std::to_string(k) + " in order");
      const int k1 = (k + 1) % n;
      const double t0 = params[k], t1 = k + 1 < n ? params[k + 1] : params[0] + 1;
      loop_t_[j] = t0;
      const double len = dist(polygon_[k], polygon_[k1]);
      std::size_t e = j + 1;
      for (; e < loop_.size() && loop_[e] >= n; ++e) {
        const Point2& x = mesh_.vertices[loop_[e]];
        if (!(std::abs(cross(polygon_[k], polygon_[k1], x)) <= 1e-9 * len * len))
          throw Error("section map: boundary vertex " + std::to_string(loop_[e]) +
                      " is not on polygon edge " + std::to_string(k));
        loop_t_[e] = t0 + (t1 - t0) * std::clamp(dist(polygon_[k], x) / len, 0.0, 1.0);
        if (!(loop_t_[e] > loop_t_[e - 1]))
          throw Error("section map: boundary vertices out of order on polygon edge " +
                      std::to_string(k));
      }
      j = e;
      k = k1;
      if (k == 0) break;
    }
    if (j != loop_.size() || k != 0)
      throw Error("section map: the mesh boundary does not run through every polygon vertex");
  }

  void embed() {
    using namespace detail::section;
    const int nv = static_cast<int>(mesh_.vertices.size());
    disk_.assign(nv, Point2{0.0, 0.0});
    std::vector<int> index(nv, -1);  // unknown number of each interior vertex
    std::vector<bool> on_boundary(nv, false);
    for (std::size_t j = 0; j < loop_.size(); ++j) {
      on_boundary[loop_[j]] = true;
      const double a = 2 * std::numbers::pi * loop_t_[j];
      disk_[loop_[j]] = {std::cos(a), std::sin(a)};
    }
    int m = 0;
    for (int v = 0; v < nv; ++v)
      if (!on_boundary[v]) index[v] = m++;
    if (m > 0) {
      // Mean-value weight of edge (i, j): (tan(alpha / 2) + tan(beta / 2)) / |x_j - x_i|, alpha
      // and beta the angles at i of the two triangles on the edge; tan(a / 2) = sin a /
      // (1 + cos a) = cross / (|e1| |e2| + dot) stays accurate for thin triangles.
      std::vector<detail::SparseEntry> trip;
      detail::DenseColumns rhs(m, 2);
      const auto& X = mesh_.vertices;
      for (const auto& tr : mesh_.triangles)
        for (int c = 0; c < 3; ++c) {
          const int i = tr[c], a = tr[(c + 1) % 3], b = tr[(c + 2) % 3];
          if (index[i] < 0) continue;
          const double la = dist(X[i], X[a]), lb = dist(X[i], X[b]);
          const double dot =
              (X[a][0] - X[i][0]) * (X[b][0] - X[i][0]) + (X[a][1] - X[i][1]) * (X[b][1] - X[i][1]);
          const double half = cross(X[i], X[a], X[b]) / (la * lb + dot);
          for (const auto& [j, l] : {std::pair{a, la}, std::pair{b, lb}}) {
            const double w = half / l;
            trip.emplace_back(index[i], index[i], w);
            if (index[j] >= 0) {
              trip.emplace_back(index[i], index[j], -w);
            } else {
              rhs(index[i], 0) += w * disk_[j][0];
              rhs(index[i], 1) += w * disk_[j][1];
            }
          }
        }
      detail::DenseColumns x;
      if (!detail::sparse_lu_solve(m, trip, rhs, x))
        throw SingularSystem("section map: the mean-value system is singular");
      for (int v = 0; v < nv; ++v)
        if (index[v] >= 0) disk_[v] = {x(index[v], 0), x(index[v], 1)};
    }
    const double mean = std::numbers::pi / static_cast<double>(mesh_.triangles.size());
    smallest_ = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < mesh_.triangles.size(); ++t) {
      const auto& tr = mesh_.triangles[t];
      const double a = 0.5 * cross(disk_[tr[0]], disk_[tr[1]], disk_[tr[2]]) / mean;
      smallest_ = std::min(smallest_, a);
    }
    if (!(smallest_ > 1e-12))
      throw Error("section map: the mean-value embedding folded (smallest triangle area " +
                  std::to_string(smallest_) + " of the mean)");
  }

  static Grid make_grid(const std::vector<Point2>& x, const std::vector<std::array<int, 3>>& tris) {
    Grid g;
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (const Point2& p : x) {
      x0 = std::min(x0, p[0]), y0 = std::min(y0, p[1]);
      x1 = std::max(x1, p[0]), y1 = std::max(y1, p[1]);
    }
    const double side = std::max(x1 - x0, y1 - y0);
    std::vector<std::array<double, 4>> boxes(tris.size());  // each triangle's (x0, y0, x1, y1)
    for (std::size_t t = 0; t < tris.size(); ++t) {
      boxes[t] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
      for (int c : tris[t]) {
        boxes[t][0] = std::min(boxes[t][0], x[c][0]), boxes[t][1] = std::min(boxes[t][1], x[c][1]);
        boxes[t][2] = std::max(boxes[t][2], x[c][0]), boxes[t][3] = std::max(boxes[t][3], x[c][1]);
      }
    }
    g.x0 = x0, g.y0 = y0;
    // About two triangles a cell, unless their boxes would then cover more than kCover cells each
    // on average: long slivers (a section stretched by a contour point far off the others, 1e5 mm
    // in the fuzzer) covered most of the grid each and ran out of memory. The cells then grow until
    // the grid holds at most kCover entries a triangle.
    constexpr double kCover = 16;
    for (int cells = std::max(1, static_cast<int>(std::sqrt(tris.size() / 2.0)));; cells /= 2) {
      g.h = side / cells;
      g.nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / g.h)));
      g.ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / g.h)));
      double covered = 0;
      for (const auto& b : boxes) {
        const auto [i0, j0] = g_cell(g, b[0], b[1]);
        const auto [i1, j1] = g_cell(g, b[2], b[3]);
        covered += double(i1 - i0 + 1) * double(j1 - j0 + 1);
      }
      if (covered <= kCover * double(tris.size()) || cells == 1) break;
    }
    g.cells.assign(static_cast<std::size_t>(g.nx) * g.ny, {});
    for (std::size_t t = 0; t < tris.size(); ++t) {
      const auto [i0, j0] = g_cell(g, boxes[t][0], boxes[t][1]);
      const auto [i1, j1] = g_cell(g, boxes[t][2], boxes[t][3]);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
          g.cells[static_cast<std::size_t>(j) * g.nx + i].push_back(static_cast<int>(t));
    }
    return g;
  }
  static std::array<int, 2> g_cell(const Grid& g, double x, double y) {
    const int i = std::clamp(static_cast<int>(std::floor((x - g.x0) / g.h)), 0, g.nx - 1);
    const int j = std::clamp(static_cast<int>(std::floor((y - g.y0) / g.h)), 0, g.ny - 1);
    return {i, j};
  }

  void build_grids() {
    disk_grid_ = make_grid(disk_, mesh_.triangles);
    section_grid_ = make_grid(mesh_.vertices, mesh_.triangles);
  }

  // Locates q among the triangles with corners `from` and returns the same barycentric
  // combination of the corners `to`. The triangle whose smallest barycentric weight is largest
  // wins, so a point on an edge, or just outside the mesh by rounding, still gets its nearest
  // triangle; the grid cell is searched first, the whole mesh only if that cell has no triangle
  // holding q.
  Point2 interpolate(const Grid& g, const std::vector<Point2>& from, const std::vector<Point2>& to,
                     const Point2& q) const {
    using namespace detail::section;
    int best = -1;
    double best_min = -INFINITY;
    std::array<double, 3> best_l{};
    const auto test = [&](int t) {
      const auto& tr = mesh_.triangles[t];
      const Point2 &a = from[tr[0]], &b = from[tr[1]], &c = from[tr[2]];
      const double A = cross(a, b, c);
      const std::array<double, 3> l{cross(q, b, c) / A, cross(a, q, c) / A, cross(a, b, q) / A};
      const double lo = std::min({l[0], l[1], l[2]});
      if (lo > best_min) best_min = lo, best = t, best_l = l;
    };
    const auto [i, j] = g_cell(g, q[0], q[1]);
    for (int t : g.cells[static_cast<std::size_t>(j) * g.nx + i]) test(t);
    if (!(best_min >= -1e-9))
      for (int t = 0; t < static_cast<int>(mesh_.triangles.size()); ++t) test(t);
    // Outside the mesh (a point just past the boundary): the nearest triangle's plane, with the
    // weights clamped so the result stays in that triangle.
    double sum = 0;
    for (double& l : best_l) sum += (l = std::max(l, 0.0));
    const auto& tr = mesh_.triangles[best];
    Point2 out{0.0, 0.0};
    for (int c = 0; c < 3; ++c) {
      out[0] += best_l[c] / sum * to[tr[c]][0];
      out[1] += best_l[c] / sum * to[tr[c]][1];
    }
    return out;
  }

  std::vector<Point2> polygon_;
  SectionMesh mesh_;
  std::vector<int> loop_;
  std::vector<double> loop_t_;
  std::vector<Point2> disk_;
  double smallest_ = 0;
  Grid disk_grid_, section_grid_;
  std::vector<double> ray_length_;
};

}  // namespace bsolid
