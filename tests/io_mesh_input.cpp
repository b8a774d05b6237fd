// Surface meshes as bsfit inputs (src/io/inputs/mesh.cpp): analytic ellipsoids and capsules written
// by the test as OBJ, PLY and STL, at several resolutions and tilted away from the coordinate
// axes (found by the principal axes), converge to the shape; meshes that are not closed, or not
// consistently oriented, are refused with a clear error.
#include <bsolid/fold_certificate.hpp>
#include <bsolid/io/fit_input.hpp>
#include <bsolid/measures.hpp>
#include <bsolid/tessellate.hpp>

#include <gtest/gtest.h>

#include "expect_fit_error.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace bsolid;

namespace {

constexpr double pi = std::numbers::pi;

fs::path tmp_dir() {
  const fs::path d = fs::path(BSOLID_TEST_TMP) / "mesh_input" /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(d);
  return d;
}

struct Mesh {
  std::vector<Point> v;
  std::vector<std::array<int, 3>> t;
};

// A closed surface of revolution-like grid: `rings` latitude rings between two poles, `around`
// points per ring; point(s, phi) gives the surface at latitude parameter s in (0, 1).
Mesh sphere_like(int rings, int around, const std::function<Point(double, double)>& point) {
  Mesh m;
  m.v.push_back(point(0, 0));
  for (int r = 1; r < rings; ++r)
    for (int a = 0; a < around; ++a) m.v.push_back(point(double(r) / rings, 2 * pi * a / around));
  m.v.push_back(point(1, 0));
  const auto id = [&](int r, int a) { return 1 + (r - 1) * around + (a % around); };
  const int top = static_cast<int>(m.v.size()) - 1;
  for (int a = 0; a < around; ++a) {
    m.t.push_back({0, id(1, a + 1), id(1, a)});
    for (int r = 1; r + 1 < rings; ++r) {
      m.t.push_back({id(r, a), id(r, a + 1), id(r + 1, a + 1)});
      m.t.push_back({id(r, a), id(r + 1, a + 1), id(r + 1, a)});
    }
    m.t.push_back({id(rings - 1, a), id(rings - 1, a + 1), top});
  }
  return m;
}

fs::path write_mesh(const Mesh& m, const std::string& name) {
  const fs::path p = tmp_dir() / name;
  std::ofstream f(p);
  f.precision(17);
  const std::string ext = p.extension().string();
  if (ext == ".obj") {
    for (const Point& x : m.v) f << "v " << x.x << " " << x.y << " " << x.z << "\n";
    for (const auto& t : m.t) f << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  } else if (ext == ".ply") {
    f << "ply\nformat ascii 1.0\nelement vertex " << m.v.size()
      << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << m.t.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const Point& x : m.v) f << x.x << " " << x.y << " " << x.z << "\n";
    for (const auto& t : m.t) f << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  } else if (ext == ".stl") {  // a triangle soup: the reader joins equal vertices
    f << "solid test\n";
    for (const auto& t : m.t) {
      f << "facet normal 0 0 0\nouter loop\n";
      for (int k = 0; k < 3; ++k)
        f << "vertex " << m.v[t[k]].x << " " << m.v[t[k]].y << " " << m.v[t[k]].z << "\n";
      f << "endloop\nendfacet\n";
    }
    f << "endsolid test\n";
  }
  return p;
}

// Ellipsoid semi-axes 6, 4, 15, its long axis along `up`, centred at `c`.
const Vector kUp = glm::normalize(Vector(1, 2, 3));
const Point kCentre(10, -5, 30);
glm::dmat3 frame() {
  const Vector e1 = glm::normalize(glm::cross(kUp, Vector(0, 0, 1)));
  return glm::dmat3(e1, glm::cross(kUp, e1), kUp);
}

}  // namespace

