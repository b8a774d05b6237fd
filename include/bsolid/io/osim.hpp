#pragma once
// Implemented in src/io/osim/: xml.cpp and functions.cpp (reading elements, OpenSim functions),
// read_model.cpp, read_bodies.cpp, frames.cpp, read_joints.cpp, read_forces.cpp (read_osim),
// model.cpp and kinematics.cpp (OsimModel, posing), write.cpp (with_muscle,
// write_osim_with_muscle), solid_muscle.cpp (muscle_from_solid, centroid_path, place_on_path).
//
// OpenSim models (.osim, OpenSim 4's XML): the bodies with their meshes, the joints that connect
// them, their coordinates, and each muscle's GeometryPath; the bodies posed in ground at given
// coordinate values, as OpenSim's Frame::getTransformInGround places them. Lengths are in the
// model's metres and angles in radians throughout. This header includes no XML parser.
#include <bsolid/architecture.hpp>
#include <bsolid/io/bone_mesh.hpp>
#include <bsolid/io/named_solid.hpp>
#include <bsolid/types.hpp>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace bsolid::io {

/// A rigid transform: a point p of a body's frame is at rotation * p + translation in ground.
struct RigidTransform {
  glm::dmat3 rotation{1.0};
  Vector translation{0.0};
  Point apply(const Point& p) const { return rotation * p + translation; }
  RigidTransform operator*(const RigidTransform& o) const {
    return {rotation * o.rotation, rotation * o.translation + translation};
  }
  RigidTransform inverse() const {
    const glm::dmat3 rt = glm::transpose(rotation);
    return {rt, -(rt * translation)};
  }
};

/// A mesh attached to a body (attached_geometry/Mesh), in the body's frame.
struct OsimMesh {
  std::string file;             ///< mesh_file as written
  std::filesystem::path found;  ///< where it is (next to the model or in Geometry/), or empty
  Vector scale{1.0};            ///< scale_factors
};

struct OsimBody {
  std::string name;
  double mass = 0;
  std::vector<OsimMesh> meshes;
};

struct OsimCoordinate {
  std::string name, joint;
  double default_value = 0;
  std::array<double, 2> range{0, 0};
  bool locked = false;
  bool rotational = false;  ///< drives a rotation (radians), else a translation (metres)
};

struct OsimJoint {
  std::string name, type;     ///< type: CustomJoint, PinJoint, SliderJoint, WeldJoint
  std::string parent, child;  ///< body names ("ground" for the ground)
  std::vector<std::string> coordinates;
};

/// A point of a muscle's path. A ConditionalPathPoint is on the path only while its coordinate is
/// within range; a MovingPathPoint's location is three functions of coordinates (`location` is
/// then its place at the default coordinates).
struct OsimPathPoint {
  std::string name, type;  ///< type: PathPoint, ConditionalPathPoint or MovingPathPoint
  std::string body;        ///< the body whose frame holds `location`
  Point location{0.0};
  std::string coordinate;             ///< conditional: the coordinate tested
  std::array<double, 2> range{0, 0};  ///< conditional: the range it is active in
  std::array<std::string, 3> moving;  ///< moving: the coordinates of x, y, z
};

struct OsimMuscle {
  std::string name, type;  ///< type: the XML element, e.g. Millard2012EquilibriumMuscle
  double max_isometric_force = 0, optimal_fiber_length = 0, tendon_slack_length = 0,
         pennation_angle_at_optimal = 0, max_contraction_velocity = 0;  ///< NaN when absent
  bool ignore_tendon_compliance = false;  ///< a rigid tendon (ignore_tendon_compliance)
  std::vector<OsimPathPoint> path;
  int wrap_objects = 0;  ///< PathWrapSet entries: wrapping is not evaluated (lengths ignore it)
};

/// Coordinate values by name (radians or metres); a coordinate not named keeps its default.
using OsimCoordinates = std::map<std::string, double>;

/// A path point placed in ground at a pose.
struct OsimPosedPoint {
  Point position{0.0};
  bool active = true;  ///< false for a ConditionalPathPoint out of its range
};

class OsimModel {
 public:
  const std::string& name() const;
  const std::filesystem::path& file() const;
  const std::vector<OsimBody>& bodies() const;  ///< the ground first
  const std::vector<OsimJoint>& joints() const;
  const std::vector<OsimCoordinate>& coordinates() const;
  const std::vector<OsimMuscle>& muscles() const;
  /// Throws bsolid::Error naming the file for an unknown name.
  const OsimBody& body(const std::string& name) const;
  const OsimMuscle& muscle(const std::string& name) const;
  const OsimCoordinate& coordinate(const std::string& name) const;

