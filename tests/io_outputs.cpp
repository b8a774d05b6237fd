// outputs.hpp: every mesh output written through write_output and read back with VTK's and
// OpenMesh's own readers, compared with the library's tessellation.
#include <bsolid/io/outputs.hpp>
#include <bsolid/io/solid_file.hpp>
#include <bsolid/knots.hpp>
#include <bsolid/solid.hpp>
#include <bsolid/tessellate.hpp>

#include <bsolid/fold_certificate.hpp>

#include <gtest/gtest.h>

#include "test_folder.hpp"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLStructuredGridReader.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include "text_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using bsolid::BSplineSolid;
using bsolid::Point;

// A contour-like solid: u from the axis (u = 0) to the rim, v around (closed), w along. With
// `pinch`, w is linear and the middle layer sits on the axis, so the rim touches the axis at
// w = 1/2: a collapsed row inside the u = 1 face.
BSplineSolid spindle(bool pinch = false) {
  const int nu = 3, nv = 9, nw = 5;
  std::array<bsolid::KnotVector, 3> kv{bsolid::clamped_uniform_knots(nu, 2),
                                       bsolid::periodic_uniform_knots(nv, 3),
                                       bsolid::clamped_uniform_knots(nw, pinch ? 1 : 2)};
  std::vector<Point> q;
  for (int k = 0; k < kv[2].size(); ++k)
    for (int j = 0; j < kv[1].size(); ++j)
      for (int i = 0; i < kv[0].size(); ++i) {
        double r = 8 * (0.6 + 0.4 * std::sin(std::numbers::pi * k / (nw - 1))) * i / (nu - 1);
        if (pinch && k == nw / 2) r = 0;
        const double a = 2 * std::numbers::pi * (j % nv) / nv;
        q.push_back(Point(r * std::cos(a), r * std::sin(a), 60.0 * k / (nw - 1)));
      }
  return BSplineSolid(kv, q);
}

// A fresh, empty folder per test under BSOLID_TEST_TMP.
fs::path folder() {
  return bsolid::test::fresh_folder("io_outputs");
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string field_string(vtkDataObject* data, const char* name) {
  const auto v = text_field(data, name);
  return v.size() == 1 ? v[0] : std::string("<missing>");
}

// Binary XML (inline base64 of the raw bytes), compressed with zlib: checked in the header text.
void expect_binary_compressed(const fs::path& p) {
  const std::string text = read_text(p);
  EXPECT_NE(text.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_NE(text.find("format=\"binary\""), std::string::npos);
  EXPECT_EQ(text.find("format=\"ascii\""), std::string::npos);
  EXPECT_EQ(text.find("format=\"appended\""), std::string::npos);
}

// Float64 arrays in binary XML round-trip bit for bit: values are compared exactly. T: Point or
// MaterialCoords (component c is expected[n][c]).
template <class T>
void expect_array(vtkDataArray* a, int components, const std::vector<T>& expected) {
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->GetDataType(), VTK_DOUBLE);
  ASSERT_EQ(a->GetNumberOfComponents(), components);
  ASSERT_EQ(a->GetNumberOfTuples(), static_cast<vtkIdType>(expected.size()));
  for (std::size_t n = 0; n < expected.size(); ++n)
    for (int c = 0; c < components; ++c)
      ASSERT_EQ(a->GetComponent(static_cast<vtkIdType>(n), c), expected[n][c]) << "tuple " << n;
}

void expect_points(vtkPoints* p, const std::vector<Point>& expected) {
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->GetDataType(), VTK_DOUBLE);
  expect_array(p->GetData(), 3, expected);
}

bsolid::io::OutputOptions options() {
  bsolid::io::OutputOptions o;
  o.resolution = std::array<int, 3>{4, 12, 7};
  o.units = "mm";
  o.name = "spindle";
  o.source = "io_outputs test";
  return o;
}