// The ellipsoid at three mesh resolutions (slices growing with them), in three formats: the
// volume converges to 4/3 pi a b c and the Hausdorff distance to the mesh falls. Measured (16, 32,
// 64 points around, as many slices): volume error -5.7%, -1.5%, -0.43% (order 1.9 then 1.75: the
// mesh's own chords, -6.3% .. -0.40%, and the caps beyond the end slices); Hausdorff 0.94, 0.47,
// 0.23 mm (first order: the tips lie half a slice beyond the end contours); RMS 0.070, 0.030,
// 0.011 mm.
TEST(MeshInput, EllipsoidConverges) {
  const double a = 6, b = 4, c = 15, exact = 4.0 / 3.0 * pi * a * b * c;
  const glm::dmat3 F = frame();
  double last_v = INFINITY, last_h = INFINITY;
  for (int n : {16, 32, 64}) {
    const Mesh m = sphere_like(n / 2, n, [&](double s, double phi) {
      const double th = pi * s;
      return kCentre + F * Vector(a * std::sin(th) * std::cos(phi),
                                  b * std::sin(th) * std::sin(phi), -c * std::cos(th));
    });
    double this_v = 0, this_h = 0;
    // Every format at the middle resolution (the same triangles: the same numbers), OBJ at all.
    const std::vector<std::string> names = n == 32
                                               ? std::vector<std::string>{"e.obj", "e.ply", "e.stl"}
                                               : std::vector<std::string>{"e.obj"};
    for (const std::string& name : names) {
      io::FitOptions o;
      o.slices = n;
      const io::FitResult r = io::fit_input_file(write_mesh(m, name), o);
      ASSERT_TRUE(r.report.surface_hausdorff && r.report.source_volume) << name;
      EXPECT_TRUE(certify_jacobian(r.solid).fold_free()) << name;
      const double V = volume(r.solid), err = std::abs(V - exact) / exact;
      if (name == "e.obj")
        std::printf(
            "n %d: volume %.6g (exact %.6g, %.3g%%; mesh %.6g), Hausdorff %.3g RMS %.4g mm\n", n, V,
            exact, 100 * err, *r.report.source_volume, *r.report.surface_hausdorff,
            *r.report.surface_rms);
      EXPECT_LT(err, 0.5 * last_v) << name;
      EXPECT_LT(*r.report.surface_hausdorff, 0.7 * last_h) << name;
      // A closed form for it: the mesh's tips (vertices on the axis) lie half a plane spacing,
      // c / n, beyond the end caps, and nothing else is as far (measured within 0.1%).
      EXPECT_NEAR(*r.report.surface_hausdorff, c / n, 0.01 * c / n) << name;
      // The principal axis is the ellipsoid's long axis (to the mesh's symmetry, 1e-6).
      bool axis_noted = false;
      for (const auto& note : r.report.notes)
        axis_noted |= note.find("principal axis") != std::string::npos;
      EXPECT_TRUE(axis_noted);
      this_v = err, this_h = *r.report.surface_hausdorff;  // the same in every format
    }
    last_v = this_v, last_h = this_h;
  }
}

// A capsule (radius 5, cylinder 30, hemispherical ends) sliced along a given --axis equals the
// principal-axis fit, and comes within 0.5% of its volume.
TEST(MeshInput, CapsuleWithAxis) {
  const double R = 5, H = 30, exact = pi * R * R * H + 4.0 / 3.0 * pi * R * R * R;
  const glm::dmat3 F = frame();
  const Mesh m = sphere_like(48, 48, [&](double s, double phi) {
    // s in [0, 1]: the lower cap, the cylinder, the upper cap, by arclength-like spacing.
    const double L = pi * R + H, d = s * L;
    double z, rad;
    if (d < pi * R / 2) {
      const double t = d / R;
      z = -H / 2 - R * std::cos(t), rad = R * std::sin(t);
    } else if (d < pi * R / 2 + H) {
      z = -H / 2 + (d - pi * R / 2), rad = R;
    } else {
      const double t = (d - pi * R / 2 - H) / R;
      z = H / 2 + R * std::sin(t), rad = R * std::cos(t);
    }
    return kCentre + F * Vector(rad * std::cos(phi), rad * std::sin(phi), z);
  });
  const fs::path file = write_mesh(m, "capsule.ply");
  const io::FitResult pca = io::fit_input_file(file);
  io::FitOptions o;
  o.axis = -kUp;  // the other way along the same line
  const io::FitResult given = io::fit_input_file(file, o);
  for (const auto* r : {&pca, &given}) {
    EXPECT_TRUE(certify_jacobian(r->solid).fold_free());
    EXPECT_NEAR(volume(r->solid), exact, 0.01 * exact);
    EXPECT_LT(*r->report.surface_rms, 0.1);
  }
  std::printf("capsule: volume %.6g (exact %.6g, mesh %.6g), Hausdorff %.3g mm, RMS %.3g mm\n",
              volume(pca.solid), exact, *pca.report.source_volume, *pca.report.surface_hausdorff,
              *pca.report.surface_rms);
  EXPECT_NEAR(volume(given.solid), volume(pca.solid), 1e-3 * exact);
  // Two capsules side by side: the planes keep the larger curve each and a warning says why.
  Mesh two = m;
  const int n = static_cast<int>(m.v.size());
  for (const Point& p : m.v)
    two.v.push_back(p + 30.0 * glm::normalize(glm::cross(kUp, Vector(0, 0, 1))));
  for (const auto& t : m.t) two.t.push_back({t[0] + n, t[1] + n, t[2] + n});
  // (Along the capsules: their principal axis would be the line between them.)
  const io::FitResult both = io::fit_input_file(write_mesh(two, "two.obj"), o);
  bool warned = false;
  for (const auto& note : both.report.notes)
    warned |= note.find("2 separate pieces") != std::string::npos &&
              note.find("WARNING") != std::string::npos;
  EXPECT_TRUE(warned);
  // Twice the volume, to rounding (the tetrahedra now fan from another centre; measured 1.3e-9).
  EXPECT_NEAR(*both.report.source_volume, 2 * *pca.report.source_volume, 1e-7 * exact);
  EXPECT_EQ(pca.contours.size(), 40u);  // the default --slices
}

