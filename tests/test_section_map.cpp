// The mean-value section map (section_map.hpp) on structured triangulations of sections that are
// not star-shaped about their centroid (a crescent, an L, a U whose centroid lies outside it):
// the embedding is one-to-one, its boundary sits at the arclength angles, the inverse map is
// one-to-one and maps back, and bad meshes are refused.
#include <bsolid/section_map.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <vector>

namespace {

using namespace bsolid;
constexpr double pi = std::numbers::pi;

struct Section {
  std::vector<Point2> polygon;
  SectionMesh mesh;
};

double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

// Relabels a triangulated disk so that its boundary loop (edges of one triangle, followed
// counter-clockwise from `start`) comes first: the polygon and the SectionMesh layout.
Section from_triangles(const std::vector<Point2>& x, const std::vector<std::array<int, 3>>& tris,
                       int start) {
  std::map<std::pair<int, int>, int> count;
  for (const auto& t : tris)
    for (int e = 0; e < 3; ++e) ++count[{t[e], t[(e + 1) % 3]}];
  std::map<int, int> next;
  for (const auto& [e, c] : count)
    if (!count.count({e.second, e.first})) next[e.first] = e.second;
  std::vector<int> label(x.size(), -1);
  Section s;
  for (int v = start; label[v] < 0; v = next.at(v)) {
    label[v] = static_cast<int>(s.polygon.size());
    s.polygon.push_back(x[v]);
  }
  s.mesh.vertices = s.polygon;
  for (std::size_t v = 0; v < x.size(); ++v)
    if (label[v] < 0)
      label[v] = static_cast<int>(s.mesh.vertices.size()), s.mesh.vertices.push_back(x[v]);
  for (const auto& t : tris) s.mesh.triangles.push_back({label[t[0]], label[t[1]], label[t[2]]});
  return s;
}

// A (nx + 1) x (ny + 1) grid of points p(i, j), cells kept where keep(i, j), two triangles each.
template <class P, class K>
Section grid(int nx, int ny, const P& p, const K& keep, int start) {
  std::vector<Point2> x;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) x.push_back(p(i, j));
  std::vector<std::array<int, 3>> tris;
  const auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (keep(i, j)) {
        tris.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        tris.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
  // Drop points of no kept cell.
  std::vector<int> used(x.size(), -1);
  std::vector<Point2> y;
  for (auto& t : tris)
    for (int& c : t) {
      if (used[c] < 0) used[c] = static_cast<int>(y.size()), y.push_back(x[c]);
      c = used[c];
    }
  return from_triangles(y, tris, used[start]);
}

// 240 degrees of the annulus 11 < r < 23 (a muscle wrapping a bone): centroid at r = 6.8, inside
// the bone.
Section crescent() {
  const int nr = 8, nt = 60;
  return grid(
      nr, nt,
      [&](int i, int j) {
        const double r = 11 + 12.0 * i / nr, a = -2 * pi / 3 + 4 * pi / 3 * j / nt;
        return Point2{r * std::cos(a), r * std::sin(a)};
      },
      [](int, int) { return true; }, 0);
}
// Legs 40 x 12 and 12 x 24 in 2 mm cells: centroid (16.8, 8.8) inside, kernel [0, 12]^2.
Section l_shape() {
  return grid(
      20, 12,
      [](int i, int j) {
        return Point2{2.0 * i, 2.0 * j};
      },
      [](int i, int j) { return j < 6 || i < 6; }, 0);
}
// A U 30 x 30 with walls 8: centroid (15, 12.9) in the gap.
Section u_shape() {
  return grid(
      15, 15,
      [](int i, int j) {
        return Point2{2.0 * i, 2.0 * j};
      },
      [](int i, int j) { return j < 4 || i < 4 || i >= 11; }, 0);
}

double area(const std::vector<Point2>& p) {
  double a = 0;
  for (std::size_t k = 0; k < p.size(); ++k) a += cross({0, 0}, p[k], p[(k + 1) % p.size()]);
  return a / 2;
}
Point2 centroid(const std::vector<Point2>& p) {
  double a2 = 0, cx = 0, cy = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Point2 &a = p[k], &b = p[(k + 1) % p.size()];
    const double c = a[0] * b[1] - b[0] * a[1];
    a2 += c, cx += (a[0] + b[0]) * c, cy += (a[1] + b[1]) * c;
  }
  return {cx / (3 * a2), cy / (3 * a2)};
}
bool inside(const std::vector<Point2>& p, const Point2& q) {  // even-odd rule
  bool in = false;
  for (std::size_t k = 0, l = p.size() - 1; k < p.size(); l = k++)
    if ((p[k][1] > q[1]) != (p[l][1] > q[1]) &&
        q[0] < p[l][0] + (q[1] - p[l][1]) * (p[k][0] - p[l][0]) / (p[k][1] - p[l][1]))
      in = !in;
  return in;
}
// The polygon point at arclength fraction t from vertex 0.
Point2 at_fraction(const std::vector<Point2>& p, double t) {
  const std::size_t n = p.size();
  double total = 0;
  for (std::size_t k = 0; k < n; ++k)
    total += std::hypot(p[(k + 1) % n][0] - p[k][0], p[(k + 1) % n][1] - p[k][1]);
  double s = (t - std::floor(t)) * total;
  for (std::size_t k = 0; k < n; ++k) {
    const Point2 &a = p[k], &b = p[(k + 1) % n];
    const double l = std::hypot(b[0] - a[0], b[1] - a[1]);
    if (s <= l || k + 1 == n) return {a[0] + (b[0] - a[0]) * s / l, a[1] + (b[1] - a[1]) * s / l};
    s -= l;
  }
  return p[0];
}

