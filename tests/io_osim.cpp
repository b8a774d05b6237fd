// io::read_osim on small models written here, checked against closed forms: a SimmSpline
// reproduces a cubic (the Forsythe-Malcolm-Moler end conditions are exact for cubics) and
// continues linearly outside its knots; Linear, Polynomial and Multiplier functions; a Pin joint
// with rotated offset frames, a Weld and a Slider; a two-point path about the pin whose length and
// moment arm are known in closed form; conditional and moving points; errors naming the file and
// the XML path. On gait2392 (shared data, when present) the counts and soleus_r's parameters as
// the file states them, and its moment arm as OpenSim 4.6 measured it (tests/osim/osim_pose.py
// compares the whole model with OpenSim itself).
#include <bsolid/errors.hpp>
#include <bsolid/io/osim.hpp>
#include <bsolid/knots.hpp>
#include <bsolid/nesting.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using namespace bsolid;

fs::path write(const std::string& name, const std::string& text) {
  const fs::path d = fs::path(BSOLID_TEST_TMP) / "osim";
  fs::create_directories(d);
  std::ofstream(d / name) << text;
  return d / name;
}

std::string axis(const char* name, const char* coordinate, const char* dir, const std::string& f) {
  return std::string("<TransformAxis name=\"") + name + "\"><coordinates>" + coordinate +
         "</coordinates><axis>" + dir + "</axis>" + f + "</TransformAxis>";
}
const std::string kZero = "<Constant name=\"function\"><value>0</value></Constant>";

double cubic(double x) {
  return 0.3 * x * x * x - x * x + 0.5 * x + 2;
}

// ground -> slide: a CustomJoint translating along x, y, z by a SimmSpline of a cubic, a
// LinearFunction and a MultiplierFunction of a PolynomialFunction of q.
std::string function_model() {
  std::string xs, ys;
  for (double x : {-1.0, -0.4, 0.1, 0.35, 1.2, 2.0}) {
    xs += std::to_string(x) + " ";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g ", cubic(x));
    ys += buf;
  }
  return R"(<?xml version="1.0"?><OpenSimDocument Version="40000"><Model name="f">
<Ground name="ground"/><BodySet><objects><Body name="slide"><mass>1</mass></Body></objects></BodySet>
<JointSet><objects><CustomJoint name="j"><socket_parent_frame>/ground</socket_parent_frame>
<socket_child_frame>/bodyset/slide</socket_child_frame>
<coordinates><Coordinate name="q"><default_value>0.2</default_value><range>-1 2</range></Coordinate></coordinates>
<SpatialTransform>)" +
         axis("rotation1", "", "1 0 0", kZero) + axis("rotation2", "", "0 1 0", kZero) +
         axis("rotation3", "", "0 0 1", kZero) +
         axis("translation1", "q", "1 0 0",
              "<SimmSpline name=\"function\"><x>" + xs + "</x><y>" + ys + "</y></SimmSpline>") +
         axis("translation2", "q", "0 1 0",
              "<LinearFunction name=\"function\"><coefficients>2 0.5</coefficients>"
              "</LinearFunction>") +
         axis("translation3", "q", "0 0 1",
              "<MultiplierFunction name=\"function\"><function><PolynomialFunction>"
              "<coefficients>1 0 -2</coefficients></PolynomialFunction></function>"
              "<scale>3</scale></MultiplierFunction>") +
         "</SpatialTransform></CustomJoint></objects></JointSet></Model></OpenSimDocument>";
}

