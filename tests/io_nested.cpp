// io/nested.hpp: reading models to embed, the nested file, checking a changed envelope and writing
// a model re-evaluated in it (docs/formats/nested.md).
//
// Tolerances, and why:
// - read_embeddable: points compare exactly: every coordinate in these files is a small dyadic
//   number (k / 8), which float and double both hold exactly, so single-precision readers lose
//   nothing. `precision` is compared exactly to 2 * 2^-23 * max |coordinate| (the source's
//   definition, "two float ulps, 2^-23 relative each") and, independently, bracketed by the true
//   float ulp there (std::nextafter): exactly two ulps at a power of two, [2, 4) ulps elsewhere.
// - write_nested / read_nested: exact. The writer (nlohmann::json) prints every double as the
//   shortest decimal that reads back to the same double, so points, material coordinates,
//   residuals, the tolerance and the inner solid's knots and control points return bit for bit.
// - check_outer and the bad files: exact (exception type, file, JSON pointer).
// - write_deformed: B-splines reproduce affine maps (partition of unity), so the model in the
//   envelope moved by x -> A x + b is A p + b up to A times the inversion residual (~1e-14 mm) and
//   rounding of the evaluation (a few ulps of 30 mm, ~1e-14): tested to 1e-9 of the envelope's
//   size (~5e-8 mm), five orders above that. The deformed .obj is written with 17 digits, so a
//   double reader gets exactly what was computed and the same 1e-9 applies; read back through
//   read_embeddable, which counts an .obj as single precision (OpenMesh may round to float), the
//   tolerance adds that reader's own `precision` (two float ulps at the largest coordinate, ~1e-5
//   mm here).
// - all-or-none: exact (which files exist, byte contents).
#include <bsolid/errors.hpp>
#include <bsolid/io/nested.hpp>
#include <bsolid/io/solid_file.hpp>
#include <bsolid/knots.hpp>
#include <bsolid/nesting.hpp>

#include <gtest/gtest.h>

#include "test_folder.hpp"

#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace bsolid;

namespace {

using test::get;
using test::put;

fs::path folder() {
  return test::fresh_folder("io_nested");
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// A lattice of nx x ny x nz stored control points over [0, 10] x [0, 8] x [0, 30], gently bent so
// that inversion has work to do (the bends are small against the spacing: no fold).
std::vector<Point> lattice(int nx, int ny, int nz) {
  std::vector<Point> q;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double u = double(i) / (nx - 1), v = double(j) / (ny - 1), w = double(k) / (nz - 1);
        q.emplace_back(10 * u + 0.3 * std::sin(3 * w), 8 * v + 0.2 * u * w, 30 * w + 0.4 * u * v);
      }
  return q;
}

// The envelope: degrees (2, 2, 3), 4 x 3 x 5 control points, open in every direction.
BSplineSolid envelope() {
  return BSplineSolid(
      {clamped_uniform_knots(4, 2), clamped_uniform_knots(3, 2), clamped_uniform_knots(5, 3)},
      lattice(4, 3, 5));
}

// An inner solid closed in v (wrapped copies stored): a ring around the envelope's axis.
BSplineSolid ring() {
  const KnotVector ku = clamped_uniform_knots(2, 1), kv = periodic_uniform_knots(4, 2),
                   kw = clamped_uniform_knots(3, 2);
  std::vector<Point> q;
  for (int k = 0; k < kw.size(); ++k)
    for (int j = 0; j < kv.size(); ++j)
      for (int i = 0; i < ku.size(); ++i) {
        const double t = 2 * 3.14159265358979 * (j % kv.distinct()) / kv.distinct();
        const double r = 1.0 + 1.0 / 3 * i;
        q.emplace_back(5 + r * std::cos(t), 4 + r * std::sin(t), 8 + 7.1 * k);
      }
  return BSplineSolid({ku, kv, kw}, q);
}

// An octahedron inside the envelope, as OBJ faces (coordinates exact in float).
const char* const kOctahedronVertices =
    "v 7 4 15\nv 3 4 15\nv 5 6 15\nv 5 2 15\nv 5 4 23\nv 5 4 7\n";
const char* const kOctahedronFaces =
    "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";
const std::vector<Point> kOctahedron = {{7, 4, 15}, {3, 4, 15}, {5, 6, 15},
                                        {5, 2, 15}, {5, 4, 23}, {5, 4, 7}};

// The nested file bsembed would write for `inner` in `outer`.
io::NestedFile nest(io::EmbeddedModel inner, const BSplineSolid& outer) {
  io::NestedFile f;
  f.inner = std::move(inner);
  f.units = "mm";
  f.outer_source = "outer.json";
  for (int d = 0; d < 3; ++d) {
    f.outer_degree[d] = outer.degree(d);
    f.outer_control[d] = outer.distinct(d);
    f.outer_periodic[d] = outer.closed(d);
  }
  f.embedding = embed_points(outer, f.inner.points);
  return f;
}

// The true single-precision ulp at |x|.
double float_ulp(double x) {
  const float f = static_cast<float>(std::abs(x));
  return static_cast<double>(std::nextafter(f, INFINITY)) - static_cast<double>(f);
}

// The points of an .obj's "v" lines, read as doubles (an independent reader, not OpenMesh).
std::vector<Point> obj_vertices(const fs::path& p) {
  std::ifstream in(p);
  std::vector<Point> out;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ss(line);
    std::string key;
    ss >> key;
    if (key != "v") continue;
    Point x;
    ss >> x.x >> x.y >> x.z;
    out.push_back(x);
  }
  return out;
}