TEST(Outputs, VolumeMeshReadsBackWithVtk) {
  const fs::path dir = folder(), path = dir / "mesh.vtu";
  const BSplineSolid s = spindle();
  const auto o = options();
  bsolid::io::write_output(path, s, o);
  EXPECT_EQ(listing(dir), std::vector<std::string>{"mesh.vtu"});  // no temporary left
  expect_binary_compressed(path);

  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkUnstructuredGrid* g = reader->GetOutput();
  const auto m = bsolid::tessellate_volume(s, *o.resolution);
  ASSERT_EQ(g->GetNumberOfPoints(), static_cast<vtkIdType>(m.points.size()));
  ASSERT_EQ(g->GetNumberOfCells(), static_cast<vtkIdType>(m.cells.size()));
  expect_points(g->GetPoints(), m.points);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c) {
    ASSERT_EQ(g->GetCellType(c), VTK_HEXAHEDRON);
    g->GetCellPoints(c, ids);
    ASSERT_EQ(ids->GetNumberOfIds(), 8);
    for (int r = 0; r < 8; ++r) ASSERT_EQ(ids->GetId(r), static_cast<vtkIdType>(m.cells[c][r]));
  }
  vtkPointData* pd = g->GetPointData();
  expect_array(pd->GetArray("MaterialCoordinates"), 3, m.material);
  expect_array(pd->GetArray("FibreDirection"), 3, m.fibre);
  ASSERT_NE(pd->GetVectors(), nullptr);
  EXPECT_STREQ(pd->GetVectors()->GetName(), "FibreDirection");
  // det J as tessellated, but exactly 0 on the collapsed axis u = 0 (the fold certificate's face).
  std::vector<Point> jac;
  for (std::size_t n = 0; n < m.jacobian.size(); ++n)
    jac.push_back(Point(m.material[n].u == 0 ? 0.0 : m.jacobian[n], 0, 0));
  expect_array(pd->GetArray("JacobianDeterminant"), 1, jac);
  // The proven sign per cell: this spindle is fold-free, so +1 in every cell.
  vtkDataArray* sign = g->GetCellData()->GetArray("FoldSign");
  ASSERT_NE(sign, nullptr);
  ASSERT_EQ(sign->GetNumberOfTuples(), g->GetNumberOfCells());
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c) ASSERT_EQ(sign->GetComponent(c, 0), 1.0);
  EXPECT_EQ(field_string(g, "Units"), "mm");
  EXPECT_EQ(field_string(g, "Name"), "spindle");
  EXPECT_EQ(field_string(g, "Source"), "io_outputs test");
}

TEST(Outputs, FoldSignMarksTheFoldedKnotSpanBoxes) {
  const fs::path dir = folder(), path = dir / "folded.vtu";
  BSplineSolid s = spindle();
  // Push an interior rim point through the axis: the boxes around it fold.
  s.set_control_point(1, 2, 2, -1.5 * s.control_point(2, 2, 2) + Point(0, 0, 60.0 * 2 / 4));
  const bsolid::FoldCertificate cert = bsolid::certify_jacobian(s);
  ASSERT_TRUE(cert.folded());
  bsolid::io::write_output(path, s, options());
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkDataArray* sign = reader->GetOutput()->GetCellData()->GetArray("FoldSign");
  ASSERT_NE(sign, nullptr);
  int proven_positive = 0, folding = 0;
  for (vtkIdType c = 0; c < sign->GetNumberOfTuples(); ++c) {
    const double x = sign->GetComponent(c, 0);
    proven_positive += x == 1;
    folding += x == 0 || x == -1;
  }
  EXPECT_GT(folding, 0);
  EXPECT_GT(proven_positive, 0);
}

