// tessellate.hpp: the display sampling of a solid (volume mesh and boundary surface).
#include <bsolid/knots.hpp>
#include <bsolid/measures.hpp>
#include <bsolid/solid.hpp>
#include <bsolid/tessellate.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

namespace {

using bsolid::BSplineSolid;
using bsolid::FaceStatus;
using bsolid::KnotVector;
using bsolid::Point;
using bsolid::Vector;

// Greville abscissae: control points placed at them make the solid reproduce linear maps exactly.
std::vector<double> greville(const KnotVector& kv) {
  std::vector<double> g(kv.size());
  for (int i = 0; i < kv.size(); ++i) {
    double s = 0;
    for (int r = 1; r <= kv.degree; ++r) s += kv.knots[i + r];
    g[i] = s / kv.degree;
  }
  return g;
}

// A solid from a control-point function of the distinct indices and the Greville abscissae of the
// open directions (closed directions pass the angle 2 pi j / m instead); wrapped copies written
// out.
using ControlFn = std::function<Point(int i, int j, int k, double gu, double gv, double gw)>;
BSplineSolid make_solid(std::array<int, 3> counts, std::array<int, 3> degrees,
                        std::array<bool, 3> closed, const ControlFn& f) {
  std::array<KnotVector, 3> kv;
  std::array<std::vector<double>, 3> g;
  for (int d = 0; d < 3; ++d) {
    kv[d] = closed[d] ? bsolid::periodic_uniform_knots(counts[d], degrees[d])
                      : bsolid::clamped_uniform_knots(counts[d], degrees[d]);
    if (closed[d])
      for (int j = 0; j < counts[d]; ++j) g[d].push_back(2 * std::numbers::pi * j / counts[d]);
    else
      g[d] = greville(kv[d]);
  }
  std::vector<Point> q;
  for (int k = 0; k < kv[2].size(); ++k)
    for (int j = 0; j < kv[1].size(); ++j)
      for (int i = 0; i < kv[0].size(); ++i) {
        const int a = i % counts[0], b = j % counts[1], c = k % counts[2];
        q.push_back(f(a, b, c, g[0][a], g[1][b], g[2][c]));
      }
  return BSplineSolid(kv, q);
}

// An exact parallelepiped (a linear map of the parameter cube), so convex with planar faces.
BSplineSolid parallelepiped() {
  return make_solid({4, 5, 6}, {2, 2, 3}, {false, false, false},
                    [](int, int, int, double u, double v, double w) {
                      return Point(30 * u + 4 * v + 2 * w, 3 * u + 20 * v - 1 * w, 2 * w * 50 + u);
                    });
}

// A box bent smoothly but well away from folding: every cell is a clean hexahedron.
BSplineSolid bent_box() {
  return make_solid({5, 4, 6}, {3, 2, 3}, {false, false, false},
                    [](int, int, int, double u, double v, double w) {
                      return Point(20 * u + 3 * std::sin(3 * w), 15 * v + 2 * u * u,
                                   60 * w + 4 * std::sin(2 * u + v));
                    });
}

// A contour-like solid: u radial from the axis (u = 0, all control points of a layer on it) to the
// rim, v around (closed), w along. The radius 0.6 + 0.4 sin(pi w) is concave, so the solid is
// convex; with `tip` the radius goes to zero at w = 0, collapsing that end cap to a point.
BSplineSolid spindle(bool tip = false, double mirror = 1.0) {
  return make_solid({3, 8, 6}, {2, 3, 3}, {false, true, false},
                    [=](int, int, int k, double u, double angle, double w) {
                      double r = 10 * (0.6 + 0.4 * std::sin(std::numbers::pi * w));
                      if (tip && k == 0) r = 0;
                      return Point(mirror * u * r * std::cos(angle), u * r * std::sin(angle),
                                   80 * w);
                    });
}

double tet_volume(const Point& a, const Point& b, const Point& c, const Point& d) {
  return glm::dot(b - a, glm::cross(c - a, d - a)) / 6;
}

// Volume of a VTK_HEXAHEDRON as six tetrahedra around the diagonal 0-6 (exact for a trilinear
// cell with planar faces; for warped faces, one of the consistent decompositions VTK uses).
double hex_volume(const std::vector<Point>& x, const std::array<std::size_t, 8>& c) {
  const int tets[6][2] = {{1, 2}, {2, 3}, {3, 7}, {7, 4}, {4, 5}, {5, 1}};
  double v = 0;
  for (const auto& t : tets) v += tet_volume(x[c[0]], x[c[t[0]]], x[c[t[1]]], x[c[6]]);
  return v;
}

// sum over triangles of dot(centroid, normal) area / 3: the volume a closed surface encloses.
double enclosed_volume(const bsolid::SurfaceTessellation& s) {
  double v = 0;
  for (const auto& t : s.triangles) {
    const Point &a = s.points[t[0]], &b = s.points[t[1]], &c = s.points[t[2]];
    v += glm::dot((a + b + c) / 3.0, glm::cross(b - a, c - a)) / 6;
  }
  return v;
}

TEST(DisplayParameters, OpenIncludesBothEndsClosedLeavesOutTheSeam) {
  const BSplineSolid s = spindle();
  const auto u = bsolid::display_parameters(s, 0, 5), v = bsolid::display_parameters(s, 1, 8);
  ASSERT_EQ(u.size(), 5u);
  ASSERT_EQ(v.size(), 8u);
  // Exact: i / (n - 1) and j / n of [0, 1] are computed with one division each.
  EXPECT_EQ(u.front(), 0.0);
  EXPECT_EQ(u.back(), 1.0);
  EXPECT_EQ(v.front(), 0.0);
  EXPECT_DOUBLE_EQ(v.back(), 7.0 / 8.0);
  EXPECT_THROW(bsolid::display_parameters(s, 0, 1), bsolid::Error);
  EXPECT_THROW(bsolid::display_parameters(s, 1, 2), bsolid::Error);  // closed needs 3
}

TEST(TessellateVolume, CountsForOpenAndClosedDirections) {
  const auto open = bsolid::tessellate_volume(parallelepiped(), {4, 5, 6});
  EXPECT_EQ(open.points.size(), 4u * 5 * 6);
  EXPECT_EQ(open.cells.size(), 3u * 4 * 5);
  const auto closed = bsolid::tessellate_volume(spindle(), {3, 8, 5});
  EXPECT_EQ(closed.points.size(), 3u * 8 * 5);
  EXPECT_EQ(closed.cells.size(), 2u * 8 * 4);  // v wraps: 8 cells around for 8 samples
  for (const auto& m : {open, closed}) {
    EXPECT_EQ(m.material.size(), m.points.size());
    EXPECT_EQ(m.fibre.size(), m.points.size());
    EXPECT_EQ(m.jacobian.size(), m.points.size());
    for (const auto& c : m.cells)
      for (std::size_t n : c) EXPECT_LT(n, m.points.size());
  }
  // The seam is not repeated: no sample at v = 1, and the last cell around closes onto v = 0.
  for (const auto& uvw : closed.material) EXPECT_LT(uvw.v, 1.0);
  const auto& wrap = closed.cells[(0 * 8 + 7) * 2 + 0];  // cell (0, 7, 0); 2 cells in u, u fastest
  EXPECT_EQ(wrap[0], closed.index(0, 7, 0));
  EXPECT_EQ(wrap[3], closed.index(0, 0, 0));
}

TEST(TessellateVolume, SamplesMatchDirectEvaluation) {
  for (const BSplineSolid& s : {bent_box(), spindle()}) {
    const auto m = bsolid::tessellate_volume(s, {5, 9, 7});
    // Sum factorisation and direct de Boor differ only in rounding order: 1e-12 model sizes.
    const double tol = 1e-12 * s.model_size();
    for (std::size_t n = 0; n < m.points.size(); ++n) {
      const bsolid::MaterialCoords& uvw = m.material[n];
      const auto D = s.derivatives(uvw.u, uvw.v, uvw.w);
      EXPECT_LE(glm::length(m.points[n] - s.evaluate(uvw.u, uvw.v, uvw.w)), tol);
      // det J is a triple product of derivatives: relative to |x_u| |x_v| |x_w| it keeps ~1e-13.
      const double scale = glm::length(D.xu) * glm::length(D.xv) * glm::length(D.xw);
      EXPECT_LE(std::abs(m.jacobian[n] - D.jacobian()), 1e-12 * scale);
      // FibreDirection: unit to rounding (1e-12) and parallel to x_w (sine below 1e-10).
      EXPECT_NEAR(glm::length(m.fibre[n]), 1.0, 1e-12);
      const Vector xw = D.xw / glm::length(D.xw);
      EXPECT_LE(glm::length(glm::cross(m.fibre[n], xw)), 1e-10);
      EXPECT_GT(glm::dot(m.fibre[n], xw), 0.0);
    }
  }
}

TEST(TessellateVolume, FibreDirectionIsZeroWhereTheWDerivativeVanishes) {
  // All layers in w equal: x_w = 0 everywhere, so there is no fibre direction to normalise.
  const BSplineSolid flat =
      make_solid({3, 3, 3}, {2, 2, 2}, {false, false, false},
                 [](int, int, int, double u, double v, double) { return Point(u, v, 0.0); });
  const auto m = bsolid::tessellate_volume(flat, {3, 3, 3});
  for (const auto& f : m.fibre) EXPECT_EQ(f, Vector(0.0));  // exact: set, not computed
}

TEST(TessellateVolume, HexahedraHavePositiveVolume) {
  // On a clean solid every corner of every cell is right-handed: all eight corner tetrahedra
  // positive. Margin: any cell of these solids has volume far above rounding, so "> 0" is strict.
  {
    const auto m = bsolid::tessellate_volume(bent_box(), {6, 5, 8});
    const int corner[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                              {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
    for (const auto& c : m.cells) {
      EXPECT_GT(hex_volume(m.points, c), 0.0);
      for (int k = 0; k < 8; ++k)
        EXPECT_GT(tet_volume(m.points[c[k]], m.points[c[corner[k][0]]], m.points[c[corner[k][1]]],
                             m.points[c[corner[k][2]]]),
                  0.0);
    }
  }
  // The spindle's cells at the axis are wedges (two corner pairs coincide); still positive.
  for (double mirror : {1.0, -1.0}) {
    const BSplineSolid s = spindle(false, mirror);
    const auto m = bsolid::tessellate_volume(s, {4, 12, 9});
    for (const auto& c : m.cells) EXPECT_GT(hex_volume(m.points, c), 0.0) << "mirror " << mirror;
  }
}

TEST(TessellateVolume, CellsOfALinearSolidSumToItsVolume) {
  // A linear map sends the grid to exact parallelepipeds: the sum equals the exact volume to
  // rounding (1e-12 relative).
  const BSplineSolid s = parallelepiped();
  const auto m = bsolid::tessellate_volume(s, {3, 4, 5});
  double v = 0;
  for (const auto& c : m.cells) v += hex_volume(m.points, c);
  EXPECT_NEAR(v, bsolid::volume(s), 1e-12 * std::abs(bsolid::volume(s)));
}

TEST(TessellateSurface, CountsAndFaceStatus) {
  const auto box = bsolid::tessellate_surface(parallelepiped(), {4, 5, 6});
  for (const auto& f : box.faces) EXPECT_EQ(f.status, FaceStatus::Surface);
  EXPECT_EQ(box.points.size(), 2u * (5 * 6 + 6 * 4 + 4 * 5));
  EXPECT_EQ(box.triangles.size(), 2u * 2 * (4 * 5 + 5 * 3 + 3 * 4));

  const auto sp = bsolid::tessellate_surface(spindle(), {3, 8, 5});
  EXPECT_EQ(sp.faces[0].status, FaceStatus::Collapsed);  // u = 0: the axis
  EXPECT_EQ(sp.faces[1].status, FaceStatus::Surface);
  EXPECT_EQ(sp.faces[2].status, FaceStatus::Closed);
  EXPECT_EQ(sp.faces[3].status, FaceStatus::Closed);
  EXPECT_EQ(sp.faces[4].status, FaceStatus::Surface);
  EXPECT_EQ(sp.faces[5].status, FaceStatus::Surface);
  // u = 1: 8 x 5 vertices, 8 x 4 quads. Caps: 3 x 8 vertices, 2 x 8 quads less the 8 slivers at
  // the centre.
  EXPECT_EQ(sp.faces[1].point_count, 40u);
  EXPECT_EQ(sp.faces[1].triangle_count, 64u);
  EXPECT_EQ(sp.faces[4].point_count, 24u);
  EXPECT_EQ(sp.faces[4].triangle_count, 24u);
  EXPECT_EQ(sp.points.size(), 40u + 2 * 24);
  EXPECT_EQ(sp.triangles.size(), 64u + 2 * 24);
  EXPECT_EQ(sp.normals.size(), sp.points.size());
  EXPECT_EQ(sp.material.size(), sp.points.size());
  // The axis face was measured, not assumed: its area is rounding, the rim's is not.
  EXPECT_LE(sp.faces[0].area, 1e-12 * spindle().model_size() * spindle().model_size());
  EXPECT_GT(sp.faces[1].area, 100.0);
}

TEST(TessellateSurface, CollapsedFaceIsKeptOnlyWhenItIsOne) {
  // The box's u = 0 face is a real face and stays; the spindle's is the axis and goes.
  const auto box = bsolid::tessellate_surface(bent_box(), {5, 5, 5});
  EXPECT_EQ(box.faces[0].status, FaceStatus::Surface);
  EXPECT_GT(box.faces[0].triangle_count, 0u);
  const auto tip = bsolid::tessellate_surface(spindle(true), {4, 12, 9});
  EXPECT_EQ(tip.faces[0].status, FaceStatus::Collapsed);
  EXPECT_EQ(tip.faces[4].status, FaceStatus::Collapsed);  // w = 0 end is a point
  EXPECT_EQ(tip.faces[5].status, FaceStatus::Surface);
}

TEST(TessellateSurface, MaterialCoordinatesLieOnTheirFace) {
  const BSplineSolid s = spindle();
  const auto sp = bsolid::tessellate_surface(s, {4, 10, 7});
  const double tol = 1e-12 * s.model_size();  // as SamplesMatchDirectEvaluation
  for (const auto& f : sp.faces)
    for (std::size_t n = f.first_point; n < f.first_point + f.point_count; ++n) {
      const bsolid::MaterialCoords& uvw = sp.material[n];
      EXPECT_EQ(uvw[f.direction], f.upper ? 1.0 : 0.0);  // exact: the domain end itself
      EXPECT_LE(glm::length(sp.points[n] - s.evaluate(uvw.u, uvw.v, uvw.w)), tol);
    }
}

TEST(TessellateSurface, NormalsAreUnitAndOutward) {
  for (double mirror : {1.0, -1.0})
    for (bool tip : {false, true}) {
      const BSplineSolid s = spindle(tip, mirror);
      const Point centroid = bsolid::mass_properties(s).centroid;
      const auto sp = bsolid::tessellate_surface(s, {4, 16, 11});
      for (std::size_t n = 0; n < sp.points.size(); ++n) {
        EXPECT_NEAR(glm::length(sp.normals[n]), 1.0, 1e-12);  // normalised: rounding only
        // Convex: the centroid is at least the smallest half-width (6 mm) inside every tangent
        // plane, so a margin of 1e-3 model sizes is far from both rounding and the true value.
        EXPECT_GT(glm::dot(sp.normals[n], sp.points[n] - centroid), 1e-3 * s.model_size())
            << "mirror " << mirror << " tip " << tip << " point " << n;
      }
      // Triangles wind the same way as the normals at their corners.
      for (const auto& t : sp.triangles) {
        const Vector c =
            glm::cross(sp.points[t[1]] - sp.points[t[0]], sp.points[t[2]] - sp.points[t[0]]);
        for (std::size_t v : t) EXPECT_GT(glm::dot(c, sp.normals[v]), 0.0);
      }
    }
  // The flat end cap's centre, where x_v vanishes, takes its normal from the fan around it:
  // exactly -z up to rounding (1e-12) because the cap is planar.
  const auto sp = bsolid::tessellate_surface(spindle(), {3, 8, 5});
  const auto& cap = sp.faces[4];
  int centre = 0;
  for (std::size_t n = cap.first_point; n < cap.first_point + cap.point_count; ++n) {
    if (sp.material[n].u != 0.0) continue;
    ++centre;
    EXPECT_LE(glm::length(sp.normals[n] - Vector(0, 0, -1)), 1e-12);
  }
  EXPECT_EQ(centre, 8);  // one vertex per v sample, all at the centre
}

TEST(TessellateSurface, NormalsOfAParallelepipedAreItsFaceNormals) {
  const BSplineSolid s = parallelepiped();
  const Point centroid = bsolid::mass_properties(s).centroid;
  const auto sp = bsolid::tessellate_surface(s, {3, 4, 5});
  // Planar faces: the derivative normal is the same everywhere on a face, to rounding.
  for (const auto& f : sp.faces) {
    const Vector first = sp.normals[f.first_point];
    for (std::size_t n = f.first_point; n < f.first_point + f.point_count; ++n) {
      EXPECT_LE(glm::length(sp.normals[n] - first), 1e-12);
      EXPECT_GT(glm::dot(sp.normals[n], sp.points[n] - centroid), 1e-3 * s.model_size());
    }
  }
}

TEST(TessellateSurface, EnclosedVolumeConvergesToTheExactVolume) {
  // Planar faces: the surface is exact, so its enclosed volume is exact to rounding (1e-12).
  const BSplineSolid box = parallelepiped();
  EXPECT_NEAR(enclosed_volume(bsolid::tessellate_surface(box, {3, 3, 3})), bsolid::volume(box),
              1e-12 * bsolid::volume(box));
  // Curved: the inscribed polyhedron's error is O(h^2), so each doubling of the resolution should
  // cut it by about 4 (asked: at least 3), and at 64 samples around it is below 0.5 %.
  for (double mirror : {1.0, -1.0})
    for (bool tip : {false, true}) {
      const BSplineSolid s = spindle(tip, mirror);
      const double exact = std::abs(bsolid::volume(s));
      double previous = INFINITY;
      for (int r : {16, 32, 64}) {
        const double err =
            std::abs(enclosed_volume(bsolid::tessellate_surface(s, {3, r, r / 2 + 1})) - exact) /
            exact;
        EXPECT_LT(err, previous / 3) << "resolution " << r;
        if (r == 64) {
          EXPECT_LT(err, 5e-3);
        }
        previous = err;
      }
    }
}

}  // namespace
