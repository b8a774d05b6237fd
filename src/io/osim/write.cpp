// A muscle added to a model, or in place of the one of its name: in the model (with_muscle) and
// in a copy of its file (write_osim_with_muscle).
#include "io/osim/model.hpp"
#include "io/osim/xml.hpp"

#include <bsolid/errors.hpp>
#include <bsolid/io/atomic_write.hpp>

#include <cmath>
#include <cstdio>

namespace bsolid::io {

using osim::name_of;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

namespace {

// Throws Error for a muscle with_muscle and write_osim_with_muscle refuse.
void check_new_muscle(const OsimModel& model, const OsimMuscle& m) {
  const std::string where = model.file().string() + ": muscle '" + m.name + "'";
  if (m.name.empty()) throw Error(model.file().string() + ": a muscle needs a name");
  if (m.type.empty()) throw Error(where + ": no type (e.g. Millard2012EquilibriumMuscle)");
  if (m.path.size() < 2) throw Error(where + ": a path needs at least two points");
  for (const auto& p : m.path) {
    if (p.type != "PathPoint")
      throw Error(where + ": point '" + p.name + "' is a " + p.type +
                  ", only PathPoint is written");
    model.body(p.body);  // throws for an unknown body
    if (!std::isfinite(p.location.x) || !std::isfinite(p.location.y) ||
        !std::isfinite(p.location.z))
      throw Error(where + ": point '" + p.name + "' is not finite");
  }
}
}  // namespace

OsimModel OsimModel::with_muscle(const OsimMuscle& muscle) const {
  check_new_muscle(*this, muscle);
  auto impl = std::make_shared<Impl>(*impl_);
  std::vector<Impl::PointKinematics> kin(muscle.path.size());
  std::size_t at = impl->muscles.size();
  for (std::size_t i = 0; i < impl->muscles.size(); ++i)
    if (impl->muscles[i].name == muscle.name) at = i;
  if (at == impl->muscles.size()) {
    impl->muscles.push_back(muscle);
    impl->points.push_back(kin);
  } else {
    impl->muscles[at] = muscle;
    impl->points[at] = kin;
  }
  OsimModel out;
  out.impl_ = impl;
  return out;
}

namespace {

// The ForceSet's <objects> of the model element, made when missing.
XMLElement* force_objects(XMLDocument& doc, XMLElement* m) {
  XMLElement* forces = m->FirstChildElement("ForceSet");
  if (!forces) {
    forces = doc.NewElement("ForceSet");
    m->InsertEndChild(forces);
  }
  XMLElement* objects = forces->FirstChildElement("objects");
  if (!objects) {
    objects = doc.NewElement("objects");
    forces->InsertFirstChild(objects);
  }
  return objects;
}

// The muscle's element: its finite parameters, its rigid tendon when set, its path of PathPoints
// (in the frames of their bodies, "/ground" for the ground's).
XMLElement* muscle_element(XMLDocument& doc, const OsimMuscle& muscle, const std::string& ground) {
  XMLElement* e = doc.NewElement(muscle.type.c_str());
  e->SetAttribute("name", muscle.name.c_str());
  const auto text = [&](XMLElement* parent, const char* tag, const std::string& value) {
    XMLElement* c = doc.NewElement(tag);
    c->SetText(value.c_str());
    parent->InsertEndChild(c);
  };
  const auto number = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  const std::pair<const char*, double> values[] = {
      {"max_isometric_force", muscle.max_isometric_force},
      {"optimal_fiber_length", muscle.optimal_fiber_length},
      {"tendon_slack_length", muscle.tendon_slack_length},
      {"pennation_angle_at_optimal", muscle.pennation_angle_at_optimal},
      {"max_contraction_velocity", muscle.max_contraction_velocity}};
  for (const auto& [tag, v] : values)
    if (std::isfinite(v)) text(e, tag, number(v));
  if (muscle.ignore_tendon_compliance) text(e, "ignore_tendon_compliance", "true");
  XMLElement* path = doc.NewElement("GeometryPath");
  path->SetAttribute("name", "path");
  XMLElement* set = doc.NewElement("PathPointSet");
  XMLElement* points = doc.NewElement("objects");
  for (const auto& p : muscle.path) {
    XMLElement* pe = doc.NewElement("PathPoint");
    pe->SetAttribute("name", p.name.c_str());
    text(pe, "socket_parent_frame", p.body == ground ? "/ground" : "/bodyset/" + p.body);
    text(pe, "location",
         number(p.location.x) + " " + number(p.location.y) + " " + number(p.location.z));
    points->InsertEndChild(pe);
  }
  set->InsertEndChild(points);
  path->InsertEndChild(set);
  e->InsertEndChild(path);
  return e;
}

}  // namespace

void write_osim_with_muscle(const OsimModel& model, const OsimMuscle& muscle,
                            const std::filesystem::path& out) {
  check_new_muscle(model, muscle);
  const osim::Reader r{model.file().string()};
  XMLDocument doc;
  if (doc.LoadFile(model.file().string().c_str()) != tinyxml2::XML_SUCCESS)
    r.fail("", std::string("not readable XML: ") + doc.ErrorStr());
  XMLElement* objects = force_objects(doc, doc.RootElement()->FirstChildElement("Model"));
  XMLElement* old = nullptr;
  for (XMLElement* e = objects->FirstChildElement(); e; e = e->NextSiblingElement())
    if (name_of(e) == muscle.name) old = e;
  XMLElement* e = muscle_element(doc, muscle, model.bodies().front().name);
  if (old) {
    objects->InsertAfterChild(old, e);
    objects->DeleteChild(old);
  } else {
    objects->InsertEndChild(e);
  }
  write_atomically(out, [&](const std::filesystem::path& tmp) {
    if (doc.SaveFile(tmp.string().c_str()) != tinyxml2::XML_SUCCESS)
      throw Error(out.string() + ": cannot write: " + doc.ErrorStr());
  });
}

}  // namespace bsolid::io
