// read_osim's readers alone (src/io/osim/read_*.cpp, frames.cpp), each on the elements of its
// kind parsed here: bodies (the ground first, meshes found beside the model or in Geometry/),
// the frames sockets name, a joint (its kind, offset frames, coordinates and SpatialTransform),
// the joints' order from the ground, path points and muscles (parameters NaN when absent, wrap
// objects counted), and the errors naming the element.
#include "io/osim/read.hpp"

#include <bsolid/errors.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

using namespace bsolid;
using namespace bsolid::io;
using namespace bsolid::io::osim;
namespace fs = std::filesystem;

namespace {

struct Doc {
  tinyxml2::XMLDocument doc;
  explicit Doc(const std::string& xml) { EXPECT_EQ(doc.Parse(xml.c_str()), tinyxml2::XML_SUCCESS); }
  const XMLElement* root() const { return doc.RootElement(); }
};

template <class F>
std::string failure(F f) {
  try {
    f();
  } catch (const DataError& e) {
    return e.json_path() + ": " + e.reason();
  }
  return "no error";
}

const Reader kReader{"m.osim"};

TEST(IoOsimReaders, BodiesAndTheirMeshes) {
  const fs::path dir = fs::path(BSOLID_TEST_TMP) / "osim_readers" / "model";
  fs::create_directories(dir);
  fs::create_directories(dir.parent_path() / "Geometry");
  std::ofstream(dir / "beside.vtp") << "";
  std::ofstream(dir.parent_path() / "Geometry" / "above.vtp") << "";
  Doc d(R"(<Model><Ground name=""/><BodySet><objects>
    <Body name="femur"><mass>9.3</mass><attached_geometry>
      <Mesh name="a"><mesh_file>beside.vtp</mesh_file><scale_factors>1 -1 2</scale_factors></Mesh>
      <Mesh name="b"><mesh_file>above.vtp</mesh_file></Mesh>
      <Mesh name="c"><mesh_file>missing.vtp</mesh_file></Mesh></attached_geometry></Body>
    <Body name="tibia"/></objects></BodySet></Model>)");
  const auto bodies = read_bodies(kReader, d.root(), dir);
  ASSERT_EQ(bodies.size(), 3u);
  EXPECT_EQ(bodies[0].name, "ground");
  EXPECT_EQ(bodies[1].name, "femur");
  EXPECT_EQ(bodies[1].mass, 9.3);
  EXPECT_EQ(bodies[2].mass, 0);
  ASSERT_EQ(bodies[1].meshes.size(), 3u);
  EXPECT_EQ(bodies[1].meshes[0].found, dir / "beside.vtp");
  EXPECT_EQ(bodies[1].meshes[0].scale, Vector(1, -1, 2));
  EXPECT_EQ(bodies[1].meshes[1].found, dir.parent_path() / "Geometry" / "above.vtp");
  EXPECT_EQ(bodies[1].meshes[1].scale, Vector(1.0));
  EXPECT_TRUE(bodies[1].meshes[2].found.empty());
  EXPECT_EQ(bodies[1].meshes[2].file, "missing.vtp");

  Doc twice(
      R"(<Model><BodySet><objects><Body name="a"/><Body name="a"/></objects></BodySet></Model>)");
  EXPECT_EQ(failure([&] { read_bodies(kReader, twice.root(), dir); }),
            "BodySet/Body[a]: a second body named a");
  Doc unnamed(R"(<Model><BodySet><objects><Body/></objects></BodySet></Model>)");
  EXPECT_EQ(failure([&] { read_bodies(kReader, unnamed.root(), dir); }),
            "BodySet/Body: a Body without a name");
}

TEST(IoOsimReaders, FramesSocketsName) {
  Frames frames(kReader, {"ground", "femur"});
  for (const char* p : {"/bodyset/femur", "../femur", "/femur", "femur"})
    EXPECT_EQ(frames.body_frame(p, "w").body, "femur") << p;
  Frame offset{"femur", {}};
  offset.in_body.translation = {0, -0.4, 0};
  frames.add("knee", "femur_offset", offset);
  EXPECT_EQ(frames.resolve("femur_offset", "knee", "w").in_body.translation,
            offset.in_body.translation);
  EXPECT_EQ(frames.resolve("/jointset/knee/femur_offset", "", "w").body, "femur");
  EXPECT_EQ(frames.resolve("/ground", "", "w").body, "ground");
  EXPECT_EQ(failure([&] { frames.resolve("femur_offset", "", "w"); }),
            "w: 'femur_offset' is not a body of this model");
  EXPECT_EQ(failure([&] { frames.resolve("/jointset/hip/femur_offset", "", "w"); }),
            "w: '/jointset/hip/femur_offset' is not a frame of this model");
}

const char* kAxes = R"(<SpatialTransform>
  <TransformAxis name="rotation1"><coordinates>flex</coordinates><axis>0 0 2</axis>
    <LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction></TransformAxis>
  <TransformAxis name="rotation2"><coordinates></coordinates><axis>1 0 0</axis>
    <Constant name="function"><value>0</value></Constant></TransformAxis>
  <TransformAxis name="rotation3"><axis>0 1 0</axis>
    <Constant name="function"><value>0</value></Constant></TransformAxis>
  <TransformAxis name="translation1"><coordinates>slide</coordinates><axis>1 0 0</axis>
    <LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction></TransformAxis>
  <TransformAxis name="translation2"><axis>0 1 0</axis>
    <Constant name="function"><value>0.1</value></Constant></TransformAxis>
  <TransformAxis name="translation3"><axis>0 0 1</axis>
    <Constant name="function"><value>0</value></Constant></TransformAxis>
</SpatialTransform>)";

