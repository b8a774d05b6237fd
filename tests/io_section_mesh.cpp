// Section meshes (io/section_mesh.hpp: CGAL constrained Delaunay + Mesh_2) and the contour CVSF
// with mean-value section maps on stacks of sections that are not star-shaped about their
// centroid, whose volumes are known in closed form (Cavalieri: every slice has the same area).
#include <bsolid/contour_cvsf.hpp>
#include <bsolid/fit.hpp>
#include <bsolid/fold_certificate.hpp>
#include <bsolid/io/section_mesh.hpp>
#include <bsolid/measures.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

namespace {

using namespace bsolid;
constexpr double pi = std::numbers::pi;

// An outline with its exact area.
struct Shape {
  std::vector<Point2> outline;
  double area = 0;
};

// A counter-clockwise polygon with every corner rounded by an arc of radius r, sampled about every
// h. A corner turning by phi loses (convex) or gains (reflex) r^2 (tan(|phi|/2) - |phi|/2) of area.
Shape rounded_polygon(const std::vector<Point2>& corner, double r, double h) {
  const std::size_t n = corner.size();
  Shape s;
  double a2 = 0;
  for (std::size_t k = 0; k < n; ++k)
    a2 += corner[k][0] * corner[(k + 1) % n][1] - corner[(k + 1) % n][0] * corner[k][1];
  s.area = 0.5 * a2;
  struct Fillet {
    Point2 t1, t2, c;
    double a1, a2;
  };
  std::vector<Fillet> f(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Point2 &p0 = corner[(k + n - 1) % n], &p = corner[k], &p1 = corner[(k + 1) % n];
    double dx0 = p[0] - p0[0], dy0 = p[1] - p0[1], dx1 = p1[0] - p[0], dy1 = p1[1] - p[1];
    const double l0 = std::hypot(dx0, dy0), l1 = std::hypot(dx1, dy1);
    dx0 /= l0, dy0 /= l0, dx1 /= l1, dy1 /= l1;
    const double phi = std::atan2(dx0 * dy1 - dy0 * dx1, dx0 * dx1 + dy0 * dy1);
    const double L = r * std::tan(std::abs(phi) / 2), side = phi > 0 ? 1.0 : -1.0;
    s.area -= side * r * r * (std::tan(std::abs(phi) / 2) - std::abs(phi) / 2);
    Fillet& q = f[k];
    q.t1 = {p[0] - L * dx0, p[1] - L * dy0};
    q.t2 = {p[0] + L * dx1, p[1] + L * dy1};
    q.c = {q.t1[0] - side * r * dy0, q.t1[1] + side * r * dx0};
    q.a1 = std::atan2(q.t1[1] - q.c[1], q.t1[0] - q.c[0]);
    q.a2 = q.a1 + phi;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const Fillet& q = f[k];
    const int m = std::max(2, static_cast<int>(std::ceil(std::abs(q.a2 - q.a1) * r / h)));
    for (int j = 0; j < m; ++j) {
      const double a = q.a1 + (q.a2 - q.a1) * j / m;
      s.outline.push_back({q.c[0] + r * std::cos(a), q.c[1] + r * std::sin(a)});
    }
    const Point2 &b = q.t2, &e = f[(k + 1) % n].t1;
    const int ms =
        std::max(1, static_cast<int>(std::ceil(std::hypot(e[0] - b[0], e[1] - b[1]) / h)));
    for (int j = 0; j < ms; ++j)
      s.outline.push_back({b[0] + (e[0] - b[0]) * j / ms, b[1] + (e[1] - b[1]) * j / ms});
  }
  return s;
}

// The annulus r1 < r < r2 between angles a0 and a1, with semicircular ends: a muscle wrapping a
// bone of radius r1. Its centroid lies inside the bone for a1 - a0 > about 200 degrees.
Shape crescent(double r1, double r2, double a0, double a1, double h) {
  Shape s;
  const double rm = (r1 + r2) / 2, rho = (r2 - r1) / 2;
  s.area = (a1 - a0) / 2 * (r2 * r2 - r1 * r1) + pi * rho * rho;
  const auto arc = [&](double cx, double cy, double r, double b0, double b1) {
    const int m = std::max(2, static_cast<int>(std::ceil(std::abs(b1 - b0) * r / h)));
    for (int j = 0; j < m; ++j) {
      const double a = b0 + (b1 - b0) * j / m;
      s.outline.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
    }
  };
  arc(0, 0, r2, a0, a1);
  arc(rm * std::cos(a1), rm * std::sin(a1), rho, a1, a1 + pi);
  arc(0, 0, r1, a1, a0);
  arc(rm * std::cos(a0), rm * std::sin(a0), rho, a0 + pi, a0 + 2 * pi);
  return s;
}

Shape l_shape() {  // legs 40 x 12 and 12 x 24: centroid (16.8, 8.8) inside, kernel [0, 12]^2
  return rounded_polygon({{0, 0}, {40, 0}, {40, 12}, {12, 12}, {12, 24}, {0, 24}}, 2.0, 0.5);
}
Shape u_shape() {  // a U 30 wide and high, walls 8: centroid (15, 12.9) in the gap
  return rounded_polygon({{0, 0}, {30, 0}, {30, 30}, {22, 30}, {22, 8}, {8, 8}, {8, 30}, {0, 30}},
                         2.0, 0.5);
}
Shape vastus() {  // 240 degrees around a femur of radius 11, 12 thick
  return crescent(11, 23, -2 * pi / 3, 2 * pi / 3, 0.5);
}

// n slices of a shape over height H, slice z rotated by twist * z / H about the z axis and
// shifted by shear * z along x, then translated by `at`. Every slice has the shape's area, so the
// volume is area * H.
std::vector<std::vector<Point>> stack(const Shape& s, int n, double H, double twist, double shear,
                                      Point at = Point(0.0)) {
  std::vector<std::vector<Point>> out(n);
  for (int i = 0; i < n; ++i) {
    const double z = H * i / (n - 1), a = twist * z / H, c = std::cos(a), sn = std::sin(a);
    for (const Point2& p : s.outline)
      out[i].push_back(at + Point(c * p[0] - sn * p[1] + shear * z, sn * p[0] + c * p[1], z));
  }
  return out;
}

struct Fitted {
  double volume = 0, min_det = 0;
  bsolid::MaterialCoords argmin;
  int mean_value_slices = 0;
  std::array<int, 3> counts{};
  bool certified_fold_free = false;  ///< by the fold certificate
};

Fitted fit(const std::vector<std::vector<Point>>& contours, SectionMapKind kind, int nu = 0,
           std::array<int, 3> degrees = {1, 2, 2}, int nv = 0) {
  ContourCvsfOptions o;
  o.section_map = kind;
  o.triangulate = [](const std::vector<Point2>& p) { return io::triangulate_section(p); };
  const ContourCvsf cvsf(contours, o);
  Fitted f;
  f.counts = cvsf.default_counts(degrees);
  if (nu > 0) f.counts[0] = nu;
  if (nv > 0) f.counts[1] = nv;
  const BSplineSolid s = fit_solid(cvsf, SolidShape{f.counts, degrees});
  f.volume = std::abs(volume(s));
  const JacobianRange jr = jacobian_range(s, 8);
  f.min_det = jr.min, f.argmin = jr.argmin;
  f.certified_fold_free = certify_jacobian(s).fold_free();
  for (SectionMapKind k : cvsf.section_maps_used())
    f.mean_value_slices += k == SectionMapKind::MeanValue;
  return f;
}

double polygon_area(const std::vector<Point2>& p) {
  double a2 = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Point2 &a = p[k], &b = p[(k + 1) % p.size()];
    a2 += a[0] * b[1] - b[0] * a[1];
  }
  return a2 / 2;
}

