// OpenSim's kinematics alone (src/io/osim/kinematics.cpp), on joints and points made here: the
// rotation about an axis, the offset frames' body-fixed X-Y-Z angles, each joint kind's motion
// X_FM(q) (a CustomJoint's three rotations in sequence, each about its axis in the frame the
// previous ones left, and its translation along axes of F), and a MovingPathPoint's location.
#include "io/osim/model.hpp"

#include <bsolid/errors.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace bsolid;
using namespace bsolid::io;
using namespace bsolid::io::osim;

namespace {

constexpr double kPi = std::numbers::pi;
using Impl = OsimModel::Impl;

void expect_near(const Vector& a, const Vector& b, double tol = 1e-14) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

Function constant(double v) {
  Function f;
  f.coef = {v};
  return f;
}
Function linear(double slope, double intercept) {
  Function f;
  f.kind = Function::Kind::Linear;
  f.coef = {slope, intercept};
  return f;
}

TEST(IoOsimKinematics, AxisRotationAndBodyFixedAngles) {
  expect_near(axis_rotation({0, 0, 1}, kPi / 2) * Vector(1, 0, 0), {0, 1, 0});
  expect_near(axis_rotation({1, 0, 0}, kPi / 2) * Vector(0, 1, 0), {0, 0, 1});
  const Vector u = glm::normalize(Vector(1, 2, 3));
  expect_near(axis_rotation(u, 0.7) * u, u);
  const glm::dmat3 r = axis_rotation(u, 0.7);
  const glm::dmat3 i = glm::transpose(r) * r;
  for (int c = 0; c < 3; ++c) expect_near(i[c], glm::dmat3(1.0)[c]);
  // Body-fixed X then Y: the y rotation about the x-rotated frame's y axis.
  const Vector a(kPi / 2, kPi / 2, 0);
  expect_near(
      xyz_body_fixed(a) * Vector(0, 0, 1),
      axis_rotation({1, 0, 0}, kPi / 2) * (axis_rotation({0, 1, 0}, kPi / 2) * Vector(0, 0, 1)));
  expect_near(xyz_body_fixed(a) * Vector(0, 0, 1), {1, 0, 0});
}

TEST(IoOsimKinematics, EachJointKindsMotion) {
  const Impl model;
  const OsimCoordinates q = {{"a", kPi / 2}, {"s", 0.25}};
  Impl::Joint weld;
  const RigidTransform w = model.motion(weld, q);
  expect_near(w.apply({1, 2, 3}), {1, 2, 3});
  Impl::Joint pin;
  pin.kind = Impl::Joint::Kind::Pin;
  pin.coordinate = "a";
  expect_near(model.motion(pin, q).apply({1, 0, 0}), {0, 1, 0});  // about F's z
  Impl::Joint slider;
  slider.kind = Impl::Joint::Kind::Slider;
  slider.coordinate = "s";
  expect_near(model.motion(slider, q).apply({0, 0, 0}), {0.25, 0, 0});  // along F's x
  // Custom: rotation about z by a, then about the turned frame's x by a constant pi/2; a
  // translation of 2 s + 1 along y.
  Impl::Joint custom;
  custom.kind = Impl::Joint::Kind::Custom;
  custom.axes = {
      Impl::Axis{{0, 0, 1}, "a", linear(1, 0)}, Impl::Axis{{1, 0, 0}, "", constant(kPi / 2)},
      Impl::Axis{{0, 1, 0}, "", constant(0)},   Impl::Axis{{1, 0, 0}, "", constant(0)},
      Impl::Axis{{0, 1, 0}, "s", linear(2, 1)}, Impl::Axis{{0, 0, 1}, "", constant(0)}};
  const RigidTransform x = model.motion(custom, q);
  expect_near(x.translation, {0, 1.5, 0});
  // M's y axis: turned about its x (pi/2) onto z, and z stays under the rotation about z.
  expect_near(x.rotation * Vector(0, 1, 0), {0, 0, 1});
  // M's z axis: onto -y by the second rotation, then by the first (z, pi/2) onto +x.
  expect_near(x.rotation * Vector(0, 0, 1), {1, 0, 0});
}

TEST(IoOsimKinematics, AMovingPointsLocationAndMuscleLookup) {
  OsimPathPoint p;
  p.type = "MovingPathPoint";
  p.moving = {"a", "s", "a"};
  Impl::PointKinematics k;
  k.frame.translation = {10, 0, 0};
  k.location = {linear(1, 0), linear(0, 3), constant(-1)};
  expect_near(moving_location(p, k, {{"a", 0.5}, {"s", 9}}), {10.5, 3, -1});
  Impl model;
  model.file = "m.osim";
  model.muscles.resize(2);
  model.muscles[1].name = "soleus";
  std::size_t at = 9;
  EXPECT_EQ(&model.muscle("soleus", &at), &model.muscles[1]);
  EXPECT_EQ(at, 1u);
  try {
    model.muscle("biceps");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "m.osim: no muscle named 'biceps'");
  }
}

}  // namespace
