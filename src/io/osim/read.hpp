#pragma once
// read_osim's readers, one per element kind: the bodies (BodySet, their meshes), the frames that
// sockets name, the joints (JointSet: their frames, coordinates and SpatialTransform), their order
// from the ground, and the muscles (ForceSet: parameters, path points, wrap objects). Each fails
// with Reader::fail, naming the file and the element.
#include "io/osim/model.hpp"
#include "io/osim/xml.hpp"

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace bsolid::io::osim {

using Joint = OsimModel::Impl::Joint;
using PointKinematics = OsimModel::Impl::PointKinematics;

/// A frame's attached_geometry Meshes, each found beside the model in `dir`, in its Geometry
/// folder, or in the Geometry folder beside `dir`.
std::vector<OsimMesh> read_meshes(const Reader& r, const XMLElement* frame,
                                  const std::string& where, const std::filesystem::path& dir);

/// The bodies of the model element: the ground first (named "ground" when it has no name), then
/// BodySet's, each with a name of its own.
std::vector<OsimBody> read_bodies(const Reader& r, const XMLElement* model,
                                  const std::filesystem::path& dir);

/// A frame: a body and the frame's place in it.
struct Frame {
  std::string body;
  RigidTransform in_body;
};

/// The frames a socket may name: "/bodyset/tibia_r", "/ground", a joint's own offset frame
/// ("tibia_r_offset" inside that joint, "/jointset/knee_r/tibia_r_offset" elsewhere).
class Frames {
 public:
  Frames(const Reader& r, std::set<std::string> bodies) : r_(r), bodies_(std::move(bodies)) {}
  /// A body named as a socket names it ("/bodyset/B", "../B", "/B", "B").
  Frame body_frame(const std::string& p, const std::string& where) const;
  /// `p` as a socket of `joint` (empty: outside any joint) names it.
  Frame resolve(const std::string& p, const std::string& joint, const std::string& where);
  /// Adds the offset frame `name` of `joint`.
  void add(const std::string& joint, const std::string& name, const Frame& frame);

 private:
  const Reader& r_;
  std::set<std::string> bodies_;
  std::map<std::string, std::map<std::string, Frame>> joint_frames_;  // joint -> name -> frame
};

/// One joint element read: its public part, its kinematics and its coordinates.
struct JointRead {
  OsimJoint info;
  Joint joint;
  std::vector<OsimCoordinate> coordinates;
};

/// The joint element `e` at `w`; its offset frames added to `frames`, its coordinates' names to
/// `coordinate_names` (each new to the model).
JointRead read_joint(const Reader& r, const XMLElement* e, const std::string& w, Frames& frames,
                     std::set<std::string>& coordinate_names);

/// A CustomJoint's SpatialTransform: six TransformAxis, each driven by one of `coords` (marked
/// rotational for a rotation) or by none through a Constant.
void read_spatial_transform(const Reader& r, const XMLElement* e, const std::string& w,
                            const std::string& joint, std::vector<OsimCoordinate>& coords,
                            Joint& j);

/// The joints in an order where each parent is placed before its child: one tree from the
/// ground (`bodies` the ground first; `joints` parallel to `unordered`, for their names).
std::vector<Joint> joints_from_ground(const Reader& r, const std::vector<Joint>& unordered,
                                      const std::vector<OsimJoint>& joints,
                                      const std::vector<OsimBody>& bodies);

/// The path point element `p` at `pw` (PathPoint, ConditionalPathPoint or MovingPathPoint), its
/// frame and functions in `k`.
OsimPathPoint read_path_point(const Reader& r, const XMLElement* p, const std::string& pw,
                              Frames& frames, const std::set<std::string>& coordinate_names,
                              PointKinematics& k);

/// The force element `e` at `w` with its GeometryPath `gp`: its parameters (NaN when absent),
/// its path (at least two points) and the count of its wrap objects.
OsimMuscle read_muscle(const Reader& r, const XMLElement* e, const XMLElement* gp,
                       const std::string& w, Frames& frames,
                       const std::set<std::string>& coordinate_names,
                       std::vector<PointKinematics>& kin);

/// Each MovingPathPoint's `location` set to its place at the default coordinates.
void place_moving_points(OsimModel::Impl& model);

}  // namespace bsolid::io::osim