TEST(IoOsim, FunctionsOfACustomJoint) {
  const io::OsimModel m = io::read_osim(write("functions.osim", function_model()));
  ASSERT_EQ(m.bodies().size(), 2u);
  EXPECT_EQ(m.bodies()[0].name, "ground");
  EXPECT_FALSE(m.coordinate("q").rotational);  // it drives translations only
  // The spline's end conditions are exact for a cubic: reproduced to rounding (1e-12 m).
  for (double q : {-0.9, -0.4, 0.0, 0.2, 0.7, 1.5, 1.99}) {
    const auto x = m.pose({{"q", q}}).at("slide").translation;
    EXPECT_NEAR(x.x, cubic(q), 1e-12) << q;
    EXPECT_NEAR(x.y, 2 * q + 0.5, 1e-15) << q;
    EXPECT_NEAR(x.z, 3 * (q * q - 2), 1e-14) << q;
  }
  // Outside the knots: the end value plus the end slope (the cubic's derivative) times the step.
  const double slope_hi = 0.9 * 4 - 2 * 2 + 0.5;
  EXPECT_NEAR(m.pose({{"q", 2.5}}).at("slide").translation.x, cubic(2) + 0.5 * slope_hi, 1e-12);
  const double slope_lo = 0.9 - 2 * -1.0 + 0.5;
  EXPECT_NEAR(m.pose({{"q", -1.5}}).at("slide").translation.x, cubic(-1) - 0.5 * slope_lo, 1e-12);
  // The default coordinate when none is given.
  EXPECT_NEAR(m.pose().at("slide").translation.y, 2 * 0.2 + 0.5, 1e-15);
}

// ground -> arm (PinJoint; the ground's frame at (0, 1, 0) turned 0.3 rad about z, the arm's at
// (0, 0.5, 0)), arm -> hand (WeldJoint at the arm's (0, -0.5, 0)), ground -> cart (SliderJoint).
// A muscle from the ground at (0.2, 1, 0) to the arm at (0, -0.2, 0), 0.7 below the pin; a
// conditional point active for q in [0, 0.5]; a moving point whose x is q.
const char* kPinModel = R"(<?xml version="1.0"?><OpenSimDocument Version="40000"><Model name="pin">
<Ground name="ground"/>
<BodySet><objects>
 <Body name="arm"><mass>2</mass><attached_geometry><Mesh name="g"><scale_factors>1 2 3</scale_factors>
   <mesh_file>arm.vtp</mesh_file></Mesh></attached_geometry></Body>
 <Body name="hand"><mass>1</mass></Body><Body name="cart"><mass>1</mass></Body>
</objects></BodySet>
<JointSet><objects>
 <PinJoint name="elbow"><socket_parent_frame>ground_offset</socket_parent_frame>
  <socket_child_frame>arm_offset</socket_child_frame>
  <coordinates><Coordinate name="q"><default_value>0.4</default_value><range>-1 1</range></Coordinate></coordinates>
  <frames>
   <PhysicalOffsetFrame name="ground_offset"><socket_parent>/ground</socket_parent>
    <translation>0 1 0</translation><orientation>0 0 0.3</orientation></PhysicalOffsetFrame>
   <PhysicalOffsetFrame name="arm_offset"><socket_parent>/bodyset/arm</socket_parent>
    <translation>0 0.5 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
  </frames></PinJoint>
 <WeldJoint name="wrist"><socket_parent_frame>arm_end</socket_parent_frame>
  <socket_child_frame>/bodyset/hand</socket_child_frame>
  <frames><PhysicalOffsetFrame name="arm_end"><socket_parent>/bodyset/arm</socket_parent>
    <translation>0 -0.5 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></frames>
 </WeldJoint>
 <SliderJoint name="rail"><socket_parent_frame>/ground</socket_parent_frame>
  <socket_child_frame>/bodyset/cart</socket_child_frame>
  <coordinates><Coordinate name="s"><default_value>0.25</default_value><range>0 1</range></Coordinate></coordinates>
 </SliderJoint>