struct Named {
  const char* name;
  Section s;
};
std::vector<Named> shapes() {
  return {{"crescent", crescent()}, {"L", l_shape()}, {"U", u_shape()}};
}

TEST(SectionMap, TheShapesAreNotStarShapedAboutTheirCentroid) {
  for (const auto& [name, s] : shapes()) {
    SCOPED_TRACE(name);
    EXPECT_GT(area(s.polygon), 0);
    EXPECT_FALSE(star_shaped_about(s.polygon, centroid(s.polygon)));
  }
  // The crescent's and the U's centroids lie outside them, the L's inside.
  EXPECT_FALSE(inside(crescent().polygon, centroid(crescent().polygon)));
  EXPECT_FALSE(inside(u_shape().polygon, centroid(u_shape().polygon)));
  EXPECT_TRUE(inside(l_shape().polygon, centroid(l_shape().polygon)));
  // The L's kernel is the corner square [0, 12]^2: strictly inside it, star-shaped; on its edge
  // (the line x = 12, where a ray runs along an edge) or outside, not.
  EXPECT_TRUE(star_shaped_about(l_shape().polygon, {6, 6}));
  EXPECT_TRUE(star_shaped_about(l_shape().polygon, {11.9, 11.9}));
  EXPECT_FALSE(star_shaped_about(l_shape().polygon, {12, 6}));
  EXPECT_FALSE(star_shaped_about(l_shape().polygon, {13, 6}));
}

// Exactness: the embedding's orientation and boundary are checked with the test's own geometry
// (signed areas, arclength); 1e-12 is rounding of unit-size coordinates.
TEST(SectionMap, EmbeddingIsOneToOneWithArclengthBoundary) {
  for (const auto& [name, s] : shapes()) {
    SCOPED_TRACE(name);
    const SectionMap m(s.polygon, s.mesh);
    const auto& d = m.embedding();
    for (const auto& t : s.mesh.triangles) ASSERT_GT(cross(d[t[0]], d[t[1]], d[t[2]]), 0);
    double total = 0, run = 0;
    const std::size_t n = s.polygon.size();
    for (std::size_t k = 0; k < n; ++k)
      total += std::hypot(s.polygon[(k + 1) % n][0] - s.polygon[k][0],
                          s.polygon[(k + 1) % n][1] - s.polygon[k][1]);
    for (std::size_t k = 0; k < n; ++k) {
      const double a = 2 * pi * run / total;
      EXPECT_NEAR(d[k][0], std::cos(a), 1e-12);
      EXPECT_NEAR(d[k][1], std::sin(a), 1e-12);
      run += std::hypot(s.polygon[(k + 1) % n][0] - s.polygon[k][0],
                        s.polygon[(k + 1) % n][1] - s.polygon[k][1]);
    }
    for (std::size_t k = n; k < d.size(); ++k) EXPECT_LT(std::hypot(d[k][0], d[k][1]), 1.0);
    EXPECT_GT(m.smallest_embedded_area(), 0);
  }
}

// The inverse map M = (section of embedded point) o (disk point at radius r(u, v), angle v): with
// every embedded triangle positive (previous test) the piecewise-linear part is one-to-one, so M
// is one-to-one when r increases strictly with u on every ray and the disk point turns
// counter-clockwise with v; both are checked on a 64 x 256 grid. The rim lies on the polygon at
// its arclength fraction, the centre inside it, and the forward map undoes M. Rim and round trip
// are exact up to rounding (1e-9 of the section's size, 40).
TEST(SectionMap, InverseMapIsOneToOneAndMapsBack) {
  for (const auto& [name, s] : shapes()) {
    SCOPED_TRACE(name);
    const SectionMap m(s.polygon, s.mesh);
    const int nu = 64, nv = 256;
    int bad = 0;
    for (int j = 0; j < nv; ++j) {
      const double v = double(j) / nv, v1 = double(j + 1) / nv;
      double prev = m.disk_radius(0.0, v);
      EXPECT_EQ(prev, 0.0);
      for (int i = 1; i <= nu; ++i) {
        const double u = double(i) / nu, r = m.disk_radius(u, v);
        if (!(r > prev)) ++bad;
        prev = r;
        if (!(cross({0, 0}, m.disk_point(r, v), m.disk_point(r, v1)) > 0)) ++bad;
      }
      EXPECT_EQ(prev, 1.0);
    }
    EXPECT_EQ(bad, 0);
    std::vector<Point2> x((nu + 1) * nv);
    for (int i = 0; i <= nu; ++i)
      for (int j = 0; j < nv; ++j) x[i * nv + j] = m(double(i) / nu, double(j) / nv);
    const Point2 c = m.centre();
    EXPECT_TRUE(inside(s.polygon, c));
    for (int j = 0; j < nv; ++j) {
      const double v = double(j) / nv;
      EXPECT_NEAR(x[j][0], c[0], 1e-9 * 40);
      EXPECT_NEAR(x[j][1], c[1], 1e-9 * 40);
      const Point2 rim = at_fraction(s.polygon, v);
      EXPECT_NEAR(x[nu * nv + j][0], rim[0], 1e-9 * 40);
      EXPECT_NEAR(x[nu * nv + j][1], rim[1], 1e-9 * 40);
      for (int i = 1; i < nu; i += 7) {
        const double u = double(i) / nu;
        const Point2 q = m.disk_point(m.disk_radius(u, v), v), back = m.to_disk(x[i * nv + j]);
        EXPECT_NEAR(back[0], q[0], 1e-9);
        EXPECT_NEAR(back[1], q[1], 1e-9);
      }
    }
  }
}

