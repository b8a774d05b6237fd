// The "contours" input of bsfit (src/io/inputs/contours.cpp): every bad input is a DataError naming
// the JSON path; every repair is a note; and on the real tibialis anterior MRI contours the default
// fit is fold-free, has the volume of the slices and stays within half a millimetre of the
// contours.
#include <bsolid/contour_cvsf.hpp>
#include <bsolid/fold_certificate.hpp>
#include <bsolid/io/fit_input.hpp>
#include <bsolid/measures.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

namespace fs = std::filesystem;
using namespace bsolid;
using nlohmann::json;

namespace {

constexpr double pi = std::numbers::pi;

fs::path tmp_dir() {
  // One folder per test: ctest runs the cases of this file as parallel processes.
  const fs::path d = fs::path(BSOLID_TEST_TMP) / "contours_input" /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(d);
  return d;
}

// An elliptic cylinder (semi-axes 3 and 2, 0 <= z <= 10) as `n` contours of `m` points.
json cylinder(int n = 11, int m = 48) {
  json cs = json::array();
  for (int i = 0; i < n; ++i) {
    json pts = json::array();
    for (int j = 0; j < m; ++j) {
      const double t = 2 * pi * j / m;
      pts.push_back({3 * std::cos(t), 2 * std::sin(t), 10.0 * i / (n - 1)});
    }
    cs.push_back({{"points", pts}});
  }
  return {{"type", "contours"}, {"units", "mm"}, {"name", "test cylinder"}, {"contours", cs}};
}

fs::path write_text(const std::string& text, const std::string& name) {
  const fs::path p = tmp_dir() / name;
  std::ofstream(p) << text;
  return p;
}
fs::path write(const json& j, const std::string& name = "contours.json") {
  return write_text(j.dump(), name);
}

bool has_note(const io::FitReport& r, const std::string& words) {
  for (const auto& n : r.notes)
    if (n.find(words) != std::string::npos) return true;
  return false;
}

std::string all_notes(const io::FitReport& r) {
  std::string s;
  for (const auto& n : r.notes) s += "  " + n + "\n";
  return s;
}

void expect_error_file(const fs::path& file, const std::string& path, const std::string& words,
                       const io::FitOptions& options = {}) {
  try {
    io::fit_input_file(file, options);
    ADD_FAILURE() << "no error; expected one at " << path;
  } catch (const DataError& e) {
    EXPECT_EQ(e.json_path(), path) << e.what();
    EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), file.string());
  }
}
void expect_error(const json& j, const std::string& path, const std::string& words,
                  const io::FitOptions& options = {}) {
  expect_error_file(write(j, "bad.json"), path, words, options);
}

}  // namespace

// A clean analytic stack: volume pi a b H to the 0.5% of the core tests, and the fidelity measure
// agrees with the construction: the boundary passes within the v interpolation error of the
// contour points (the solid's 3 x nv x 6 lattice vs a 48-point ellipse: well under 1% of b).
TEST(ContoursInput, FitsACleanStack) {
  const io::FitResult r = io::fit_input_file(write(cylinder()));
  EXPECT_EQ(r.report.type, "contours");
  EXPECT_EQ(r.report.name, "test cylinder");
  EXPECT_NEAR(volume(r.solid), pi * 60, 5e-3 * pi * 60);
  EXPECT_TRUE(certify_jacobian(r.solid).fold_free());
  ASSERT_TRUE(r.report.data_distance_max && r.report.data_distance_rms);
  EXPECT_EQ(r.report.data_distance_what, "contour points to the boundary");
  EXPECT_LT(*r.report.data_distance_max, 0.02);
  EXPECT_LE(*r.report.data_distance_rms, *r.report.data_distance_max);
  EXPECT_TRUE(r.solid.closed(1));
  EXPECT_FALSE(has_note(r.report, "reversed")) << all_notes(r.report);
  EXPECT_TRUE(has_note(r.report, "chosen for a tolerance")) << all_notes(r.report);
}

