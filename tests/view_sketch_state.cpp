// bssketch's state alone (src/view/sketch_state.cpp), without a window or VTK: undo and redo,
// adding, moving and deleting points of each curve, the keys, the profiles text read back, and the
// live fit. Points are stored as given and copied whole (undo keeps copies of the curves), so they
// are compared exactly; nlohmann::json writes a double with the digits that read back the same
// double, so the profiles text round-trips exactly too.
#include "view/sketch_state.hpp"

#include <bsolid/io/fit_input.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace bsolid;
using bsolid::view::SketchSummary;
using bsolid::view::detail::SketchState;
namespace fs = std::filesystem;

namespace {

fs::path tmp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(BSOLID_TEST_TMP) / "view_sketch_state" / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// n points around the z axis at height z, radius r, counter-clockwise seen from +z.
std::vector<Point> circle(double z, double r, int n) {
  std::vector<Point> p;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * 3.14159265358979 * i / n;
    p.push_back(Point(r * std::cos(t), r * std::sin(t), z));
  }
  return p;
}

// A state whose messages are kept, saving into `dir`.
struct Session {
  explicit Session(const fs::path& dir, bool untangle = true)
      : state(
            dir / "sketch.json", untangle, [this](const std::string& l) { said.push_back(l); },
            [this](const std::string& l) { logged.push_back(l); }) {}
  SketchState state;
  std::vector<std::string> said, logged;
};

void add_all(SketchState& s, SketchState::Part part, const std::vector<Point>& points) {
  s.set_mode(part);
  for (const Point& p : points) s.add(p);
}

}  // namespace

TEST(SketchState, UndoAndRedo) {
  Session t(tmp_dir());
  SketchState& s = t.state;
  const Point a(1, 2, 3), b(4, 5, 6), c(7, 8, 9);
  EXPECT_FALSE(s.undo());  // nothing yet: no change, no message
  EXPECT_FALSE(s.redo());
  EXPECT_TRUE(t.said.empty());
  s.add(a), s.add(b), s.add(c);
  ASSERT_EQ(s.undo_depth(), 3u);
  EXPECT_TRUE(s.undo());
  EXPECT_TRUE(s.undo());
  EXPECT_EQ(s.curves()[SketchState::Origin], std::vector<Point>{a});
  EXPECT_TRUE(s.redo());
  EXPECT_EQ(s.curves()[SketchState::Origin], (std::vector<Point>{a, b}));
  EXPECT_EQ(s.redo_depth(), 1u);
  // A new edit after an undo forgets what could be redone.
  s.add(c);
  EXPECT_EQ(s.redo_depth(), 0u);
  EXPECT_FALSE(s.redo());
  EXPECT_EQ(s.curves()[SketchState::Origin], (std::vector<Point>{a, b, c}));
  // Undo reaches back to the empty sketch, then stops.
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(s.undo());
  EXPECT_FALSE(s.undo());
  EXPECT_TRUE(s.curves()[SketchState::Origin].empty());
  EXPECT_EQ(s.redo_depth(), 3u);
  EXPECT_EQ(t.said.front(), "undo");
}

TEST(SketchState, EditsChangeTheCurrentCurveOnly) {
  Session t(tmp_dir());
  SketchState& s = t.state;
  add_all(s, SketchState::Insertion, {Point(0, 0, 1), Point(0, 1, 1)});
  add_all(s, SketchState::Axial, {Point(0, 0, 5)});
  add_all(s, SketchState::Middle, {Point(1, 0, 5), Point(0, 1, 5), Point(-1, 0, 5)});
  EXPECT_TRUE(s.curves()[SketchState::Origin].empty());
  EXPECT_EQ(s.curves()[SketchState::Insertion].size(), 2u);
  EXPECT_EQ(s.curves()[SketchState::Axial], std::vector<Point>{Point(0, 0, 5)});
  EXPECT_FALSE(s.on_bone());  // middle points stand off the bones; loop points lie on them
  s.set_mode(SketchState::Insertion);
  EXPECT_TRUE(s.on_bone());
  EXPECT_EQ(t.said.back(), "mode insertion");

  // A drag: many moves, one undo state, one refit at its end.
  const std::size_t depth = s.undo_depth(), fits = t.logged.size();
  s.move(1, Point(0, 2, 1));
  s.move(1, Point(0, 3, 1));
  EXPECT_EQ(s.undo_depth(), depth + 1);
  EXPECT_EQ(t.logged.size(), fits);
  EXPECT_TRUE(s.end_move());
  EXPECT_EQ(t.logged.size(), fits + 1);
  EXPECT_FALSE(s.end_move());  // a press released without a move moved nothing
  EXPECT_EQ(s.curves()[SketchState::Insertion][1], Point(0, 3, 1));
  s.undo();  // the whole drag at once
  EXPECT_EQ(s.curves()[SketchState::Insertion][1], Point(0, 1, 1));

  s.set_mode(SketchState::Middle);
  s.remove(0);
  EXPECT_EQ(t.said.back(), "deleted middle point 0");
  s.remove(-1);  // the last
  EXPECT_EQ(t.said.back(), "deleted middle point 1");
  EXPECT_EQ(s.curves()[SketchState::Middle], std::vector<Point>{Point(0, 1, 5)});
  s.clear();
  EXPECT_EQ(t.said.back(), "cleared the middle curve");
  EXPECT_TRUE(s.curves()[SketchState::Middle].empty());
  s.undo();
  EXPECT_EQ(s.curves()[SketchState::Middle].size(), 1u);
  EXPECT_EQ(s.curves()[SketchState::Insertion].size(), 2u);
}