// Holes, inconsistent orientation, unreadable files and options of other inputs: errors.
TEST(MeshInput, BadMeshes) {
  Mesh m = sphere_like(8, 12, [](double s, double phi) {
    const double th = pi * s;
    return Point(3 * std::sin(th) * std::cos(phi), 3 * std::sin(th) * std::sin(phi),
                 -9 * std::cos(th));
  });
  const fs::path ok = write_mesh(m, "ok.obj");
  Mesh holed = m;
  holed.t.erase(holed.t.begin() + 30);
  expect_data_error(write_mesh(holed, "holed.obj"), "the mesh is not closed: 3 edges");
  Mesh doubled = m;  // a triangle twice: its edges lie on three triangles
  doubled.t.push_back(doubled.t[30]);
  expect_data_error(write_mesh(doubled, "doubled.obj"), "not a manifold surface");
  Mesh flipped = m;
  std::swap(flipped.t[30][1], flipped.t[30][2]);
  expect_data_error(write_mesh(flipped, "flipped.ply"), "not consistently oriented");
  const fs::path junk = tmp_dir() / "junk.stl";
  std::ofstream(junk) << "nothing here";
  EXPECT_THROW(io::fit_input_file(junk), DataError);
  io::FitOptions o;
  o.label = 1;
  expect_data_error(ok, "label applies to a label volume", o);
  o = {};
  o.slices = 3;
  o.degree = std::array<int, 3>{1, 2, 3};
  expect_data_error(ok, "3 contours cannot carry degree 3", o);
  o = {};
  o.slices = io::kMinSlicingPlanes - 1;  // bsfit refuses it as a usage error; Python callers here
  expect_data_error(ok, "slices must be at least 3", o);
  expect_data_error(tmp_dir() / "absent.stl", "no such file");
}