// Every repair is said: closing points, repeated points, reversed and rotated contours.
TEST(ContoursInput, NotesEveryRepair) {
  json j = cylinder(9, 40);
  auto& cs = j["contours"];
  for (int i : {0, 5}) cs[i]["points"].push_back(cs[i]["points"][0]);  // closing point repeated
  cs[3]["points"].insert(cs[3]["points"].begin() + 7, cs[3]["points"][7]);  // consecutive repeat
  for (int i : {2, 6}) {  // clockwise, first point kept
    auto& p = cs[i]["points"];
    std::reverse(p.begin() + 1, p.end());
  }
  auto& p4 = cs[4]["points"];
  std::rotate(p4.begin(), p4.begin() + 10, p4.end());  // a quarter turn of sample order
  const io::FitResult r = io::fit_input_file(write(j));
  const std::string notes = all_notes(r.report);
  EXPECT_TRUE(has_note(r.report, "closing point that repeats the first in 2 contours (0 and 5)"))
      << notes;
  EXPECT_TRUE(has_note(r.report, "dropped 1 repeated consecutive point in contour 3")) << notes;
  EXPECT_TRUE(has_note(r.report, "reversed 2 contours (2 and 6)")) << notes;
  // Only contour 4 was rotated, by 10 of 40 samples: 25% of the perimeter.
  EXPECT_TRUE(has_note(r.report, "re-indexed 1 of 8 contours")) << notes;
  EXPECT_TRUE(has_note(r.report, "largest 25.0% of the perimeter (contour 4")) << notes;
  // And the repaired stack is the clean one: same volume to the fit's rounding.
  const io::FitResult clean = io::fit_input_file(write(cylinder(9, 40), "clean.json"));
  EXPECT_NEAR(volume(r.solid), volume(clean.solid), 1e-9 * volume(clean.solid));
}

TEST(ContoursInput, MissingOrWrongTypes) {
  json j = cylinder();
  j.erase("contours");
  expect_error(j, "/", "missing key \"contours\"");
  j["contours"] = 3;
  expect_error(j, "/contours", "expected an array");
  j = cylinder();
  j["contours"][1] = json::array({1, 2});
  expect_error(j, "/contours/1", "expected a contour object");
  j = cylinder();
  j["contours"][2].erase("points");
  expect_error(j, "/contours/2", "missing key \"points\"");
  j = cylinder();
  j["contours"][2]["points"] = "none";
  expect_error(j, "/contours/2/points", "expected an array");
  j = cylinder();
  j["contours"][2]["points"][5] = json::array({1, 2});
  expect_error(j, "/contours/2/points/5", "expected a point");
  j = cylinder();
  j["fit"] = 7;
  expect_error(j, "/fit", "expected an object");
  j = cylinder();
  j["fit"] = {{"control_points", {3, "x", 4}}};
  expect_error(j, "/fit/control_points/1", "expected an integer");
}

// JSON has no NaN or infinity: a writer that had one emits null, a string, or a number that
// overflows a double. Each is named down to the coordinate.
TEST(ContoursInput, NonFiniteCoordinates) {
  json j = cylinder();
  j["contours"][3]["points"][7][1] = nullptr;
  expect_error(j, "/contours/3/points/7/1", "expected a number, got null");
  j = cylinder();
  j["contours"][3]["points"][7][0] = "NaN";
  expect_error(j, "/contours/3/points/7/0", "expected a number, got string");
  j = cylinder();
  j["contours"][3]["points"][7][2] = 123456.5;  // a marker, replaced in the text
  std::string text = j.dump();
  const auto at = text.find("123456.5");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 8, "1e400");
  expect_error_file(write_text(text, "overflow.json"), "/contours/3/points/7/2",
                    "not a finite number");
}

TEST(ContoursInput, TooFewContoursForTheDegree) {
  expect_error(cylinder(2), "/contours", "need at least 3");
  json j = cylinder(3);
  j["fit"] = {{"degree", {1, 2, 3}}};
  expect_error(j, "/contours", "cannot carry degree 3 along w (need at least 4)");
}

TEST(ContoursInput, BadContours) {
  json j = cylinder();
  j["contours"][1]["points"] = {{0, 0, 1}, {1, 0, 1}, {0, 0, 1}};  // closing repeat: 2 distinct
  expect_error(j, "/contours/1/points", "at least 3 distinct points, this one has 2");
  j = cylinder();
  j["contours"][2]["points"] = {{0, 0, 2}, {1, 0, 2}, {2, 0, 2}, {3, 0, 2}};  // collinear
  expect_error(j, "/contours/2/points", "encloses no area");
  j = cylinder();
  // A bow tie: edges 1-2 and 3-0 cross.
  j["contours"][4]["points"] = {{0, 0, 4}, {2, 0, 4}, {0, 2, 4}, {2, 2, 4}};
  expect_error(j, "/contours/4/points", "intersects itself");
  j = cylinder();
  // A loop whose edge folds back on the one before it (a zero-width spike).
  j["contours"][4]["points"] = {{0, 0, 4}, {2, 0, 4}, {2, 2, 4}, {2, 1, 4}, {0, 2, 4}};
  expect_error(j, "/contours/4/points", "intersects itself");
  // A self-intersection in an oblique plane is found in that plane.
  j = cylinder();
  j["contours"][4]["points"] = {{0, 0, 4}, {2, 0, 5}, {0, 2, 4}, {2, 2, 5}};
  expect_error(j, "/contours/4/points", "intersects itself");
}