</objects></JointSet>
<ForceSet><objects>
 <Millard2012EquilibriumMuscle name="flexor"><max_isometric_force>500</max_isometric_force>
  <optimal_fiber_length>0.1</optimal_fiber_length><tendon_slack_length>0.2</tendon_slack_length>
  <pennation_angle_at_optimal>0.1</pennation_angle_at_optimal>
  <GeometryPath name="path"><PathPointSet><objects>
   <PathPoint name="o"><socket_parent_frame>/ground</socket_parent_frame><location>0.2 1 0</location></PathPoint>
   <PathPoint name="i"><socket_parent_frame>/bodyset/arm</socket_parent_frame><location>0 -0.2 0</location></PathPoint>
  </objects></PathPointSet></GeometryPath></Millard2012EquilibriumMuscle>
 <Thelen2003Muscle name="odd"><GeometryPath><PathPointSet><objects>
   <PathPoint name="a"><socket_parent_frame>/ground</socket_parent_frame><location>0 0 0</location></PathPoint>
   <ConditionalPathPoint name="c"><socket_parent_frame>/bodyset/hand</socket_parent_frame>
    <location>0 0 0</location><socket_coordinate>/jointset/elbow/q</socket_coordinate><range>0 0.5</range></ConditionalPathPoint>
   <MovingPathPoint name="m"><socket_parent_frame>/bodyset/cart</socket_parent_frame>
    <socket_x_coordinate>/jointset/elbow/q</socket_x_coordinate><socket_y_coordinate>/jointset/rail/s</socket_y_coordinate>
    <socket_z_coordinate>/jointset/elbow/q</socket_z_coordinate>
    <x_location><LinearFunction><coefficients>1 0</coefficients></LinearFunction></x_location>
    <y_location><Constant><value>0.1</value></Constant></y_location>
    <z_location><Constant><value>0</value></Constant></z_location></MovingPathPoint>
  </objects></PathPointSet><PathWrapSet><objects><WrapCylinder name="w"/></objects></PathWrapSet></GeometryPath></Thelen2003Muscle>
</objects></ForceSet></Model></OpenSimDocument>)";

TEST(IoOsim, PinWeldSliderAndAPathAboutThePin) {
  const fs::path file = write("pin.osim", kPinModel);
  std::ofstream(file.parent_path() / "arm.vtp") << "";  // the mesh is looked up, not read
  const io::OsimModel m = io::read_osim(file);
  EXPECT_EQ(m.name(), "pin");
  ASSERT_EQ(m.joints().size(), 3u);
  EXPECT_EQ(m.joints()[0].parent, "ground");
  EXPECT_EQ(m.joints()[0].child, "arm");
  EXPECT_TRUE(m.coordinate("q").rotational);
  EXPECT_FALSE(m.coordinate("s").rotational);
  const auto& arm = m.body("arm");
  ASSERT_EQ(arm.meshes.size(), 1u);
  EXPECT_EQ(arm.meshes[0].scale, Vector(1, 2, 3));
  EXPECT_EQ(arm.meshes[0].found, file.parent_path() / "arm.vtp");
  EXPECT_TRUE(m.body("hand").meshes.empty());

  for (double q : {-0.8, 0.0, 0.4, 0.9}) {
    const double phi = q + 0.3;  // the offset's turn plus the pin's
    const auto x = m.pose({{"q", q}, {"s", 0.6}});
    // 1e-15: a few roundings of unit-size sines and cosines.
    const Point arm_origin = x.at("arm").translation;
    EXPECT_NEAR(arm_origin.x, 0.5 * std::sin(phi), 1e-15);
    EXPECT_NEAR(arm_origin.y, 1 - 0.5 * std::cos(phi), 1e-15);
    EXPECT_NEAR(x.at("arm").rotation[0][0], std::cos(phi), 1e-15);  // [col][row]
    EXPECT_NEAR(x.at("arm").rotation[0][1], std::sin(phi), 1e-15);
    const Point hand = x.at("hand").translation;
    EXPECT_NEAR(hand.x, std::sin(phi), 1e-15);
    EXPECT_NEAR(hand.y, 1 - std::cos(phi), 1e-15);
    EXPECT_EQ(x.at("cart").translation, Vector(0.6, 0, 0));

    // |origin - insertion|^2 = 0.2^2 + 0.7^2 - 2 (0.2)(0.7) sin(phi); -dL/dq = 0.14 cos(phi) / L.
    const double L = std::sqrt(0.53 - 0.28 * std::sin(phi));
    EXPECT_NEAR(m.path_length("flexor", {{"q", q}}), L, 1e-15);
    // The central difference (h = 1e-6) errs by ~h^2 L''' + eps L / h, about 1e-10 m.
    EXPECT_NEAR(m.moment_arm("flexor", "q", {{"q", q}}), 0.14 * std::cos(phi) / L, 1e-9);
    // The geometric one is exact: rounding only.
    EXPECT_NEAR(m.geometric_moment_arm("flexor", "q", {{"q", q}}), 0.14 * std::cos(phi) / L, 1e-15);

    const auto odd = m.path_in_ground("odd", {{"q", q}, {"s", 0.6}});
    ASSERT_EQ(odd.size(), 3u);
    EXPECT_EQ(odd[1].active, q >= 0 && q <= 0.5);
    EXPECT_NEAR(glm::distance(odd[1].position, hand), 0, 1e-15);
    EXPECT_NEAR(glm::distance(odd[2].position, Point(0.6 + q, 0.1, 0)), 0, 1e-15);
    // The inactive point is left out of the length.
    const double direct = glm::length(odd[2].position);
    const double via =
        glm::length(odd[1].position) + glm::distance(odd[1].position, odd[2].position);
    EXPECT_NEAR(m.path_length("odd", {{"q", q}, {"s", 0.6}}), odd[1].active ? via : direct, 1e-15);
  }
  const auto& flexor = m.muscle("flexor");
  EXPECT_EQ(flexor.type, "Millard2012EquilibriumMuscle");
  EXPECT_EQ(flexor.max_isometric_force, 500);
  EXPECT_EQ(flexor.optimal_fiber_length, 0.1);
  EXPECT_TRUE(std::isnan(m.muscle("odd").max_contraction_velocity));  // absent
  EXPECT_EQ(m.muscle("odd").wrap_objects, 1);
  EXPECT_EQ(m.muscle("odd").path[2].type, "MovingPathPoint");
  EXPECT_EQ(m.muscle("odd").path[2].location, Point(0.4, 0.1, 0));  // at the defaults
  EXPECT_THROW(m.geometric_moment_arm("odd", "q"), Error);          // a point moves with q
  EXPECT_THROW(m.geometric_moment_arm("flexor", "s"), Error);       // a slider does not turn
  EXPECT_THROW(m.values({{"elbow_angle", 1}}), Error);
  EXPECT_THROW(m.path_length("biceps"), Error);
}