TEST(Outputs, SurfaceReadsBackWithVtk) {
  const fs::path dir = folder(), path = dir / "surface.vtp";
  const BSplineSolid s = spindle();
  const auto o = options();
  bsolid::io::write_output(path, s, o);
  EXPECT_EQ(listing(dir), std::vector<std::string>{"surface.vtp"});
  expect_binary_compressed(path);

  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* p = reader->GetOutput();
  // With the copies of the closed v seam that texture coordinates need.
  const auto sf = bsolid::with_texture_coordinates(s, bsolid::tessellate_surface(s, *o.resolution));
  ASSERT_EQ(p->GetNumberOfPoints(), static_cast<vtkIdType>(sf.points.size()));
  ASSERT_EQ(p->GetNumberOfPolys(), static_cast<vtkIdType>(sf.triangles.size()));
  EXPECT_EQ(p->GetNumberOfCells(), p->GetNumberOfPolys());  // no vertices, lines or strips
  expect_points(p->GetPoints(), sf.points);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < p->GetNumberOfCells(); ++c) {
    ASSERT_EQ(p->GetCellType(c), VTK_TRIANGLE);
    p->GetCellPoints(c, ids);
    for (int r = 0; r < 3; ++r)
      ASSERT_EQ(ids->GetId(r), static_cast<vtkIdType>(sf.triangles[c][r]));
  }
  vtkPointData* pd = p->GetPointData();
  ASSERT_NE(pd->GetNormals(), nullptr);
  EXPECT_STREQ(pd->GetNormals()->GetName(), "Normals");
  expect_array(pd->GetNormals(), 3, sf.normals);
  expect_array(pd->GetArray("MaterialCoordinates"), 3, sf.material);
  EXPECT_EQ(field_string(p, "Units"), "mm");
  EXPECT_EQ(field_string(p, "Name"), "spindle");
}