TEST(SketchState, Keys) {
  using Effect = SketchState::KeyEffect;
  Session t(tmp_dir());
  SketchState& s = t.state;
  int asked = 0;
  const auto under = [&](int i) { return [&asked, i] { return ++asked, i; }; };
  const auto none = under(-1);
  EXPECT_EQ(s.key("I", false, none), Effect::Redraw);  // either case
  EXPECT_EQ(s.mode(), SketchState::Insertion);
  EXPECT_EQ(s.key("x", false, none), Effect::None);  // nothing to delete: the cursor not asked
  EXPECT_EQ(asked, 0);
  EXPECT_EQ(s.key("u", false, none), Effect::None);
  for (double y : {0.0, 1.0, 2.0}) s.add(Point(0, y, 0));
  EXPECT_EQ(s.key("x", false, under(1)), Effect::Redraw);
  EXPECT_EQ(asked, 1);
  EXPECT_EQ(s.curves()[SketchState::Insertion],
            (std::vector<Point>{Point(0, 0, 0), Point(0, 2, 0)}));
  EXPECT_EQ(s.key("Delete", false, none), Effect::Redraw);  // no point under the cursor: the last
  EXPECT_EQ(s.curves()[SketchState::Insertion], std::vector<Point>{Point(0, 0, 0)});
  EXPECT_EQ(s.key("z", true, none), Effect::Redraw);  // ctrl-z undoes, as u does
  EXPECT_EQ(s.curves()[SketchState::Insertion].size(), 2u);
  EXPECT_EQ(s.key("y", true, none), Effect::Redraw);
  EXPECT_EQ(s.curves()[SketchState::Insertion].size(), 1u);
  EXPECT_EQ(s.key("z", false, none), Effect::None);  // z alone is no key of the sketch
  EXPECT_EQ(s.key("n", false, none), Effect::Redraw);
  EXPECT_TRUE(s.curves()[SketchState::Insertion].empty());
  EXPECT_EQ(s.key("l", false, none), Effect::Redraw);
  EXPECT_TRUE(s.show_lattice());
  EXPECT_FALSE(s.show_fibres());
  EXPECT_EQ(s.key("l", false, none), Effect::Redraw);
  EXPECT_FALSE(s.show_lattice());
  EXPECT_EQ(s.key("h", false, none), Effect::Redraw);
  EXPECT_EQ(t.said.back().rfind("keys: ", 0), 0u);
  EXPECT_EQ(s.key("c", false, none), Effect::Camera);
  EXPECT_EQ(s.key("q", false, none), Effect::Quit);
  EXPECT_EQ(s.key("Escape", false, none), Effect::Quit);
  EXPECT_EQ(s.key("w", false, none), Effect::None);
  EXPECT_EQ(asked, 2);  // the two deletes only
}

TEST(SketchState, ProfilesTextReadsBack) {
  const fs::path dir = tmp_dir();
  Session t(dir);
  SketchState& s = t.state;
  fs::create_directories(dir / "bones");
  s.add_bone_file(dir / "bones" / "tibia.obj", 1);
  s.add_bone_file(dir / "foot.vtp", 1000);
  const std::vector<Point> origin = circle(0, 10, 5), insertion = circle(60, 8.25, 4),
                           middle = circle(30, 12.1, 3);
  add_all(s, SketchState::Origin, origin);
  add_all(s, SketchState::Insertion, insertion);
  add_all(s, SketchState::Axial, {Point(0.1, -0.2, 20), Point(0.3, 0.4, 40)});
  add_all(s, SketchState::Middle, middle);

  const nlohmann::json live = nlohmann::json::parse(s.profiles_text(false));
  // The live fit reads the bones as the saved file names them, for the bone's normal under each
  // loop (bsfit's leads), but does not snap to them: the points are on the bones.
  EXPECT_EQ(live["bones"], nlohmann::json::parse(s.profiles_text(true))["bones"]);
  EXPECT_EQ(live["fit"], (nlohmann::json{{"snap", false}}));
  // The axial curve saved runs from centroid to centroid through the inner points.
  ASSERT_EQ(live["axial"].size(), 4u);
  const auto& a = live["axial"];
  // The centroids are means of cos and sin over whole turns: 0 to within rounding, 1e-12 mm.
  for (int i : {0, 1}) {
    EXPECT_NEAR(a[0][i].get<double>(), 0, 1e-12);
    EXPECT_NEAR(a[3][i].get<double>(), 0, 1e-12);
  }
  EXPECT_EQ(a[0][2].get<double>(), 0);
  EXPECT_EQ(a[3][2].get<double>(), 60);

  s.save();
  const nlohmann::json saved = nlohmann::json::parse(std::ifstream(dir / "sketch.json"));
  EXPECT_EQ(saved["bones"],
            (nlohmann::json{"bones/tibia.obj", {{"file", "foot.vtp"}, {"scale", 1000}}}));
  EXPECT_FALSE(saved.contains("fit"));  // none loaded, none added
  EXPECT_EQ(t.said.back(), "saved " + (dir / "sketch.json").string());

  Session back(dir);
  back.state.load_profiles(dir / "sketch.json");
  for (int p = 0; p < 4; ++p) EXPECT_EQ(back.state.curves()[p], s.curves()[p]) << p;
  ASSERT_EQ(back.state.bone_files().size(), 2u);
  EXPECT_EQ(fs::absolute(back.state.bone_files()[0].path).lexically_normal(),
            (dir / "bones" / "tibia.obj").lexically_normal());
  EXPECT_EQ(back.state.bone_files()[1].scale, 1000);
  EXPECT_EQ(back.state.profiles_text(true), s.profiles_text(true));

  // A middle loop of fewer than 3 points is not one: it is left out.
  s.set_mode(SketchState::Middle);
  s.remove(-1);
  EXPECT_FALSE(nlohmann::json::parse(s.profiles_text(false)).contains("middle"));
}

