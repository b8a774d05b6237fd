// Personalised OpenSim models (src/io/personalise.cpp): the Sacks & Roy force against numbers
// worked by hand, the split of a label over several muscles by their original forces, sides from
// label names, the report of what was left alone, the model copy read back, and a bad muscle map
// refused naming its file, line and what is wrong.
#include <bsolid/errors.hpp>
#include <bsolid/io/osim.hpp>
#include <bsolid/io/personalise.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

namespace fs = std::filesystem;
using namespace bsolid;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  const fs::path d = fs::path(BSOLID_TEST_TMP) / "personalise";
  fs::create_directories(d);
  std::ofstream(d / name, std::ios::binary) << text;
  return d / name;
}

std::string muscle(const std::string& name, double force, double length, const char* pennation) {
  std::string s = "<Millard2012EquilibriumMuscle name=\"" + name + "\">\n";
  s += "<max_isometric_force>" + std::to_string(force) + "</max_isometric_force>\n";
  s += "<optimal_fiber_length>" + std::to_string(length) + "</optimal_fiber_length>\n";
  if (pennation)
    s +=
        std::string("<pennation_angle_at_optimal>") + pennation + "</pennation_angle_at_optimal>\n";
  s += R"(<GeometryPath name="path"><PathPointSet><objects>
<PathPoint name="o"><socket_parent_frame>/ground</socket_parent_frame><location>0 1 0</location></PathPoint>
<PathPoint name="i"><socket_parent_frame>/bodyset/arm</socket_parent_frame><location>0 0 0</location></PathPoint>
</objects></PathPointSet></GeometryPath></Millard2012EquilibriumMuscle>
)";
  return s;
}

// Five muscles on a one-body model. glut_max2_r's pennation is 60 degrees (cos = 1/2), written
// with 17 digits; ercspn_r has none (OpenSim's default 0).
fs::path model_file() {
  std::string m = R"(<?xml version="1.0"?><OpenSimDocument Version="40000"><Model name="toy">
<!-- a comment the copy keeps -->
<Ground name="ground"/>
<BodySet><objects><Body name="arm"><mass>2</mass></Body></objects></BodySet>
<JointSet><objects><WeldJoint name="w"><socket_parent_frame>/ground</socket_parent_frame>
<socket_child_frame>/bodyset/arm</socket_child_frame></WeldJoint></objects></JointSet>
<ForceSet><objects>
)";
  m += muscle("glut_max1_r", 100, 0.1, "0");
  m += muscle("glut_max2_r", 300, 0.2, "1.0471975511965976");
  m += muscle("ercspn_r", 500, 0.05, nullptr);
  m += muscle("ercspn_l", 500, 0.05, "0");
  m += muscle("soleus_r", 1000, 0.05, "0.3");
  m += "</objects></ForceSet></Model></OpenSimDocument>\n";
  return write("toy.osim", m);
}

fs::path map_file() {
  return write("map.csv",
               "# a map\nlabel,muscle\ngluteus_maximus,glut_max1\ngluteus_maximus,glut_max2\n"
               "\nautochthon,ercspn\r\n");
}

// bsfit --labels --json's report, in mm: 400 cm^3 of gluteus maximus, 100 cm^3 of the right
// autochthon, the left one refused, and a liver the map does not name.
fs::path fit_file() {
  return write("fit.json", R"({"units": "mm", "labels": [
 {"label": 81, "name": "gluteus_maximus_right", "status": "fitted", "volume": 400000},
 {"label": 87, "name": "Autochthon, right", "status": "fitted", "volume": 100000,
  "cut_by_field_of_view": true},
 {"label": 86, "name": "autochthon_left", "status": "refused", "why": "folded"},
 {"label": 5, "name": "liver", "status": "fitted", "volume": 1500000}]})");
}

const io::PersonalisedMuscle& changed(const io::Personalisation& p, const std::string& name) {
  for (const auto& c : p.changed)
    if (c.muscle == name) return c;
  throw std::runtime_error("not changed: " + name);
}

void expect_map_error(const std::string& text, const std::string& where, const std::string& words) {
  const fs::path p = write("bad.csv", text);
  try {
    io::read_muscle_map(p);
    ADD_FAILURE() << "no error; expected one with: " << words;
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), p.string());
    EXPECT_EQ(e.json_path(), where) << e.what();
    EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
  }
}

}  // namespace