// Texture coordinates for a striation texture: (v, w) scaled to [0, 1] on every boundary point,
// and no triangle that wraps backwards across the closed v seam.
TEST(Outputs, SurfaceTextureCoordinatesFollowVW) {
  const fs::path dir = folder(), vtp = dir / "striated.vtp", obj = dir / "striated.obj";
  const BSplineSolid s = spindle();
  const auto o = options();  // 12 samples around (v), 7 along (w)
  bsolid::io::write_outputs({vtp, obj}, {{"", s}}, o);
  const auto sf = bsolid::with_texture_coordinates(s, bsolid::tessellate_surface(s, *o.resolution));
  const double v0 = s.knots(1).lower(), tv = s.knots(1).period(), w0 = s.knots(2).lower(),
               tw = s.knots(2).period();
  ASSERT_EQ(sf.texture.size(), sf.points.size());
  std::size_t copies = 0;
  for (std::size_t n = 0; n < sf.points.size(); ++n) {
    const auto& m = sf.material[n];
    const double want_s = (m.v - v0) / tv, want_t = (m.w - w0) / tw;
    // Tolerance: 1e-15, the rounding of one division.
    EXPECT_NEAR(sf.texture[n][1], want_t, 1e-15) << n;
    if (std::abs(sf.texture[n][0] - want_s) > 1e-15) {
      EXPECT_EQ(want_s, 0.0) << n;  // the seam's copy at s = 1
      EXPECT_EQ(sf.texture[n][0], 1.0) << n;
      ++copies;
    }
  }
  // One copy per sample of the seam line that a wrapping triangle uses: the side's 7 along w,
  // and each end cap's rim and inner ring (4 samples of u, the axis point counted: 3 each).
  EXPECT_GT(copies, 7u);
  // Neighbouring samples are 1/12 apart around and 1/6 along; a seam-wrapping triangle would span
  // 11/12. Tolerance 1e-12 for rounding.
  for (const auto& t : sf.triangles)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        EXPECT_LE(std::abs(sf.texture[t[a]][0] - sf.texture[t[b]][0]), 1.0 / 12 + 1e-12);
        EXPECT_LE(std::abs(sf.texture[t[a]][1] - sf.texture[t[b]][1]), 1.0 / 6 + 1e-12);
      }

  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(vtp.c_str());
  reader->Update();
  vtkDataArray* tc = reader->GetOutput()->GetPointData()->GetTCoords();
  ASSERT_NE(tc, nullptr);
  EXPECT_STREQ(tc->GetName(), "TCoords");
  ASSERT_EQ(tc->GetNumberOfComponents(), 2);
  ASSERT_EQ(tc->GetNumberOfTuples(), static_cast<vtkIdType>(sf.texture.size()));
  for (vtkIdType n = 0; n < tc->GetNumberOfTuples(); ++n)
    for (int c = 0; c < 2; ++c) EXPECT_EQ(tc->GetComponent(n, c), sf.texture[n][c]) << n;

  // The .obj: "vt" lines in [0, 1] and faces "f v/vt/vn"; each corner's vt is the texture
  // coordinate of a tessellation point at that corner's position (positions and vt go through
  // single precision: tolerances 1e-6 of the size and 1e-6).
  std::ifstream in(obj);
  std::vector<Point> v;
  std::vector<std::array<double, 2>> vt;
  std::size_t corners = 0, found = 0;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "v") {
      Point p;
      ls >> p.x >> p.y >> p.z;
      v.push_back(p);
    } else if (key == "vt") {
      std::array<double, 2> t{};
      ls >> t[0] >> t[1];
      EXPECT_TRUE(t[0] >= 0 && t[0] <= 1 && t[1] >= 0 && t[1] <= 1) << line;
      vt.push_back(t);
    } else if (key == "f") {
      for (std::string c; ls >> c;) {
        int iv = 0, it = 0;
        ASSERT_EQ(std::sscanf(c.c_str(), "%d/%d", &iv, &it), 2) << line;
        ASSERT_TRUE(iv >= 1 && iv <= int(v.size()) && it >= 1 && it <= int(vt.size())) << line;
        ++corners;
        for (std::size_t n = 0; n < sf.points.size(); ++n)
          if (glm::length(sf.points[n] - v[iv - 1]) <= 1e-6 * s.model_size() &&
              std::abs(sf.texture[n][0] - vt[it - 1][0]) <= 1e-6 &&
              std::abs(sf.texture[n][1] - vt[it - 1][1]) <= 1e-6) {
            ++found;
            break;
          }
      }
    }
  }
  EXPECT_GT(vt.size(), 0u);
  EXPECT_GT(corners, 0u);
  EXPECT_EQ(found, corners);
}

struct ObjTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using ObjMesh = OpenMesh::TriMesh_ArrayKernelT<ObjTraits>;

