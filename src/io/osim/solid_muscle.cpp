// A muscle made of a solid (its path, its parameters from its architecture), and a solid placed
// on a muscle's path.
#include <bsolid/centroid_curve.hpp>
#include <bsolid/errors.hpp>
#include <bsolid/io/osim.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace bsolid::io {

OsimMuscle centroid_path(const OsimModel& model, const OsimCoordinates& reference,
                         const Regions& solid, const SolidMuscleOptions& o) {
  for (const auto& b : o.bodies) model.body(b);  // throws for an unknown body
  const std::string frame = o.frame.empty() ? o.bodies[0] : o.frame;
  model.body(frame);
  if (o.sections < 2) throw Error("muscle from a solid: need at least 2 sections");
  if (solid.empty()) throw Error("muscle from a solid: no solid");
  const auto pose = model.pose(reference);
  const RigidTransform solid_in_ground = pose.at(frame);
  OsimMuscle m;
  m.name = o.name;
  m.type = o.type;
  for (int i = 0; i < o.sections; ++i) {
    const double w = static_cast<double>(i) / (o.sections - 1);
    Point first(0.0);
    double area = 0;
    for (const auto& r : solid) {
      const KnotVector& k = r.solid.knots(2);
      const SectionCentroid c = section_centroid(r.solid, k.lower() + (k.upper() - k.lower()) * w);
      first += c.area * c.centroid;
      area += c.area;
    }
    const Point ground = solid_in_ground.apply(first / area * o.metres_per_unit);
    OsimPathPoint p;
    p.name = o.name + "-P" + std::to_string(i + 1);
    p.type = "PathPoint";
    p.body = w < o.split ? o.bodies[0] : o.bodies[1];
    p.location = pose.at(p.body).inverse().apply(ground);
    m.path.push_back(p);
  }
  return m;
}

namespace {

// The path of `o.path_from`, renamed for the new muscle; points that move or switch with a
// coordinate would need their functions copied too, which with_muscle does not take.
OsimMuscle copied_path(const OsimModel& model, const SolidMuscleOptions& o,
                       std::vector<std::string>& notes) {
  const OsimMuscle& from = model.muscle(o.path_from);  // throws for an unknown muscle
  OsimMuscle m;
  m.name = o.name;
  m.type = o.type;
  for (std::size_t i = 0; i < from.path.size(); ++i) {
    const OsimPathPoint& p = from.path[i];
    if (p.type != "PathPoint")
      throw Error("muscle from a solid: " + o.path_from + "'s path point " + p.name + " is a " +
                  p.type + "; only plain PathPoints can be copied");
    OsimPathPoint c = p;
    c.name = o.name + "-P" + std::to_string(i + 1);
    m.path.push_back(c);
  }
  if (from.wrap_objects > 0)
    notes.push_back(o.path_from + "'s " + std::to_string(from.wrap_objects) +
                    " wrap object(s) are not copied: the new path is straight between its points");
  return m;
}

}  // namespace

SolidPlacement place_on_path(const OsimModel& model, const OsimCoordinates& reference,
                             const Regions& solid, const std::string& muscle,
                             double metres_per_unit, const Vector& line_of_action,
                             const Point& centroid) {
  if (solid.empty()) throw Error("placing a solid on a path: no solid");
  const auto posed = model.path_in_ground(muscle, reference);
  std::vector<Point> active;
  for (const auto& p : posed)
    if (p.active) active.push_back(p.position / metres_per_unit);
  if (active.size() < 2)
    throw Error("placing a solid on " + muscle + "'s path: fewer than two active points");
  SolidPlacement out;
  const Vector span = active.back() - active.front();
  out.path_span = glm::length(span);
  if (!(out.path_span > 0))
    throw Error("placing a solid on " + muscle + "'s path: its first and last points coincide");
  out.path_direction = span / out.path_span;
  const Vector a = glm::normalize(line_of_action), d = out.path_direction;
  out.line_of_action = a;
  // The smallest rotation taking a to d (Rodrigues); half a turn about any normal when opposite.
  const Vector axis = glm::cross(a, d);
  const double s = glm::length(axis), c = glm::dot(a, d);
  glm::dmat3 R(1.0);
  if (s > 1e-12) {
    const Vector k = axis / s;
    const glm::dmat3 K(0, k.z, -k.y, -k.z, 0, k.x, k.y, -k.x, 0);  // columns: K v = k x v
    R = glm::dmat3(1.0) + s * K + (1 - c) * (K * K);
  } else if (c < 0) {
    const Vector t = std::abs(a.x) < 0.9 ? Vector(1, 0, 0) : Vector(0, 1, 0);
    const Vector k = glm::normalize(glm::cross(a, t));
    R = 2.0 * glm::outerProduct(k, k) - glm::dmat3(1.0);
  }
  // Along the axis the least control point goes to the origin point; across it, the centroid.
  double least = std::numeric_limits<double>::infinity(), most = -least;
  for (const auto& r : solid)
    for (const Point& q : r.solid.control_points()) {
      least = std::min(least, glm::dot(q, a));
      most = std::max(most, glm::dot(q, a));
    }
  out.solid_extent = most - least;
  const Point moved = R * (centroid - a * (glm::dot(centroid, a) - least));  // on the least plane
  out.transform = {R, active.front() - moved};
  return out;
}

SolidMuscle muscle_from_solid(const OsimModel& model, const OsimCoordinates& reference,
                              const Regions& solid, const SolidMuscleOptions& o) {
  SolidMuscle out;
  out.muscle = o.path_from.empty() ? centroid_path(model, reference, solid, o)
                                   : copied_path(model, o, out.notes);
  std::vector<const BSplineSolid*> solids;
  for (const auto& r : solid) solids.push_back(&r.solid);
  FibreSampling fs;
  fs.count = o.fibres;
  fs.samples = 16;  // the measures use the exact curves; the samples are only for display
  const MuscleFibres sampled = sample_muscle_fibres(solids, fs);
  out.line_of_action = sampled.line_of_action;
  out.centroid = sampled.whole.centroid;
  ArchitectureParameters ap;
  const double cm = o.metres_per_unit * 100;
  ap.specific_tension = o.specific_tension * cm * cm;  // N per unit^2
  ap.sarcomere_length = o.sarcomere_length;
  out.architecture = architectures(sampled, ap).back();
  OsimMuscle& m = out.muscle;
  const Architecture& a = out.architecture;
  m.optimal_fiber_length = a.optimal_fibre_length.value_or(a.length.mean) * o.metres_per_unit;
  m.pennation_angle_at_optimal = a.pennation_at_optimal;
  m.max_isometric_force = a.max_isometric_force;
  m.max_contraction_velocity = 10;  // OpenSim's default, optimal fibre lengths per second
  if (o.path_from.empty())
    for (int i = 0; i < o.sections; ++i)
      out.section_w.push_back(static_cast<double>(i) / (o.sections - 1));
  out.reference_length = model.with_muscle(m).path_length(o.name, reference);
  m.tendon_slack_length =
      out.reference_length - m.optimal_fiber_length * std::cos(m.pennation_angle_at_optimal);
  if (!(m.tendon_slack_length > 0))
    throw Error("muscle from a solid: the path is " + std::to_string(out.reference_length) +
                " m at the reference pose, no longer than the fibres along it (" +
                std::to_string(m.optimal_fiber_length) + " m): no tendon");
  m.ignore_tendon_compliance = m.tendon_slack_length < m.optimal_fiber_length;
  return out;
}

}  // namespace bsolid::io
