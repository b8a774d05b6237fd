// Bone meshes (bsolid/io/bone_mesh.hpp): every format reads the same mesh, closest points agree
// with a brute-force search over all triangles, a ray pick agrees with a depth buffer rasterised
// here and unprojected by picking.hpp (Sect. 6.2: within the depth buffer's precision, misses at
// depth 1), bad files are DataErrors, and the real OpenSim bones read as the manifolds they are.
#include <bsolid/errors.hpp>
#include <bsolid/io/bone_mesh.hpp>
#include <bsolid/picking.hpp>

#include <gtest/gtest.h>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>

#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <sys/stat.h>

namespace fs = std::filesystem;
using namespace bsolid;

namespace {

fs::path tmp_dir() {
  const fs::path d = fs::path(BSOLID_TEST_TMP) / "bone_mesh";
  fs::create_directories(d);
  return d;
}

const fs::path kBones = fs::path(BSOLID_SHARED_DATA) / "opensim-bones";

// An icosphere of radius r about c: the icosahedron subdivided `levels` times, outward facing.
io::BoneMesh icosphere(double r, Point c, int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Point> v{{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                       {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f{{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (Point& p : v) p = glm::normalize(p);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    const auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(glm::normalize(v[a] + v[b]));
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& [a, b, cc] : f) {
      const int ab = midpoint(a, b), bc = midpoint(b, cc), ca = midpoint(cc, a);
      g.push_back({a, ab, ca});
      g.push_back({b, bc, ab});
      g.push_back({cc, ca, bc});
      g.push_back({ab, bc, ca});
    }
    f = std::move(g);
  }
  io::BoneMesh m;
  for (const Point& p : v) m.vertices.push_back(c + r * p);
  m.triangles = f;
  return m;
}

void write_obj(const fs::path& p, const io::BoneMesh& m) {
  std::ofstream o(p);
  o.precision(17);
  for (const Point& x : m.vertices) o << "v " << x.x << ' ' << x.y << ' ' << x.z << '\n';
  for (const auto& t : m.triangles)
    o << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
}
void write_off(const fs::path& p, const io::BoneMesh& m) {
  std::ofstream o(p);
  o.precision(17);
  o << "OFF\n" << m.vertices.size() << ' ' << m.triangles.size() << " 0\n";
  for (const Point& x : m.vertices) o << x.x << ' ' << x.y << ' ' << x.z << '\n';
  for (const auto& t : m.triangles) o << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
}
void write_ply(const fs::path& p, const io::BoneMesh& m) {
  std::ofstream o(p);
  o.precision(17);
  o << "ply\nformat ascii 1.0\nelement vertex " << m.vertices.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << m.triangles.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Point& x : m.vertices) o << x.x << ' ' << x.y << ' ' << x.z << '\n';
  for (const auto& t : m.triangles) o << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
}
void write_stl(const fs::path& p, const io::BoneMesh& m) {
  std::ofstream o(p);
  o.precision(17);
  o << "solid test\n";
  for (const auto& t : m.triangles) {
    const Vector n = glm::normalize(
        glm::cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
    o << "facet normal " << n.x << ' ' << n.y << ' ' << n.z << "\nouter loop\n";
    for (int k : t)
      o << "vertex " << m.vertices[k].x << ' ' << m.vertices[k].y << ' ' << m.vertices[k].z << '\n';
    o << "endloop\nendfacet\n";
  }
  o << "endsolid test\n";
}
void write_vtp(const fs::path& p, const io::BoneMesh& m) {
  vtkNew<vtkPoints> pts;
  for (const Point& x : m.vertices) pts->InsertNextPoint(x.x, x.y, x.z);
  vtkNew<vtkCellArray> polys;
  for (const auto& t : m.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    polys->InsertNextCell(3, ids);
  }
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(pts);
  pd->SetPolys(polys);
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetFileName(p.string().c_str());
  w->SetInputData(pd);
  w->SetDataModeToAscii();
  ASSERT_EQ(w->Write(), 1);
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5): the
// independent reference for BoneSet::closest.
Point closest_on_triangle(const Point& p, const Point& a, const Point& b, const Point& c) {
  const Vector ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vector cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double den = 1 / (va + vb + vc);
  return a + ab * (vb * den) + ac * (vc * den);
}

double brute_distance(const io::BoneMesh& m, const Point& p) {
  double best = INFINITY;
  for (const auto& t : m.triangles)
    best = std::min(best, glm::length(p - closest_on_triangle(p, m.vertices[t[0]], m.vertices[t[1]],
                                                              m.vertices[t[2]])));
  return best;
}

// A depth buffer as OpenGL fills it: each triangle's window-space vertices, pixel centres inside
// it (edge functions), depth interpolated affinely in window space (exact for a planar triangle
// under perspective, since window depth is an affine function of window x, y on it).
std::vector<double> rasterise_depth(const io::BoneMesh& m, const Camera& cam, int W, int H) {
  std::vector<double> depth(static_cast<std::size_t>(W) * H, 1.0);
  for (const auto& t : m.triangles) {
    glm::dvec3 w[3];
    for (int k = 0; k < 3; ++k) w[k] = project_point(m.vertices[t[k]], cam);
    const double area =
        (w[1].x - w[0].x) * (w[2].y - w[0].y) - (w[2].x - w[0].x) * (w[1].y - w[0].y);
    if (area == 0) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({w[0].x, w[1].x, w[2].x}))));
    const int x1 = std::min(W - 1, static_cast<int>(std::ceil(std::max({w[0].x, w[1].x, w[2].x}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({w[0].y, w[1].y, w[2].y}))));
    const int y1 = std::min(H - 1, static_cast<int>(std::ceil(std::max({w[0].y, w[1].y, w[2].y}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        double l[3];
        for (int k = 0; k < 3; ++k) {
          const glm::dvec3 &a = w[(k + 1) % 3], &b = w[(k + 2) % 3];
          l[k] = ((b.x - a.x) * (py - a.y) - (px - a.x) * (b.y - a.y)) / area;
        }
        if (l[0] < 0 || l[1] < 0 || l[2] < 0) continue;
        const double z = l[0] * w[0].z + l[1] * w[1].z + l[2] * w[2].z;
        double& d = depth[static_cast<std::size_t>(y) * W + x];
        if (z >= 0 && z < d) d = z;
      }
  }
  return depth;
}

struct PickStats {
  int hits = 0, misses = 0, disagree = 0;
  double worst_ratio = 0, worst_error = 0, worst_precision = 0;
};

// Every pixel: the ray pick (CGAL) against the unprojected rasterised depth at `bits` bits.
PickStats compare_picks(const io::BoneSet& bones, const io::BoneMesh& m, const Camera& cam,
                        int bits) {
  const int W = static_cast<int>(cam.viewport[2]), H = static_cast<int>(cam.viewport[3]);
  const std::vector<double> depth = rasterise_depth(m, cam, W, H);
  PickStats s;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const glm::dvec2 pixel(x + 0.5, y + 0.5);
      const double z = depth[static_cast<std::size_t>(y) * W + x];
      const double stored = z < 1 ? quantize_depth(z, bits) : 1.0;
      const auto picked = unproject_depth(glm::dvec3(pixel, stored), cam);
      const auto hit = bones.intersect(pick_ray(pixel, cam));
      if (picked.has_value() != hit.has_value()) {
        ++s.disagree;  // a pixel centre on a silhouette edge: coverage and the ray differ by
                       // rounding
        continue;
      }
      if (!hit) {
        ++s.misses;
        continue;
      }
      ++s.hits;
      const double err = glm::length(*picked - hit->point);
      const double prec = depth_precision(glm::dvec3(pixel, stored), bits, cam);
      s.worst_error = std::max(s.worst_error, err);
      s.worst_precision = std::max(s.worst_precision, prec);
      s.worst_ratio = std::max(s.worst_ratio, err / prec);
    }
  return s;
}

Camera look_at(const io::BoneMesh& m, const Point& eye_offset, int W, int H) {
  Point lo(INFINITY), hi(-INFINITY);
  for (const Point& p : m.vertices) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const Point centre = 0.5 * (lo + hi);
  Camera c;
  c.model_view = glm::lookAt(centre + eye_offset, centre, glm::dvec3(0, 1, 0));
  const auto [near, far] = clip_planes_around(c.model_view, lo, hi);
  c.projection = glm::perspective(glm::radians(35.0), double(W) / H, near, far);
  c.viewport = glm::dvec4(0, 0, W, H);
  return c;
}

void check_picks(const io::BoneMesh& m, const Point& eye_offset, const char* what) {
  const io::BoneSet bones({m});
  const Camera cam = look_at(m, eye_offset, 160, 120);
  for (int bits : {16, 24}) {
    const PickStats s = compare_picks(bones, m, cam, bits);
    std::printf(
        "%s, %d-bit depth: %d hits, %d misses, %d silhouette disagreements; worst "
        "unprojection error %.3g mm, precision %.3g mm, ratio %.3f\n",
        what, bits, s.hits, s.misses, s.disagree, s.worst_error, s.worst_precision, s.worst_ratio);
    EXPECT_GT(s.hits, 1000);
    EXPECT_GT(s.misses, 1000);
    // Pixel centres exactly on an edge between covered and empty: a handful at most.
    EXPECT_LE(s.disagree, 5);
    // The rasterised depth is the plane's exact depth at the pixel centre, rounded to the
    // buffer: the unprojection is within half a code step, plus double rounding (1e-6).
    EXPECT_LE(s.worst_ratio, 1 + 1e-6);
  }
}

io::BoneMesh read_back(const fs::path& p) {
  return io::read_bone_mesh(p);
}

template <class F>
void expect_data_error(F&& f, const std::string& file_words, const std::string& words) {
  try {
    f();
    ADD_FAILURE() << "no DataError (" << words << ")";
  } catch (const DataError& e) {
    EXPECT_NE(e.file().find(file_words), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(BoneMesh, EveryFormatReadsTheSameMesh) {
  const io::BoneMesh m = icosphere(20, {5, -3, 8}, 2);
  const fs::path d = tmp_dir();
  write_obj(d / "s.obj", m);
  write_off(d / "s.off", m);
  write_ply(d / "s.ply", m);
  write_stl(d / "s.stl", m);
  write_vtp(d / "s.vtp", m);
  for (const char* name : {"s.obj", "s.off", "s.ply", "s.stl", "s.vtp"}) {
    const io::BoneMesh r = read_back(d / name);
    EXPECT_EQ(r.triangles.size(), m.triangles.size()) << name;
    EXPECT_EQ(r.boundary_edges, 0) << name;
    EXPECT_EQ(r.dropped_degenerate, 0) << name;
    // STL has no shared vertices: OpenMesh merges equal positions, so the count is the same.
    EXPECT_EQ(r.vertices.size(), m.vertices.size()) << name;
    // The same surface: every vertex of the original on the read mesh. PLY is declared float
    // here (and OpenMesh reads OBJ, OFF and STL coordinates as float): 20 mm * 6e-8 ~ 1e-6.
    const io::BoneSet s({r});
    double worst = 0;
    for (const Point& p : m.vertices) worst = std::max(worst, s.closest(p).distance);
    EXPECT_LT(worst, 1e-5) << name;
  }
  EXPECT_EQ(io::read_bone_mesh(d / "s.obj", 2.0).vertices[0],
            2.0 * read_back(d / "s.obj").vertices[0]);
}

TEST(BoneMesh, ClosestPointMatchesBruteForce) {
  // Two spheres in one set: the closest point is on the nearer, at the brute-force distance
  // (both exact to rounding: 1e-9 mm).
  const io::BoneMesh a = icosphere(20, {0, 0, 0}, 2), b = icosphere(10, {60, 0, 0}, 2);
  const io::BoneSet s({a, b});
  std::uint32_t seed = 12345;
  const auto rnd = [&] {
    seed = seed * 1664525u + 1013904223u;
    return (seed >> 8) / double(1 << 24);
  };
  for (int k = 0; k < 200; ++k) {
    const Point p(-40 + 120 * rnd(), -40 + 80 * rnd(), -40 + 80 * rnd());
    const io::SurfacePoint c = s.closest(p);
    const double da = brute_distance(a, p), db = brute_distance(b, p);
    EXPECT_NEAR(c.distance, std::min(da, db), 1e-9);
    EXPECT_EQ(c.mesh, da <= db ? 0 : 1);
    EXPECT_NEAR(glm::length(c.point - p), c.distance, 1e-9);
  }
}

TEST(BoneMesh, RayPickAgreesWithTheUnprojectedDepthBuffer) {
  check_picks(icosphere(20, {5, -3, 8}, 3), Point(30, 20, 90), "icosphere");
}

TEST(BoneMesh, RayPickMissesAndHits) {
  const io::BoneSet s({icosphere(20, {0, 0, 0}, 3)});
  const auto hit = s.intersect(Ray{{0, 0, 100}, {0, 0, -1}});
  ASSERT_TRUE(hit);
  // The icosphere's vertex (0, 0, 20) is not one; the face there is within the chord sag
  // 20 (1 - cos(edge / 2)) of the sphere (~0.3 mm at 3 levels).
  EXPECT_NEAR(hit->point.z, 20, 0.5);
  EXPECT_NEAR(hit->distance, 100 - hit->point.z, 1e-12);
  EXPECT_FALSE(s.intersect(Ray{{0, 30, 100}, {0, 0, -1}}));
  EXPECT_FALSE(s.intersect(Ray{{0, 0, 100}, {0, 0, 1}}));  // pointing away
  EXPECT_FALSE(io::BoneSet().intersect(Ray{{0, 0, 100}, {0, 0, -1}}));
}

TEST(BoneMesh, BadFiles) {
  const fs::path d = tmp_dir();
  expect_data_error([&] { io::read_bone_mesh(d / "missing.obj"); }, "missing.obj", "no such file");
  std::ofstream(d / "bone.xyz") << "1 2 3\n";
  expect_data_error([&] { io::read_bone_mesh(d / "bone.xyz"); }, "bone.xyz",
                    "unknown bone mesh format");
  std::ofstream(d / "garbage.obj") << "this is not a mesh\n";
  expect_data_error([&] { io::read_bone_mesh(d / "garbage.obj"); }, "garbage.obj",
                    "line 1: \"this\" is not an OBJ statement");
  std::ofstream(d / "garbage.vtp") << "<VTKFile type=\"PolyData\"> not xml at all";
  expect_data_error([&] { io::read_bone_mesh(d / "garbage.vtp"); }, "garbage.vtp", "VTK");
  std::ofstream(d / "binary.stl") << "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n";
  expect_data_error([&] { io::read_bone_mesh(d / "binary.stl"); }, "binary.stl", "");
  // Three triangles on one edge (a "book" with three pages).
  std::ofstream(d / "book.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
                                   "f 1 2 3\nf 2 1 4\nf 1 2 5\n";
  expect_data_error([&] { io::read_bone_mesh(d / "book.obj"); }, "book.obj",
                    "edge between vertices 0 and 1 (0-based) lies on 3 triangles");
  // Two tetrahedra touching at one vertex: every edge is fine, the vertex is not.
  std::ofstream(d / "bowtie.off")
      << "OFF\n7 8 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n-1 0 0\n0 -1 0\n0 0 -1\n"
         "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
         "3 0 4 5\n3 0 6 4\n3 0 5 6\n3 4 6 5\n";
  expect_data_error([&] { io::read_bone_mesh(d / "bowtie.off"); }, "bowtie.off",
                    "2 separate fans of triangles meet at vertex 0");
  std::ofstream(d / "nan.obj") << "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n";
  expect_data_error([&] { io::read_bone_mesh(d / "nan.obj"); }, "nan.obj", "");
  expect_data_error([&] { io::read_bone_mesh(d / "book.obj", -1); }, "book.obj", "scale");
}

// `text` with its first `from` replaced by `to`, written to d / name.
fs::path spoil(const fs::path& good, const std::string& name, const std::string& from,
               const std::string& to) {
  std::ifstream in(good, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const fs::path out = good.parent_path() / name;
  std::ofstream(out, std::ios::binary) << text;
  return out;
}

// Garbage lines and tokens, and header counts one more or one fewer than the data: OpenMesh
// skipped or zeroed them and a mesh was drawn. Each is refused naming the line or the element.
TEST(BoneMesh, GarbageAndCountsThatDisagreeWithTheData) {
  const io::BoneMesh m = icosphere(20, {5, -3, 8}, 1);  // 42 vertices, 80 faces
  const fs::path d = tmp_dir();
  write_obj(d / "good.obj", m);
  write_stl(d / "good.stl", m);
  write_ply(d / "good.ply", m);
  const std::string nv = std::to_string(m.vertices.size()), nf = std::to_string(m.triangles.size());
  const auto refused = [&](const fs::path& p, const std::string& words) {
    expect_data_error([&] { io::read_bone_mesh(p); }, p.filename().string(), words);
  };
  std::ofstream(d / "good.obj", std::ios::app) << "g part\ns off\n# a comment\n";
  EXPECT_EQ(io::read_bone_mesh(d / "good.obj").triangles.size(), m.triangles.size());
  refused(spoil(d / "good.obj", "line.obj", "f ", "hello world\nf "),
          "line " + std::to_string(m.vertices.size() + 1) + ": \"hello\" is not an OBJ statement");
  refused(spoil(d / "good.obj", "token.obj", "v ", "v 1 x "), "\"x\" is not a finite number");
  refused(spoil(d / "good.obj", "short.obj", "v ", "v 1\nv "),
          "line 1: \"v\" takes 3 to 7 numbers");
  refused(spoil(d / "good.stl", "token.stl", "vertex ", "vertex 1 garbage "),
          "line 4: \"vertex 1 garbage ");
  refused(spoil(d / "good.stl", "token.stl", "vertex ", "vertex 1 garbage "),
          "is not a valid ASCII STL line here (expected vertex x y z)");
  refused(spoil(d / "good.stl", "line.stl", "endloop", "endloop\nrubbish"),
          "line 8: \"rubbish\" is not a valid ASCII STL line here (expected endfacet)");
  refused(spoil(d / "good.stl", "end.stl", "endsolid test\n", ""), "ends inside a solid");
  // PLY: one more vertex than the data reads the first face line as a vertex; one more face
  // than the data runs out; one fewer leaves data over; a garbage token.
  const std::string lines = std::to_string(10 + m.vertices.size());  // 9 header lines, vertices
  refused(spoil(d / "good.ply", "vertex+1.ply", "element vertex " + nv,
                "element vertex " + std::to_string(m.vertices.size() + 1)),
          "line " + lines + ": vertex " + nv + " of the " + std::to_string(m.vertices.size() + 1) +
              " the header declares: 4 values, its properties need 3");
  refused(spoil(d / "good.ply", "face+1.ply", "element face " + nf,
                "element face " + std::to_string(m.triangles.size() + 1)),
          "the data ends after " + nf + " of the " + std::to_string(m.triangles.size() + 1) +
              " face elements the header declares");
  refused(spoil(d / "good.ply", "face-1.ply", "element face " + nf,
                "element face " + std::to_string(m.triangles.size() - 1)),
          "data after the last element the header declares");
  refused(spoil(d / "good.ply", "token.ply", "end_header\n", "end_header\n1 2e ")
              .replace_extension(".ply"),
          "\"2e\" is not a finite number");
  // Binary PLY: the same walk over the bytes; a good one reads, one more vertex is refused.
  const auto binary_ply = [&](const fs::path& p, std::size_t vertices) {
    std::ofstream o(p, std::ios::binary);
    o << "ply\nformat binary_little_endian 1.0\nelement vertex " << vertices
      << "\nproperty double x\nproperty double y\nproperty double z\nelement face "
      << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const Point& x : m.vertices) o.write(reinterpret_cast<const char*>(&x), sizeof x);
    for (const auto& t : m.triangles) {
      o.put(3);
      for (int k : t) o.write(reinterpret_cast<const char*>(&k), sizeof k);
    }
  };
  binary_ply(d / "binary.ply", m.vertices.size());
  EXPECT_EQ(io::read_bone_mesh(d / "binary.ply").triangles.size(), m.triangles.size());
  binary_ply(d / "binary+1.ply", m.vertices.size() + 1);
  refused(d / "binary+1.ply", "the header declares has a list of 0 vertex indices");
  std::ofstream(d / "binary.ply", std::ios::app | std::ios::binary) << "xx";
  refused(d / "binary.ply", "2 bytes after the last element the header declares");
}

// Not a regular file: refused by its kind before a byte is read; a file past the size limit
// names the limit and the variable that raises it.
TEST(BoneMesh, NotARegularFileOrTooLarge) {
  const fs::path d = tmp_dir();
  fs::create_directories(d / "folder.stl");
  expect_data_error([&] { io::read_bone_mesh(d / "folder.stl"); }, "folder.stl",
                    "not a regular file (a directory)");
  fs::remove(d / "pipe.obj");
  ASSERT_EQ(mkfifo((d / "pipe.obj").c_str(), 0600), 0);
  expect_data_error([&] { io::read_bone_mesh(d / "pipe.obj"); }, "pipe.obj",
                    "not a regular file (a FIFO or pipe)");
  fs::remove(d / "pipe.obj");
  expect_data_error([&] { io::read_bone_mesh("/dev/zero"); }, "/dev/zero",
                    "not a regular file (a character device)");
  write_obj(d / "limit.obj", icosphere(20, {0, 0, 0}, 1));
  setenv("BSOLID_MAX_INPUT_BYTES", "100", 1);
  expect_data_error([&] { io::read_bone_mesh(d / "limit.obj"); }, "limit.obj",
                    "bytes in one input file exceed the limit of 100 (set BSOLID_MAX_INPUT_BYTES "
                    "to raise it)");
  unsetenv("BSOLID_MAX_INPUT_BYTES");
}

TEST(BoneMesh, OpenSimBones) {
  if (!fs::exists(kBones)) GTEST_SKIP() << kBones << " absent";
  for (const char* name : {"tibia.obj", "fibula.obj", "talus.obj", "foot.obj"}) {
    const io::BoneMesh m = io::read_bone_mesh(kBones / name);
    EXPECT_GT(m.triangles.size(), 100u) << name;
    EXPECT_EQ(m.dropped_degenerate, 0) << name;
  }
  // The OpenSim original is in metres and in the tibia's own frame, which is the posed frame of
  // tibia.obj: scaled by 1000 it is the same mesh (the OBJ has 4 decimals: 5e-5 mm).
  const io::BoneMesh vtp = io::read_bone_mesh(kBones / "tibia_r.vtp", 1000);
  const io::BoneMesh obj = io::read_bone_mesh(kBones / "tibia.obj");
  ASSERT_EQ(vtp.vertices.size(), obj.vertices.size());
  ASSERT_EQ(vtp.triangles.size(), obj.triangles.size());
  double worst = 0;
  for (std::size_t i = 0; i < obj.vertices.size(); ++i)
    worst = std::max(worst, glm::length(vtp.vertices[i] - obj.vertices[i]));
  EXPECT_LT(worst, 1e-3);
  check_picks(obj, Point(-250, 40, 80), "OpenSim tibia");
}

}  // namespace
