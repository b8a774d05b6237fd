// The solid file (docs/formats/solid.md): round trip, and a DataError naming the JSON path for
// every kind of bad file.
#include <bsolid/fit.hpp>
#include <bsolid/io/solid_file.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

namespace fs = std::filesystem;
using namespace bsolid;

namespace {

fs::path tmp_dir() {
  // One folder per test: ctest runs the cases of this file as parallel processes.
  const fs::path d = fs::path(BSOLID_TEST_TMP) / "solid_file" /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(d);
  return d;
}

struct Tube {
  Axes3 closed() const { return {false, true, false}; }
  Point operator()(double u, double v, double w) const {
    const double t = 2 * std::numbers::pi * v, r = 1 + u;
    return {r * std::cos(t), r * std::sin(t), 5 * w + 0.3 * std::sin(3 * t)};
  }
};

BSplineSolid tube() {
  return fit_solid(Tube{}, SolidShape{{3, 10, 5}, {1, 2, 3}});
}

nlohmann::json as_json(const BSplineSolid& s) {
  return nlohmann::json::parse(io::solid_file_text({s, "mm", "tube", "test"}));
}

fs::path write(const std::string& name, const nlohmann::json& j) {
  const fs::path p = tmp_dir() / name;
  std::ofstream(p) << j.dump();
  return p;
}

// Expects read_solid_file to throw a DataError at `path` whose reason mentions `words`.
void expect_error(const nlohmann::json& j, const std::string& path, const std::string& words) {
  const fs::path p = write("bad.json", j);
  try {
    io::read_solid_file(p);
    FAIL() << "no error for " << path;
  } catch (const DataError& e) {
    EXPECT_EQ(e.json_path(), path) << e.what();
    EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), p.string());
  }
}

}  // namespace

TEST(SolidFile, RoundTripIsBitExact) {
  const BSplineSolid s = tube();
  const fs::path p = tmp_dir() / "tube.json";
  io::write_solid_file(p, {s, "mm", "tube", "test"});
  const io::SolidFile back = io::read_solid_file(p);
  EXPECT_EQ(back.units, "mm");
  EXPECT_EQ(back.name, "tube");
  // %.17g round-trips every double exactly, so nothing may differ at all.
  ASSERT_EQ(back.solid.control_points().size(), s.control_points().size());
  for (std::size_t i = 0; i < s.control_points().size(); ++i)
    EXPECT_EQ(back.solid.control_points()[i], s.control_points()[i]);
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(back.solid.knots(d).knots, s.knots(d).knots);
    EXPECT_EQ(back.solid.closed(d), s.closed(d));
    EXPECT_EQ(back.solid.degree(d), s.degree(d));
  }
}

TEST(SolidFile, LayoutIsTheDocumentedOne) {
  const BSplineSolid s = tube();
  const auto j = as_json(s);
  EXPECT_EQ(j["format"], "bsolid");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["periodic"], nlohmann::json({false, true, false}));
  // A closed direction writes p wrapped control points: 10 distinct + 2 in v.
  EXPECT_EQ(j["knots"][1].size(), 12u + 2 + 1);
  EXPECT_EQ(j["control_points"].size(), 3u * 12 * 5);
  // u fastest: point (i, j, k) at index (k * nv + j) * nu + i; wrapped j = 10 repeats j = 0.
  const auto& q = j["control_points"];
  for (int k = 0; k < 5; ++k)
    for (int i = 0; i < 3; ++i) EXPECT_EQ(q[(k * 12 + 10) * 3 + i], q[(k * 12 + 0) * 3 + i]);
  // A plain de Boor evaluation on the file's own numbers reproduces the solid (independent of the
  // library's periodic handling): evaluate with basis_function on the stored knots, no wrapping.
  const std::vector<double> tu = j["knots"][0], tv = j["knots"][1], tw = j["knots"][2];
  const double u = 0.37, v = 0.81, w = 0.55;
  Point x(0.0);
  for (int k = 0; k < 5; ++k)
    for (int jj = 0; jj < 12; ++jj)
      for (int i = 0; i < 3; ++i) {
        const double B = basis_function<double>(tu, 1, i, u) *
                         basis_function<double>(tv, 2, jj, v) * basis_function<double>(tw, 3, k, w);
        const auto& c = q[(k * 12 + jj) * 3 + i];
        x += B * Point(c[0], c[1], c[2]);
      }
  // Rounding of a 27-term sum of model-size numbers.
  EXPECT_LT(glm::length(x - s.evaluate(u, v, w)), 1e-12);
}

