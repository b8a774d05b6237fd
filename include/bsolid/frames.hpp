#pragma once
// Rotation-minimising frames (RMF) along a space curve (Sect. 6.1): a frame (t, r, s) whose normal
// r turns only as much as the tangent t forces it to, so it has no angular velocity about t.
// The profile CVSF expresses its cross-sections in these frames; a frame that twisted (Frenet's,
// which spins with the torsion and flips at inflections) would twist the muscle with it.
//
// Two stepping rules from one frame to the next sample of the curve:
// - double reflection (Wang, Juettler, Zheng, Liu, "Computation of rotation minimizing frames",
//   ACM TOG 27(1), 2008): reflect the frame in the bisecting plane of the chord x0 -> x1, then in
//   the plane that takes the reflected tangent onto t1. Global error O(h^4) for a step h.
// - rotation (Bloomenthal, "Calculation of reference frames along a space curve", Graphics Gems,
//   1990, the paper's [2]): rotate the frame about t0 x t1 by the angle between the tangents.
//   Kept for comparison; global error O(h^2) (tests/test_frames.cpp measures both on a helix).
#include <bsolid/arclength.hpp>
#include <bsolid/errors.hpp>
#include <bsolid/types.hpp>

#include <glm/mat3x3.hpp>

#include <algorithm>
#include <span>
#include <vector>

namespace bsolid {

/// An orthonormal right-handed frame: unit tangent t, normal r, and s = t x r.
struct Frame {
  Vector t{1, 0, 0}, r{0, 1, 0}, s{0, 0, 1};

  /// Columns t, r, s: maps local coordinates (along t, r, s) to world directions. The paper's
  /// L_rotmin; its transpose maps world directions to local ones (Eq. 3).
  glm::dmat3 matrix() const { return glm::dmat3(t, r, s); }
  Vector to_local(const Vector& d) const {
    return Vector(glm::dot(d, t), glm::dot(d, r), glm::dot(d, s));
  }
  Vector to_world(const Vector& p) const { return p.x * t + p.y * r + p.z * s; }
};

enum class RmfMethod { DoubleReflection, Rotation };

/// The frame with unit tangent `t` whose normal is `towards` projected into the normal plane;
/// when `towards` is (nearly) along t, the coordinate axis least aligned with t is used instead,
/// so the result is deterministic for any input.
inline Frame initial_frame(const Vector& t, const Vector& towards) {
  Frame f;
  f.t = glm::normalize(t);
  Vector r = towards - glm::dot(towards, f.t) * f.t;
  if (!(glm::length(r) > 1e-6 * glm::length(towards))) {
    const Vector a = glm::abs(f.t);
    const Vector axis = a.x <= a.y && a.x <= a.z ? Vector(1, 0, 0)
                        : a.y <= a.z             ? Vector(0, 1, 0)
                                                 : Vector(0, 0, 1);
    r = axis - glm::dot(axis, f.t) * f.t;
  }
  f.r = glm::normalize(r);
  f.s = glm::cross(f.t, f.r);
  return f;
}

/// The frame at x1 (unit tangent t1) one step on from frame f0 at x0.
inline Frame rmf_step(const Frame& f0, const Point& x0, const Point& x1, const Vector& t1,
                      RmfMethod method = RmfMethod::DoubleReflection) {
  Frame f;
  f.t = t1;
  if (method == RmfMethod::DoubleReflection) {
    const Vector v1 = x1 - x0;
    const double c1 = glm::dot(v1, v1);
    Vector rL = f0.r, tL = f0.t;
    if (c1 > 0) {
      rL -= (2 / c1) * glm::dot(v1, f0.r) * v1;
      tL -= (2 / c1) * glm::dot(v1, f0.t) * v1;
    }
    const Vector v2 = t1 - tL;
    const double c2 = glm::dot(v2, v2);
    f.r = c2 > 0 ? rL - (2 / c2) * glm::dot(v2, rL) * v2 : rL;
  } else {
    const Vector axis = glm::cross(f0.t, t1);
    const double sin_a = glm::length(axis), cos_a = glm::dot(f0.t, t1);
    if (sin_a > 0) {
      // Rodrigues' rotation of r about the unit axis k by the angle between the tangents.
      const Vector k = axis / sin_a;
      f.r = f0.r * cos_a + glm::cross(k, f0.r) * sin_a + k * glm::dot(k, f0.r) * (1 - cos_a);
    } else {
      f.r = f0.r;
    }
  }
  // Both rules keep r orthogonal to t1 up to rounding; re-orthonormalising keeps it so over
  // thousands of steps.
  f.r = glm::normalize(f.r - glm::dot(f.r, f.t) * f.t);
  f.s = glm::cross(f.t, f.r);
  return f;
}

/// Frames at points x[i] with unit tangents t[i], starting from the frame whose normal is
/// `towards` projected into the normal plane at x[0].
inline std::vector<Frame> rmf_frames(std::span<const Point> x, std::span<const Vector> t,
                                     const Vector& towards,
                                     RmfMethod method = RmfMethod::DoubleReflection) {
  std::vector<Frame> f;
  if (x.empty()) return f;
  f.reserve(x.size());
  f.push_back(initial_frame(t[0], towards));
  for (std::size_t i = 1; i < x.size(); ++i)
    f.push_back(rmf_step(f.back(), x[i - 1], x[i], glm::normalize(t[i]), method));
  return f;
}

/// Rotation-minimising frames along an arclength-parameterised curve: frames at `steps` + 1
/// points evenly spaced in arclength, and between them one more step from the sample below, so
/// frame(f) is continuous in f and as accurate as the samples.
class RotationMinimizingFrames {
 public:
  /// 256 steps leave the double-reflection frames within ~1e-9 rad of the exact RMF on a
  /// curve bending by a radian over a tenth of its length (error ~ (h kappa)^4 per unit length).
  static constexpr int kDefaultSteps = 256;

  RotationMinimizingFrames() = default;
  /// Keeps its own copy of `curve`, so the frames stay valid however the caller's copy moves.
  RotationMinimizingFrames(ArclengthCurve curve, const Vector& towards, int steps = kDefaultSteps,
                           RmfMethod method = RmfMethod::DoubleReflection)
      : curve_(std::move(curve)), method_(method) {
    if (steps < 1) throw Error("rotation-minimising frames: need at least one step");
    x_.resize(steps + 1);
    std::vector<Vector> t(steps + 1);
    for (int i = 0; i <= steps; ++i) {
      const double f = double(i) / steps;
      x_[i] = curve_.at_fraction(f);
      t[i] = curve_.tangent_at_fraction(f);
    }
    frames_ = rmf_frames(x_, t, towards, method);
  }

  /// The frame at fraction f in [0, 1] of the curve's length.
  Frame frame(double f) const {
    f = std::clamp(f, 0.0, 1.0);
    const int n = static_cast<int>(frames_.size()) - 1;
    const double x = f * n;
    const int i = std::min(static_cast<int>(x), n);
    if (x == i) return frames_[i];
    return rmf_step(frames_[i], x_[i], curve_.at_fraction(f), curve_.tangent_at_fraction(f),
                    method_);
  }

  const std::vector<Frame>& samples() const { return frames_; }
  RmfMethod method() const { return method_; }
  const ArclengthCurve& curve() const { return curve_; }

 private:
  ArclengthCurve curve_;
  RmfMethod method_ = RmfMethod::DoubleReflection;
  std::vector<Point> x_;
  std::vector<Frame> frames_;
};

}  // namespace bsolid
