#pragma once
// What an OsimModel holds beside its public parts: each joint's kinematics and each path point's
// frame and functions, as read_osim builds them and the kinematics (kinematics.cpp) evaluates
// them. OpenSim 4's kinematics: each joint places its child body as
//   X_G,child = X_G,parent * X_parent,F * X_FM(q) * X_child,M^-1,
// F and M its two offset frames, X_FM the joint's own motion (a CustomJoint's SpatialTransform:
// three rotations in sequence, each about its axis in the frame the previous ones left, and a
// translation along three axes of F).
#include "io/osim/functions.hpp"

#include <bsolid/io/osim.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace bsolid::io {

struct OsimModel::Impl {
  struct Axis {
    Vector axis{0.0};
    std::string coordinate;  // empty: the function is a constant
    osim::Function f;
  };
  struct Joint {
    enum class Kind { Custom, Pin, Slider, Weld } kind = Kind::Weld;
    std::string parent, child;
    RigidTransform parent_offset, child_offset;  // X_parent,F and X_child,M
    std::array<Axis, 6> axes;                    // Custom: rotation1-3, translation1-3
    std::string coordinate;                      // Pin, Slider
  };
  struct PointKinematics {
    RigidTransform frame;                    // the point's frame in its body
    std::array<osim::Function, 3> location;  // MovingPathPoint only
  };

  std::string name;
  std::filesystem::path file;
  std::vector<OsimBody> bodies;
  std::vector<OsimJoint> joints;
  std::vector<OsimCoordinate> coordinates;
  std::vector<OsimMuscle> muscles;
  std::vector<Joint> kinematics;  // parallel to joints, in an order where parents come first
  std::vector<std::vector<PointKinematics>> points;  // parallel to muscles[i].path

  /// The muscle of that name (its index in `index`); throws Error naming the file otherwise.
  const OsimMuscle& muscle(const std::string& n, std::size_t* index = nullptr) const;
  double value(const OsimCoordinates& q, const std::string& c) const { return q.at(c); }
  /// The joint's own motion X_FM at the coordinates q (every coordinate given).
  RigidTransform motion(const Joint& j, const OsimCoordinates& q) const;
};

namespace osim {

/// Rotation by angle about a unit axis (Rodrigues).
glm::dmat3 axis_rotation(const Vector& u, double angle);
/// An offset frame's orientation: body-fixed X-Y-Z angles.
glm::dmat3 xyz_body_fixed(const Vector& a);
/// A MovingPathPoint's location in its body at the coordinates q (every coordinate given).
Point moving_location(const OsimPathPoint& p, const OsimModel::Impl::PointKinematics& k,
                      const OsimCoordinates& q);

}  // namespace osim

}  // namespace bsolid::io