TEST(Outputs, ObjReadsBackWithOpenMesh) {
  const fs::path dir = folder(), path = dir / "surface.obj";
  const BSplineSolid s = spindle();
  const auto o = options();
  bsolid::io::write_output(path, s, o);
  EXPECT_EQ(listing(dir), std::vector<std::string>{"surface.obj"});

  ObjMesh mesh;
  mesh.request_vertex_normals();
  OpenMesh::IO::Options opt(OpenMesh::IO::Options::VertexNormal);
  ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, path.string(), opt));
  EXPECT_TRUE(opt.check(OpenMesh::IO::Options::VertexNormal));
  const auto sf = bsolid::tessellate_surface(s, *o.resolution);
  // The faces' seams share their vertices: fewer vertices than the tessellation's points, and the
  // surface is closed (every edge has two faces), so bsfit can read it back as a muscle mesh.
  const double eps = 1e-6 * s.model_size();
  const auto same = [&](const Point& a, const Point& b) { return glm::length(a - b) <= eps; };
  EXPECT_LT(mesh.n_vertices(), sf.points.size());
  for (const auto eh : mesh.edges()) EXPECT_FALSE(mesh.is_boundary(eh)) << "edge " << eh.idx();
  // Same triangles in the same order and winding, less those whose corners were welded together
  // (a face may start at any of its corners). OpenMesh's OBJ writer goes through single precision
  // (and 9 decimals): positions agree to float rounding, 2^-23 relative, plus the last decimal.
  std::size_t k = 0;
  for (const auto fh : mesh.faces()) {
    std::vector<Point> got;
    for (const auto v : fh.vertices()) {
      const auto& y = mesh.point(v);
      got.push_back(Point(y[0], y[1], y[2]));
      const auto& n = mesh.normal(v);
      EXPECT_NEAR(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-6);
    }
    ASSERT_EQ(got.size(), 3u);
    const auto corners = [&](std::size_t t) {
      return std::vector<Point>{sf.points[sf.triangles[t][0]], sf.points[sf.triangles[t][1]],
                                sf.points[sf.triangles[t][2]]};
    };
    while (k < sf.triangles.size()) {
      const auto c = corners(k);
      if (!same(c[0], c[1]) && !same(c[1], c[2]) && !same(c[0], c[2])) break;
      ++k;
    }
    ASSERT_LT(k, sf.triangles.size());
    const auto want = corners(k++);
    bool match = false;
    for (int r = 0; r < 3; ++r)
      match = match || (same(got[0], want[r]) && same(got[1], want[(r + 1) % 3]) &&
                        same(got[2], want[(r + 2) % 3]));
    EXPECT_TRUE(match) << "face " << fh.idx();
  }
}

TEST(Outputs, ObjKeepsEveryTriangleOfAPinchedSurface) {
  // Around the pinch the dropped slivers leave vertices whose triangles meet only at that vertex;
  // the half-edge mesh must still take every triangle.
  const fs::path dir = folder(), path = dir / "pinched.obj";
  const BSplineSolid s = spindle(true);
  auto o = options();
  o.resolution = std::array<int, 3>{3, 12, 9};  // w = 4/8 is sampled: the pinch itself
  bsolid::io::write_output(path, s, o);
  const auto sf = bsolid::tessellate_surface(s, *o.resolution);
  // The rim: 12 x 8 quads, less one sliver on each side of the pinch per sample around.
  ASSERT_EQ(sf.faces[1].triangle_count, 2u * 12 * 8 - 2 * 12);
  ObjMesh mesh;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, path.string()));
  EXPECT_EQ(mesh.n_faces(), sf.triangles.size());
  // At least one vertex per distinct point (counted here pairwise, 1e-6 of the size); more only
  // if corners had to be split.
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < sf.points.size(); ++i) {
    bool seen = false;
    for (std::size_t j = 0; j < i && !seen; ++j)
      seen = glm::length(sf.points[i] - sf.points[j]) <= 1e-6 * s.model_size();
    distinct += !seen;
  }
  EXPECT_GE(mesh.n_vertices(), distinct);
}

TEST(Outputs, LatticeReadsBackWithVtk) {
  const fs::path dir = folder(), path = dir / "lattice.vts";
  const BSplineSolid s = spindle();
  bsolid::io::write_output(path, s, options());
  EXPECT_EQ(listing(dir), std::vector<std::string>{"lattice.vts"});
  expect_binary_compressed(path);

  vtkNew<vtkXMLStructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkStructuredGrid* g = reader->GetOutput();
  int dims[3];
  g->GetDimensions(dims);
  // Distinct control points: the closed v direction's wrapped copies are not repeated.
  EXPECT_EQ(dims[0], s.distinct(0));
  EXPECT_EQ(dims[1], s.distinct(1));
  EXPECT_EQ(dims[2], s.distinct(2));
  std::vector<Point> q, ijk;
  for (int k = 0; k < s.distinct(2); ++k)
    for (int j = 0; j < s.distinct(1); ++j)
      for (int i = 0; i < s.distinct(0); ++i) {
        q.push_back(s.control_point(i, j, k));
        ijk.push_back(Point(i, j, k));
      }
  expect_points(g->GetPoints(), q);
  vtkDataArray* index = g->GetPointData()->GetArray("ControlIndex");
  ASSERT_NE(index, nullptr);
  ASSERT_EQ(index->GetNumberOfComponents(), 3);
  ASSERT_EQ(index->GetNumberOfTuples(), static_cast<vtkIdType>(ijk.size()));
  for (std::size_t n = 0; n < ijk.size(); ++n)
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(index->GetComponent(static_cast<vtkIdType>(n), c), ijk[n][c]);
  EXPECT_EQ(field_string(g, "Units"), "mm");
  EXPECT_EQ(field_string(g, "Name"), "spindle");
}