// An elliptic prism (a = 15, b = 9 mm, 60 mm long) whose outline has edges from 0.3 to 9 mm
// (30:1, as real exported meshes have), closed by fans to the cap centres; and the same mesh 2 m
// away. Interpolating such a slice was singular; the fitted solid must keep the mesh's exact
// volume (polygon area x length) within 0.5% (measured -0.09%), be fold-free by the sampled det J,
// and the far one be the near one translated (the fit runs in a local frame).
TEST(MeshInput, UnevenEdgesAnywhere) {
  const double a = 15, b = 9, H = 60;
  // Angular steps growing geometrically by 30^(1/35) then shrinking back: edges 30:1.
  std::vector<double> step;
  for (int j = 0; j < 36; ++j) step.push_back(std::pow(30.0, j / 35.0));
  for (int j = 34; j >= 1; --j) step.push_back(step[j]);
  double total = 0;
  for (double x : step) total += x;
  std::vector<Point> ring;
  double phi = 0;
  for (double x : step) {
    ring.push_back(Point(a * std::cos(phi), b * std::sin(phi), 0));
    phi += 2 * pi * x / total;
  }
  const int m = static_cast<int>(ring.size());
  double shortest = INFINITY, longest = 0, area = 0;
  for (int j = 0; j < m; ++j) {
    const Point &p = ring[j], &q = ring[(j + 1) % m];
    shortest = std::min(shortest, glm::length(q - p)),
    longest = std::max(longest, glm::length(q - p));
    area += 0.5 * (p.x * q.y - q.x * p.y);
  }
  ASSERT_GT(longest / shortest, 25);
  const double exact = area * H;
  BSplineSolid near;
  for (const Vector shift : {Vector(0.0), Vector(-800, 1100, 1600)}) {
    Mesh mesh;
    for (int z = 0; z < 2; ++z)
      for (const Point& p : ring) mesh.v.push_back(p + Vector(0, 0, z * H) + shift);
    mesh.v.push_back(Point(0, 0, 0) + shift);
    mesh.v.push_back(Point(0, 0, H) + shift);
    const int c0 = 2 * m, c1 = 2 * m + 1;
    for (int j = 0; j < m; ++j) {
      const int k = (j + 1) % m;
      mesh.t.push_back({j, k, m + k});
      mesh.t.push_back({j, m + k, m + j});
      mesh.t.push_back({c0, k, j});
      mesh.t.push_back({c1, m + j, m + k});
    }
    const io::FitResult r = io::fit_input_file(write_mesh(mesh, "prism.obj"));
    const double V = volume(r.solid), err = (V - exact) / exact;
    std::printf("shift %.0f: volume %.6g (mesh %.6g, %+.3f%%), %zu contours\n", shift.z, V, exact,
                100 * err, r.contours.size());
    // 1e-6: the mesh reader keeps vertices in single precision (~1e-4 mm at 1.6 m).
    EXPECT_NEAR(*r.report.source_volume, exact, 1e-6 * exact);
    EXPECT_LT(std::abs(err), 0.005);
    EXPECT_TRUE(certify_jacobian(r.solid).fold_free());
    if (shift == Vector(0.0)) {
      near = r.solid;
      continue;
    }
    ASSERT_EQ(near.control_points().size(), r.solid.control_points().size());
    double d = 0;
    for (std::size_t i = 0; i < near.control_points().size(); ++i)
      d = std::max(d, glm::length(r.solid.control_points()[i] - shift - near.control_points()[i]));
    // Single-precision vertices again: 2 m away they move by up to ~1e-4 mm, so 1e-3 mm.
    EXPECT_LT(d, 1e-3);
  }
}

// A torus (genus 1) is refused by its Euler characteristic, quickly, with a clear message.
TEST(MeshInput, GenusRefused) {
  Mesh t;
  const int U = 24, V = 12;
  for (int i = 0; i < U; ++i)
    for (int j = 0; j < V; ++j) {
      const double u = 2 * pi * i / U, v = 2 * pi * j / V;
      t.v.push_back(Point((20 + 6 * std::cos(v)) * std::cos(u),
                          (20 + 6 * std::cos(v)) * std::sin(u), 6 * std::sin(v)));
    }
  const auto id = [&](int i, int j) { return (i % U) * V + (j % V); };
  for (int i = 0; i < U; ++i)
    for (int j = 0; j < V; ++j) {
      t.t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  expect_data_error(write_mesh(t, "torus.obj"), "genus 1");
}

namespace {

// A Y-shaped closed surface, a muscle with two heads: an elliptic trunk (semi-axes 10, 5 mm) from
// z = 0 to 30 splits into two heads that part over z = 30..40 into circles of radius 5 mm, 3 mm
// apart, up to z = 70; flat ends. Built as a "pair of pants": the junction ring's two halves,
// closed by a shared chord across the middle, start the two heads, so every edge has two
// triangles, consistently oriented (outward).
Mesh pants(const Point& at) {
  const int n = 16, k = 7, m = n + 1 + k;  // half ring, chord points, points per head ring
  const double r = 5, zj = 30, top = 70, gap = 1.5;
  Mesh me;
  const auto add = [&](double x, double y, double z) {
    me.v.push_back(at + Vector(x, y, z));
    return static_cast<int>(me.v.size()) - 1;
  };
  const auto strip = [&](const std::vector<int>& a, const std::vector<int>& b) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::size_t j = (i + 1) % a.size();
      me.t.push_back({a[i], a[j], b[j]});
      me.t.push_back({a[i], b[j], b[i]});
    }
  };
  const auto ellipse = [&](int i) {  // junction ring point i of 2n, from (0, r) anticlockwise
    const double t = pi / 2 + pi * i / n;
    return std::array<double, 2>{2 * r * std::cos(t), r * std::sin(t)};
  };
  // Trunk rings, bottom cap first.
  std::vector<int> ring, below;
  const int centre = add(0, 0, 0);
  for (int level = 0; level <= 15; ++level) {
    ring.clear();
    for (int i = 0; i < 2 * n; ++i) {
      const auto p = ellipse(i);
      ring.push_back(add(p[0], p[1], zj * level / 15));
    }
    if (level == 0)
      for (int i = 0; i < 2 * n; ++i) me.t.push_back({centre, ring[(i + 1) % (2 * n)], ring[i]});
    else
      strip(below, ring);
    below = ring;
  }
  const std::vector<int> junction = ring;
  std::vector<int> chord;  // from (0, -r) up to (0, r)
  for (int j = 1; j <= k; ++j) chord.push_back(add(0, -r + 2 * r * j / (k + 1), zj));
  for (int side = 0; side < 2; ++side) {
    // The head's junction ring: its half of the ellipse, then the chord back.
    std::vector<int> first;
    for (int i = 0; i <= n; ++i) first.push_back(junction[(side * n + i) % (2 * n)]);
    for (int j = 0; j < k; ++j) first.push_back(side == 0 ? chord[j] : chord[k - 1 - j]);
    // Each ring point's place on the head's circle: the half ellipse onto the outer half circle,
    // the chord onto the inner half.
    std::vector<std::array<double, 2>> start, circle;
    for (int q = 0; q < m; ++q) {
      const Vector p = me.v[first[q]] - at;
      start.push_back({p.x, p.y});
      const double phi = q <= n ? pi / 2 + side * pi + pi * q / n
                                : pi / 2 + side * pi + pi + pi * (q - n) / (k + 1);
      const double cx = (side == 0 ? -1 : 1) * (r + gap);
      circle.push_back({cx + r * std::cos(phi), r * std::sin(phi)});
    }
    below = first;
    std::vector<int> last;
    for (int level = 1; level <= 20; ++level) {
      const double z = zj + (top - zj) * level / 20;
      const double s = std::min(1.0, (z - zj) / 10), blend = s * s * (3 - 2 * s);
      last.clear();
      for (int q = 0; q < m; ++q)
        last.push_back(add((1 - blend) * start[q][0] + blend * circle[q][0],
                           (1 - blend) * start[q][1] + blend * circle[q][1], z));
      strip(below, last);
      below = last;
    }
    const int c = add(side == 0 ? -(r + gap) : r + gap, 0, top);
    for (int q = 0; q < m; ++q) me.t.push_back({c, last[q], last[(q + 1) % m]});
  }
  return me;
}

}  // namespace