// PCSA = V cos(alpha) / L_opt and F = PCSA x sigma, by hand: 300 cm^3 at 60 degrees and 0.1 m
// is 3e-4 x 0.5 / 0.1 = 1.5e-3 m^2 = 15 cm^2, 900 N at 60 N/cm^2. 1e-14 relative: cos(pi/3) is
// 0.5 within one rounding, and three more operations.
TEST(Personalise, SacksRoyFormula) {
  const double a = io::pcsa(3e-4, std::numbers::pi / 3, 0.1);
  EXPECT_NEAR(a, 1.5e-3, 1e-14 * 1.5e-3);
  EXPECT_NEAR(io::max_isometric_force(a, 60), 900, 1e-14 * 900);
  EXPECT_DOUBLE_EQ(io::max_isometric_force(io::pcsa(2e-4, 0, 0.05), 25), 1000);  // 40 cm^2
  const auto s = io::volume_shares({100, 200, 300});
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0], 1.0 / 6);
  EXPECT_DOUBLE_EQ(s[1], 2.0 / 6);
  EXPECT_DOUBLE_EQ(s[2], 3.0 / 6);
  EXPECT_TRUE(io::volume_shares({0, 0}).empty());
}

TEST(Personalise, SidesFromLabelNames) {
  EXPECT_EQ(io::normalise_label_name(" Autochthon, left "), "autochthon_left");
  const auto check = [](const std::string& name, char side, const std::string& base) {
    const auto s = io::label_side(name);
    EXPECT_EQ(s.side, side) << name;
    EXPECT_EQ(s.base, base) << name;
  };
  check("left_erector_spinae", 'l', "erector_spinae");  // MuscleMap
  check("iliopsoas_right", 'r', "iliopsoas");           // TotalSegmentator
  check("Gluteus maximus (Right)", 'r', "gluteus_maximus");
  check("soleus_L", 'l', "soleus");
  check("r_soleus", 'r', "soleus");
  check("liver", 0, "liver");
  check("l", 0, "l");  // a lone "l" is a name, not a side
}

// The numbers by hand (sigma = 60 N/cm^2): gluteus maximus 400 cm^3 splits 100 : 300 by the
// original forces, so glut_max1_r has 100 cm^3 at 0 rad over 0.1 m = 10 cm^2 -> 600 N and
// glut_max2_r 300 cm^3 x 0.5 / 0.2 m = 7.5 cm^2 -> 450 N; ercspn_r 100 cm^3 / 0.05 m = 20 cm^2
// -> 1200 N. 1e-12 relative: a few roundings of the unit conversions and cos(pi/3).
TEST(Personalise, ForcesByHand) {
  const io::OsimModel model = io::read_osim(model_file());
  const io::MuscleMap map = io::read_muscle_map(map_file());
  ASSERT_EQ(map.rows.size(), 3u);
  EXPECT_EQ(map.rows[2].line, 6);
  const auto labels = io::read_fitted_labels(fit_file());
  ASSERT_EQ(labels.size(), 4u);
  EXPECT_NEAR(labels[0].volume, 4e-4, 1e-12 * 4e-4);
  const io::Personalisation p = io::personalise(model, map, labels, 60);
  ASSERT_EQ(p.changed.size(), 3u);
  const auto& g1 = changed(p, "glut_max1_r");
  const auto& g2 = changed(p, "glut_max2_r");
  const auto& e = changed(p, "ercspn_r");
  EXPECT_NEAR(g1.share, 0.25, 1e-15);
  EXPECT_NEAR(g2.share, 0.75, 1e-15);
  EXPECT_NEAR(g1.new_force, 600, 600e-12);
  EXPECT_NEAR(g2.new_force, 450, 450e-12);
  EXPECT_NEAR(e.new_force, 1200, 1200e-12);
  EXPECT_NEAR(g2.pcsa, 7.5e-4, 7.5e-16);
  EXPECT_EQ(g1.old_force, 100);
  EXPECT_EQ(e.label, "Autochthon, right");
  EXPECT_TRUE(e.cut_by_field_of_view);
  EXPECT_EQ(e.pennation_angle_at_optimal, 0);

  ASSERT_EQ(p.unchanged.size(), 2u);
  EXPECT_EQ(p.unchanged[0].muscle, "ercspn_l");
  EXPECT_NE(p.unchanged[0].why.find("refused: folded"), std::string::npos) << p.unchanged[0].why;
  EXPECT_EQ(p.unchanged[1].muscle, "soleus_r");
  EXPECT_EQ(p.unchanged[1].why, "no label in the map");
  ASSERT_EQ(p.unused_labels.size(), 2u);
  EXPECT_EQ(p.unused_labels[1].label, "liver");

  // Specific tension scales every force.
  const io::Personalisation q = io::personalise(model, map, labels, 30);
  EXPECT_NEAR(changed(q, "ercspn_r").new_force, 600, 600e-12);
}