TEST(Outputs, SolidFileReadsBack) {
  const fs::path dir = folder(), path = dir / "solid.json";
  const BSplineSolid s = spindle();
  bsolid::io::write_output(path, s, options());
  EXPECT_EQ(listing(dir), std::vector<std::string>{"solid.json"});
  const auto f = bsolid::io::read_solid_file(path);
  EXPECT_EQ(f.units, "mm");
  EXPECT_EQ(f.name, "spindle");
  ASSERT_EQ(f.solid.control_points().size(), s.control_points().size());
  // JSON text: the file's own round trip, allowed 1e-12 model sizes (17 digits are exact).
  for (std::size_t n = 0; n < s.control_points().size(); ++n)
    EXPECT_LE(glm::length(f.solid.control_points()[n] - s.control_points()[n]),
              1e-12 * s.model_size());
}

TEST(Outputs, UnknownExtensionThrowsAndCreatesNothing) {
  const fs::path dir = folder();
  EXPECT_THROW(bsolid::io::write_output(dir / "mesh.stl", spindle(), options()), bsolid::Error);
  EXPECT_THROW(bsolid::io::write_output(dir / "mesh", spindle(), options()), bsolid::Error);
  EXPECT_TRUE(listing(dir).empty());
}

// The table of formats is what --help, output_kind and the checks see: every extension listed
// once, each format described, and the refusal of an unknown one naming them all.
TEST(Outputs, TheTableOfFormatsIsWhatTheChecksKnow) {
  const auto formats = bsolid::io::output_formats();
  const auto extensions = bsolid::io::output_extensions();
  EXPECT_EQ(extensions,
            (std::vector<std::string>{".vtu", ".bezier.vtu", ".vtp", ".obj", ".vts", ".json"}));
  std::vector<std::string> listed;
  for (const auto& f : formats) {
    ASSERT_FALSE(f.extensions.empty());
    EXPECT_FALSE(f.description.empty()) << f.extensions.front();
    for (const auto& e : f.extensions) {
      listed.push_back(e);
      EXPECT_EQ(bsolid::io::output_kind("x" + e), f.extensions.front());
    }
    // The sampled formats are the meshes of --resolution; a .vts holds one region.
    const std::string name = f.extensions.front();
    EXPECT_EQ(f.sampled, name == ".vtu" || name == ".vtp" || name == ".obj") << name;
    EXPECT_EQ(f.max_regions, name == ".vts" ? 1u : 0u) << name;
  }
  EXPECT_EQ(listed, extensions);
  try {
    bsolid::io::output_kind("mesh.stl");
    ADD_FAILURE() << "a .stl output was accepted";
  } catch (const bsolid::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "mesh.stl: unknown output extension \".stl\" (use .vtu, .bezier.vtu, .vtp, .obj, "
              ".vts or .json)");
  }
}