  /// The default value of every coordinate, with `values` over it; throws bsolid::Error for a
  /// name that is no coordinate of the model.
  OsimCoordinates values(const OsimCoordinates& values = {}) const;
  /// Every body's transform in ground (by name, "ground" included) at these coordinates.
  std::map<std::string, RigidTransform> pose(const OsimCoordinates& values = {}) const;
  /// A muscle's path points in ground at these coordinates, one per OsimMuscle::path entry.
  std::vector<OsimPosedPoint> path_in_ground(const std::string& muscle,
                                             const OsimCoordinates& values = {}) const;
  /// The path's length: the straight segments between its active points (no wrapping).
  double path_length(const std::string& muscle, const OsimCoordinates& values = {}) const;
  /// OpenSim's moment arm -dL/dq about `coordinate`, by a central difference of path_length
  /// with step h (1e-6 rad or m: the error, ~h^2 L''' + eps L / h, is below 1e-9 m here).
  double moment_arm(const std::string& muscle, const std::string& coordinate,
                    const OsimCoordinates& values = {}, double h = 1e-6) const;
  /// The geometric moment arm: for each path segment between a point moving with the joint's
  /// child and one that does not, (r x u) . k f'(q), k the unit axis the coordinate turns about,
  /// r from a point of the axis to the child's end, u the unit direction from that end to the
  /// other; summed. It is -dL/dq exactly where the coordinate only turns its joint about one axis
  /// (a PinJoint, or one CustomJoint rotation with nothing else depending on it); throws
  /// bsolid::Error for a coordinate that also translates or drives a moving point.
  double geometric_moment_arm(const std::string& muscle, const std::string& coordinate,
                              const OsimCoordinates& values = {}) const;

  /// A copy of this model with `muscle` added, or in place of the muscle of that name. Its path
  /// points must be plain PathPoints on bodies of the model (locations in the body frames,
  /// metres); throws bsolid::Error otherwise.
  OsimModel with_muscle(const OsimMuscle& muscle) const;

  struct Impl;

 private:
  OsimModel() = default;  // made by read_osim only
  friend OsimModel read_osim(const std::filesystem::path& path);
  std::shared_ptr<const Impl> impl_;
};

/// The meshes of `bodies` placed in ground at the coordinates `values` (defaults for the rest), in
/// units of `units_per_metre` (1 for OpenSim's metres, 1000 for mm): each vertex scaled by its
/// mesh's scale_factors, moved by its body's transform, then converted, as OpenSim draws them.
/// Each is named "BODY/FILE". Throws DataError naming the model for an unknown body, a body without
/// meshes or a mesh file that was not found, and the mesh file for one that cannot be read.
std::vector<BoneMesh> posed_bone_meshes(const OsimModel& model,
                                        const std::vector<std::string>& bodies,
                                        const OsimCoordinates& values, double units_per_metre);

/// A muscle's active path points in ground at the coordinates `values`, in model units of
/// `units_per_metre`; throws bsolid::Error for an unknown muscle.
std::vector<Point> path_points_in_ground(const OsimModel& model, const std::string& muscle,
                                         const OsimCoordinates& values, double units_per_metre);

/// Reads an .osim file. Throws DataError(file, where, reason), `where` an XML path such as
/// "JointSet/CustomJoint[knee_r]/SpatialTransform/TransformAxis[translation1]", for a file that
/// is not XML or not a model, a joint or function type it does not evaluate, a frame it cannot
/// resolve, or numbers that are not numbers.
OsimModel read_osim(const std::filesystem::path& path);

/// Writes a copy of model.file() (every element and comment kept, re-indented) with `muscle` in its
/// ForceSet, in place of the force of that name or appended, to `out`, all or nothing: an element
/// of type muscle.type with max_isometric_force, optimal_fiber_length, tendon_slack_length,
/// pennation_angle_at_optimal, max_contraction_velocity (the finite ones), ignore_tendon_compliance
/// when set (OpenSim's defaults for the rest) and a GeometryPath of its PathPoints. Throws
/// bsolid::Error for a muscle with_muscle refuses.
void write_osim_with_muscle(const OsimModel& model, const OsimMuscle& muscle,
                            const std::filesystem::path& out);