TEST(IoOsimReaders, AJoint) {
  Frames frames(kReader, {"ground", "femur", "tibia"});
  std::set<std::string> names;
  Doc d(std::string(
            R"(<CustomJoint name="knee"><socket_parent_frame>femur_offset</socket_parent_frame>
    <socket_child_frame>/bodyset/tibia</socket_child_frame>
    <frames><PhysicalOffsetFrame name="femur_offset"><socket_parent>/bodyset/femur</socket_parent>
      <translation>0 -0.4 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></frames>
    <coordinates><Coordinate name="flex"><default_value>0.3</default_value><range>-2 0.5</range>
      <locked>true</locked></Coordinate><Coordinate name="slide"/></coordinates>)") +
        kAxes + "</CustomJoint>");
  const JointRead j = read_joint(kReader, d.root(), "JointSet/CustomJoint[knee]", frames, names);
  EXPECT_EQ(j.info.name, "knee");
  EXPECT_EQ(j.info.type, "CustomJoint");
  EXPECT_EQ(j.info.parent, "femur");
  EXPECT_EQ(j.info.child, "tibia");
  EXPECT_EQ(j.info.coordinates, (std::vector<std::string>{"flex", "slide"}));
  EXPECT_EQ(j.joint.kind, Joint::Kind::Custom);
  EXPECT_EQ(j.joint.parent_offset.translation, Vector(0, -0.4, 0));
  EXPECT_EQ(j.joint.axes[0].axis, Vector(0, 0, 1));  // normalised
  EXPECT_EQ(j.joint.axes[0].coordinate, "flex");
  EXPECT_TRUE(j.joint.axes[1].coordinate.empty());
  EXPECT_EQ(j.joint.axes[4].f(0), 0.1);
  ASSERT_EQ(j.coordinates.size(), 2u);
  EXPECT_EQ(j.coordinates[0].joint, "knee");
  EXPECT_EQ(j.coordinates[0].default_value, 0.3);
  EXPECT_EQ(j.coordinates[0].range, (std::array<double, 2>{-2, 0.5}));
  EXPECT_TRUE(j.coordinates[0].locked);
  EXPECT_TRUE(j.coordinates[0].rotational);
  EXPECT_FALSE(j.coordinates[1].rotational);
  EXPECT_EQ(names, (std::set<std::string>{"flex", "slide"}));
  // The offset frame is the joint's, and now also by its full path.
  EXPECT_EQ(frames.resolve("/jointset/knee/femur_offset", "", "w").body, "femur");

  Doc pin(R"(<PinJoint name="p"><socket_parent_frame>/ground</socket_parent_frame>
    <socket_child_frame>/bodyset/femur</socket_child_frame>
    <coordinates><Coordinate name="flex"/></coordinates></PinJoint>)");
  EXPECT_EQ(failure([&] { read_joint(kReader, pin.root(), "J", frames, names); }),
            "J/coordinates/Coordinate[flex]: a second coordinate named flex");
  std::set<std::string> fresh;
  const JointRead p = read_joint(kReader, pin.root(), "J", frames, fresh);
  EXPECT_EQ(p.joint.kind, Joint::Kind::Pin);
  EXPECT_EQ(p.joint.coordinate, "flex");
  EXPECT_TRUE(p.coordinates[0].rotational);
  Doc weld(R"(<WeldJoint name="w"><socket_parent_frame>/ground</socket_parent_frame>
    <socket_child_frame>/bodyset/femur</socket_child_frame>
    <coordinates><Coordinate name="x"/></coordinates></WeldJoint>)");
  EXPECT_EQ(failure([&] { read_joint(kReader, weld.root(), "J", frames, fresh); }),
            "J: WeldJoint needs 0 coordinate(s), it has 1");
  Doc ball(R"(<BallJoint name="b"/>)");
  EXPECT_EQ(failure([&] { read_joint(kReader, ball.root(), "J", frames, fresh); }),
            "J: joint type BallJoint is not supported (supported: CustomJoint, PinJoint, "
            "SliderJoint, WeldJoint)");
}