// Runs `f`, which must throw DataError, and returns it.
DataError data_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const DataError& e) {
    return e;
  }
  ADD_FAILURE() << "no DataError thrown";
  return DataError("", "", "");
}

const glm::dmat3 kA(1.1, 0.2, -0.1, 0.05, 0.9, 0.3, 0.0, -0.2, 1.3);  // columns; det ~ 1.4
const Vector kB(3, -2, 7);

}  // namespace

// ---------------------------------------------------------------------------------------------
// read_embeddable

TEST(ReadEmbeddable, ASolidFileIsItsControlPointsRegionAfterRegionAtPrecisionZero) {
  const fs::path dir = folder(), path = dir / "inner.json";
  io::SolidsFile s;
  s.name = "two";
  s.regions.push_back({"a", ring()});
  s.regions.push_back({"b", envelope()});
  io::write_solids(path, s);
  const io::EmbeddedModel m = io::read_embeddable(path);
  EXPECT_EQ(m.kind, io::EmbeddedKind::Solid);
  EXPECT_EQ(m.source, "inner.json");
  EXPECT_EQ(m.precision, 0.0);  // a solid file is written with 17 digits: exact
  ASSERT_EQ(m.solids.regions.size(), 2u);
  EXPECT_EQ(m.solids.regions[0].name, "a");
  EXPECT_EQ(m.solids.regions[1].name, "b");
  std::vector<Point> expected = ring().control_points();  // wrapped copies included
  const std::vector<Point> more = envelope().control_points();
  expected.insert(expected.end(), more.begin(), more.end());
  ASSERT_EQ(m.points.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(m.points[i], expected[i]) << i;
  EXPECT_TRUE(m.triangles.empty());
  EXPECT_TRUE(m.polylines.empty());
}

TEST(ReadEmbeddable, AnObjMeshIsItsVerticesAndTrianglesAtTwoFloatUlps) {
  const fs::path dir = folder(), path = dir / "mesh.obj";
  // The largest magnitude is a negative coordinate, 32: a power of two, where 2 * 2^-23 * 32 is
  // exactly two true float ulps. It is on a second component, a triangle of its own.
  put(path, std::string("# octahedron\n") + kOctahedronVertices +
                "v -32 0.125 1\nv -31 0.125 1\nv -31 1 1\n" + kOctahedronFaces + "f 7 8 9\n");
  const io::EmbeddedModel m = io::read_embeddable(path);
  EXPECT_EQ(m.kind, io::EmbeddedKind::Mesh);
  EXPECT_EQ(m.source, "mesh.obj");
  ASSERT_EQ(m.points.size(), 9u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(m.points[i], kOctahedron[i]) << i;
  EXPECT_EQ(m.points[6], Point(-32, 0.125, 1));
  ASSERT_EQ(m.triangles.size(), 9u);
  EXPECT_EQ(m.triangles[0], (std::array<int, 3>{0, 2, 4}));
  EXPECT_EQ(m.triangles[8], (std::array<int, 3>{6, 7, 8}));
  EXPECT_TRUE(m.polylines.empty());
  EXPECT_EQ(m.precision, 2 * std::ldexp(32.0, -23));
  EXPECT_EQ(m.precision, 2 * float_ulp(-32));  // 2^-17, independently
}

TEST(ReadEmbeddable, AnOffMeshReadsAsTheSameMesh) {
  const fs::path dir = folder(), path = dir / "mesh.off";
  std::string text = "OFF\n6 8 0\n";
  for (const Point& p : kOctahedron)
    text += std::to_string(int(p.x)) + " " + std::to_string(int(p.y)) + " " +
            std::to_string(int(p.z)) + "\n";
  text += "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";
  put(path, text);
  const io::EmbeddedModel m = io::read_embeddable(path);
  EXPECT_EQ(m.kind, io::EmbeddedKind::Mesh);
  ASSERT_EQ(m.points.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(m.points[i], kOctahedron[i]) << i;
  ASSERT_EQ(m.triangles.size(), 8u);
  EXPECT_EQ(m.triangles[1], (std::array<int, 3>{2, 1, 4}));
  // Largest coordinate 23, not a power of two: the formula is 2 * 2^-23 * 23, which lies between
  // two and four true float ulps at 23 (the ulp there is 2^-19; 23 < 2^5 = 32).
  EXPECT_EQ(m.precision, 2 * std::ldexp(23.0, -23));
  EXPECT_GE(m.precision, 2 * float_ulp(23));
  EXPECT_LT(m.precision, 4 * float_ulp(23));
}

TEST(ReadEmbeddable, AnObjOfLinesOnlyIsFibres) {
  const fs::path dir = folder(), path = dir / "fibres.obj";
  put(path,
      "# fibres (bsfibres)\nv 5 4 7\nv 5.25 4 12\nv 5.5 4.125 18\nv 4 3 8\nv 4 3 20\n"
      "l 1 2 3\nl 4 5\n");
  const io::EmbeddedModel m = io::read_embeddable(path);
  EXPECT_EQ(m.kind, io::EmbeddedKind::Fibres);
  EXPECT_EQ(m.source, "fibres.obj");
  ASSERT_EQ(m.points.size(), 5u);
  EXPECT_EQ(m.points[2], Point(5.5, 4.125, 18));
  ASSERT_EQ(m.polylines.size(), 2u);
  EXPECT_EQ(m.polylines[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(m.polylines[1], (std::vector<int>{3, 4}));
  EXPECT_TRUE(m.triangles.empty());
  EXPECT_EQ(m.precision, 2 * std::ldexp(20.0, -23));  // largest coordinate 20
  EXPECT_GE(m.precision, 2 * float_ulp(20));
  EXPECT_LT(m.precision, 4 * float_ulp(20));
}

TEST(ReadEmbeddable, AnUnknownExtensionIsADataErrorNamingTheFile) {
  const fs::path dir = folder(), path = dir / "model.xyz";
  put(path, "1 2 3\n");
  const DataError e = data_error([&] { io::read_embeddable(path); });
  EXPECT_EQ(e.file(), path.string());
  EXPECT_NE(e.reason().find(".xyz"), std::string::npos) << e.what();
}

// ---------------------------------------------------------------------------------------------
// write_nested / read_nested

TEST(NestedFile, AMeshRoundTripsExactly) {
  const fs::path dir = folder(), mesh = dir / "mesh.obj", path = dir / "nested.json";
  put(mesh, std::string(kOctahedronVertices) + kOctahedronFaces);
  io::NestedFile f = nest(io::read_embeddable(mesh), envelope());
  ASSERT_TRUE(f.embedding.outside.empty());
  f.units = "cm";
  f.outer_source = "envelope v2.json";
  // Awkward doubles where the inversion's would be unremarkable: the domain's ends, 1/3, the
  // doubles beside 1 and 0.5, a residual of 1e-300.
  f.embedding.material[0] = {0.0, 1.0, 1.0 / 3};
  f.embedding.material[1] = {std::nextafter(1.0, 0.0), std::nextafter(0.5, 1.0), 0.1};
  f.embedding.residual[2] = 1e-300;
  f.embedding.outside = {3, 5};
  f.embedding.tolerance = 6.4e-08;
  io::write_nested(path, f);
  const io::NestedFile g = io::read_nested(path);
  EXPECT_EQ(g.inner.kind, io::EmbeddedKind::Mesh);
  EXPECT_EQ(g.inner.source, "mesh.obj");
  EXPECT_EQ(g.units, "cm");
  EXPECT_EQ(g.outer_source, "envelope v2.json");
  EXPECT_EQ(g.outer_degree, (std::array<int, 3>{2, 2, 3}));
  EXPECT_EQ(g.outer_control, (std::array<int, 3>{4, 3, 5}));
  EXPECT_EQ(g.outer_periodic, (std::array<bool, 3>{false, false, false}));
  EXPECT_EQ(g.inner.points, f.inner.points);
  EXPECT_EQ(g.inner.triangles, f.inner.triangles);
  ASSERT_EQ(g.embedding.material.size(), f.embedding.material.size());
  for (std::size_t i = 0; i < f.embedding.material.size(); ++i)
    EXPECT_EQ(g.embedding.material[i], f.embedding.material[i]) << i;  // bit for bit
  EXPECT_EQ(g.embedding.residual, f.embedding.residual);
  EXPECT_EQ(g.embedding.outside, f.embedding.outside);
  EXPECT_EQ(g.embedding.tolerance, f.embedding.tolerance);
}

TEST(NestedFile, ASolidRoundTripsWithItsInnerSolidFile) {
  const fs::path dir = folder(), solid = dir / "ring.json", path = dir / "nested.json";
  io::SolidFile s;
  s.solid = ring();
  s.name = "ring";
  io::write_solid_file(solid, s);
  io::NestedFile f = nest(io::read_embeddable(solid), envelope());
  f.outer_periodic = {false, true, true};  // the lattice shape is data here: both values
  io::write_nested(path, f);
  const io::NestedFile g = io::read_nested(path);
  EXPECT_EQ(g.inner.kind, io::EmbeddedKind::Solid);
  EXPECT_EQ(g.outer_periodic, (std::array<bool, 3>{false, true, true}));
  EXPECT_EQ(g.inner.points, f.inner.points);
  for (std::size_t i = 0; i < f.embedding.material.size(); ++i)
    EXPECT_EQ(g.embedding.material[i], f.embedding.material[i]) << i;
  ASSERT_EQ(g.inner.solids.regions.size(), 1u);
  EXPECT_EQ(g.inner.solids.name, "ring");
  const BSplineSolid& r = g.inner.solids.regions[0].solid;
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(r.knots(d).knots, ring().knots(d).knots) << d;
    EXPECT_EQ(r.degree(d), ring().degree(d)) << d;
    EXPECT_EQ(r.closed(d), ring().closed(d)) << d;
  }
  EXPECT_EQ(r.control_points(), ring().control_points());
}

TEST(NestedFile, FibresRoundTripExactly) {
  const fs::path dir = folder(), fibres = dir / "fibres.obj", path = dir / "nested.json";
  put(fibres, "v 5 4 7\nv 5.1 4 12.3\nv 5.5 4.2 18\nv 4 3 8\nv 4 3 20\nl 1 2 3\nl 4 5\n");
  const io::NestedFile f = nest(io::read_embeddable(fibres), envelope());
  ASSERT_TRUE(f.embedding.outside.empty());
  io::write_nested(path, f);
  const io::NestedFile g = io::read_nested(path);
  EXPECT_EQ(g.inner.kind, io::EmbeddedKind::Fibres);
  EXPECT_EQ(g.inner.points, f.inner.points);  // 5.1 and 12.3: not dyadic, still exact
  EXPECT_EQ(g.inner.polylines, f.inner.polylines);
  for (std::size_t i = 0; i < f.embedding.material.size(); ++i)
    EXPECT_EQ(g.embedding.material[i], f.embedding.material[i]) << i;
}

// ---------------------------------------------------------------------------------------------
// check_outer

TEST(CheckOuter, AcceptsItsEnvelopeAndRefusesAnotherLattice) {
  const BSplineSolid outer = envelope();
  io::NestedFile f = nest({io::EmbeddedKind::Mesh, kOctahedron, {}, {}, {}, "m.obj", 0}, outer);
  EXPECT_NO_THROW(io::check_outer(f, outer, "outer.json"));
  // Moved control points, same lattice: accepted (that is what a deformation is).
  EXPECT_NO_THROW(io::check_outer(f, affine_image(outer, kA, kB), "moved.json"));

  const auto refused = [&](const BSplineSolid& changed, const std::string& direction) {
    const DataError e = data_error([&] { io::check_outer(f, changed, "changed.json"); });
    EXPECT_EQ(e.file(), "changed.json");
    EXPECT_EQ(e.json_path(), "");
    EXPECT_NE(e.reason().find("(" + direction + ":"), std::string::npos) << e.what();
  };
  // Degree 3 in u, the same 4 x 3 x 5 control points.
  refused(BSplineSolid({clamped_uniform_knots(4, 3), clamped_uniform_knots(3, 2),
                        clamped_uniform_knots(5, 3)},
                       lattice(4, 3, 5)),
          "u");
  // Six control points in w.
  refused(BSplineSolid({clamped_uniform_knots(4, 2), clamped_uniform_knots(3, 2),
                        clamped_uniform_knots(6, 3)},
                       lattice(4, 3, 6)),
          "w");
  // Closed in v, three distinct control points of degree 2 as before (five stored).
  refused(BSplineSolid({clamped_uniform_knots(4, 2), periodic_uniform_knots(3, 2),
                        clamped_uniform_knots(5, 3)},
                       lattice(4, 5, 5)),
          "v");
}

// ---------------------------------------------------------------------------------------------
// write_deformed

TEST(WriteDeformed, AnAffinelyMovedEnvelopeMovesTheMeshByTheSameMap) {
  const fs::path dir = folder(), mesh = dir / "mesh.off";
  put(mesh,
      "OFF\n6 8 0\n7 4 15\n3 4 15\n5 6 15\n5 2 15\n5 4 23\n5 4 7\n"
      "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n");
  const BSplineSolid outer = envelope();
  const io::NestedFile f = nest(io::read_embeddable(mesh), outer);
  ASSERT_TRUE(f.embedding.outside.empty());
  const BSplineSolid moved = affine_image(outer, kA, kB);
  const fs::path obj = dir / "deformed.obj", vtp = dir / "deformed.vtp";
  io::write_deformed({obj, vtp}, f, moved);
  const double tol = 1e-9 * moved.model_size();

  // The .obj, read as doubles: 17 digits, so exactly what was evaluated.
  const std::vector<Point> x = obj_vertices(obj);
  ASSERT_EQ(x.size(), f.inner.points.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    EXPECT_LT(glm::length(x[i] - (kA * f.inner.points[i] + kB)), tol) << i;
  // Read back as a model (single precision): up to its stated precision more.
  const io::EmbeddedModel back = io::read_embeddable(obj);
  EXPECT_EQ(back.kind, io::EmbeddedKind::Mesh);
  EXPECT_EQ(back.triangles, f.inner.triangles);
  ASSERT_EQ(back.points.size(), f.inner.points.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    EXPECT_LT(glm::length(back.points[i] - (kA * f.inner.points[i] + kB)), tol + back.precision)
        << i;

  // The .vtp: double points, the same triangles, and the material coordinates as point data.
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(vtp.c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  ASSERT_EQ(poly->GetNumberOfPoints(), static_cast<vtkIdType>(f.inner.points.size()));
  EXPECT_EQ(poly->GetNumberOfPolys(), static_cast<vtkIdType>(f.inner.triangles.size()));
  vtkDataArray* mc = poly->GetPointData()->GetArray("MaterialCoordinates");
  ASSERT_NE(mc, nullptr);
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double p[3];
    poly->GetPoint(i, p);
    const std::size_t k = static_cast<std::size_t>(i);
    EXPECT_LT(glm::length(Point(p[0], p[1], p[2]) - (kA * f.inner.points[k] + kB)), tol) << i;
    const double* m = mc->GetTuple3(i);
    EXPECT_EQ(MaterialCoords(m[0], m[1], m[2]), f.embedding.material[k]) << i;  // doubles
  }
}

TEST(WriteDeformed, FibresAndASolidFollowTheAffineMap) {
  const fs::path dir = folder(), fibres = dir / "fibres.obj", solid = dir / "ring.json";
  put(fibres, "v 5 4 7\nv 5.1 4 12.3\nv 5.5 4.2 18\nv 4 3 8\nv 4 3 20\nl 1 2 3\nl 4 5\n");
  io::SolidFile s;
  s.solid = ring();
  io::write_solid_file(solid, s);
  const BSplineSolid outer = envelope(), moved = affine_image(outer, kA, kB);
  const double tol = 1e-9 * moved.model_size();  // as above

  const io::NestedFile ff = nest(io::read_embeddable(fibres), outer);
  ASSERT_TRUE(ff.embedding.outside.empty());
  io::write_deformed({dir / "fibres_out.obj"}, ff, moved);
  const io::EmbeddedModel fb = io::read_embeddable(dir / "fibres_out.obj");  // parsed as doubles
  EXPECT_EQ(fb.kind, io::EmbeddedKind::Fibres);
  EXPECT_EQ(fb.polylines, ff.inner.polylines);
  ASSERT_EQ(fb.points.size(), ff.inner.points.size());
  for (std::size_t i = 0; i < fb.points.size(); ++i)
    EXPECT_LT(glm::length(fb.points[i] - (kA * ff.inner.points[i] + kB)), tol) << i;

  // A solid through its control points: the deformed solid is the affine image of the ring.
  const io::NestedFile fs_ = nest(io::read_embeddable(solid), outer);
  ASSERT_TRUE(fs_.embedding.outside.empty());
  io::write_deformed({dir / "ring_out.json"}, fs_, moved);
  const io::SolidFile out = io::read_solid_file(dir / "ring_out.json");
  const BSplineSolid expected = affine_image(ring(), kA, kB);
  for (int d = 0; d < 3; ++d) EXPECT_EQ(out.solid.knots(d).knots, expected.knots(d).knots);
  ASSERT_EQ(out.solid.control_points().size(), expected.control_points().size());
  for (std::size_t i = 0; i < expected.control_points().size(); ++i)
    EXPECT_LT(glm::length(out.solid.control_points()[i] - expected.control_points()[i]), tol) << i;
}

TEST(WriteDeformed, OneBadPathWritesNone) {
  const fs::path dir = folder();
  const io::NestedFile f =
      nest({io::EmbeddedKind::Mesh, kOctahedron, {}, {{0, 2, 4}}, {}, "m.obj", 0}, envelope());
  const BSplineSolid moved = affine_image(envelope(), kA, kB);
  put(dir / "old.obj", "# old\n");
  // An extension a mesh cannot be written as: an OptionError (a DataError) naming that path.
  try {
    io::write_deformed({dir / "a.obj", dir / "old.obj", dir / "b.json"}, f, moved);
    ADD_FAILURE() << "the .json output of a mesh was not refused";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.file(), (dir / "b.json").string());
  }
  EXPECT_EQ(listing(dir), std::set<std::string>{"old.obj"});
  EXPECT_EQ(get(dir / "old.obj"), "# old\n");
  // A folder that does not exist, listed last: still nothing written.
  try {
    io::write_deformed({dir / "a.obj", dir / "old.obj", dir / "missing" / "c.vtp"}, f, moved);
    ADD_FAILURE() << "a missing folder was not reported";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "missing" / "c.vtp").string()), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(listing(dir), std::set<std::string>{"old.obj"});
  EXPECT_EQ(get(dir / "old.obj"), "# old\n");
}

// ---------------------------------------------------------------------------------------------
// read_nested of bad files

namespace {

// A small valid mesh nested file; `edit` replaces its first occurrence of `from` by `to`.
std::string nested_text(const std::string& from = "", const std::string& to = "") {
  std::string t =
      "{\"format\": \"bsolid-nested\", \"version\": 1, \"units\": \"mm\", \"kind\": \"mesh\",\n"
      " \"outer\": {\"degree\": [2, 2, 3], \"control\": [4, 3, 5],"
      " \"periodic\": [false, false, false]},\n"
      " \"points\": [[5, 4, 10], [6, 4, 10], [5, 5, 10]],\n"
      " \"material_coordinates\": [[0.5, 0.5, 0.3], [0.6, 0.5, 0.3], [0.5, 0.6, 0.3]],\n"
      " \"residuals\": [0, 0, 0], \"outside\": [], \"tolerance\": 1e-8,\n"
      " \"triangles\": [[0, 1, 2]]}\n";
  if (!from.empty()) {
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
  }
  return t;
}

void expect_refused(const std::string& text, const std::string& json_path,
                    const std::string& words) {
  // One file per test: ctest runs the tests of this binary in parallel processes.
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path path =
      fs::path(BSOLID_TEST_TMP) / "io_nested" / "bad" / info->name() / "nested.json";
  fs::create_directories(path.parent_path());
  put(path, text);
  const DataError e = data_error([&] { io::read_nested(path); });
  EXPECT_EQ(e.file(), path.string());
  EXPECT_EQ(e.json_path(), json_path) << e.what();
  EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
}

}  // namespace

TEST(ReadNested, TheValidFileOfTheseTestsReads) {
  const fs::path path = folder() / "nested.json";
  put(path, nested_text());
  const io::NestedFile f = io::read_nested(path);
  EXPECT_EQ(f.inner.points.size(), 3u);
  EXPECT_EQ(f.embedding.material[1], MaterialCoords(0.6, 0.5, 0.3));
}

TEST(ReadNested, BadFilesAreDataErrorsNamingFileAndPath) {
  // Malformed JSON: no pointer to give (the parser stopped), the byte instead.
  expect_refused(nested_text("\"kind\": \"mesh\",", "\"kind\": \"mesh\""), "", "not valid JSON");
  expect_refused("[1, 2, 3]\n", "/", "expected a JSON object");
  // Another file's format, a version this build does not read, an unknown kind.
  expect_refused(nested_text("bsolid-nested", "bsolid"), "/format", "not a nested file");
  expect_refused(nested_text("\"version\": 1", "\"version\": 2"), "/version", "version");
  expect_refused(nested_text("\"mesh\"", "\"surface\""), "/kind", "\"surface\"");
  // Material coordinates: one fewer than the points; one outside the domain [0, 1].
  expect_refused(nested_text(", [0.5, 0.6, 0.3]]", "]"), "/material_coordinates",
                 "expected 3 entries");
  expect_refused(nested_text("[0.6, 0.5, 0.3]", "[0.6, 0.5, 1.5]"), "/material_coordinates/1/2",
                 "[0, 1]");
  // A triangle of a point that does not exist, an outside index that is no point.
  expect_refused(nested_text("[[0, 1, 2]]", "[[0, 1, 3]]"), "/triangles/0/2", "out of range");
  expect_refused(nested_text("\"outside\": []", "\"outside\": [7]"), "/outside/0",
                 "not a point index");
  // The lattice shape: not three integers.
  expect_refused(nested_text("[4, 3, 5]", "[4, 3]"), "/outer/control", "array of 3 entries");
  // A solid whose points are not one per control point of the inner solid.
  const fs::path dir = folder();
  io::SolidFile s;
  s.solid = ring();
  io::write_solid_file(dir / "ring.json", s);
  io::NestedFile f = nest(io::read_embeddable(dir / "ring.json"), envelope());
  f.inner.points.pop_back();
  f.embedding.material.pop_back();
  f.embedding.residual.pop_back();
  f.embedding.outside.clear();
  io::write_nested(dir / "nested.json", f);
  expect_refused(get(dir / "nested.json"), "/points", "control points");
}

// "residuals" of another length than "points" were dropped without a word (every residual set
// to 0), so a truncated file was accepted and bsdeform reported residuals of 0; refused at its
// path now, as every other per-point array is.
TEST(ReadNested, ResidualsOfAnotherCountAreRefused) {
  expect_refused(nested_text("\"residuals\": [0, 0, 0]", "\"residuals\": [0, 0]"), "/residuals",
                 "one per point");
}
