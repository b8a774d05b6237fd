// The muscles of an .osim model (ForceSet): every force with a GeometryPath, its parameters,
// path points and wrap objects.
#include "io/osim/read.hpp"

#include <limits>

namespace bsolid::io::osim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The coordinate a socket of `e` names (its last path component), one of the model's.
std::string coordinate_of(const Reader& r, const XMLElement* e, const char* socket,
                          const std::string& w, const std::set<std::string>& coordinate_names) {
  const std::string n = last_component(r.text(r.need(e, socket, w)));
  if (!coordinate_names.count(n))
    r.fail(w + "/" + socket, "'" + n + "' is not a coordinate of this model");
  return n;
}

// The PathWrapSet's entries.
int wrap_objects(const XMLElement* gp) {
  int n = 0;
  if (const XMLElement* wraps = gp->FirstChildElement("PathWrapSet"))
    if (const XMLElement* objs = wraps->FirstChildElement("objects"))
      for (const XMLElement* x = objs->FirstChildElement(); x; x = x->NextSiblingElement()) ++n;
  return n;
}

}  // namespace

OsimPathPoint read_path_point(const Reader& r, const XMLElement* p, const std::string& pw,
                              Frames& frames, const std::set<std::string>& coordinate_names,
                              PointKinematics& k) {
  OsimPathPoint pt;
  pt.name = name_of(p);
  pt.type = p->Name();
  if (pt.type != "PathPoint" && pt.type != "ConditionalPathPoint" && pt.type != "MovingPathPoint")
    r.fail(pw, "path point type " + pt.type +
                   " is not supported (supported: PathPoint, ConditionalPathPoint, "
                   "MovingPathPoint)");
  const Frame f =
      frames.resolve(r.text(r.need(p, "socket_parent_frame", pw)), "", pw + "/socket_parent_frame");
  pt.body = f.body;
  k = PointKinematics{f.in_body, {}};
  if (pt.type == "MovingPathPoint") {
    const char* sockets[3] = {"socket_x_coordinate", "socket_y_coordinate", "socket_z_coordinate"};
    const char* locations[3] = {"x_location", "y_location", "z_location"};
    for (int d = 0; d < 3; ++d) {
      pt.moving[d] = coordinate_of(r, p, sockets[d], pw, coordinate_names);
      k.location[d] = function_in(r, r.need(p, locations[d], pw), pw + "/" + locations[d]);
    }
  } else {
    pt.location = f.in_body.apply(r.vec3(p, "location", pw));
  }
  if (pt.type == "ConditionalPathPoint") {
    pt.coordinate = coordinate_of(r, p, "socket_coordinate", pw, coordinate_names);
    const auto range = r.numbers(r.need(p, "range", pw), pw + "/range", 2);
    pt.range = {range[0], range[1]};
  }
  return pt;
}

OsimMuscle read_muscle(const Reader& r, const XMLElement* e, const XMLElement* gp,
                       const std::string& w, Frames& frames,
                       const std::set<std::string>& coordinate_names,
                       std::vector<PointKinematics>& kin) {
  const std::string gw = w + "/GeometryPath";
  OsimMuscle m;
  m.name = name_of(e);
  m.type = e->Name();
  m.max_isometric_force = r.number_or(e, "max_isometric_force", w, kNaN);
  m.optimal_fiber_length = r.number_or(e, "optimal_fiber_length", w, kNaN);
  m.tendon_slack_length = r.number_or(e, "tendon_slack_length", w, kNaN);
  m.pennation_angle_at_optimal = r.number_or(e, "pennation_angle_at_optimal", w, kNaN);
  m.max_contraction_velocity = r.number_or(e, "max_contraction_velocity", w, kNaN);
  if (const XMLElement* rigid = e->FirstChildElement("ignore_tendon_compliance"))
    m.ignore_tendon_compliance = r.text(rigid) == "true";
  const XMLElement* pps = r.need(gp, "PathPointSet", gw);
  if (const XMLElement* objs = pps->FirstChildElement("objects"))
    for (const XMLElement* p = objs->FirstChildElement(); p; p = p->NextSiblingElement()) {
      PointKinematics k;
      m.path.push_back(
          read_path_point(r, p, below(gw + "/PathPointSet", p), frames, coordinate_names, k));
      kin.push_back(k);
    }
  if (m.path.size() < 2) r.fail(gw + "/PathPointSet", "a path needs at least two points");
  m.wrap_objects = wrap_objects(gp);
  return m;
}

void place_moving_points(OsimModel::Impl& model) {
  OsimCoordinates q;
  for (const auto& c : model.coordinates) q[c.name] = c.default_value;
  for (std::size_t m = 0; m < model.muscles.size(); ++m)
    for (std::size_t i = 0; i < model.muscles[m].path.size(); ++i) {
      auto& p = model.muscles[m].path[i];
      if (p.type == "MovingPathPoint") p.location = moving_location(p, model.points[m][i], q);
    }
}

}  // namespace bsolid::io::osim
