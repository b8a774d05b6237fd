// The grid input of bsfit (docs/formats/grid.md): fits exactly, bad files name the JSON path.
#include <bsolid/io/fit_input.hpp>
#include <bsolid/measures.hpp>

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
  const fs::path d = fs::path(BSOLID_TEST_TMP) / "grid_input" /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(d);
  return d;
}

// An elliptic tube sampled on nu x nv x nw points, u fastest.
nlohmann::json grid(int nu = 3, int nv = 8, int nw = 5) {
  nlohmann::json pts = nlohmann::json::array();
  for (int k = 0; k < nw; ++k)
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i) {
        const double r = 1.0 + i, t = 2 * std::numbers::pi * j / nv;
        pts.push_back({3 * r * std::cos(t), 2 * r * std::sin(t), 4.0 * k});
      }
  return {{"type", "grid"},         {"units", "mm"},
          {"degree", {1, 2, 2}},    {"periodic", {false, true, false}},
          {"counts", {nu, nv, nw}}, {"points", pts}};
}

fs::path write(const nlohmann::json& j, const std::string& name = "grid.json") {
  const fs::path p = tmp_dir() / name;
  std::ofstream(p) << j.dump();
  return p;
}

void expect_error(const nlohmann::json& j, const std::string& path, const std::string& words) {
  try {
    io::fit_input_file(write(j, "bad.json"));
    FAIL() << "no error for " << path;
  } catch (const DataError& e) {
    EXPECT_EQ(e.json_path(), path) << e.what();
    EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(GridInput, InterpolatesEveryPointAtUmax) {
  const auto j = grid();
  const io::FitResult r = io::fit_input_file(write(j));
  EXPECT_EQ(r.report.type, "grid");
  EXPECT_EQ(r.solid.distinct(1), 8);
  EXPECT_EQ(r.solid.stored_count(1), 10);  // wrapped: 8 + p
  ASSERT_TRUE(r.report.data_distance_max.has_value());
  // The report's own measure, and an independent check of one point through u_max: 1e-10 of the
  // model size (~20 mm) is far above the rounding of a cyclic solve of this size.
  EXPECT_LT(*r.report.data_distance_max, 1e-10 * 20);
  const auto um = collocation_parameters(periodic_uniform_knots(8, 2));
  // Sample j goes to the j-th smallest basis maximum in [0, 1): (j + 0.5) / 8 for degree 2.
  EXPECT_NEAR(um[3], 3.5 / 8, 1e-15);
  const auto& p = j["points"][(2 * 8 + 3) * 3 + 1];
  const Point x = r.solid.evaluate(0.5, um[3], 0.5);
  EXPECT_LT(glm::length(x - Point(p[0], p[1], p[2])), 1e-10 * 20);
}

TEST(GridInput, BadFiles) {
  const auto good = grid();
  auto j = good;
  j.erase("type");
  expect_error(j, "/", "missing key \"type\"");
  j = good, j["type"] = "grids";
  expect_error(j, "/type", "unknown input type");
  j = good, j["counts"] = {3, 8, 6};
  expect_error(j, "/points", "expected 3 x 8 x 6 = 144 points, got 120");
  j = good, j["points"][17] = {1.0, nullptr, 2.0};
  expect_error(j, "/points/17/1", "expected a number");
  j = good, j["points"][17][2] = "3";
  expect_error(j, "/points/17/2", "expected a number, got string");
  j = good, j["degree"] = {1, 2, 5};
  expect_error(j, "/counts/2", "cannot carry degree 5");
  j = good, j["degree"] = "2";
  expect_error(j, "/degree", "array of 3");
  j = good, j["periodic"] = {false, "yes", false};
  expect_error(j, "/periodic/1", "true or false");
  j = good, j["counts"][0] = 2.5;
  expect_error(j, "/counts/0", "integer");
  j = good, j.erase("points");
  expect_error(j, "/", "missing key \"points\"");
}

TEST(GridInput, InfiniteAndNonJsonNumbers) {
  // JSON has no NaN or infinity: 1e999 overflows to infinity and must be refused, a bare NaN is
  // not JSON at all.
  const fs::path p = tmp_dir() / "inf.json";
  std::string text = grid().dump();
  const auto at = text.find("[3.0,0.0,0.0]");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 13, "[1e999,0.0,0.0]");
  std::ofstream(p) << text;
  try {
    io::fit_input_file(p);
    FAIL();
  } catch (const DataError& e) {
    // The JSON parser stops at the overflow, so the message quotes the number, not a path.
    EXPECT_NE(std::string(e.what()).find("1e999"), std::string::npos) << e.what();
  }
  text.replace(at, 15, "[NaN,0.0,0.0]");
  std::ofstream(p, std::ios::trunc) << text;
  EXPECT_THROW(io::fit_input_file(p), DataError);
}
