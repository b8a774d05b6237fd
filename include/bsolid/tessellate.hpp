#pragma once
// Sampling a solid for display: a hexahedral volume mesh and the boundary surface as plain arrays,
// so that the file adapters (VTK, OpenMesh) only convert.
//
// Samples are uniform in each direction's domain. An open direction of resolution N takes N samples
// from the lower to the upper end of its domain; a closed direction takes N samples around without
// repeating the seam, and its cells wrap from the last sample back to the first. Positions are in
// model units (those of the control points); material coordinates are the parameters themselves.
//
// Orientation: a solid is right-handed when det [x_u x_v x_w] > 0, i.e. its signed volume
// (measures.hpp) is positive. Cells and triangles are ordered for that case; a left-handed solid is
// meshed as its mirror image in parameter space, so that cells still have positive volume and
// surface normals still point out of the solid. The sampled values (points, material coordinates,
// FibreDirection, JacobianDeterminant) are never changed by that choice.
#include <bsolid/errors.hpp>
#include <bsolid/measures.hpp>
#include <bsolid/solid.hpp>
#include <bsolid/types.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

namespace bsolid {

/// The `n` display samples of direction `d` (see the file comment), in increasing order. Throws
/// Error when `n` is below 2, or below 3 in a closed direction (two samples around would make cells
/// that fold back onto themselves).
inline std::vector<double> display_parameters(const BSplineSolid& solid, int d, int n) {
  const char* name = d == 0 ? "u" : d == 1 ? "v" : "w";
  const int least = solid.closed(d) ? 3 : 2;
  if (n < least)
    throw Error(std::string("resolution: direction ") + name +
                (solid.closed(d) ? " (closed)" : "") + " needs at least " + std::to_string(least) +
                " samples, got " + std::to_string(n));
  return uniform_parameters(solid.knots(d), n, /*include_end=*/!solid.closed(d));
}

/// +1 for a right-handed solid (signed volume >= 0), -1 for a left-handed one.
inline int orientation_sign(const BSplineSolid& solid) {
  return volume(solid) < 0 ? -1 : 1;
}

/// The volume mesh: samples on a (N_u, N_v, N_w) grid and the hexahedra between them.
struct VolumeTessellation {
  std::array<int, 3> resolution{};                ///< samples per direction (N_u, N_v, N_w)
  std::array<std::vector<double>, 3> parameters;  ///< the samples' u, v and w values
  /// x at sample (i, j, k), stored at index(i, j, k) (u fastest); model units.
  std::vector<Point> points;
  /// (u, v, w) of each point; parameter units (dimensionless for the [0, 1] domains bsolid makes).
  std::vector<MaterialCoords> material;
  /// dx/dw / |dx/dw|: the muscle's fibre direction, dimensionless unit vectors; the zero vector
  /// where |dx/dw| is below 1e-12 model sizes per unit of w (no direction to speak of).
  std::vector<Vector> fibre;
  /// det [x_u x_v x_w]: model units^3 per unit parameter volume (du dv dw).
  std::vector<double> jacobian;
  /// Hexahedra as 8 point indices in VTK_HEXAHEDRON order: the face at the lower w first
  /// (corners (i, j), (i+1, j), (i+1, j+1), (i, j+1)), then the same corners at the upper w. Cell
  /// (i, j, k) spans samples i..i+1, j..j+1, k..k+1 (modulo N in a closed direction), u fastest.
  /// Positive VTK volume (see the file comment on orientation).
  std::vector<std::array<std::size_t, 8>> cells;

  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const {
    return (k * static_cast<std::size_t>(resolution[1]) + j) *
               static_cast<std::size_t>(resolution[0]) +
           i;
  }
};

/// What became of one face of the parameter cube in the boundary surface.
enum class FaceStatus {
  Surface,    ///< meshed: part of the boundary
  Closed,     ///< its direction is closed, so it is glued to the opposite face: no boundary there
  Collapsed,  ///< its points all lie on a curve or a point (e.g. the axis u = 0 of a contour solid)
};

/// One face of the parameter cube: `direction` held at its lower or upper end.
struct BoundaryFace {
  int direction = 0;   ///< the fixed parameter: 0 = u, 1 = v, 2 = w
  bool upper = false;  ///< at the upper end of the domain (else the lower)
  FaceStatus status = FaceStatus::Surface;
  /// Area of the face's sampled triangles, model units^2 (0 when Closed, which is not sampled).
  double area = 0;
  /// Its vertices and triangles in SurfaceTessellation (empty unless status is Surface).
  std::size_t first_point = 0, point_count = 0;
  std::size_t first_triangle = 0, triangle_count = 0;
};

/// The boundary surface: the faces of the parameter cube that are neither closed nor collapsed.
/// Each face has its own vertices (duplicated along the edges where faces meet), so that normals
/// stay sharp at those edges. Along a collapsed edge (the centre of an end cap) the coincident
/// samples stay separate vertices, since their material coordinates differ, and share one normal.
struct SurfaceTessellation {
  std::vector<Point> points;             ///< model units
  std::vector<Vector> normals;           ///< outward unit normals, one per point (dimensionless)
  std::vector<MaterialCoords> material;  ///< (u, v, w) of each point, parameter units
  /// Point indices, counter-clockwise seen from outside (right-hand normal points out). Triangles
  /// of zero area (where a face edge collapses, such as the centre of an end cap) are left out,
  /// and so are the vertices that only they used.
  std::vector<std::array<std::size_t, 3>> triangles;
  /// In the order u lower, u upper, v lower, v upper, w lower, w upper.
  std::array<BoundaryFace, 6> faces;
  /// Texture coordinates (s, t), one per point; empty unless with_texture_coordinates made them.
  std::vector<std::array<double, 2>> texture;
};

/// Samples `solid` on a grid of `resolution` (N_u, N_v, N_w) samples (see display_parameters)
/// with first derivatives, by sum factorisation (evaluate_grid).
inline VolumeTessellation tessellate_volume(const BSplineSolid& solid,
                                            const std::array<int, 3>& resolution) {
  VolumeTessellation m;
  m.resolution = resolution;
  for (int d = 0; d < 3; ++d) m.parameters[d] = display_parameters(solid, d, resolution[d]);
  GridSamples g = evaluate_grid(solid, m.parameters[0], m.parameters[1], m.parameters[2], true);
  const std::size_t Nu = resolution[0], Nv = resolution[1], Nw = resolution[2];
  const std::size_t total = Nu * Nv * Nw;
  m.points = std::move(g.x);
  m.material.resize(total);
  m.fibre.resize(total);
  m.jacobian.resize(total);
  // Derivatives scale as model size / domain length; a tangent this short is rounding noise.
  const double tiny_w = 1e-12 * solid.model_size() / solid.knots(2).period();
  for (std::size_t k = 0; k < Nw; ++k)
    for (std::size_t j = 0; j < Nv; ++j)
      for (std::size_t i = 0; i < Nu; ++i) {
        const std::size_t n = m.index(i, j, k);
        m.material[n] = MaterialCoords(m.parameters[0][i], m.parameters[1][j], m.parameters[2][k]);
        const double len = glm::length(g.xw[n]);
        m.fibre[n] = len > tiny_w ? g.xw[n] / len : Vector(0.0);
        m.jacobian[n] = glm::dot(g.xu[n], glm::cross(g.xv[n], g.xw[n]));
      }

  const std::array<std::size_t, 3> N{Nu, Nv, Nw};
  std::array<std::size_t, 3> cells_in{};
  for (int d = 0; d < 3; ++d) cells_in[d] = solid.closed(d) ? N[d] : N[d] - 1;
  // Mirroring w swaps the two layers of every cell, which reverses its orientation.
  const bool mirror = orientation_sign(solid) < 0;
  m.cells.reserve(cells_in[0] * cells_in[1] * cells_in[2]);
  for (std::size_t k = 0; k < cells_in[2]; ++k)
    for (std::size_t j = 0; j < cells_in[1]; ++j)
      for (std::size_t i = 0; i < cells_in[0]; ++i) {
        const std::size_t i1 = (i + 1) % Nu, j1 = (j + 1) % Nv;
        std::size_t k0 = k, k1 = (k + 1) % Nw;
        if (mirror) std::swap(k0, k1);
        m.cells.push_back({m.index(i, j, k0), m.index(i1, j, k0), m.index(i1, j1, k0),
                           m.index(i, j1, k0), m.index(i, j, k1), m.index(i1, j, k1),
                           m.index(i1, j1, k1), m.index(i, j1, k1)});
      }
  return m;
}

namespace detail {
// Union-find over a face's vertices, for grouping the coincident vertices of a collapsed edge.
struct VertexGroups {
  std::vector<std::size_t> parent;
  explicit VertexGroups(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t root(std::size_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  }
  void join(std::size_t a, std::size_t b) { parent[root(a)] = root(b); }
};
}  // namespace detail

/// The boundary surface of `solid` sampled at `resolution` (N_u, N_v, N_w): a face with direction d
/// fixed uses the samples of the other two directions. A face is Collapsed when its sampled area is
/// at most 2e-12 model sizes times its extent (the diagonal of its points' bounding box): the area
/// of a strip 1e-12 model sizes either side of a curve that long, so that only faces whose points
/// all lie within rounding of a curve or a point go. Normals come from x_a x x_b (a, b the face's
/// directions in cyclic order after d) where that cross product is non-degenerate, else from the
/// area-weighted triangle normals around the vertex and the vertices that coincide with it.
inline SurfaceTessellation tessellate_surface(const BSplineSolid& solid,
                                              const std::array<int, 3>& resolution) {
  std::array<std::vector<double>, 3> t;
  for (int d = 0; d < 3; ++d) t[d] = display_parameters(solid, d, resolution[d]);
  const double size = solid.model_size();
  const double tol = 1e-12 * size;  // distances below this are rounding
  const int sign = orientation_sign(solid);
  SurfaceTessellation out;

  for (int f = 0; f < 6; ++f) {
    const int d = f / 2;
    const bool upper = f % 2 == 1;
    BoundaryFace& face = out.faces[f];
    face.direction = d;
    face.upper = upper;
    face.first_point = out.points.size();
    face.first_triangle = out.triangles.size();
    if (solid.closed(d)) {
      face.status = FaceStatus::Closed;
      continue;
    }
    // (a, b, d) cyclic: x_a x x_b points to increasing d on a right-handed solid.
    const int a = (d + 1) % 3, b = (d + 2) % 3;
    std::array<std::vector<double>, 3> p = t;
    p[d] = {upper ? solid.knots(d).upper() : solid.knots(d).lower()};
    const GridSamples g = evaluate_grid(solid, p[0], p[1], p[2], true);
    const std::size_t Na = t[a].size(), Nb = t[b].size();
    const auto sample = [&](std::size_t ia, std::size_t ib) {
      std::array<std::size_t, 3> ijk{};
      ijk[a] = ia, ijk[b] = ib;
      return g.index(ijk[0], ijk[1], ijk[2]);
    };
    const auto local = [&](std::size_t ia, std::size_t ib) { return ib * Na + ia; };
    const std::size_t nloc = Na * Nb;
    std::vector<Point> x(nloc);
    std::vector<Vector> tangent_cross(nloc);
    Point lo(INFINITY), hi(-INFINITY);
    for (std::size_t ib = 0; ib < Nb; ++ib)
      for (std::size_t ia = 0; ia < Na; ++ia) {
        const std::size_t s = sample(ia, ib), v = local(ia, ib);
        const Vector* dx[3] = {&g.xu[s], &g.xv[s], &g.xw[s]};
        x[v] = g.x[s];
        tangent_cross[v] = glm::cross(*dx[a], *dx[b]);
        lo = glm::min(lo, x[v]), hi = glm::max(hi, x[v]);
      }
    // Outward is +d at the upper face of a right-handed solid; the rest follows by sign.
    const bool flip = (upper ? sign : -sign) < 0;

    const std::size_t qa = solid.closed(a) ? Na : Na - 1, qb = solid.closed(b) ? Nb : Nb - 1;
    std::vector<std::array<std::size_t, 3>> tris;
    std::vector<Vector> tri_cross;  // (x1 - x0) x (x2 - x0): twice the area, along the normal
    double area = 0;
    for (std::size_t ib = 0; ib < qb; ++ib)
      for (std::size_t ia = 0; ia < qa; ++ia) {
        const std::size_t ia1 = (ia + 1) % Na, ib1 = (ib + 1) % Nb;
        const std::size_t v00 = local(ia, ib), v10 = local(ia1, ib), v11 = local(ia1, ib1),
                          v01 = local(ia, ib1);
        for (std::array<std::size_t, 3> tri : {std::array<std::size_t, 3>{v00, v10, v11},
                                               std::array<std::size_t, 3>{v00, v11, v01}}) {
          if (flip) std::swap(tri[1], tri[2]);
          const Vector e1 = x[tri[1]] - x[tri[0]], e2 = x[tri[2]] - x[tri[0]];
          const Vector c = glm::cross(e1, e2);
          const double twice = glm::length(c);
          area += 0.5 * twice;
          const double longest =
              std::max({glm::length(e1), glm::length(e2), glm::length(x[tri[2]] - x[tri[1]])});
          // Height over the longest edge within rounding: a sliver at a collapsed edge.
          if (!(twice > 0) || twice <= tol * longest) continue;
          tris.push_back(tri);
          tri_cross.push_back(c);
        }
      }
    face.area = area;
    const double extent = lo.x <= hi.x ? glm::length(hi - lo) : 0.0;
    if (area <= 2 * tol * extent) {
      face.status = FaceStatus::Collapsed;
      continue;
    }

    // Tangents scale as model size / domain length; a cross product this small is rounding.
    const double tiny = 1e-8 * (size / solid.knots(a).period()) * (size / solid.knots(b).period());
    std::vector<char> degenerate(nloc);
    for (std::size_t v = 0; v < nloc; ++v) degenerate[v] = glm::length(tangent_cross[v]) <= tiny;
    detail::VertexGroups groups(nloc);
    for (std::size_t ib = 0; ib < Nb; ++ib)
      for (std::size_t ia = 0; ia < Na; ++ia) {
        const std::size_t v = local(ia, ib);
        if (!degenerate[v]) continue;
        const bool more_a = ia + 1 < Na || solid.closed(a), more_b = ib + 1 < Nb || solid.closed(b);
        for (std::size_t w :
             {more_a ? local((ia + 1) % Na, ib) : v, more_b ? local(ia, (ib + 1) % Nb) : v})
          if (w != v && degenerate[w] && glm::length(x[w] - x[v]) <= tol) groups.join(v, w);
      }
    std::vector<Vector> group_sum(nloc, Vector(0.0)), last_cross(nloc, Vector(0.0));
    std::vector<char> used(nloc, 0);
    for (std::size_t n = 0; n < tris.size(); ++n) {
      std::size_t roots[3];
      int count = 0;
      for (std::size_t v : tris[n]) {
        used[v] = 1;
        last_cross[v] = tri_cross[n];
        if (!degenerate[v]) continue;
        const std::size_t r = groups.root(v);
        if (std::find(roots, roots + count, r) == roots + count) roots[count++] = r;
      }
      for (int c = 0; c < count; ++c) group_sum[roots[c]] += tri_cross[n];
    }

    std::vector<std::size_t> renumber(nloc, 0);
    const double out_sign = flip ? -1.0 : 1.0;
    for (std::size_t ib = 0; ib < Nb; ++ib)
      for (std::size_t ia = 0; ia < Na; ++ia) {
        const std::size_t v = local(ia, ib);
        if (!used[v]) continue;
        Vector n = degenerate[v] ? group_sum[groups.root(v)] : out_sign * tangent_cross[v];
        // Triangle normals around a fold can cancel; any one of them still faces out.
        if (!(glm::length(n) > 0)) n = last_cross[v];
        const double len = glm::length(n);
        renumber[v] = out.points.size();
        out.points.push_back(x[v]);
        out.normals.push_back(len > 0 ? n / len : Vector(0.0));
        MaterialCoords uvw;
        uvw[d] = p[d][0], uvw[a] = t[a][ia], uvw[b] = t[b][ib];
        out.material.push_back(uvw);
      }
    for (const auto& tri : tris)
      out.triangles.push_back({renumber[tri[0]], renumber[tri[1]], renumber[tri[2]]});
    face.point_count = out.points.size() - face.first_point;
    face.triangle_count = out.triangles.size() - face.first_triangle;
  }
  return out;
}

/// `s` with texture coordinates for a striation texture: every point gets (s, t) = (v, w) scaled to
/// [0, 1] over their domains, so t runs along the muscle (the fibre direction x_w) and s around it;
/// a texture whose stripes run along t follows the fibres on the side u = 1. The end caps (w fixed)
/// get t = 0 or 1 and s around, so the stripes meet their rim and run in as spokes. A closed v has
/// no sample at v = 1: the points of a triangle that wraps from the last sample around to v = 0 are
/// copied with s = 1 (same position, normal and material coordinates), so that no triangle spans
/// the whole texture backwards. The copies follow all the other points: the faces' point ranges
/// leave them out.
inline SurfaceTessellation with_texture_coordinates(const BSplineSolid& solid,
                                                    SurfaceTessellation s) {
  const KnotVector &kv = solid.knots(1), &kw = solid.knots(2);
  s.texture.resize(s.points.size());
  for (std::size_t n = 0; n < s.points.size(); ++n)
    s.texture[n] = {std::clamp((s.material[n].v - kv.lower()) / kv.period(), 0.0, 1.0),
                    std::clamp((s.material[n].w - kw.lower()) / kw.period(), 0.0, 1.0)};
  if (!solid.closed(1)) return s;
  std::vector<std::size_t> copy_of(s.points.size(), SIZE_MAX);  // the s = 1 copy of a point
  std::vector<std::array<std::size_t, 3>>& tris = s.triangles;
  for (std::size_t n = 0; n < tris.size(); ++n) {
    double lo = 1, hi = 0;
    for (std::size_t c : tris[n])
      lo = std::min(lo, s.texture[c][0]), hi = std::max(hi, s.texture[c][0]);
    // Neighbouring samples differ by at most 1/3 in s (a closed direction has >= 3 samples).
    if (hi - lo <= 0.5) continue;
    for (std::size_t& c : tris[n]) {
      if (s.texture[c][0] >= 0.5) continue;
      if (copy_of[c] == SIZE_MAX) {
        copy_of[c] = s.points.size();
        s.points.push_back(s.points[c]);
        s.normals.push_back(s.normals[c]);
        s.material.push_back(s.material[c]);
        s.texture.push_back({s.texture[c][0] + 1.0, s.texture[c][1]});
        copy_of.push_back(SIZE_MAX);
      }
      c = copy_of[c];
    }
  }
  return s;
}

}  // namespace bsolid