// The arm's mesh (a tetrahedron, scale factors 1 2 3) placed in ground as OpenSim draws it: each
// vertex scaled, turned by phi = q + 0.3 about z and moved to the arm's origin
// (0.5 sin phi, 1 - 0.5 cos phi, 0), then in millimetres; the path's active points alike.
TEST(IoOsim, PosedBoneMeshesAndPathPoints) {
  const fs::path dir = fs::path(BSOLID_TEST_TMP) / "osim-meshes";
  fs::create_directories(dir);
  std::string text = kPinModel;
  text.replace(text.find("arm.vtp"), 7, "arm.obj");
  std::ofstream(dir / "pin.osim") << text;
  // Coordinates exact in single precision (OpenMesh reads floats).
  std::ofstream(dir / "arm.obj") << "v 0 0 0\nv 0.125 0 0\nv 0 0.125 0\nv 0 0 0.125\n"
                                    "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
  const io::OsimModel m = io::read_osim(dir / "pin.osim");
  const Point corners[4] = {Point(0.0), Point(0.125, 0, 0), Point(0, 0.25, 0), Point(0, 0, 0.375)};
  for (double q : {-0.8, 0.4}) {
    const auto meshes = io::posed_bone_meshes(m, {"arm"}, {{"q", q}}, 1000);
    ASSERT_EQ(meshes.size(), 1u);
    EXPECT_EQ(meshes[0].name, "arm/arm.obj");
    ASSERT_EQ(meshes[0].vertices.size(), 4u);
    const double phi = q + 0.3, c = std::cos(phi), sn = std::sin(phi);
    for (int i = 0; i < 4; ++i) {
      const Point& v = corners[i];
      const Point expected =
          1000.0 * Point(c * v.x - sn * v.y + 0.5 * sn, sn * v.x + c * v.y + 1 - 0.5 * c, v.z);
      // 1e-12 mm: a few roundings of millimetre-size products.
      EXPECT_NEAR(glm::distance(meshes[0].vertices[i], expected), 0, 1e-12) << i;
    }
    // The inactive conditional point (q outside [0, 0.5]) is left out.
    const auto points = io::path_points_in_ground(m, "odd", {{"q", q}, {"s", 0.6}}, 1000);
    EXPECT_EQ(points.size(), q >= 0 && q <= 0.5 ? 3u : 2u);
    EXPECT_NEAR(glm::distance(points.back(), 1000.0 * Point(0.6 + q, 0.1, 0)), 0, 1e-12);
  }
  const auto message = [&](const std::vector<std::string>& bodies) {
    try {
      io::posed_bone_meshes(m, bodies, {}, 1);
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({"leg"}).find("no body \"leg\" in the model (bodies: arm, hand, cart)"),
            std::string::npos)
      << message({"leg"});
  EXPECT_NE(message({"hand"}).find("body \"hand\" has no mesh geometry"), std::string::npos);
  fs::remove(dir / "arm.obj");
  const io::OsimModel lost = io::read_osim(dir / "pin.osim");
  try {
    io::posed_bone_meshes(lost, {"arm"}, {}, 1);
    ADD_FAILURE() << "a mesh not found was accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("\"arm.obj\" was found neither"), std::string::npos)
        << e.what();
  }
}