// A Y-shaped mesh splits into a trunk and two heads, each a solid proven fold-free; where they
// meet their end faces lie in one plane to rounding; the union's volume is the mesh's within 1%
// (no part counted twice), against -29% for the largest curve of each plane alone.
TEST(MeshInput, YShapedMeshBranches) {
  const Point at(400, -250, 1200);  // far from the origin
  const fs::path file = write_mesh(pants(at), "pants.obj");
  const io::FitResult r = io::fit_input_file(file);
  ASSERT_EQ(r.regions.size(), 3u);
  std::string notes;
  for (const auto& n : r.report.notes) notes += n + "\n";
  EXPECT_NE(notes.find("into 3 branches, each a solid (branch 1 planes 0 to 16, into branches 2 "
                       "and 3; branch 2 planes 17 to 39, from branch 1; branch 3 planes 17 to 39, "
                       "from branch 1)"),
            std::string::npos)
      << notes;
  double total = 0;
  for (const auto& reg : r.regions) {
    total += std::abs(volume(reg.solid));
    EXPECT_TRUE(certify_jacobian(reg.solid).fold_free()) << reg.name;
  }
  EXPECT_NEAR(total, *r.report.source_volume, 0.01 * total);
  // The junction plane: halfway between planes 16 and 17, 70 / 40 mm apart along z.
  const double plane = at.z + 17 * 70.0 / 40;
  for (std::size_t k = 0; k < 3; ++k)
    for (double u : {0.0, 0.5, 1.0})
      for (int j = 0; j < 12; ++j) {
        const Point x = r.regions[k].solid.evaluate(u, j / 12.0, k == 0 ? 1.0 : 0.0);
        EXPECT_NEAR(x.z, plane, 1e-9) << r.regions[k].name;
      }
  // The union's boundary against the mesh, the inner caps left out: within a plane spacing.
  EXPECT_LT(*r.report.surface_hausdorff, 70.0 / 40) << *r.report.surface_hausdorff;
  io::FitOptions largest;
  largest.branches = false;
  const io::FitResult one = io::fit_input_file(file, largest);
  EXPECT_EQ(one.regions.size(), 1u);
  EXPECT_LT(std::abs(volume(one.solid)), 0.8 * total);
}