TEST(SketchState, ProfilesFileErrors) {
  const fs::path dir = tmp_dir();
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  Session t(dir);
  EXPECT_THROW(t.state.load_profiles(write("grid.json", R"({"type": "grid"})")), DataError);
  try {
    t.state.load_profiles(
        write("bad.json", R"({"type": "profiles", "origin": [[0, 0, 0], [1, 2]]})"));
    FAIL() << "a two-number point was read";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("/origin/1"), std::string::npos) << e.what();
  }
}

TEST(SketchState, RefitNeedsThreePointsOnEachLoop) {
  Session t(tmp_dir());
  SketchState& s = t.state;
  add_all(s, SketchState::Origin, {Point(10, 0, 0), Point(0, 10, 0)});
  add_all(s, SketchState::Insertion, circle(60, 8, 3));
  EXPECT_FALSE(s.solid());
  EXPECT_EQ(s.fit_message(), "solid: needs 3 origin and 3 insertion points");
  EXPECT_EQ(t.logged.back(), s.fit_message());
  EXPECT_TRUE(s.certificate().empty());
  EXPECT_FALSE(s.fold_free());
  SketchSummary summary;
  summary.solid_fitted = true;
  s.report(summary);
  EXPECT_FALSE(summary.solid_fitted);
}

TEST(SketchState, RefitOfTwoLoopsIsFoldFree) {
  const fs::path dir = tmp_dir();
  Session t(dir);
  SketchState& s = t.state;
  // Two coaxial circles 60 mm apart, radii 10 and 8 mm: a truncated cone, far from folding.
  add_all(s, SketchState::Origin, circle(0, 10, 8));
  add_all(s, SketchState::Insertion, circle(60, 8, 5));
  ASSERT_TRUE(s.solid()) << s.fit_message();
  EXPECT_EQ(s.solid()->size(), 1u);
  EXPECT_TRUE(s.fold_free()) << s.certificate();
  EXPECT_NE(s.certificate().find("no fold (proven)"), std::string::npos) << s.certificate();
  EXPECT_FALSE(s.fold_at());
  EXPECT_NE(s.fit_message().find("control points, fitted in"), std::string::npos);
  // The live fit is bsfit's fit of the same text: the same control points, to 1e-9 mm (the same
  // computation; the margin only for a summation order that threads might change).
  const io::FitResult r = io::fit_input_text(s.profiles_text(false), dir / "sketch.json");
  const BSplineSolid& live = s.solid()->front().solid;
  ASSERT_EQ(live.distinct(0), r.solid.distinct(0));
  ASSERT_EQ(live.distinct(1), r.solid.distinct(1));
  ASSERT_EQ(live.distinct(2), r.solid.distinct(2));
  for (int k = 0; k < live.distinct(2); ++k)
    for (int j = 0; j < live.distinct(1); ++j)
      for (int i = 0; i < live.distinct(0); ++i)
        EXPECT_LT(glm::length(live.control_point(i, j, k) - r.solid.control_point(i, j, k)), 1e-9);
  SketchSummary summary;
  s.report(summary);
  EXPECT_TRUE(summary.solid_fitted && summary.fold_free);
  EXPECT_EQ(summary.certificate, s.certificate());
  // Undoing three of the five insertion points leaves too few: the solid goes with them.
  s.undo(), s.undo(), s.undo();
  EXPECT_FALSE(s.solid());
  EXPECT_TRUE(s.certificate().empty());
}