TEST(IoOsim, WritesAMuscleIntoACopyAndReadsItBack) {
  const fs::path file = write("pin-write.osim", kPinModel);
  const io::OsimModel m = io::read_osim(file);
  io::OsimMuscle added;
  added.name = "added";
  added.type = "Thelen2003Muscle";
  added.max_isometric_force = 123.456789012345678;
  added.optimal_fiber_length = 0.1 / 3;
  added.tendon_slack_length = 0.2;
  added.pennation_angle_at_optimal = 0.3;
  added.max_contraction_velocity = 10;
  added.ignore_tendon_compliance = true;
  const auto point = [](std::string name, std::string body, Point at) {
    io::OsimPathPoint p;
    p.name = std::move(name);
    p.type = "PathPoint";
    p.body = std::move(body);
    p.location = at;
    return p;
  };
  added.path = {point("a", "ground", {0.2, 1, 0}), point("b", "arm", {0, -0.2, 0}),
                point("c", "hand", {0.1, 0, 0})};
  const io::OsimModel with = m.with_muscle(added);
  EXPECT_EQ(with.muscles().size(), 3u);
  EXPECT_EQ(m.muscles().size(), 2u);  // the original is unchanged
  // a-b is the flexor's path; b-c runs from 0.7 below the pin to 1 below it plus 0.1 sideways.
  const double phi = 0.4 + 0.3;
  const double ab = std::sqrt(0.53 - 0.28 * std::sin(phi)), bc = std::sqrt(0.3 * 0.3 + 0.1 * 0.1);
  EXPECT_NEAR(with.path_length("added"), ab + bc, 1e-15);

  const fs::path out = fs::path(BSOLID_TEST_TMP) / "osim" / "written.osim";
  fs::remove(out);
  io::write_osim_with_muscle(m, added, out);
  const io::OsimModel back = io::read_osim(out);
  ASSERT_EQ(back.muscles().size(), 3u);
  const auto& r = back.muscle("added");
  // Written with 17 significant digits: read back to the last bit.
  EXPECT_EQ(r.type, "Thelen2003Muscle");
  EXPECT_EQ(r.max_isometric_force, added.max_isometric_force);
  EXPECT_EQ(r.optimal_fiber_length, added.optimal_fiber_length);
  EXPECT_EQ(r.tendon_slack_length, 0.2);
  EXPECT_EQ(r.pennation_angle_at_optimal, 0.3);
  EXPECT_TRUE(r.ignore_tendon_compliance);
  ASSERT_EQ(r.path.size(), 3u);
  EXPECT_EQ(r.path[1].body, "arm");
  EXPECT_EQ(r.path[2].location, Point(0.1, 0, 0));
  EXPECT_EQ(back.path_length("added"), with.path_length("added"));
  EXPECT_EQ(back.muscle("odd").path[1].type, "ConditionalPathPoint");  // the rest kept

  // In place of a muscle of the same name, at its place.
  added.name = "flexor";
  io::write_osim_with_muscle(m, added, out);
  const io::OsimModel replaced = io::read_osim(out);
  ASSERT_EQ(replaced.muscles().size(), 2u);
  EXPECT_EQ(replaced.muscles()[0].name, "flexor");
  EXPECT_EQ(replaced.muscles()[0].path.size(), 3u);

  // Refused, and nothing written: a point on no body, a point of another type.
  const fs::path none = fs::path(BSOLID_TEST_TMP) / "osim" / "refused.osim";
  fs::remove(none);
  io::OsimMuscle bad = added;
  bad.path[2].body = "leg";
  EXPECT_THROW(io::write_osim_with_muscle(m, bad, none), Error);
  EXPECT_THROW(m.with_muscle(bad), Error);
  bad = added;
  bad.path[1].type = "MovingPathPoint";
  EXPECT_THROW(io::write_osim_with_muscle(m, bad, none), Error);
  EXPECT_FALSE(fs::exists(none));
}