TEST(IoOsimReaders, SpatialTransformErrors) {
  std::vector<OsimCoordinate> coords(2);
  coords[0].name = "flex";
  coords[1].name = "slide";
  Joint j;
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string axes = kAxes;
    axes.replace(axes.find(from), from.size(), to);
    return "<CustomJoint>" + axes + "</CustomJoint>";
  };
  Doc no_slide(with("<coordinates>slide</coordinates>", "<coordinates>other</coordinates>"));
  EXPECT_EQ(
      failure([&] { read_spatial_transform(kReader, no_slide.root(), "J", "knee", coords, j); }),
      "J/SpatialTransform/TransformAxis[translation1]/coordinates: 'other' is not a "
      "coordinate of joint knee");
  Doc zero(with("<axis>0 0 2</axis>", "<axis>0 0 0</axis>"));
  EXPECT_EQ(failure([&] { read_spatial_transform(kReader, zero.root(), "J", "knee", coords, j); }),
            "J/SpatialTransform/TransformAxis[rotation1]/axis: the axis is zero");
  Doc two(with("<coordinates>flex</coordinates>", "<coordinates>flex slide</coordinates>"));
  EXPECT_EQ(failure([&] { read_spatial_transform(kReader, two.root(), "J", "knee", coords, j); }),
            "J/SpatialTransform/TransformAxis[rotation1]/coordinates: a function of several "
            "coordinates is not supported (found 2)");
  Doc moving(with("<Constant name=\"function\"><value>0.1</value></Constant>",
                  "<LinearFunction><coefficients>1 0</coefficients></LinearFunction>"));
  EXPECT_EQ(
      failure([&] { read_spatial_transform(kReader, moving.root(), "J", "knee", coords, j); }),
      "J/SpatialTransform/TransformAxis[translation2]: an axis without a coordinate must "
      "have a Constant function");
  Doc missing(with("name=\"rotation3\"", "name=\"rotation4\""));
  EXPECT_EQ(
      failure([&] { read_spatial_transform(kReader, missing.root(), "J", "knee", coords, j); }),
      "J/SpatialTransform: expected a TransformAxis named rotation3");
}

TEST(IoOsimReaders, JointsFromTheGround) {
  const auto joint = [](const char* parent, const char* child) {
    Joint j;
    j.parent = parent;
    j.child = child;
    return j;
  };
  std::vector<OsimJoint> names(3);
  names[0].name = "ankle";
  names[1].name = "knee";
  names[2].name = "hip";
  std::vector<OsimBody> bodies(4);
  bodies[0].name = "ground";
  bodies[1].name = "femur";
  bodies[2].name = "tibia";
  bodies[3].name = "foot";
  const auto ordered = joints_from_ground(
      kReader, {joint("tibia", "foot"), joint("femur", "tibia"), joint("ground", "femur")}, names,
      bodies);
  ASSERT_EQ(ordered.size(), 3u);
  EXPECT_EQ(ordered[0].child, "femur");
  EXPECT_EQ(ordered[1].child, "tibia");
  EXPECT_EQ(ordered[2].child, "foot");
  EXPECT_EQ(failure([&] {
              joints_from_ground(kReader, {joint("ground", "femur"), joint("tibia", "femur")},
                                 names, bodies);
            }),
            "JointSet: body femur is the child of two joints (a closed loop)");
  EXPECT_EQ(failure([&] {
              joints_from_ground(kReader, {joint("ground", "femur"), joint("foot", "tibia")}, names,
                                 bodies);
            }),
            "JointSet: joint knee is not connected to the ground");
  EXPECT_EQ(
      failure([&] { joints_from_ground(kReader, {joint("ground", "femur")}, names, bodies); }),
      "BodySet: body tibia has no joint to the ground");
}

