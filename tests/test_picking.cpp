// Picking by depth-buffer unprojection (picking.hpp, Sect. 6.2) against the exact ray pick of an
// analytic sphere: a synthetic depth buffer (the exact hit's depth rounded to 16 or 24 bits)
// unprojects to within the depth-buffer precision of the hit, pixels that see nothing (depth 1)
// are misses, and bounding the geometry closely with the clipping planes improves precision.
// (The same comparison against a CGAL ray cast on a mesh is in io_bone_mesh.cpp.)
#include <bsolid/picking.hpp>

#include <gtest/gtest.h>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>

#include <cmath>
#include <cstdio>
#include <optional>

namespace {

using namespace bsolid;

// A sphere of radius 40 about (10, -20, 5), as bones go in millimetres.
const Point kCentre(10, -20, 5);
constexpr double kRadius = 40;

std::optional<double> hit_sphere(const Ray& r) {
  const Vector d = r.origin - kCentre;
  const double b = glm::dot(d, r.direction), c = glm::dot(d, d) - kRadius * kRadius;
  const double disc = b * b - c;
  if (disc < 0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t < 0) return std::nullopt;
  return t;
}

Camera camera(double near, double far) {
  Camera c;
  c.model_view = glm::lookAt(glm::dvec3(150, 60, 200), glm::dvec3(kCentre), glm::dvec3(0, 1, 0));
  c.projection = glm::perspective(glm::radians(30.0), 4.0 / 3.0, near, far);
  c.viewport = glm::dvec4(0, 0, 320, 240);
  return c;
}

struct Stats {
  int hits = 0, misses = 0;
  double worst_ratio = 0;  // error / depth_precision
  double worst_error = 0, worst_precision = 0;
};

Stats pick_all(const Camera& cam, int bits) {
  Stats s;
  for (int py = 0; py < 240; py += 6)
    for (int px = 0; px < 320; px += 6) {
      const glm::dvec2 pixel(px + 0.5, py + 0.5);
      const Ray ray = pick_ray(pixel, cam);
      const std::optional<double> t = hit_sphere(ray);
      // The synthetic depth buffer: the exact hit's depth, rounded; 1 where nothing is drawn.
      const double depth = t ? quantize_depth(project_point(ray.at(*t), cam).z, bits) : 1.0;
      const std::optional<Point> picked = unproject_depth(glm::dvec3(pixel, depth), cam);
      EXPECT_EQ(picked.has_value(), t.has_value()) << px << ", " << py;
      if (!t || !picked) {
        ++s.misses;
        continue;
      }
      ++s.hits;
      const double err = glm::length(*picked - ray.at(*t));
      const double prec = depth_precision(glm::dvec3(pixel, depth), bits, cam);
      s.worst_ratio = std::max(s.worst_ratio, err / prec);
      s.worst_error = std::max(s.worst_error, err);
      s.worst_precision = std::max(s.worst_precision, prec);
    }
  return s;
}

TEST(Picking, UnprojectionIsWithinDepthPrecisionOfTheRayPick) {
  const Camera base = camera(1, 1000);
  const auto [near, far] =
      clip_planes_around(base.model_view, kCentre - Point(kRadius), kCentre + Point(kRadius));
  const Camera cam = camera(near, far);
  for (int bits : {16, 24}) {
    const Stats s = pick_all(cam, bits);
    std::printf(
        "%d-bit depth, near %.1f far %.1f: %d hits, %d misses, worst error %.3g mm "
        "(precision %.3g mm), error/precision %.3f\n",
        bits, near, far, s.hits, s.misses, s.worst_error, s.worst_precision, s.worst_ratio);
    EXPECT_GT(s.hits, 300);  // 450 of the 2160 pixels sampled see the sphere
    EXPECT_GT(s.misses, 500);
    // Rounding to the nearest code moves depth by at most half a step: the error is within the
    // precision, plus ~1e-9 of the unprojection's own double rounding (ratio <= 1 + 1e-6).
    EXPECT_LE(s.worst_ratio, 1 + 1e-6);
  }
}

TEST(Picking, UnquantisedDepthRecoversTheHitToDoublePrecision) {
  // No depth rounding: only the matrix inversions' rounding, ~1e-16 * condition (~1e4 here)
  // * 250 mm: 1e-9 mm is a generous bound.
  const Camera cam = camera(150, 350);
  for (double px : {100.5, 160.5, 200.5}) {
    const Ray ray = pick_ray({px, 120.5}, cam);
    const auto t = hit_sphere(ray);
    ASSERT_TRUE(t);
    const glm::dvec3 win = project_point(ray.at(*t), cam);
    EXPECT_LT(glm::length(*unproject_depth(win, cam) - ray.at(*t)), 1e-9);
  }
}

TEST(Picking, MissesAndOutOfRangeDepths) {
  const Camera cam = camera(150, 350);
  EXPECT_FALSE(unproject_depth({10, 10, 1.0}, cam));
  EXPECT_FALSE(unproject_depth({10, 10, 1.5}, cam));
  EXPECT_FALSE(unproject_depth({10, 10, -0.1}, cam));
  EXPECT_FALSE(unproject_depth({10, 10, std::nan("")}, cam));
  EXPECT_TRUE(unproject_depth({10, 10, 0.0}, cam));  // on the near plane: drawn there
  // The corner pixel sees past the sphere.
  EXPECT_FALSE(hit_sphere(pick_ray({0.5, 0.5}, cam)));
}

TEST(Picking, TightClipPlanesImprovePrecision) {
  // The paper's advice, measured: a 16-bit buffer with near = 1, far = 1000 against near/far
  // bounding the sphere. Perspective depth precision goes as d^2 (1/near - 1/far): at d ~ 250
  // the loose planes are ~ 100x worse; require 10x.
  const Camera loose = camera(1, 1000);
  const auto [near, far] =
      clip_planes_around(loose.model_view, kCentre - Point(kRadius), kCentre + Point(kRadius));
  const Stats a = pick_all(loose, 16), b = pick_all(camera(near, far), 16);
  std::printf("16-bit worst precision: loose %.3g mm, tight %.3g mm\n", a.worst_precision,
              b.worst_precision);
  EXPECT_GT(a.worst_precision, 10 * b.worst_precision);
  EXPECT_LE(a.worst_ratio, 1 + 1e-6);
}

TEST(Picking, PickRayRunsFromNearToFarPlane) {
  const Camera cam = camera(150, 350);
  const Ray r = pick_ray({160, 120}, cam);
  EXPECT_NEAR(glm::length(r.direction), 1.0, 1e-15);
  EXPECT_NEAR(project_point(r.origin, cam).z, 0.0, 1e-9);
  // The centre pixel looks at the look-at point.
  const Vector to_centre = glm::normalize(kCentre - r.origin);
  EXPECT_GT(glm::dot(to_centre, r.direction), 1 - 1e-9);
}

}  // namespace