void expect_data_error(const std::string& name, const std::string& text, const std::string& where,
                       const std::string& words) {
  const fs::path file = write(name, text);
  try {
    io::read_osim(file);
    ADD_FAILURE() << name << ": no error; expected one with: " << words;
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.json_path(), where) << e.what();
    EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
  }
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto k = s.find(from);
  EXPECT_NE(k, std::string::npos) << from;
  return s.replace(k, from.size(), to);
}

// A trilinear box x = O + u A + v B + w E in mm: its fibres run straight along E (w), its longest
// side.
io::Regions box_muscle(const glm::dmat3& turn, const Point& at) {
  const Vector A = turn * Vector(8, 0, 0), B = turn * Vector(0, 12, 0), E = turn * Vector(0, 0, 60);
  std::array<KnotVector, 3> kv{clamped_uniform_knots(2, 1), clamped_uniform_knots(2, 1),
                               clamped_uniform_knots(2, 1)};
  std::vector<Point> q;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) q.push_back(at + double(i) * A + double(j) * B + double(k) * E);
  return {{"", BSplineSolid(kv, q)}};
}

TEST(IoOsim, AFibreSetMuscleOnAModelsPath) {
  const fs::path file = write("pin-path.osim", kPinModel);
  const io::OsimModel m = io::read_osim(file);
  const io::OsimCoordinates q = m.values();
  // Turned about an oblique axis and far from the origin, as a digitised muscle comes.
  const double c = std::cos(1.1), s = std::sin(1.1);
  const glm::dmat3 turn =
      glm::dmat3(c, s, 0, -s, c, 0, 0, 0, 1) * glm::dmat3(1, 0, 0, 0, 0.6, 0.8, 0, -0.8, 0.6);
  const io::Regions solid = box_muscle(turn, Point(1200, -800, 450));

  io::SolidMuscleOptions o;
  o.path_from = "flexor";
  o.name = "flexor_bs";
  o.fibres = 40;
  const io::SolidMuscle made = io::muscle_from_solid(m, q, solid, o);
  const io::OsimMuscle& flexor = m.muscle("flexor");
  ASSERT_EQ(made.muscle.path.size(), flexor.path.size());
  for (std::size_t i = 0; i < flexor.path.size(); ++i) {
    EXPECT_EQ(made.muscle.path[i].name, "flexor_bs-P" + std::to_string(i + 1));
    EXPECT_EQ(made.muscle.path[i].body, flexor.path[i].body);
    EXPECT_EQ(made.muscle.path[i].location, flexor.path[i].location);
  }
  EXPECT_TRUE(made.section_w.empty());
  // Straight fibres along the box: 60 mm, pennation 0 (to the eigensolver's precision, ~1e-8).
  EXPECT_NEAR(made.muscle.optimal_fiber_length, 0.06, 1e-12);
  EXPECT_NEAR(made.muscle.pennation_angle_at_optimal, 0, 1e-6);
  EXPECT_EQ(made.reference_length, m.path_length("flexor", q));
  EXPECT_NEAR(made.muscle.tendon_slack_length, made.reference_length - 0.06, 1e-12);
  const io::OsimModel with = m.with_muscle(made.muscle);
  EXPECT_EQ(with.moment_arm("flexor_bs", "q", q), m.moment_arm("flexor", "q", q));  // same path

  // Placed: the line of action (+E, with the fibres) along the path, from its first point.
  const io::SolidPlacement pl =
      io::place_on_path(m, q, solid, "flexor", 1e-3, made.line_of_action, made.centroid);
  const auto ground = m.path_in_ground("flexor", q);
  const Point origin = ground.front().position * 1e3, insertion = ground.back().position * 1e3;
  const Vector d = glm::normalize(insertion - origin);
  EXPECT_LT(glm::length(pl.path_direction - d), 1e-15);
  EXPECT_NEAR(pl.path_span, glm::length(insertion - origin), 1e-9);
  EXPECT_LT(glm::length(pl.line_of_action - turn * Vector(0, 0, 1)), 1e-8);
  EXPECT_NEAR(pl.solid_extent, 60, 1e-9);
  // The rotation is a rotation and takes the line of action onto the path (1e-14: roundings of
  // unit vectors).
  const glm::dmat3 R = pl.transform.rotation;
  EXPECT_NEAR(glm::determinant(R), 1, 1e-14);
  EXPECT_LT(glm::length(R * pl.line_of_action - d), 1e-14);
  io::Regions placed = solid;
  for (auto& r : placed)
    r.solid = affine_image(r.solid, pl.transform.rotation, pl.transform.translation);
  double least = 1e300;
  for (const Point& p : placed[0].solid.control_points())
    least = std::min(least, glm::dot(p - origin, d));
  EXPECT_NEAR(least, 0, 1e-9);  // mm: roundings of coordinates ~1e3 mm
  // The box's axis (through its centroid) lies on the path's line.
  const Point centre = placed[0].solid.evaluate(0.5, 0.5, 0.5);
  const Vector off = centre - origin;
  EXPECT_LT(glm::length(off - glm::dot(off, d) * d), 1e-9);
  EXPECT_NEAR(glm::dot(off, d), 30, 1e-9);
  // A rigid move keeps the architecture (the fibres are traced from the same seeds).
  const io::SolidMuscle again = io::muscle_from_solid(m, q, placed, o);
  EXPECT_NEAR(again.muscle.optimal_fiber_length, made.muscle.optimal_fiber_length, 1e-14);
  EXPECT_NEAR(again.muscle.max_isometric_force, made.muscle.max_isometric_force,
              1e-10 * made.muscle.max_isometric_force);

  // A path with points that move or switch is not copied; an unknown muscle is named.
  o.path_from = "odd";
  try {
    io::muscle_from_solid(m, q, solid, o);
    ADD_FAILURE() << "a ConditionalPathPoint was copied";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ConditionalPathPoint"), std::string::npos) << e.what();
  }
  o.path_from = "extensor";
  EXPECT_THROW(io::muscle_from_solid(m, q, solid, o), Error);
  EXPECT_THROW(io::place_on_path(m, q, solid, "extensor", 1e-3, made.line_of_action, made.centroid),
               Error);
}

