// The joints of an .osim model (JointSet): their kinds, offset frames, coordinates and
// SpatialTransforms, and their order from the ground.
#include "io/osim/read.hpp"

#include <algorithm>
#include <sstream>

namespace bsolid::io::osim {

namespace {

using Kind = Joint::Kind;

Kind joint_kind(const Reader& r, const std::string& type, const std::string& w) {
  if (type == "CustomJoint") return Kind::Custom;
  if (type == "PinJoint") return Kind::Pin;
  if (type == "SliderJoint") return Kind::Slider;
  if (type == "WeldJoint") return Kind::Weld;
  r.fail(w, "joint type " + type +
                " is not supported (supported: CustomJoint, PinJoint, SliderJoint, WeldJoint)");
}

// The joint's <frames>: its PhysicalOffsetFrames, each on a body.
void read_offset_frames(const Reader& r, const XMLElement* e, const std::string& w,
                        const std::string& joint, Frames& frames) {
  if (const XMLElement* fs = e->FirstChildElement("frames"))
    for (const XMLElement* f = fs->FirstChildElement("PhysicalOffsetFrame"); f;
         f = f->NextSiblingElement("PhysicalOffsetFrame")) {
      const std::string fw = below(w + "/frames", f);
      Frame fr = frames.body_frame(r.text(r.need(f, "socket_parent", fw)), fw + "/socket_parent");
      fr.in_body.translation = r.vec3(f, "translation", fw);
      fr.in_body.rotation = xyz_body_fixed(r.vec3(f, "orientation", fw));
      frames.add(joint, name_of(f), fr);
    }
}

// The joint's <coordinates>: default value, range and lock, each name new to the model.
std::vector<OsimCoordinate> read_coordinates(const Reader& r, const XMLElement* e,
                                             const std::string& w, const std::string& joint,
                                             std::set<std::string>& coordinate_names) {
  std::vector<OsimCoordinate> coords;
  if (const XMLElement* cs = e->FirstChildElement("coordinates"))
    for (const XMLElement* c = cs->FirstChildElement("Coordinate"); c;
         c = c->NextSiblingElement("Coordinate")) {
      const std::string cw = below(w + "/coordinates", c);
      OsimCoordinate co;
      co.name = name_of(c);
      co.joint = joint;
      co.default_value = r.number_or(c, "default_value", cw, 0.0);
      if (c->FirstChildElement("range")) {
        const auto range = r.numbers(c->FirstChildElement("range"), cw + "/range", 2);
        co.range = {range[0], range[1]};
      }
      if (const XMLElement* l = c->FirstChildElement("locked")) co.locked = r.text(l) == "true";
      if (!coordinate_names.insert(co.name).second)
        r.fail(cw, "a second coordinate named " + co.name);
      coords.push_back(co);
    }
  return coords;
}

}  // namespace

void read_spatial_transform(const Reader& r, const XMLElement* e, const std::string& w,
                            const std::string& joint, std::vector<OsimCoordinate>& coords,
                            Joint& j) {
  const std::string sw = w + "/SpatialTransform";
  const XMLElement* st = r.need(e, "SpatialTransform", w);
  const char* names[6] = {"rotation1",    "rotation2",    "rotation3",
                          "translation1", "translation2", "translation3"};
  for (int i = 0; i < 6; ++i) {
    const XMLElement* ta = st->FirstChildElement("TransformAxis");
    while (ta && name_of(ta) != names[i]) ta = ta->NextSiblingElement("TransformAxis");
    if (!ta) r.fail(sw, std::string("expected a TransformAxis named ") + names[i]);
    const std::string aw = below(sw, ta);
    auto& axis = j.axes[i];
    axis.axis = r.vec3(ta, "axis", aw);
    const double len = glm::length(axis.axis);
    if (!(len > 0)) r.fail(aw + "/axis", "the axis is zero");
    axis.axis /= len;
    std::istringstream names_in(ta->FirstChildElement("coordinates")
                                    ? r.text(ta->FirstChildElement("coordinates"))
                                    : std::string());
    std::vector<std::string> driving;
    for (std::string s; names_in >> s;) driving.push_back(s);
    if (driving.size() > 1)
      r.fail(aw + "/coordinates", "a function of several coordinates is not supported (found " +
                                      std::to_string(driving.size()) + ")");
    axis.f = function_in(r, ta, aw);
    if (driving.empty()) {
      if (axis.f.kind != Function::Kind::Constant)
        r.fail(aw, "an axis without a coordinate must have a Constant function");
    } else {
      axis.coordinate = driving[0];
      const auto it = std::find_if(coords.begin(), coords.end(),
                                   [&](const auto& c) { return c.name == driving[0]; });
      if (it == coords.end())
        r.fail(aw + "/coordinates", "'" + driving[0] + "' is not a coordinate of joint " + joint);
      if (i < 3) it->rotational = true;
    }
  }
}

JointRead read_joint(const Reader& r, const XMLElement* e, const std::string& w, Frames& frames,
                     std::set<std::string>& coordinate_names) {
  const std::string type = e->Name();
  JointRead out;
  Joint& j = out.joint;
  j.kind = joint_kind(r, type, w);
  OsimJoint& info = out.info;
  info = {name_of(e), type, "", "", {}};
  read_offset_frames(r, e, w, info.name, frames);
  const Frame parent = frames.resolve(r.text(r.need(e, "socket_parent_frame", w)), info.name,
                                      w + "/socket_parent_frame");
  const Frame child = frames.resolve(r.text(r.need(e, "socket_child_frame", w)), info.name,
                                     w + "/socket_child_frame");
  info.parent = j.parent = parent.body;
  info.child = j.child = child.body;
  j.parent_offset = parent.in_body;
  j.child_offset = child.in_body;
  std::vector<OsimCoordinate>& coords = out.coordinates;
  coords = read_coordinates(r, e, w, info.name, coordinate_names);
  for (const auto& c : coords) info.coordinates.push_back(c.name);
  const auto count = [&](std::size_t n) {
    if (coords.size() != n)
      r.fail(w, type + " needs " + std::to_string(n) + " coordinate(s), it has " +
                    std::to_string(coords.size()));
  };
  if (j.kind == Kind::Pin || j.kind == Kind::Slider) {
    count(1);
    j.coordinate = coords[0].name;
    coords[0].rotational = j.kind == Kind::Pin;
  } else if (j.kind == Kind::Weld) {
    count(0);
  } else {
    read_spatial_transform(r, e, w, info.name, coords, j);
  }
  return out;
}

std::vector<Joint> joints_from_ground(const Reader& r, const std::vector<Joint>& unordered,
                                      const std::vector<OsimJoint>& joints,
                                      const std::vector<OsimBody>& bodies) {
  std::vector<Joint> out;
  std::set<std::string> placed = {bodies[0].name}, children;
  for (std::size_t i = 0; i < unordered.size(); ++i)
    if (!children.insert(unordered[i].child).second)
      r.fail("JointSet",
             "body " + unordered[i].child + " is the child of two joints (a closed loop)");
  std::vector<bool> done(unordered.size(), false);
  for (bool progress = true; progress;) {
    progress = false;
    for (std::size_t i = 0; i < unordered.size(); ++i)
      if (!done[i] && placed.count(unordered[i].parent)) {
        out.push_back(unordered[i]);
        placed.insert(unordered[i].child);
        done[i] = progress = true;
      }
  }
  for (std::size_t i = 0; i < unordered.size(); ++i)
    if (!done[i]) r.fail("JointSet", "joint " + joints[i].name + " is not connected to the ground");
  for (const auto& b : bodies)
    if (!placed.count(b.name)) r.fail("BodySet", "body " + b.name + " has no joint to the ground");
  return out;
}

}  // namespace bsolid::io::osim