// u is the arclength fraction along each ray's image: the image of [0, u] has about u of the
// ray's length. Tolerance 0.01: the table has 64 radii per ray and rays 1/512 of a turn apart,
// and the length here is taken over 200 steps of the final map (chords of a piecewise-linear path).
TEST(SectionMap, UIsArclengthAlongRays) {
  const Section s = u_shape();
  const SectionMap m(s.polygon, s.mesh);
  for (double v : {0.0, 0.13, 0.4, 0.57, 0.7, 0.93}) {
    std::vector<double> len(201, 0.0);
    for (int i = 1; i <= 200; ++i) {
      const Point2 a = m((i - 1) / 200.0, v), b = m(i / 200.0, v);
      len[i] = len[i - 1] + std::hypot(b[0] - a[0], b[1] - a[1]);
    }
    for (int i = 20; i < 200; i += 20) EXPECT_NEAR(len[i] / len[200], i / 200.0, 0.01) << v;
  }
}

TEST(SectionMap, BadInputIsRefused) {
  const Section s = l_shape();
  {  // clockwise polygon
    std::vector<Point2> p(s.polygon.rbegin(), s.polygon.rend());
    EXPECT_THROW(SectionMap(p, s.mesh), Error);
  }
  {  // a flipped triangle
    SectionMesh mesh = s.mesh;
    std::swap(mesh.triangles[3][0], mesh.triangles[3][1]);
    EXPECT_THROW(SectionMap(s.polygon, mesh), Error);
  }
  {  // a missing triangle (a hole, or a notch in the boundary)
    SectionMesh mesh = s.mesh;
    mesh.triangles.erase(mesh.triangles.begin() + static_cast<long>(mesh.triangles.size() / 2));
    EXPECT_THROW(SectionMap(s.polygon, mesh), Error);
  }
  {  // a vertex index out of range
    SectionMesh mesh = s.mesh;
    mesh.triangles[0][2] = static_cast<int>(mesh.vertices.size());
    EXPECT_THROW(SectionMap(s.polygon, mesh), Error);
  }
  {  // the polygon's vertices not first in the mesh
    SectionMesh mesh = s.mesh;
    std::swap(mesh.vertices[0], mesh.vertices[1]);
    EXPECT_THROW(SectionMap(s.polygon, mesh), Error);
  }
  {  // parameters that do not increase
    std::vector<double> t = arclength_fractions(s.polygon);
    std::swap(t[2], t[3]);
    EXPECT_THROW(SectionMap(s.polygon, s.mesh, t), Error);
  }
}

}  // namespace

// The polygon helpers against closed forms: an L of three unit squares (area 3, centroid
// (5/6, 5/6) by the squares' centroids), clockwise giving the negated area, and the even-odd
// test, in the arms and not in the notch. Tolerance 1e-15: sums of
// a few exact products.
TEST(SectionMap, PolygonAreaCentroidAndContains) {
  const std::vector<Point2> L{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  const auto m = detail::section::area_centroid(L);
  EXPECT_NEAR(m.area, 3, 1e-15);
  EXPECT_NEAR(m.centroid[0], 5.0 / 6, 1e-15);
  EXPECT_NEAR(m.centroid[1], 5.0 / 6, 1e-15);
  const std::vector<Point2> reversed(L.rbegin(), L.rend());
  EXPECT_NEAR(detail::section::area_centroid(reversed).area, -3, 1e-15);
  EXPECT_TRUE(detail::section::contains(L, {0.5, 1.5}));
  EXPECT_TRUE(detail::section::contains(L, {1.5, 0.5}));
  EXPECT_FALSE(detail::section::contains(L, {1.5, 1.5}));  // the notch
  EXPECT_FALSE(detail::section::contains(L, {-0.5, 0.5}));
  EXPECT_TRUE(detail::section::contains(reversed, m.centroid));
}