/// How muscle_from_solid makes a muscle of a solid.
struct SolidMuscleOptions {
  std::array<std::string, 2> bodies;  ///< origin and insertion bodies
  std::string frame;                  ///< the body whose frame holds the solid; default bodies[0]
  double metres_per_unit = 1e-3;      ///< the solid's units (1e-3 for mm)
  int sections = 11;                  ///< cross-sections on the path, >= 2
  double split = 1;  ///< sections at w >= split move with the insertion body, the rest the origin's
  std::string name, type = "Millard2012EquilibriumMuscle";
  double specific_tension = 60;            ///< N/cm^2
  std::optional<double> sarcomere_length;  ///< um
  std::size_t fibres = 200;                ///< sampled for the architecture
  /// When set, the line of action is this muscle of the model's path, copied point by point (its
  /// points must be plain PathPoints; renamed NAME-P1, ...), instead of the solid's centroid
  /// curve; `bodies`, `frame`, `sections` and `split` are then unused. This is the path for a
  /// fibre-set solid: its w runs along the fibres, from one aponeurosis to the other, so its w
  /// cross-sections are not transverse and their centroids do not trace the line of action.
  std::string path_from;
};

struct SolidMuscle {
  OsimMuscle muscle;               ///< PathPoints on the two bodies, metres
  Architecture architecture;       ///< the whole muscle, in the solid's units
  double reference_length = 0;     ///< the path's length at the reference pose, m
  std::vector<double> section_w;   ///< w of each path point (none with path_from)
  std::vector<std::string> notes;  ///< what the caller should tell the user (e.g. dropped wraps)
  /// The fibres' line of action (unit; the principal long axis, signed to run with the fibres from
  /// w = 0 to w = 1) and the centroid, in the solid's frame and units: what place_on_path turns.
  Vector line_of_action{0.0};
  Point centroid{0.0};
};

/// The path alone of muscle_from_solid (no parameters): the centroids of `options.sections`
/// cross-sections as PathPoints on the two bodies, for a line of action and its moment arms.
OsimMuscle centroid_path(const OsimModel& model, const OsimCoordinates& reference,
                         const Regions& solid, const SolidMuscleOptions& options);

/// "NAME=VALUE" as the tools take it: VALUE in degrees for a rotational coordinate, metres
/// otherwise (as OpenSim's GUI shows them); returns the name and the value in radians or metres.
/// Throws bsolid::OptionError naming the text for a malformed one (the caller's usage), Error for
/// a coordinate the model does not have.
std::pair<std::string, double> parse_coordinate_value(const OsimModel& model,
                                                      const std::string& text);

/// A muscle from a solid (one or several regions sharing w from origin to insertion), placed
/// from the frame `options.frame` at the reference pose `reference`: its path the centroids of
/// the cross-sections (centroid_curve.hpp, area-weighted over the regions at each w), or the path
/// of the muscle `options.path_from` names, copied; its
/// parameters the solid's architecture (architecture.hpp): max_isometric_force = PCSA x specific
/// tension, optimal_fiber_length = the mean fibre length (x 2.7 / sarcomere length when given),
/// pennation_angle_at_optimal, max_contraction_velocity 10 (OpenSim's default), and
///   tendon_slack_length = path length at the reference pose - optimal_fiber_length cos(pennation)
/// (the fibres optimal and the tendon slack in the pose the solid was built in), the tendon rigid
/// (ignore_tendon_compliance) when shorter than the fibres: an elastic tendon that short is too
/// stiff for OpenSim's integrators. Throws bsolid::Error when no tendon is left or a body is not
/// in the model.
SolidMuscle muscle_from_solid(const OsimModel& model, const OsimCoordinates& reference,
                              const Regions& solid, const SolidMuscleOptions& options);

/// A solid moved rigidly onto a model muscle's path: its line of action `line_of_action` (from
/// muscle_from_solid: the principal long axis, signed to run with the fibres from the origin face
/// w = 0 to the insertion face w = 1, as architecture.hpp measures pennation against it) turned
/// onto the path's direction, from its first to its last active point at the reference pose, by
/// the smallest rotation; then moved along that direction until no control point lies before the
/// path's first point, one touching it (so, by the convex-hull property, the whole solid lies at or
/// beyond the origin point: the belly starts at the origin and the tendon runs from its far end to
/// the insertion), with the axis through `centroid`. The roll about the axis is the smallest
/// rotation's. Lengths in the solid's units, `metres_per_unit` converting them. The moved solid is
/// affine_image (nesting.hpp) of each region by the transform.
struct SolidPlacement {
  RigidTransform transform;    ///< solid coordinates to ground, in the solid's units
  Vector line_of_action{0.0};  ///< the solid's, before the move (unit)
  Vector path_direction{0.0};  ///< unit, in ground
  double path_span = 0;        ///< first to last active path point, the solid's units
  double solid_extent = 0;     ///< the control points' extent along the line of action
};

/// Throws bsolid::Error for an unknown muscle, a path with fewer than two active points at the
/// reference pose, or points that coincide.
SolidPlacement place_on_path(const OsimModel& model, const OsimCoordinates& reference,
                             const Regions& solid, const std::string& muscle,
                             double metres_per_unit, const Vector& line_of_action,
                             const Point& centroid);

}  // namespace bsolid::io