// The copy holds the new forces (17 digits: read back exactly) and everything else as it was.
TEST(Personalise, WritesTheModelCopy) {
  const io::OsimModel model = io::read_osim(model_file());
  const auto p = io::personalise(model, io::read_muscle_map(map_file()),
                                 io::read_fitted_labels(fit_file()), 60);
  const fs::path out = fs::path(BSOLID_TEST_TMP) / "personalise" / "toy-personal.osim";
  io::write_osim_forces(model, p.forces(), out);
  const io::OsimModel back = io::read_osim(out);
  ASSERT_EQ(back.muscles().size(), model.muscles().size());
  for (const auto& m : model.muscles()) {
    const auto& b = back.muscle(m.name);
    const auto f = p.forces();
    EXPECT_EQ(b.max_isometric_force, f.count(m.name) ? f.at(m.name) : m.max_isometric_force)
        << m.name;
    EXPECT_EQ(b.optimal_fiber_length, m.optimal_fiber_length);
    EXPECT_TRUE(std::isnan(b.pennation_angle_at_optimal) ==
                std::isnan(m.pennation_angle_at_optimal));
    EXPECT_EQ(b.path.size(), m.path.size());
  }
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("a comment the copy keeps"), std::string::npos);
  EXPECT_THROW(io::write_osim_forces(model, {{"nope", 1.0}}, out), Error);
}

TEST(Personalise, BadMapNamesFileAndLine) {
  expect_map_error("muscle,label\na,b\n", "line 1", "expected the header \"label,muscle\"");
  expect_map_error("# only a comment\n", "", "no header");
  expect_map_error("label,muscle\n", "", "no rows");
  expect_map_error("label,muscle\nsoleus,soleus,extra\n", "line 2", "expected 2 fields");
  expect_map_error("label,muscle\nsoleus\n", "line 2", "expected 2 fields");
  expect_map_error("label,muscle\nsoleus,\n", "line 2", "the muscle name is empty");
  expect_map_error("label,muscle\n,soleus\n", "line 2", "the label name is empty");
  expect_map_error("label,muscle\n# c\nsoleus,sol eus\n", "line 3", "is not a model muscle");
  expect_map_error("label,muscle\nsoleus,soleus\nsoleus,soleus\n", "line 3", "there twice");
  expect_map_error("label,muscle\nsoleus,soleus\ngastrocnemius,soleus\n", "line 3",
                   "already mapped from another label on line 2");
  expect_map_error("label,muscle\n\"soleus,soleus\n", "line 2", "quoted field is not closed");
  expect_map_error("label,muscle\n---,soleus\n", "line 2", "has no letters or digits");
  // A quoted label may hold a comma.
  const auto m = io::read_muscle_map(write("quoted.csv", "label,muscle\n\"soleus, x\",soleus\n"));
  EXPECT_EQ(m.rows.at(0).label, "soleus_x");

  // A muscle the model does not have (as written, nor with a side) names the map's line.
  const fs::path bad = write("unknown.csv", "label,muscle\nautochthon,ercspn\nsoleus,solues\n");
  try {
    io::personalise(io::read_osim(model_file()), io::read_muscle_map(bad),
                    io::read_fitted_labels(fit_file()), 60);
    ADD_FAILURE() << "no error for an unknown muscle";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), bad.string());
    EXPECT_EQ(e.json_path(), "line 3");
    EXPECT_NE(e.reason().find("solues (nor solues_r, solues_l) is not a muscle"), std::string::npos)
        << e.what();
  }
}

TEST(Personalise, BadFitReport) {
  const auto expect = [](const std::string& text, const std::string& where,
                         const std::string& words) {
    const fs::path p = write("badfit.json", text);
    try {
      io::read_fitted_labels(p);
      ADD_FAILURE() << "no error; expected one with: " << words;
    } catch (const DataError& e) {
      EXPECT_EQ(e.file(), p.string());
      EXPECT_EQ(e.json_path(), where) << e.what();
      EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
    }
  };
  expect(R"({"regions": []})", "/", "expected the report of bsfit --labels");
  expect(R"({"units": "in", "labels": []})", "/units", "unknown units");
  expect(R"({"units": "mm", "labels": [{"label": 1, "name": "a", "status": "fitted"}]})",
         "/labels/0", "missing key \"volume\"");
  expect(R"({"units": "mm", "labels": [{"label": 1, "name": "a", "status": "fitted",
          "volume": -3}]})",
         "/labels/0/volume", "must be positive");
}