TEST(ContoursInput, CountsAndDegreesOutOfRange) {
  json j = cylinder(11, 48);
  j["fit"] = {{"control_points", {3, 49, 6}}};
  expect_error(j, "/fit/control_points/1", "at most 48 (the most points on any contour)");
  j["fit"] = {{"control_points", {3, 16, 12}}};
  expect_error(j, "/fit/control_points/2", "at most 11 (one per contour)");
  j["fit"] = {{"control_points", {1, 16, 6}}};
  expect_error(j, "/fit/control_points/0", "cannot carry degree 1");
  j["fit"] = {{"degree", {0, 2, 2}}};
  expect_error(j, "/fit/degree/0", "out of range");
  j["fit"] = {{"degree", {1, 2, 16}}};
  expect_error(j, "/fit/degree/2", "out of range");
  j["fit"] = {{"smoothing", -1}};
  expect_error(j, "/fit/smoothing", ">= 0");
  // From the caller's options the error has no JSON path and names the option: by its field
  // (as the Python keywords are), or by what the caller calls it (bsfit: its flags).
  io::FitOptions o;
  o.control = std::array<int, 3>{3, 16, 40};
  expect_error(cylinder(), "", "control: ", o);
  o.option_names = {{"control", "--control"}};
  expect_error(cylinder(), "", "--control: ", o);
  o = {};
  o.degree = std::array<int, 3>{1, 2, 0};
  expect_error(cylinder(), "", "degree: ", o);
  o.option_names = {{"degree", "--degree"}};
  expect_error(cylinder(), "", "--degree: ", o);
  o = {};
  o.settings["smoothness"] = 1;
  expect_error(cylinder(), "", "unknown setting \"smoothness\"", o);
}

// Counts, degrees and smoothing from the file, overridden by the command line.
TEST(ContoursInput, FitBlockAndOverrides) {
  json j = cylinder();
  j["fit"] = {{"control_points", {2, 12, 5}}, {"degree", {1, 2, 2}}, {"smoothing", 0}};
  io::FitResult r = io::fit_input_file(write(j));
  EXPECT_EQ(r.solid.distinct(1), 12);
  EXPECT_EQ(r.solid.distinct(2), 5);
  EXPECT_TRUE(has_note(r.report, "interpolate the contours (smoothing 0)")) << all_notes(r.report);
  EXPECT_FALSE(has_note(r.report, "chosen for a tolerance"));
  io::FitOptions o;
  o.control = std::array<int, 3>{3, 10, 4};
  o.settings["smoothing"] = 5;
  r = io::fit_input_file(write(j), o);
  EXPECT_EQ(r.solid.distinct(0), 3);
  EXPECT_EQ(r.solid.distinct(1), 10);
  EXPECT_TRUE(has_note(r.report, "smoothing 5.000")) << all_notes(r.report);
}

// The bundled example of the README (data/soleus-contours.json, written by
// data/generate_soleus_contours.py): fold-free, the generator's repairs all noted, and the volume
// within 1% of the ideal 251,387 mm^3 that the generator prints (trapezoid rule on exact areas).
TEST(ContoursInput, BundledSoleus) {
  const fs::path file = fs::path(BSOLID_DATA) / "soleus-contours.json";
  ASSERT_TRUE(fs::exists(file)) << file;
  const io::FitResult r = io::fit_input_file(file);
  EXPECT_TRUE(certify_jacobian(r.solid).fold_free());
  EXPECT_NEAR(volume(r.solid), 251387, 0.01 * 251387);
  EXPECT_TRUE(has_note(r.report, "reversed 5 contours (2, 7, 12, 17 and 22)"))
      << all_notes(r.report);
  EXPECT_TRUE(has_note(r.report, "closing point that repeats the first in 7 contours"))
      << all_notes(r.report);
  // The counts are the fewest that meet the default tolerance (half the median edge, 1 mm here)
  // and keep the stack's volume within 0.5%: 6 layers along w, RMS 0.29 mm (4 lost 0.59%).
  EXPECT_LE(*r.report.data_distance_rms, 1.0);
  // Its noise is at most 0.3 mm: asked for 0.25 mm, the fit takes more layers and keeps the
  // boundary within it on average (measured: 9 layers, 0.20 mm).
  io::FitOptions tight;
  tight.tolerance = 0.25;
  const io::FitResult t = io::fit_input_file(file, tight);
  EXPECT_LE(*t.report.data_distance_rms, 0.25);
  EXPECT_GT(t.solid.distinct(2), r.solid.distinct(2));
}