// The triangulation of each test outline: polygon first and unchanged, triangles counter-clockwise
// and tiling the polygon (their areas sum to its area: 1e-9 relative is rounding), added boundary
// points on polygon edges, refinement to the size asked (longest edge <= size bound, or a
// constrained edge of the polygon itself), and a section map accepts it.
TEST(SectionMesh, TilesThePolygonWithThePolygonFirst) {
  for (const Shape& s : {vastus(), l_shape(), u_shape()}) {
    const SectionMesh m = io::triangulate_section(s.outline);
    const std::size_t n = s.outline.size();
    ASSERT_GE(m.vertices.size(), n);
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_EQ(m.vertices[k][0], s.outline[k][0]);
      EXPECT_EQ(m.vertices[k][1], s.outline[k][1]);
    }
    const double A = polygon_area(s.outline), bound = std::sqrt(A) / 20;
    double sum = 0, longest = 0, polygon_edge = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const Point2 &a = s.outline[k], &b = s.outline[(k + 1) % n];
      polygon_edge = std::max(polygon_edge, std::hypot(b[0] - a[0], b[1] - a[1]));
    }
    for (const auto& t : m.triangles) {
      const Point2 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
      const double area = ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) / 2;
      EXPECT_GT(area, 0);
      sum += area;
      for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}})
        longest = std::max(longest, std::hypot(q[0] - p[0], q[1] - p[1]));
    }
    EXPECT_NEAR(sum, A, 1e-9 * A);
    EXPECT_LE(longest, std::max(bound, polygon_edge) * (1 + 1e-9));
    EXPECT_GT(m.triangles.size(), 200u);
    EXPECT_NO_THROW(SectionMap(s.outline, m));
  }
}

