// OpenSim 4's kinematics rebuilt from the file (model.hpp says how a joint places its child):
// the joints' motions, the bodies posed in ground, the muscles' paths, their lengths and moment
// arms, and the bone meshes placed at a pose.
#include "io/osim/model.hpp"

#include <bsolid/errors.hpp>

#include <algorithm>
#include <set>

namespace bsolid::io {

namespace osim {

glm::dmat3 axis_rotation(const Vector& u, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  glm::dmat3 m;  // column-major: m[col][row]
  m[0] = {t * u.x * u.x + c, t * u.x * u.y + s * u.z, t * u.x * u.z - s * u.y};
  m[1] = {t * u.x * u.y - s * u.z, t * u.y * u.y + c, t * u.y * u.z + s * u.x};
  m[2] = {t * u.x * u.z + s * u.y, t * u.y * u.z - s * u.x, t * u.z * u.z + c};
  return m;
}

glm::dmat3 xyz_body_fixed(const Vector& a) {
  return axis_rotation({1, 0, 0}, a.x) * axis_rotation({0, 1, 0}, a.y) *
         axis_rotation({0, 0, 1}, a.z);
}

Point moving_location(const OsimPathPoint& p, const OsimModel::Impl::PointKinematics& k,
                      const OsimCoordinates& q) {
  return k.frame.apply({k.location[0](q.at(p.moving[0])), k.location[1](q.at(p.moving[1])),
                        k.location[2](q.at(p.moving[2]))});
}

}  // namespace osim

const OsimMuscle& OsimModel::Impl::muscle(const std::string& n, std::size_t* index) const {
  for (std::size_t i = 0; i < muscles.size(); ++i)
    if (muscles[i].name == n) {
      if (index) *index = i;
      return muscles[i];
    }
  throw Error(file.string() + ": no muscle named '" + n + "'");
}

RigidTransform OsimModel::Impl::motion(const Joint& j, const OsimCoordinates& q) const {
  RigidTransform x;
  switch (j.kind) {
    case Joint::Kind::Weld:
      break;
    case Joint::Kind::Pin:
      x.rotation = osim::axis_rotation({0, 0, 1}, value(q, j.coordinate));
      break;
    case Joint::Kind::Slider:
      x.translation = {value(q, j.coordinate), 0, 0};
      break;
    case Joint::Kind::Custom:
      for (int i = 0; i < 6; ++i) {
        const Axis& a = j.axes[i];
        const double v = a.f(a.coordinate.empty() ? 0.0 : value(q, a.coordinate));
        if (i < 3)
          x.rotation = x.rotation * osim::axis_rotation(a.axis, v);
        else
          x.translation += v * a.axis;
      }
      break;
  }
  return x;
}

OsimCoordinates OsimModel::values(const OsimCoordinates& given) const {
  OsimCoordinates q;
  for (const auto& c : impl_->coordinates) q[c.name] = c.default_value;
  for (const auto& [n, v] : given) {
    if (!q.count(n)) coordinate(n);  // throws, naming it
    q[n] = v;
  }
  return q;
}

std::map<std::string, RigidTransform> OsimModel::pose(const OsimCoordinates& given) const {
  const OsimCoordinates q = values(given);
  std::map<std::string, RigidTransform> x;
  x[impl_->bodies.front().name] = RigidTransform{};
  for (const auto& j : impl_->kinematics)
    x[j.child] = x.at(j.parent) * j.parent_offset * impl_->motion(j, q) * j.child_offset.inverse();
  return x;
}

std::vector<OsimPosedPoint> OsimModel::path_in_ground(const std::string& name,
                                                      const OsimCoordinates& given) const {
  std::size_t m = 0;
  const OsimMuscle& muscle = impl_->muscle(name, &m);
  const OsimCoordinates q = values(given);
  const auto x = pose(q);
  std::vector<OsimPosedPoint> out;
  for (std::size_t i = 0; i < muscle.path.size(); ++i) {
    const OsimPathPoint& p = muscle.path[i];
    const auto& k = impl_->points[m][i];
    Point local = p.location;
    if (p.type == "MovingPathPoint") local = osim::moving_location(p, k, q);
    OsimPosedPoint posed{x.at(p.body).apply(local), true};
    if (p.type == "ConditionalPathPoint") {
      const double v = q.at(p.coordinate);
      posed.active = v >= p.range[0] && v <= p.range[1];
    }
    out.push_back(posed);
  }
  return out;
}

double OsimModel::path_length(const std::string& muscle, const OsimCoordinates& given) const {
  double length = 0;
  const Point* last = nullptr;
  const auto points = path_in_ground(muscle, given);
  for (const auto& p : points) {
    if (!p.active) continue;
    if (last) length += glm::distance(*last, p.position);
    last = &p.position;
  }
  return length;
}

double OsimModel::moment_arm(const std::string& muscle, const std::string& coordinate_name,
                             const OsimCoordinates& given, double h) const {
  OsimCoordinates q = values(given);
  coordinate(coordinate_name);  // throws for an unknown one
  const double q0 = q.at(coordinate_name);
  q[coordinate_name] = q0 + h;
  const double up = path_length(muscle, q);
  q[coordinate_name] = q0 - h;
  const double down = path_length(muscle, q);
  return -(up - down) / (2 * h);
}

double OsimModel::geometric_moment_arm(const std::string& name, const std::string& coordinate_name,
                                       const OsimCoordinates& given) const {
  const OsimCoordinate& co = coordinate(coordinate_name);
  std::size_t m = 0;
  const OsimMuscle& muscle = impl_->muscle(name, &m);
  const OsimCoordinates q = values(given);
  const auto x = pose(q);
  const std::string why = "geometric moment arm about " + co.name + ": ";
  // The joint the coordinate drives, its axis in ground and the rate f'(q).
  const Impl::Joint* joint = nullptr;
  for (const auto& j : impl_->kinematics)
    if (j.coordinate == co.name ||
        std::any_of(j.axes.begin(), j.axes.end(),
                    [&](const Impl::Axis& a) { return a.coordinate == co.name; }))
      joint = &j;
  if (!joint) throw Error(why + "no joint moves with it");
  const RigidTransform frame = x.at(joint->parent) * joint->parent_offset;  // F in ground
  Vector k{0, 0, 1};
  double rate = 1;
  if (joint->kind == Impl::Joint::Kind::Custom) {
    int driven = -1;
    glm::dmat3 before(1.0);  // the rotations ahead of the driven one, F -> that axis's frame
    for (int i = 0; i < 6; ++i) {
      const Impl::Axis& a = joint->axes[i];
      if (a.coordinate == co.name) {
        if (i >= 3 || driven >= 0)
          throw Error(why + "it drives more than one rotation or a translation of joint " +
                      co.joint + " (use -dL/dq)");
        driven = i;
        k = before * a.axis;
        rate = a.f.slope(q.at(co.name));
      }
      if (i < 3 && driven < 0)
        before = before *
                 osim::axis_rotation(a.axis, a.f(a.coordinate.empty() ? 0.0 : q.at(a.coordinate)));
    }
  } else if (joint->kind != Impl::Joint::Kind::Pin) {
    throw Error(why + "joint " + co.joint + " does not turn");
  }
  // The axis passes through the joint's translation p_FM (constant in this coordinate).
  Vector p_fm(0.0);
  if (joint->kind == Impl::Joint::Kind::Custom)
    for (int i = 3; i < 6; ++i) {
      const Impl::Axis& a = joint->axes[i];
      p_fm += a.f(a.coordinate.empty() ? 0.0 : q.at(a.coordinate)) * a.axis;
    }
  k = frame.rotation * k;
  const Point o = frame.apply(p_fm);
  // Bodies moving with the joint's child.
  std::set<std::string> moving = {joint->child};
  for (const auto& j : impl_->kinematics)
    if (moving.count(j.parent)) moving.insert(j.child);
  const auto posed = path_in_ground(name, q);
  double arm = 0;
  const OsimPathPoint* last = nullptr;
  Point last_at{0.0};
  for (std::size_t i = 0; i < posed.size(); ++i) {
    const OsimPathPoint& p = muscle.path[i];
    if (p.type == "MovingPathPoint" &&
        std::find(p.moving.begin(), p.moving.end(), co.name) != p.moving.end())
      throw Error(why + "point " + p.name + " of " + name + " moves with it (use -dL/dq)");
    if (!posed[i].active) continue;
    if (last && moving.count(last->body) != moving.count(p.body)) {
      const bool here = moving.count(p.body) > 0;
      const Point child = here ? posed[i].position : last_at,
                  other = here ? last_at : posed[i].position;
      const Vector u = glm::normalize(other - child);
      arm += glm::dot(glm::cross(child - o, u), k) * rate;
    }
    last = &p;
    last_at = posed[i].position;
  }
  return arm;
}

std::vector<BoneMesh> posed_bone_meshes(const OsimModel& model,
                                        const std::vector<std::string>& bodies,
                                        const OsimCoordinates& values, double units_per_metre) {
  const std::string file = model.file().string();
  const auto pose = model.pose(values);
  std::vector<BoneMesh> out;
  for (const std::string& name : bodies) {
    const auto it = std::find_if(model.bodies().begin(), model.bodies().end(),
                                 [&](const OsimBody& b) { return b.name == name; });
    if (it == model.bodies().end()) {
      std::string known;
      for (const OsimBody& b : model.bodies())
        if (b.name != "ground") known += (known.empty() ? "" : ", ") + b.name;
      throw DataError(file, "", "no body \"" + name + "\" in the model (bodies: " + known + ")");
    }
    if (it->meshes.empty())
      throw DataError(file, "", "body \"" + name + "\" has no mesh geometry to place");
    const RigidTransform& to_ground = pose.at(name);
    for (const OsimMesh& m : it->meshes) {
      if (m.found.empty())
        throw DataError(file, "",
                        "body \"" + name + "\": mesh file \"" + m.file +
                            "\" was found neither beside the model nor in its Geometry folder");
      BoneMesh mesh = read_bone_mesh(m.found);
      for (Point& p : mesh.vertices)
        p = units_per_metre *
            to_ground.apply(Point(p.x * m.scale.x, p.y * m.scale.y, p.z * m.scale.z));
      // A mirroring scale turns the triangles inside out; keep their outward order.
      if (m.scale.x * m.scale.y * m.scale.z < 0)
        for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
      mesh.name = name + "/" + m.file;
      out.push_back(std::move(mesh));
    }
  }
  return out;
}

std::vector<Point> path_points_in_ground(const OsimModel& model, const std::string& muscle,
                                         const OsimCoordinates& values, double units_per_metre) {
  std::vector<Point> out;
  for (const OsimPosedPoint& p : model.path_in_ground(muscle, values))
    if (p.active) out.push_back(units_per_metre * p.position);
  return out;
}

}  // namespace bsolid::io