TEST(IoOsim, BadModelsNameTheFileAndTheElement) {
  expect_data_error("not-xml.osim", "<OpenSimDocument><Model>", "", "not readable XML");
  expect_data_error("not-model.osim", "<?xml version=\"1.0\"?><svg/>", "",
                    "expected <OpenSimDocument>");
  expect_data_error(
      "ball.osim",
      replaced(replaced(kPinModel, "<WeldJoint", "<BallJoint"), "</WeldJoint>", "</BallJoint>"),
      "JointSet/BallJoint[wrist]", "joint type BallJoint is not supported");
  expect_data_error(
      "nan.osim", replaced(kPinModel, "<translation>0 1 0", "<translation>0 one 0"),
      "JointSet/PinJoint[elbow]/frames/PhysicalOffsetFrame[ground_offset]/translation",
      "'one' is not a finite number");
  expect_data_error(
      "frame.osim",
      replaced(kPinModel, "<socket_parent>/bodyset/arm</socket_parent>\n    <translation>0 0.5",
               "<socket_parent>/bodyset/leg</socket_parent>\n    <translation>0 0.5"),
      "JointSet/PinJoint[elbow]/frames/PhysicalOffsetFrame[arm_offset]/socket_parent",
      "'/bodyset/leg' is not a body");
  expect_data_error("coordinate.osim",
                    replaced(kPinModel, "<socket_coordinate>/jointset/elbow/q",
                             "<socket_coordinate>/jointset/elbow/r"),
                    "ForceSet/Thelen2003Muscle[odd]/GeometryPath/PathPointSet/"
                    "ConditionalPathPoint[c]/socket_coordinate",
                    "'r' is not a coordinate");
  expect_data_error(
      "spline.osim", replaced(function_model(), "<x>-1.000000 -0.400000", "<x>-1.000000 -1.400000"),
      "JointSet/CustomJoint[j]/SpatialTransform/TransformAxis[translation1]/SimmSpline[function]/x",
      "x must increase");
  expect_data_error(
      "gcv.osim",
      replaced(replaced(function_model(), "<LinearFunction name=\"function\">",
                        "<GCVSpline name=\"function\">"),
               "</LinearFunction>", "</GCVSpline>"),
      "JointSet/CustomJoint[j]/SpatialTransform/TransformAxis[translation2]/GCVSpline[function]",
      "function type GCVSpline is not supported");
  expect_data_error(
      "loose.osim",
      replaced(
          kPinModel,
          "<socket_parent_frame>/ground</socket_parent_frame>\n  <socket_child_frame>/bodyset/cart",
          "<socket_parent_frame>/bodyset/cart</socket_parent_frame>\n  "
          "<socket_child_frame>/bodyset/cart"),
      "JointSet", "joint rail is not connected to the ground");
  EXPECT_THROW(io::read_osim(fs::path(BSOLID_TEST_TMP) / "osim" / "absent.osim"), DataError);
}

