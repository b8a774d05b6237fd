// The "profiles" input of bsfit (src/io/inputs/profiles.cpp): fits through the profile CVSF with
// the boundary properties intact, snapping onto bone meshes by the distances the summary reports,
// every bad input a DataError naming the file and JSON path, the bundled example fold-free, and
// (when ../shared/data is present) a soleus sketched from the OpenSim tibia to the calcaneus that
// snaps to the bones and has det J > 0 everywhere.
#include <bsolid/errors.hpp>
#include <bsolid/io/bone_mesh.hpp>
#include <bsolid/io/fit_input.hpp>
#include <bsolid/measures.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using namespace bsolid;
using nlohmann::json;

namespace {

constexpr double pi = std::numbers::pi;
const fs::path kBones = fs::path(BSOLID_SHARED_DATA) / "opensim-bones";

fs::path tmp_dir() {
  const fs::path d = fs::path(BSOLID_TEST_TMP) / "profiles_input";
  fs::create_directories(d);
  return d;
}

fs::path write(const json& j, const std::string& name = "profiles.json") {
  const fs::path p = tmp_dir() / name;
  std::ofstream(p) << j.dump(1);
  return p;
}

json pt(const Point& p) {
  return json::array({p.x, p.y, p.z});
}

// A circle of m points of radius r about c, in the plane perpendicular to n.
json circle(Point c, Vector n, double r, int m, double start = 0) {
  n = glm::normalize(n);
  const Vector a =
      glm::normalize(glm::cross(n, std::abs(n.x) < 0.9 ? Vector(1, 0, 0) : Vector(0, 1, 0)));
  const Vector b = glm::cross(n, a);
  json out = json::array();
  for (int j = 0; j < m; ++j) {
    const double t = start + 2 * pi * j / m;
    out.push_back(pt(c + r * (std::cos(t) * a + std::sin(t) * b)));
  }
  return out;
}

// A bent spindle: origin radius 4 at the bottom, insertion radius 3 at the top, no bones.
json spindle() {
  return {{"type", "profiles"},
          {"units", "mm"},
          {"name", "spindle"},
          {"origin", circle({0, 0, 0}, {0.2, 0, 1}, 4, 8)},
          {"insertion", circle({6, 0, 40}, {0.3, 0, 1}, 3, 7, 1.0)},
          {"axial", json::array({pt({0, 0, 0}), pt({2, 0, 20}), pt({6, 0, 40})})}};
}

bool has_note(const io::FitReport& r, const std::string& words) {
  for (const auto& n : r.notes)
    if (n.find(words) != std::string::npos) return true;
  return false;
}
std::string all_notes(const io::FitReport& r) {
  std::string s;
  for (const auto& n : r.notes) s += n + "\n";
  return s;
}

void expect_error(const json& doc, const std::string& path, const std::string& words,
                  const io::FitOptions& options = {}, const std::string& name = "bad.json") {
  const fs::path p = write(doc, name);
  try {
    io::fit_input_file(p, options);
    ADD_FAILURE() << "no error for " << words;
  } catch (const DataError& e) {
    EXPECT_EQ(e.json_path(), path) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

// Writes an icosphere bone as OBJ (radius r about c, 3 subdivisions: ~0.1 mm chord sag at r 15).
fs::path sphere_obj(const std::string& name, Point c, double r) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Point> v{{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                       {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f{{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (Point& p : v) p = glm::normalize(p);
  for (int l = 0; l < 3; ++l) {
    std::map<std::pair<int, int>, int> mid;
    std::vector<std::array<int, 3>> g;
    const auto m = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      if (auto it = mid.find(key); it != mid.end()) return it->second;
      v.push_back(glm::normalize(v[a] + v[b]));
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    for (const auto& [a, b, c2] : f) {
      const int ab = m(a, b), bc = m(b, c2), ca = m(c2, a);
      g.push_back({a, ab, ca}), g.push_back({b, bc, ab}), g.push_back({c2, ca, bc}),
          g.push_back({ab, bc, ca});
    }
    f = std::move(g);
  }
  const fs::path p = tmp_dir() / name;
  std::ofstream o(p);
  o.precision(17);
  for (const Point& x : v)
    o << "v " << c.x + r * x.x << ' ' << c.y + r * x.y << ' ' << c.z + r * x.z << '\n';
  for (const auto& tri : f)
    o << "f " << tri[0] + 1 << ' ' << tri[1] + 1 << ' ' << tri[2] + 1 << '\n';
  return p;
}

TEST(ProfilesInput, SpindleFitsWithTheBoundaryProperties) {
  const io::FitResult r = io::fit_input_file(write(spindle()));
  EXPECT_EQ(r.report.type, "profiles");
  EXPECT_EQ(r.report.name, "spindle");
  EXPECT_TRUE(has_note(r.report, "middle loop generated")) << all_notes(r.report);
  EXPECT_TRUE(has_note(r.report, "chosen from the data")) << all_notes(r.report);
  const JacobianRange J = jacobian_range(r.solid);
  EXPECT_GT(J.min, 0);
  // The solid interpolates the CVSF only at its samples; the loop points lie between them, within
  // the quadratic's approximation of the loops (a few hundredths of a mm here).
  ASSERT_TRUE(r.report.data_distance_max);
  EXPECT_LT(*r.report.data_distance_max, 0.05);
  // The axis u = 0 runs from the first axial point to the last.
  EXPECT_LT(glm::length(r.solid.evaluate(0, 0.3, 0) - Point(0, 0, 0)), 1e-3);
  EXPECT_LT(glm::length(r.solid.evaluate(0, 0.8, 1) - Point(6, 0, 40)), 1e-3);
  // Volume: a tapered tube of radii 4 .. 3 over ~40.5 mm, ~ pi * 3.5^2 * 40.5 ~ 1560 mm^3 within
  // the bias's bulge (the middle is the average, so the taper is monotone): 10%.
  EXPECT_NEAR(volume(r.solid), 1560, 160);
}

TEST(ProfilesInput, CommandLineAndFitBlock) {
  json doc = spindle();
  doc["fit"] = {{"control_points", {3, 12, 9}}, {"degree", {1, 2, 2}}};
  io::FitResult r = io::fit_input_file(write(doc));
  EXPECT_EQ(r.solid.distinct(1), 12);
  EXPECT_EQ(r.solid.distinct(2), 9);
  io::FitOptions o;
  o.control = std::array<int, 3>{2, 10, 8};
  r = io::fit_input_file(write(doc), o);
  EXPECT_EQ(r.solid.distinct(0), 2);
  EXPECT_EQ(r.solid.distinct(2), 8);
  // A closing point that repeats the first is dropped with a note.
  doc = spindle();
  doc["origin"].push_back(doc["origin"][0]);
  r = io::fit_input_file(write(doc));
  EXPECT_TRUE(has_note(r.report, "closing point")) << all_notes(r.report);
}

TEST(ProfilesInput, SnapsToBonesByTheReportedDistances) {
  // Two spheres as bones; the loops are circles 2 mm outside them, their planes tangent to the
  // spheres, so each point moves ~2 mm (plus up to the chord sag, 0.1 mm) straight in.
  const Point c0(0, 0, -15), c1(6, 0, 55);
  const fs::path b0 = sphere_obj("bottom.obj", c0, 15), b1 = sphere_obj("top.obj", c1, 15);
  json doc = spindle();
  // The loops sit on the spheres' caps facing each other: radius 5 circles at 2 mm off.
  const Vector n0 = glm::normalize(Vector(0.2, 0, 1)), n1 = glm::normalize(Vector(-0.3, 0, -1));
  const double h0 = std::sqrt(15.0 * 15 - 25);  // distance of the cap circle's plane from centre
  doc["origin"] = circle(c0 + (h0 + 2) * n0, n0, 5, 8);
  doc["insertion"] = circle(c1 + (h0 + 2) * n1, n1, 5, 8);
  doc["axial"] = json::array({pt(c0 + h0 * n0), pt({3, 0, 20}), pt(c1 + h0 * n1)});
  doc["bones"] = json::array({"bottom.obj", "top.obj"});
  const io::FitResult r = io::fit_input_file(write(doc));
  // Each point is sqrt((h0 + 2)^2 + 5^2) from the centre, 1.897 mm outside the sphere; the
  // inscribed facets lie up to the chord sag (0.1 mm) further in. The note lists every distance.
  const double expected = std::sqrt((h0 + 2) * (h0 + 2) + 25) - 15;
  for (const char* what : {"origin", "insertion"}) {
    const std::string head = std::string("snapped the ") + what + " points to the bones: moved ";
    std::string note;
    for (const auto& n : r.report.notes)
      if (n.rfind(head, 0) == 0) note = n.substr(head.size());
    ASSERT_FALSE(note.empty()) << all_notes(r.report);
    std::istringstream in(note);
    for (int j = 0; j < 8; ++j) {
      double d = 0;
      char comma = 0;
      in >> d;
      if (j < 7) in >> comma;
      EXPECT_GE(d, expected - 0.006) << what << " " << j << ": " << note;  // printed to 0.01
      EXPECT_LE(d, expected + 0.11) << what << " " << j << ": " << note;
    }
  }
  EXPECT_TRUE(has_note(r.report, "onto top.obj")) << all_notes(r.report);
  EXPECT_GT(jacobian_range(r.solid).min, 0);
  // The fitted solid's end faces lie on the bones: every snapped point is within the fit's
  // fidelity of the boundary, and the boundary at w = 0 within it of the bottom sphere.
  const io::BoneSet bones({io::read_bone_mesh(b0), io::read_bone_mesh(b1)});
  for (int k = 0; k < 32; ++k) {
    const Point x0 = r.solid.evaluate(1, k / 32.0, 0), x1 = r.solid.evaluate(1, k / 32.0, 1);
    EXPECT_LT(bones.closest(x0).distance, 0.1) << k;
    EXPECT_LT(bones.closest(x1).distance, 0.1) << k;
  }
  // fit.snap = false keeps the points where they are.
  doc["fit"] = {{"snap", false}, {"end_tolerance", 1.0}};
  const io::FitResult kept = io::fit_input_file(write(doc));
  EXPECT_TRUE(has_note(kept.report, "not snapped")) << all_notes(kept.report);
  // --bone adds bones from the command line.
  doc.erase("bones");
  doc.erase("fit");
  io::FitOptions o;
  o.bones = {b0.string(), b1.string()};
  const io::FitResult cli = io::fit_input_file(write(doc), o);
  EXPECT_TRUE(has_note(cli.report, "onto bottom.obj")) << all_notes(cli.report);
}

TEST(ProfilesInput, BadInput) {
  json doc = spindle();
  doc["origin"] = json::array({pt({0, 0, 0}), pt({1, 0, 0})});
  expect_error(doc, "/origin", "at least 3 distinct points");
  doc = spindle();
  doc["insertion"] = json::array({doc["insertion"][0], doc["insertion"][1], doc["insertion"][0]});
  expect_error(doc, "/insertion", "at least 3 distinct points");  // closing repeat dropped: 2 left
  doc = spindle();
  doc["origin"][5] = doc["origin"][2];
  expect_error(doc, "/origin/5", "points 2 and 5 coincide");
  doc = spindle();
  doc["axial"] = json::array({pt({0, 0, 0})});
  expect_error(doc, "/axial", "at least 2 points");
  doc = spindle();
  doc["axial"][1] = doc["axial"][0];
  expect_error(doc, "/axial/1", "coincide");
  doc = spindle();
  doc["axial"][0] = pt({5, 0, 0});
  expect_error(doc, "/axial/0", "does not start near the origin loop");
  doc = spindle();
  doc["axial"][2] = pt({6, 0, 46});
  expect_error(doc, "/axial/2", "does not end near the insertion loop");
  // ... unless the tolerance allows it (6 mm from a loop of radius ~3: 2 radii).
  io::FitOptions loose;
  loose.settings["end_tolerance"] = 2.5;
  EXPECT_NO_THROW(io::fit_input_file(write(doc), loose));
  doc["fit"] = {{"end_tolerance", -1}};
  expect_error(doc, "/fit/end_tolerance", "must be > 0");
  doc = spindle();
  doc["origin"][3] = json::array({1, "x", 2});
  expect_error(doc, "/origin/3/1", "expected a number");
  doc = spindle();
  doc["fit"] = {{"middle_at", 1.0}};
  expect_error(doc, "/fit/middle_at", "strictly between 0 and 1");
  doc = spindle();
  doc["fit"] = {{"control_points", {3, 2, 8}}};
  expect_error(doc, "/fit/control_points/1", "cannot carry degree 2");
  io::FitOptions unknown;
  unknown.settings["smoothing"] = 1;
  expect_error(spindle(), "/type", "smoothing applies to a contours input", unknown);
  doc = spindle();
  doc.erase("insertion");
  expect_error(doc, "/", "missing key \"insertion\"");
  // Bones: missing, unreadable, non-manifold: the profile file's path and the bone file's name.
  doc = spindle();
  doc["bones"] = json::array({"no-such-bone.obj"});
  expect_error(doc, "/bones/0", "no-such-bone.obj: no such file");
  std::ofstream(tmp_dir() / "book.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
                                           "f 1 2 3\nf 2 1 4\nf 1 2 5\n";
  std::ofstream(tmp_dir() / "empty.stl") << "";
  doc["bones"] =
      json::array({sphere_obj("ok.obj", {0, 0, -30}, 10).filename().string(), "book.obj"});
  expect_error(doc, "/bones/1", "book.obj: not a manifold surface");
  doc["bones"] = json::array({"empty.stl"});
  expect_error(doc, "/bones/0", "empty.stl");
  doc["bones"] = json::array({json{{"file", "ok.obj"}, {"scale", 0}}});
  expect_error(doc, "/bones/0/scale", "must be > 0");
  doc["bones"] = json::array({3});
  expect_error(doc, "/bones/0", "expected a file name");
  io::FitOptions cli;
  cli.bones = {(tmp_dir() / "book.obj").string()};
  try {
    io::fit_input_file(write(spindle()), cli);
    ADD_FAILURE() << "no error for --bone book.obj";
  } catch (const DataError& e) {
    EXPECT_NE(e.file().find("book.obj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bones: not a manifold"), std::string::npos) << e.what();
  }
  // Snapping that merges two points (both onto the one nearest vertex region) is an error there.
  doc = spindle();
  const fs::path tiny = sphere_obj("tiny.obj", {0, 0, -200}, 0.5);
  doc["bones"] = json::array({tiny.filename().string()});
  doc["fit"] = {{"end_tolerance", 1000}};
  expect_error(doc, "/origin/1", "points 0 and 1 coincide (after snapping to the bones)");
}

TEST(ProfilesInput, BundledExampleIsFoldFree) {
  const fs::path p =
      fs::path(BSOLID_TEST_DATA) / ".." / ".." / "data" / "profile-example" / "profiles.json";
  ASSERT_TRUE(fs::exists(p)) << p;
  const io::FitResult r = io::fit_input_file(p);
  const JacobianRange J = jacobian_range(r.solid, 8);
  std::printf("bundled example: det J %.4g .. %.4g, volume %.6g mm^3, fidelity max %.3g mm\n%s",
              J.min, J.max, volume(r.solid), *r.report.data_distance_max,
              all_notes(r.report).c_str());
  EXPECT_GT(J.min, 0);
  EXPECT_TRUE(has_note(r.report, "snapped the origin points")) << all_notes(r.report);
}

// fit_input_text (bssketch's live fit) is the file reader without the file: the same text fits the
// same control points bit for bit (same code path after parsing), relative bones resolve against
// the given path's folder, and bad text names that path.
TEST(ProfilesInput, TextInMemoryFitsAsTheFile) {
  const fs::path p =
      fs::path(BSOLID_TEST_DATA) / ".." / ".." / "data" / "profile-example" / "profiles.json";
  std::stringstream ss;
  ss << std::ifstream(p).rdbuf();
  const io::FitResult a = io::fit_input_file(p);
  const io::FitResult b = io::fit_input_text(ss.str(), p);
  ASSERT_EQ(a.solid.control_points().size(), b.solid.control_points().size());
  for (std::size_t i = 0; i < a.solid.control_points().size(); ++i)
    ASSERT_EQ(a.solid.control_points()[i], b.solid.control_points()[i]) << i;
  EXPECT_EQ(b.report.input, p.string());
  EXPECT_TRUE(has_note(b.report, "snapped the origin points")) << all_notes(b.report);
  try {
    io::fit_input_text("{\"type\": \"profiles\", ", "sketch.json");
    FAIL() << "no exception";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), "sketch.json");
    EXPECT_NE(e.reason().find("not valid JSON"), std::string::npos) << e.what();
  }
}

TEST(ProfilesInput, SoleusOnTheOpenSimBones) {
  if (!fs::exists(kBones)) GTEST_SKIP() << kBones << " absent";
  std::ifstream in(kBones / "soleus-path.json");
  const json path = json::parse(in);
  const auto point = [](const json& a) {
    return Point(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
  };
  const Point O = point(path["origin_on_tibia"]), I = point(path["insertion_on_calcaneus"]);
  std::vector<io::BoneMesh> meshes;
  json bones = json::array();
  for (const char* n : {"tibia.obj", "fibula.obj", "talus.obj", "foot.obj"}) {
    meshes.push_back(io::read_bone_mesh(kBones / n));
    bones.push_back((kBones / n).string());
  }
  const io::BoneSet set(std::move(meshes));
  // The model's path points lie a few mm off (or inside) the coarse meshes; the sketch starts
  // from the bone points nearest them and the triangle normals there (outward: posterior-lateral
  // on the tibia, posterior-up on the calcaneus). Loops: circles 2 mm outside the bone in the
  // tangent plane, radius 8 mm, which snapping lays onto the surface.
  const io::SurfacePoint so = set.closest(O), si = set.closest(I);
  const Vector no = set.normal(so), ni = set.normal(si);
  std::printf("soleus origin %.2f mm from the tibia mesh, insertion %.2f mm from the foot mesh\n",
              so.distance, si.distance);
  json doc = {{"type", "profiles"}, {"units", "mm"}, {"name", "soleus (sketch)"}};
  doc["origin"] = circle(so.point + 2.0 * no, no, 8, 8);
  doc["insertion"] = circle(si.point + 2.0 * ni, ni, 8, 8);
  // The axial curve leaves the tibia backwards and down, runs behind it and reaches the
  // calcaneus from above.
  const Point mid = 0.5 * (so.point + si.point) + Vector(-20, 0, 0);
  doc["axial"] = json::array({pt(so.point), pt(so.point + 30.0 * no + Vector(0, -40, 0)), pt(mid),
                              pt(si.point + Vector(-5, 45, 0)), pt(si.point)});
  doc["bones"] = bones;
  const io::FitResult r = io::fit_input_file(write(doc, "soleus.json"));
  std::printf("%s", all_notes(r.report).c_str());
  EXPECT_TRUE(has_note(r.report, "snapped the origin points to the bones")) << all_notes(r.report);
  EXPECT_TRUE(has_note(r.report, "onto tibia.obj")) << all_notes(r.report);
  EXPECT_TRUE(has_note(r.report, "onto foot.obj")) << all_notes(r.report);
  const JacobianRange J = jacobian_range(r.solid, 8);
  std::printf(
      "soleus: %d x %d x %d, det J %.4g .. %.4g mm^3, volume %.6g mm^3, fidelity max %.3g mm\n",
      r.solid.distinct(0), r.solid.distinct(1), r.solid.distinct(2), J.min, J.max, volume(r.solid),
      *r.report.data_distance_max);
  EXPECT_GT(J.min, 0);
  // The snapped loop points are on the bones and the solid passes within its fidelity of them.
  EXPECT_LT(*r.report.data_distance_max, 0.1);
  // Between the points the quadratic loop curves cut chords across the coarse, curved meshes
  // (radius 8 mm loops on a shaft of radius ~15 mm sampled by 8 points): allow half the loop's
  // radius, 4 mm (measured 3.3 mm).
  double worst = 0;
  for (int k = 0; k < 64; ++k)
    for (double w : {0.0, 1.0})
      worst = std::max(worst, set.closest(r.solid.evaluate(1, k / 64.0, w)).distance);
  EXPECT_LT(worst, 4.0);
  std::printf("soleus end curves: at most %.3g mm from the bones\n", worst);
}

}  // namespace