TEST(Outputs, FailedWriteLeavesNoFileAndNoTemporary) {
  const fs::path dir = folder();
  // The target's name fits (254 characters) but its temporary's cannot (at least 259 > 255), so
  // each writer's own open fails, whoever runs the test (root ignores read-only folders).
  const std::string stem(250, 'm');
  for (const char* ext : {".vtu", ".vtp", ".obj", ".vts"}) {
    const fs::path target = dir / (stem + ext);
    try {
      bsolid::io::write_output(target, spindle(), options());
      ADD_FAILURE() << ext << ": the write did not fail";
    } catch (const bsolid::Error& e) {
      EXPECT_NE(std::string(e.what()).find(stem), std::string::npos) << e.what();
    }
    EXPECT_TRUE(listing(dir).empty()) << ext;
  }
}

TEST(Outputs, FailedWriteKeepsAnExistingTarget) {
  const fs::path dir = folder(), target = dir / "mesh.vtu";
  std::ofstream(target) << "old";
  auto o = options();
  o.resolution = std::array<int, 3>{4, 2, 7};  // two samples around a closed direction: refused
  try {
    bsolid::io::write_output(target, spindle(), o);
    ADD_FAILURE() << "the write did not fail";
  } catch (const bsolid::Error& e) {
    EXPECT_NE(std::string(e.what()).find("closed"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_text(target), "old");
  EXPECT_EQ(listing(dir), std::vector<std::string>{"mesh.vtu"});
}

// ---- several regions (a fibre-set muscle): every output carries them all ----

bsolid::io::Regions two_regions() {
  // The spindle and a shifted, pinched copy: different shapes, different mesh sizes.
  BSplineSolid b = spindle(true);
  std::vector<Point> q = b.control_points();
  for (auto& p : q) p += Point(30, 0, 0);
  return {{"posterior", spindle()}, {"marginal", BSplineSolid(b.knot_vectors(), q)}};
}

std::string field_value(vtkDataObject* data, const char* name, vtkIdType i) {
  const auto v = text_field(data, name);
  return static_cast<vtkIdType>(v.size()) > i ? v[i] : std::string("<missing>");
}

TEST(Outputs, SeveralRegionsInOneVolumeMesh) {
  const fs::path dir = folder(), path = dir / "muscle.vtu";
  const auto regions = two_regions();
  const auto o = options();
  bsolid::io::write_outputs({path}, regions, o);
  EXPECT_EQ(listing(dir), std::vector<std::string>{"muscle.vtu"});
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkUnstructuredGrid* g = reader->GetOutput();
  // Region after region: each one's tessellation, its cells offset by the points before it.
  std::vector<Point> points;
  std::vector<bsolid::MaterialCoords> material;
  std::vector<std::array<std::size_t, 8>> cells;
  std::vector<int> region;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const auto m = bsolid::tessellate_volume(regions[r].solid, *o.resolution);
    const std::size_t offset = points.size();
    points.insert(points.end(), m.points.begin(), m.points.end());
    material.insert(material.end(), m.material.begin(), m.material.end());
    for (auto c : m.cells) {
      for (auto& id : c) id += offset;
      cells.push_back(c);
      region.push_back(static_cast<int>(r));
    }
  }
  expect_points(g->GetPoints(), points);
  expect_array(g->GetPointData()->GetArray("MaterialCoordinates"), 3, material);
  ASSERT_EQ(g->GetNumberOfCells(), static_cast<vtkIdType>(cells.size()));
  vtkNew<vtkIdList> ids;
  vtkDataArray* reg = g->GetCellData()->GetArray("Region");
  ASSERT_NE(reg, nullptr);
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c) {
    g->GetCellPoints(c, ids);
    for (int k = 0; k < 8; ++k) ASSERT_EQ(ids->GetId(k), static_cast<vtkIdType>(cells[c][k]));
    ASSERT_EQ(reg->GetTuple1(c), region[c]) << c;
  }
  EXPECT_EQ(field_value(g, "RegionNames", 0), "posterior");
  EXPECT_EQ(field_value(g, "RegionNames", 1), "marginal");
  EXPECT_EQ(field_string(g, "Name"), "spindle");
}