TEST(SectionMesh, RefusesCrossingAndClockwisePolygons) {
  const std::vector<Point2> bowtie{{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  EXPECT_THROW(io::triangulate_section(bowtie), Error);
  const std::vector<Point2> clockwise{{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  EXPECT_THROW(io::triangulate_section(clockwise), Error);
  const std::vector<Point2> repeated{{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_THROW(io::triangulate_section(repeated), Error);
}

TEST(ContourCvsfSectionMap, NeedsATriangulator) {
  ContourCvsfOptions o;
  o.section_map = SectionMapKind::MeanValue;
  EXPECT_THROW(ContourCvsf(stack(l_shape(), 5, 20, 0, 0), o), Error);
}

// Auto keeps the radial map (and the paper's CVSF, bit for bit) on star-shaped slices.
TEST(ContourCvsfSectionMap, AutoKeepsRadialOnStarShapedSlices) {
  Shape disk;  // an ellipse, star-shaped about its centre
  for (int k = 0; k < 100; ++k)
    disk.outline.push_back({12 * std::cos(2 * pi * k / 100), 7 * std::sin(2 * pi * k / 100)});
  ContourCvsfOptions o;
  o.section_map = SectionMapKind::Auto;
  o.triangulate = [](const std::vector<Point2>& p) { return io::triangulate_section(p); };
  const auto st = stack(disk, 7, 30, 0.3, 0.1);
  const ContourCvsf a(st, o), r(st);
  for (SectionMapKind k : a.section_maps_used()) EXPECT_EQ(k, SectionMapKind::Radial);
  for (double u : {0.0, 0.4, 1.0})
    for (double v : {0.0, 0.3})
      for (double w : {0.0, 0.5, 0.9}) EXPECT_EQ(a(u, v, w), r(u, v, w));
}

// The paper's radial map and the mean-value map on stacks whose exact volume is area * height
// (every slice is the same shape, rotated or sheared). Fold-free means proven by the fold
// certificate (min det J is reported from a dense sample); the volume tolerance
// 0.5% is the target (the volumes found are within 0.1%: the v count is chosen for 0.1%
// of the area).
struct Case {
  const char* name;
  Shape shape;
  double twist, shear;
  Point at{0.0};
};
std::vector<Case> cases() {
  return {{"vastus crescent, twisting 60 degrees", vastus(), pi / 3, 0.0},
          {"L, sheared", l_shape(), 0.0, 0.1},
          {"vastus crescent, 2 m away", vastus(), pi / 3, 0.0, Point(1200, -900, 1600)},
          {"L, 2 m away", l_shape(), 0.0, 0.1, Point(1200, -900, 1600)}};
}

TEST(ContourCvsfSectionMap, AutoFitsNonStarShapedStacksFoldFree) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const auto st = stack(c.shape, 21, 100, c.twist, c.shear, c.at);
    const double exact = c.shape.area * 100;
    const Fitted radial = fit(st, SectionMapKind::Radial);
    const Fitted mapped = fit(st, SectionMapKind::Auto, 0, {2, 2, 2});
    std::printf(
        "%-40s radial %2d x %2d x %2d: min det J %10.4g, volume %+.3f%%; mean-value "
        "(%d slices) %2d x %2d x %2d: min det J %10.4g, volume %+.3f%%\n",
        c.name, radial.counts[0], radial.counts[1], radial.counts[2], radial.min_det,
        100 * (radial.volume / exact - 1), mapped.mean_value_slices, mapped.counts[0],
        mapped.counts[1], mapped.counts[2], mapped.min_det, 100 * (mapped.volume / exact - 1));
    EXPECT_EQ(mapped.mean_value_slices, 21);
    EXPECT_EQ(mapped.counts[0], 5);
    EXPECT_GT(mapped.min_det, 0);
    EXPECT_TRUE(mapped.certified_fold_free);
    EXPECT_NEAR(mapped.volume / exact, 1, 0.005);
    // The baseline: the radial map folds on every one of these.
    EXPECT_LT(radial.min_det, 0);
  }
}

}  // namespace