TEST(SolidFile, BadFilesNameTheJsonPath) {
  const auto good = as_json(tube());
  auto j = good;
  j.erase("format");
  expect_error(j, "/", "missing key \"format\"");
  // An input file given where a solid file is wanted says what to do with it.
  expect_error(nlohmann::json{{"type", "contours"}, {"contours", nlohmann::json::array()}}, "/",
               "\"contours\" input, not a solid file: fit it first");
  j = good, j["format"] = "grid";
  expect_error(j, "/format", "not a solid file");
  j = good, j["version"] = 2;
  expect_error(j, "/version", "unsupported version");
  j = good, j["degree"] = {1, 2};
  expect_error(j, "/degree", "array of 3");
  j = good, j["degree"][1] = "two";
  expect_error(j, "/degree/1", "expected an integer");
  j = good, j["periodic"][1] = 1;
  expect_error(j, "/periodic/1", "true or false");
  j = good, j["knots"][2][4] = 0.1, j["knots"][2][5] = 0.05;
  expect_error(j, "/knots/2", "decrease");
  j = good, j["knots"][0] = {0, 0, 1.0 / 3, 2.0 / 3, 1, 1};
  expect_error(j, "/control_points", "expected");
  j = good, j["control_points"][7] = {1, nullptr, 2};
  expect_error(j, "/control_points/7/1", "expected a number");
  j = good, j["control_points"][7] = {1, 2};
  expect_error(j, "/control_points/7", "[x, y, z]");
  j = good, j["control_points"][3 * 10][0] = 99.0;  // wrapped j = 10 of k = 0, i = 0
  expect_error(j, "/control_points/30", "wrapped");
  j = good;
  for (auto& t : j["knots"][2]) t = 2.0 * t.get<double>();
  expect_error(j, "/knots/2", "[0, 1]");
}

TEST(SolidFile, NotJsonAndMissingFile) {
  const fs::path p = tmp_dir() / "not.json";
  std::ofstream(p) << "{ \"format\": \"bsolid\", ";
  EXPECT_THROW(io::read_solid_file(p), DataError);
  try {
    io::read_solid_file(tmp_dir() / "absent.json");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.json: no such file"), std::string::npos);
  }
}

TEST(SolidFile, WriteIntoMissingFolderLeavesNothing) {
  const fs::path p = tmp_dir() / "no" / "such" / "folder" / "s.json";
  EXPECT_THROW(io::write_solid_file(p, {tube(), "mm", "", ""}), Error);
  EXPECT_FALSE(fs::exists(p));
}

// ---- the multi-region form ----

namespace {
io::SolidsFile muscle() {
  BSplineSolid b = fit_solid(Tube{}, SolidShape{{2, 8, 4}, {1, 2, 2}});
  return {"mm", "soleus", "test", {{"posterior", tube()}, {"marginal", b}}};
}
}  // namespace

TEST(SolidFile, RegionsRoundTripBitExact) {
  const auto m = muscle();
  const fs::path p = tmp_dir() / "muscle.json";
  io::write_solids(p, m);
  const auto back = io::read_solids(p);
  EXPECT_EQ(back.units, "mm");
  EXPECT_EQ(back.name, "soleus");
  EXPECT_EQ(back.source, "test");
  ASSERT_EQ(back.regions.size(), 2u);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(back.regions[r].name, m.regions[r].name);
    EXPECT_EQ(back.regions[r].solid.control_points(), m.regions[r].solid.control_points());
    for (int d = 0; d < 3; ++d)
      EXPECT_EQ(back.regions[r].solid.knots(d).knots, m.regions[r].solid.knots(d).knots);
  }
  // Each region holds the single form's solid keys.
  const auto j = nlohmann::json::parse(io::solids_file_text(m));
  EXPECT_FALSE(j.contains("control_points"));
  for (const char* key : {"name", "degree", "periodic", "counts", "knots", "control_points"})
    EXPECT_TRUE(j["regions"][1].contains(key)) << key;
}

TEST(SolidFile, OneUnnamedRegionIsTheSingleForm) {
  const BSplineSolid s = tube();
  const io::SolidsFile one{"mm", "tube", "test", {{"", s}}};
  EXPECT_EQ(io::solids_file_text(one), io::solid_file_text({s, "mm", "tube", "test"}));
  // Read back either way.
  const fs::path p = tmp_dir() / "one.json";
  io::write_solids(p, one);
  const auto all = io::read_solids(p);
  ASSERT_EQ(all.regions.size(), 1u);
  EXPECT_EQ(all.regions[0].name, "");
  EXPECT_EQ(io::read_solid_file(p).solid.control_points(), s.control_points());
}