TEST(Outputs, SeveralRegionsInOneSurfaceAndObj) {
  const fs::path dir = folder(), vtp = dir / "muscle.vtp", obj = dir / "muscle.obj";
  const auto regions = two_regions();
  const auto o = options();
  bsolid::io::write_outputs({vtp, obj}, regions, o);
  std::size_t triangles = 0, points = 0;
  std::vector<std::size_t> per_region;
  for (const auto& r : regions) {
    const auto sf = bsolid::with_texture_coordinates(
        r.solid, bsolid::tessellate_surface(r.solid, *o.resolution));
    per_region.push_back(sf.triangles.size());
    triangles += sf.triangles.size();
    points += sf.points.size();
  }
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(vtp.c_str());
  reader->Update();
  vtkPolyData* p = reader->GetOutput();
  ASSERT_EQ(p->GetNumberOfPolys(), static_cast<vtkIdType>(triangles));
  ASSERT_EQ(p->GetNumberOfPoints(), static_cast<vtkIdType>(points));
  vtkDataArray* reg = p->GetCellData()->GetArray("Region");
  ASSERT_NE(reg, nullptr);
  for (vtkIdType c = 0; c < p->GetNumberOfCells(); ++c)
    ASSERT_EQ(reg->GetTuple1(c), c < static_cast<vtkIdType>(per_region[0]) ? 0 : 1) << c;
  EXPECT_EQ(field_value(p, "RegionNames", 1), "marginal");
  // The .obj: every region's triangles, read back by OpenMesh, and one group line per region
  // before its first face.
  ObjMesh mesh;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, obj.string()));
  EXPECT_EQ(mesh.n_faces(), triangles);
  std::istringstream text(read_text(obj));
  std::string line;
  std::vector<std::string> groups;
  std::vector<std::size_t> faces_before;
  std::size_t faces = 0;
  while (std::getline(text, line)) {
    if (line.rfind("g ", 0) == 0) groups.push_back(line.substr(2)), faces_before.push_back(faces);
    if (line.rfind("f ", 0) == 0) ++faces;
  }
  EXPECT_EQ(groups, (std::vector<std::string>{"posterior", "marginal"}));
  EXPECT_EQ(faces_before, (std::vector<std::size_t>{0, per_region[0]}));
}

TEST(Outputs, SingleRegionMeshesCarryAZeroRegion) {
  const fs::path dir = folder(), path = dir / "one.vtu";
  bsolid::io::write_output(path, spindle(), options());
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkDataArray* reg = reader->GetOutput()->GetCellData()->GetArray("Region");
  ASSERT_NE(reg, nullptr);
  double range[2];
  reg->GetRange(range);
  EXPECT_EQ(range[0], 0.0);
  EXPECT_EQ(range[1], 0.0);
  // No region names for the one unnamed solid.
  EXPECT_EQ(reader->GetOutput()->GetFieldData()->GetAbstractArray("RegionNames"), nullptr);
}

TEST(Outputs, SeveralRegionsInTheSolidFile) {
  const fs::path dir = folder(), path = dir / "muscle.json";
  const auto regions = two_regions();
  bsolid::io::write_outputs({path}, regions, options());
  const auto f = bsolid::io::read_solids(path);
  ASSERT_EQ(f.regions.size(), 2u);
  EXPECT_EQ(f.name, "spindle");
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(f.regions[r].name, regions[r].name);
    EXPECT_EQ(f.regions[r].solid.control_points(), regions[r].solid.control_points());  // %.17g
  }
}

TEST(Outputs, ALatticeFileTakesOneRegion) {
  const fs::path dir = folder();
  try {
    bsolid::io::write_outputs({dir / "a.json", dir / "a.vts"}, two_regions(), options());
    ADD_FAILURE() << "a .vts of two regions was written";
  } catch (const bsolid::Error& e) {
    EXPECT_NE(std::string(e.what()).find("a.vts"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2 regions"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(listing(dir).empty());  // the .json was not written either
}

}  // namespace