TEST(IoOsimReaders, PathPointsAndMuscles) {
  Frames frames(kReader, {"ground", "femur", "tibia"});
  const std::set<std::string> coordinates = {"flex"};
  Doc d(R"(<Thelen2003Muscle name="m"><max_isometric_force>500</max_isometric_force>
    <ignore_tendon_compliance>true</ignore_tendon_compliance>
    <GeometryPath><PathPointSet><objects>
      <PathPoint name="o"><socket_parent_frame>/bodyset/femur</socket_parent_frame><location>0 0.1 0</location></PathPoint>
      <ConditionalPathPoint name="c"><socket_parent_frame>/ground</socket_parent_frame><location>1 2 3</location>
        <socket_coordinate>/jointset/knee/flex</socket_coordinate><range>-1 0</range></ConditionalPathPoint>
      <MovingPathPoint name="v"><socket_parent_frame>/bodyset/tibia</socket_parent_frame>
        <socket_x_coordinate>flex</socket_x_coordinate><socket_y_coordinate>flex</socket_y_coordinate>
        <socket_z_coordinate>flex</socket_z_coordinate>
        <x_location><LinearFunction><coefficients>2 0</coefficients></LinearFunction></x_location>
        <y_location><Constant><value>0.5</value></Constant></y_location>
        <z_location><Constant><value>0</value></Constant></z_location></MovingPathPoint>
    </objects></PathPointSet><PathWrapSet><objects><PathWrap/><PathWrap/></objects></PathWrapSet>
    </GeometryPath></Thelen2003Muscle>)");
  std::vector<PointKinematics> kin;
  const OsimMuscle m = read_muscle(kReader, d.root(), d.root()->FirstChildElement("GeometryPath"),
                                   "ForceSet/Thelen2003Muscle[m]", frames, coordinates, kin);
  EXPECT_EQ(m.name, "m");
  EXPECT_EQ(m.type, "Thelen2003Muscle");
  EXPECT_EQ(m.max_isometric_force, 500);
  EXPECT_TRUE(std::isnan(m.optimal_fiber_length));
  EXPECT_TRUE(std::isnan(m.max_contraction_velocity));
  EXPECT_TRUE(m.ignore_tendon_compliance);
  EXPECT_EQ(m.wrap_objects, 2);
  ASSERT_EQ(m.path.size(), 3u);
  ASSERT_EQ(kin.size(), 3u);
  EXPECT_EQ(m.path[0].body, "femur");
  EXPECT_EQ(m.path[0].location, Point(0, 0.1, 0));
  EXPECT_EQ(m.path[1].coordinate, "flex");
  EXPECT_EQ(m.path[1].range, (std::array<double, 2>{-1, 0}));
  EXPECT_EQ(m.path[2].moving, (std::array<std::string, 3>{"flex", "flex", "flex"}));
  EXPECT_EQ(kin[2].location[0](0.25), 0.5);

  // The moving point's location at the default coordinates.
  OsimModel::Impl model;
  model.coordinates.resize(1);
  model.coordinates[0].name = "flex";
  model.coordinates[0].default_value = 0.25;
  model.muscles = {m};
  model.points = {kin};
  place_moving_points(model);
  EXPECT_EQ(model.muscles[0].path[2].location, Point(0.5, 0.5, 0));
  EXPECT_EQ(model.muscles[0].path[0].location, Point(0, 0.1, 0));

  Doc one(R"(<M name="x"><GeometryPath><PathPointSet><objects>
      <PathPoint name="o"><socket_parent_frame>/ground</socket_parent_frame><location>0 0 0</location></PathPoint>
    </objects></PathPointSet></GeometryPath></M>)");
  EXPECT_EQ(failure([&] {
              read_muscle(kReader, one.root(), one.root()->FirstChildElement("GeometryPath"), "F",
                          frames, coordinates, kin);
            }),
            "F/GeometryPath/PathPointSet: a path needs at least two points");
  Doc via(R"(<ViaPoint name="p"/>)");
  PointKinematics k;
  EXPECT_EQ(failure([&] { read_path_point(kReader, via.root(), "P", frames, coordinates, k); }),
            "P: path point type ViaPoint is not supported (supported: PathPoint, "
            "ConditionalPathPoint, MovingPathPoint)");
  Doc unknown(R"(<ConditionalPathPoint name="c"><socket_parent_frame>/ground</socket_parent_frame>
    <location>1 2 3</location><socket_coordinate>knee/other</socket_coordinate></ConditionalPathPoint>)");
  EXPECT_EQ(failure([&] { read_path_point(kReader, unknown.root(), "P", frames, coordinates, k); }),
            "P/socket_coordinate: 'other' is not a coordinate of this model");
}

}  // namespace