TEST(IoOsim, Gait2392AsTheFileStatesIt) {
  const fs::path file =
      fs::path(BSOLID_SHARED_DATA) / "opensim-gait2392" / "gait2392_millard2012muscle.osim";
  if (!fs::exists(file)) GTEST_SKIP() << file << " is absent";
  const io::OsimModel m = io::read_osim(file);
  EXPECT_EQ(m.bodies().size(), 13u);  // ground and 12 bodies
  EXPECT_EQ(m.coordinates().size(), 23u);
  EXPECT_EQ(m.muscles().size(), 92u);
  for (const auto& b : m.bodies())
    for (const auto& mesh : b.meshes) EXPECT_FALSE(mesh.found.empty()) << mesh.file;
  const auto& soleus = m.muscle("soleus_r");
  EXPECT_EQ(soleus.optimal_fiber_length, 0.05);
  EXPECT_EQ(soleus.tendon_slack_length, 0.25);
  EXPECT_NEAR(soleus.pennation_angle_at_optimal, 0.436, 5e-4);  // the data README's rounding
  EXPECT_NEAR(soleus.max_isometric_force, 3549, 0.5);
  ASSERT_EQ(soleus.path.size(), 2u);
  EXPECT_EQ(soleus.path[0].body, "tibia_r");
  EXPECT_EQ(soleus.path[1].body, "calcn_r");
  // OpenSim 4.6's computeMomentArm at the default pose, as the issue states it (-0.04535 m,
  // rounded to 1e-5 m).
  EXPECT_NEAR(m.moment_arm("soleus_r", "ankle_angle_r"), -0.04535, 5e-6);
  // The ankle turns about one axis: the geometric moment arm is -dL/dq, to the central
  // difference's error (~1e-10 m).
  for (double a : {-0.5, 0.0, 0.3})
    EXPECT_NEAR(m.geometric_moment_arm("soleus_r", "ankle_angle_r", {{"ankle_angle_r", a}}),
                m.moment_arm("soleus_r", "ankle_angle_r", {{"ankle_angle_r", a}}), 1e-9);
  // The knee angle also translates the tibia (SimmSplines): refused.
  EXPECT_THROW(m.geometric_moment_arm("semimem_r", "knee_angle_r"), Error);
}

}  // namespace