TEST(SolidFile, TheSingleReaderTakesOneRegionAndRefusesSeveral) {
  auto m = muscle();
  const fs::path p = tmp_dir() / "regions.json";
  io::write_solids(p, m);
  try {
    io::read_solid_file(p);
    FAIL() << "two regions read as one solid";
  } catch (const DataError& e) {
    EXPECT_EQ(e.json_path(), "/regions");
    EXPECT_NE(e.reason().find("2 regions"), std::string::npos) << e.what();
  }
  m.regions.resize(1);
  io::write_solids(p, m);
  const auto f = io::read_solid_file(p);
  EXPECT_EQ(f.solid.control_points(), m.regions[0].solid.control_points());
  EXPECT_EQ(f.name, "soleus");
}

TEST(SolidFile, BadRegionsNameTheJsonPath) {
  const auto good = nlohmann::json::parse(io::solids_file_text(muscle()));
  const auto expect = [](const nlohmann::json& j, const std::string& path,
                         const std::string& words) {
    const fs::path p = write("bad_regions.json", j);
    try {
      io::read_solids(p);
      ADD_FAILURE() << "no error for " << path;
    } catch (const DataError& e) {
      EXPECT_EQ(e.json_path(), path) << e.what();
      EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
    }
  };
  auto j = good;
  j["regions"][1]["name"] = "posterior";
  expect(j, "/regions/1/name", "duplicate region name \"posterior\" (also at /regions/0/name)");
  j = good, j["regions"][0]["name"] = "";
  expect(j, "/regions/0/name", "needs a name");
  j = good, j["regions"][0].erase("name");
  expect(j, "/regions/0", "missing key \"name\"");
  j = good, j["regions"] = nlohmann::json::array();
  expect(j, "/regions", "at least 1");
  j = good, j["regions"][1]["control_points"][5] = {1, "x", 2};
  expect(j, "/regions/1/control_points/5/1", "expected a number");
  j = good, j["regions"][0]["knots"][2][4] = 0.9, j["regions"][0]["knots"][2][5] = 0.1;
  expect(j, "/regions/0/knots/2", "decrease");
  j = good, j["degree"] = {1, 2, 2};
  expect(j, "/degree", "does not belong at the top level");
  j = good, j["regions"][1] = 3;
  expect(j, "/regions/1", "expected a region object");
  EXPECT_THROW(io::solids_file_text({"mm", "", "", {{"a", tube()}, {"a", tube()}}}), Error);
  EXPECT_THROW(io::solids_file_text({"mm", "", "", {{"a", tube()}, {"", tube()}}}), Error);
  EXPECT_THROW(io::solids_file_text({"mm", "", "", {}}), Error);
  j = good, j["regions"][0]["color"] = {0.5, 1.2, 0};
  expect(j, "/regions/0/color/1", "in [0, 1], got 1.2");
  j = good, j["regions"][0]["color"] = {0.5, 1};
  expect(j, "/regions/0/color", "expected a colour [r, g, b]");
  j = good, j["regions"][1]["color"] = {0.5, "red", 1};
  expect(j, "/regions/1/color/1", "expected a number");
}

// The frame a label volume declares (LPS, RAS) is kept in either form; another is refused.
TEST(SolidFile, FrameRoundTrips) {
  auto m = muscle();
  m.frame = "RAS";
  const fs::path p = tmp_dir() / "framed.json";
  io::write_solids(p, m);
  EXPECT_EQ(io::read_solids(p).frame, "RAS");
  io::write_solid_file(p, {tube(), "mm", "tube", "", "LPS"});
  EXPECT_EQ(io::read_solid_file(p).frame, "LPS");
  auto j = nlohmann::json::parse(io::solids_file_text(m));
  j["frame"] = "RAI";
  const fs::path bad = write("bad_frame.json", j);
  try {
    io::read_solids(bad);
    ADD_FAILURE() << "an unknown frame read";
  } catch (const DataError& e) {
    EXPECT_EQ(e.json_path(), "/frame");
    EXPECT_NE(e.reason().find("unknown frame \"RAI\" (known: LPS, RAS"), std::string::npos)
        << e.what();
  }
}

// A region's colour (a label table's, bsfit --labels) is kept bit for bit, and a region without
// one stays without.
TEST(SolidFile, RegionColoursRoundTrip) {
  auto m = muscle();
  m.regions[1].color = std::array<double, 3>{0.1, 2.0 / 3.0, 1.0};
  const fs::path p = tmp_dir() / "coloured.json";
  io::write_solids(p, m);
  const auto back = io::read_solids(p);
  EXPECT_FALSE(back.regions[0].color.has_value());
  ASSERT_TRUE(back.regions[1].color.has_value());
  EXPECT_EQ(*back.regions[1].color, *m.regions[1].color);
}