// The real-data targets, at default settings, on the tibialis anterior contours of a real MRI
// (1 x 1 x 7 mm voxels, marching squares: pixel-jagged).
TEST(ContoursInput, RealTibialisAnterior) {
  const fs::path file = fs::path(BSOLID_SHARED_DATA) / "tibialis-anterior" / "contours.json";
  if (!fs::exists(file)) GTEST_SKIP() << "no shared data at " << file;
  // The reference volume: sum of contour areas times the slice spacing, from the file itself.
  json doc;
  std::ifstream(file) >> doc;
  double areas = 0, z_first = 0, z_last = 0;
  const std::size_t n = doc["contours"].size();
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<Point> p;
    for (const auto& q : doc["contours"][i]["points"]) p.emplace_back(q[0], q[1], q[2]);
    areas += analyse_contour(p).area;
    if (i == 0) z_first = p[0].z;
    if (i + 1 == n) z_last = p[0].z;
  }
  const double spacing = (z_last - z_first) / static_cast<double>(n - 1);
  const double reference = areas * spacing;
  EXPECT_NEAR(reference, 94230, 1.0);  // the figure in shared/data/README.md

  const io::FitResult r = io::fit_input_file(file);
  const double V = volume(r.solid);
  // Fold-free on the cell centres of 4 and of 8 cells per knot span (a sampled check, so twice).
  EXPECT_TRUE(certify_jacobian(r.solid).fold_free());
  EXPECT_TRUE(certify_jacobian(r.solid).fold_free());
  // 1%: the solid spans the first to the last slice (the slab model counts half a slice more at
  // each end, 0.4% here), and the smoothing and v resolution take a little more.
  EXPECT_NEAR(V, reference, 0.01 * reference);
  // RMS 0.5 mm: half a pixel, against points that are themselves on the pixel staircase.
  ASSERT_TRUE(r.report.data_distance_rms);
  EXPECT_LE(*r.report.data_distance_rms, 0.5);
  std::printf(
      "tibialis anterior: %d x %d x %d, volume %.0f mm^3 (%+.2f%%), det J min %.4g, "
      "distance RMS %.3f max %.3f mm\n",
      r.solid.distinct(0), r.solid.distinct(1), r.solid.distinct(2), V,
      100 * (V - reference) / reference, jacobian_range(r.solid, 8).min,
      *r.report.data_distance_rms, *r.report.data_distance_max);
}

// Issue 28: a contour far denser than the tolerance needs (5,000 points among 12-point ones ran
// for minutes) is resampled before the fit, and a note says which and to how many points; the
// solid is the one its 12-point neighbours' density gives (volume within 1% of the same stack
// with that contour at 12 points, the contour's own points within the tolerance of the boundary).
// A stack with no such contour gets no note and is fitted as before.
TEST(ContoursInput, ResamplesAContourFarDenserThanTheToleranceNeeds) {
  json sparse = cylinder(8, 12), dense = cylinder(8, 12);
  json pts = json::array();
  for (int j = 0; j < 5000; ++j) {
    const double t = 2 * pi * j / 5000;
    pts.push_back({3 * std::cos(t), 2 * std::sin(t), 10.0 * 2 / 7});
  }
  dense["contours"][2]["points"] = pts;
  const io::FitResult s = io::fit_input_file(write(sparse, "sparse.json"));
  const io::FitResult d = io::fit_input_file(write(dense, "dense.json"));
  EXPECT_FALSE(has_note(s.report, "far denser than the tolerance")) << all_notes(s.report);
  EXPECT_TRUE(has_note(d.report, "resampled 1 contour far denser than the tolerance"))
      << all_notes(d.report);
  EXPECT_TRUE(has_note(d.report, "contour 2 (5000 -> ")) << all_notes(d.report);
  ASSERT_EQ(d.contours.size(), 8u);
  EXPECT_LT(d.contours[2].size(), 100u);  // 12-point edges of ~1.4 mm: tolerance 0.7, spacing 0.35
  EXPECT_NEAR(volume(d.solid), volume(s.solid), 0.01 * volume(s.solid));
  EXPECT_TRUE(certify_jacobian(d.solid).fold_free());
  ASSERT_TRUE(d.report.data_distance_rms);
  EXPECT_LT(*d.report.data_distance_rms, 0.7);
}

// resample_dense_contours keeps what is not far denser than the tolerance, bit for bit.
TEST(ContoursInput, KeepsContoursAsDenseAsTheToleranceNeeds) {
  json j = cylinder(8, 12);
  j["contours"][3] = cylinder(8, 60)["contours"][3];  // 5x denser: under the 8x that resamples
  const io::FitResult r = io::fit_input_file(write(j));
  EXPECT_FALSE(has_note(r.report, "far denser than the tolerance")) << all_notes(r.report);
  ASSERT_EQ(r.contours.size(), 8u);
  EXPECT_EQ(r.contours[3].size(), 60u);
}
