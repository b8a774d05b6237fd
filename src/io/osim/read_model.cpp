// read_osim: an .osim file's document, then its bodies, joints and muscles by their readers
// (read.hpp).
#include "io/osim/read.hpp"

#include <bsolid/io/limits.hpp>

namespace bsolid::io {

OsimModel read_osim(const std::filesystem::path& path) {
  using namespace osim;
  const Reader r{path.string()};
  tinyxml2::XMLDocument doc;
  check_input_file(path);
  if (doc.LoadFile(path.string().c_str()) != tinyxml2::XML_SUCCESS)
    r.fail("", std::string("not readable XML: ") + doc.ErrorStr());
  const XMLElement* root = doc.RootElement();
  const XMLElement* model = root && std::string(root->Name()) == "OpenSimDocument"
                                ? root->FirstChildElement("Model")
                                : nullptr;
  if (!model) r.fail("", "expected <OpenSimDocument> with a <Model> (an OpenSim 4 .osim file)");
  auto impl = std::make_shared<OsimModel::Impl>();
  impl->file = path;
  impl->name = name_of(model);

  impl->bodies = read_bodies(r, model, path.parent_path());
  std::set<std::string> body_names;
  for (const auto& b : impl->bodies) body_names.insert(b.name);
  Frames frames(r, body_names);

  // Joints, their frames and coordinates.
  std::set<std::string> coordinate_names;
  std::vector<Joint> unordered;
  if (const XMLElement* set = model->FirstChildElement("JointSet"))
    if (const XMLElement* objects = set->FirstChildElement("objects"))
      for (const XMLElement* e = objects->FirstChildElement(); e; e = e->NextSiblingElement()) {
        JointRead j = read_joint(r, e, below("JointSet", e), frames, coordinate_names);
        for (auto& c : j.coordinates) impl->coordinates.push_back(c);
        impl->joints.push_back(j.info);
        unordered.push_back(j.joint);
      }
  impl->kinematics = joints_from_ground(r, unordered, impl->joints, impl->bodies);

  // Muscles: every force with a GeometryPath.
  if (const XMLElement* set = model->FirstChildElement("ForceSet"))
    if (const XMLElement* objects = set->FirstChildElement("objects"))
      for (const XMLElement* e = objects->FirstChildElement(); e; e = e->NextSiblingElement()) {
        const XMLElement* gp = e->FirstChildElement("GeometryPath");
        if (!gp) continue;
        std::vector<PointKinematics> kin;
        impl->muscles.push_back(
            read_muscle(r, e, gp, below("ForceSet", e), frames, coordinate_names, kin));
        impl->points.push_back(kin);
      }

  // A moving point's `location` is its place at the default coordinates.
  place_moving_points(*impl);

  OsimModel out;
  out.impl_ = impl;
  return out;
}

}  // namespace bsolid::io
