#pragma once
// Picking points on displayed geometry (Sect. 6.2). A renderer's depth buffer already holds, per
// pixel, where the visible surface is; unprojecting the window point (x, y, depth) through the
// inverse of the projection and model-view matrices gives the world point in constant time, where
// a ray cast against the scene costs a search (bsolid::io::BoneSet::intersect does that one,
// for comparison and for callers without a depth buffer).
//
// Conventions are OpenGL's (and GLM's defaults): window x, y in pixels from the viewport's lower
// left corner, depth in [0, 1] with 0 at the near plane and 1 at the far plane; a pixel where
// nothing was drawn keeps the cleared depth 1, so depth 1 is a miss.
//
// Precision: a b-bit depth buffer stores depth to 1 / (2^b - 1); depth_precision says how far
// along the view ray that moves the unprojected point. With a perspective projection that grows
// with the square of the distance and shrinks as near/far tighten around the geometry, which is
// why the paper bounds the geometry closely with the clipping planes (clip_planes_around).
#include <bsolid/types.hpp>

#include <glm/ext/matrix_projection.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace bsolid {

/// What the renderer drew with: world -> eye (model-view), eye -> clip (projection), and the
/// viewport (x, y, width, height) in pixels.
struct Camera {
  glm::dmat4 model_view{1.0};
  glm::dmat4 projection{1.0};
  glm::dvec4 viewport{0, 0, 1, 1};
};

/// A half-line: origin and unit direction.
struct Ray {
  Point origin{0.0};
  Vector direction{0, 0, -1};
  Point at(double t) const { return origin + t * direction; }
};

/// The world point under window point (x, y) at depth-buffer value `depth`; nullopt for a miss
/// (depth >= 1, the cleared far plane, or not a finite depth in [0, 1]).
inline std::optional<Point> unproject_depth(const glm::dvec3& window, const Camera& cam) {
  if (!(window.z >= 0 && window.z < 1)) return std::nullopt;
  return glm::unProject(window, cam.model_view, cam.projection, cam.viewport);
}

/// Window coordinates (x, y, depth) of a world point.
inline glm::dvec3 project_point(const Point& x, const Camera& cam) {
  return glm::project(x, cam.model_view, cam.projection, cam.viewport);
}

/// The view ray through window point (x, y): from the near plane towards the far plane.
inline Ray pick_ray(const glm::dvec2& window, const Camera& cam) {
  const Point a =
      glm::unProject(glm::dvec3(window, 0.0), cam.model_view, cam.projection, cam.viewport);
  const Point b =
      glm::unProject(glm::dvec3(window, 1.0), cam.model_view, cam.projection, cam.viewport);
  return Ray{a, glm::normalize(b - a)};
}

/// The depth a `bits`-bit fixed-point depth buffer stores for depth z in [0, 1] (nearest code).
inline double quantize_depth(double z, int bits) {
  const double levels = std::ldexp(1.0, bits) - 1;
  return std::round(std::clamp(z, 0.0, 1.0) * levels) / levels;
}

/// How far the unprojected point can be from the true surface point because the depth buffer
/// rounds to `bits` bits: the distance between the unprojections of depth +- half a code step.
inline double depth_precision(const glm::dvec3& window, int bits, const Camera& cam) {
  const double half = 0.5 / (std::ldexp(1.0, bits) - 1);
  const glm::dvec3 lo(window.x, window.y, std::max(window.z - half, 0.0));
  const glm::dvec3 hi(window.x, window.y, std::min(window.z + half, 1.0));
  const Point a = glm::unProject(lo, cam.model_view, cam.projection, cam.viewport);
  const Point b = glm::unProject(hi, cam.model_view, cam.projection, cam.viewport);
  return 0.5 * glm::length(b - a);
}

/// Near and far distances for a perspective camera that bound an axis-aligned box (world
/// corners lo, hi) as closely as the view allows: the extreme eye-space depths of its corners,
/// widened by `margin` of their span; near is kept at least `min_near` of far, since a near
/// plane at zero would leave no depth precision at all.
inline std::array<double, 2> clip_planes_around(const glm::dmat4& model_view, const Point& lo,
                                                const Point& hi, double margin = 0.01,
                                                double min_near = 1e-3) {
  double zmin = INFINITY, zmax = -INFINITY;
  for (int c = 0; c < 8; ++c) {
    const glm::dvec4 p(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z, 1.0);
    const double d = -(model_view * p).z;  // eye space looks down -z
    zmin = std::min(zmin, d), zmax = std::max(zmax, d);
  }
  const double pad = margin * (zmax - zmin);
  const double far = zmax + pad;
  return {std::max(zmin - pad, min_near * far), far};
}

}  // namespace bsolid
