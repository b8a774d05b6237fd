// Rotation-minimising frames (frames.hpp) against curves whose exact RMF is known in closed form:
// the helix (the RMF turns against the Frenet frame at the rate of the torsion) and the circle
// (the RMF of a plane curve keeps the plane's normal). Measures the orders of accuracy of double
// reflection and of Bloomenthal's rotation method, and that neither twists about the tangent.
#include <bsolid/frames.hpp>
#include <bsolid/interpolate.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace {

using namespace bsolid;
constexpr double pi = std::numbers::pi;

// The helix (a cos th, a sin th, b th). With c = sqrt(a^2 + b^2), arclength s = c th and torsion
// tau = b / c^2; r = cos(phi) N + sin(phi) B with phi' = -tau (per arclength) has r' parallel to
// T, so the exact RMF starting at N(0) is phi(th) = -b th / c.
struct Helix {
  double a = 2, b = 1;
  double c() const { return std::sqrt(a * a + b * b); }
  Point x(double th) const { return Point(a * std::cos(th), a * std::sin(th), b * th); }
  Vector t(double th) const { return Vector(-a * std::sin(th), a * std::cos(th), b) / c(); }
  Vector N(double th) const { return Vector(-std::cos(th), -std::sin(th), 0); }
  Vector B(double th) const { return Vector(b * std::sin(th), -b * std::cos(th), a) / c(); }
  Vector exact_r(double th) const {
    const double phi = -b * th / c();
    return std::cos(phi) * N(th) + std::sin(phi) * B(th);
  }
  double torsion() const { return b / (c() * c()); }
};

double angle(const Vector& p, const Vector& q) {
  return std::atan2(glm::length(glm::cross(p, q)), glm::dot(p, q));
}

// Largest angle between the computed and exact normals over `steps` steps on [0, sweep].
double helix_error(const Helix& h, double sweep, int steps, RmfMethod m) {
  std::vector<Point> x(steps + 1);
  std::vector<Vector> t(steps + 1);
  for (int i = 0; i <= steps; ++i) x[i] = h.x(sweep * i / steps), t[i] = h.t(sweep * i / steps);
  const std::vector<Frame> f = rmf_frames(x, t, h.N(0), m);
  double worst = 0;
  for (int i = 0; i <= steps; ++i)
    worst = std::max(worst, angle(f[i].r, h.exact_r(sweep * i / steps)));
  return worst;
}

// Observed order from errors at steps n and 2n.
double order(double e_n, double e_2n) {
  return std::log2(e_n / e_2n);
}

TEST(Frames, DoubleReflectionIsFourthOrderOnTheHelix) {
  // Two turns of a helix; the errors at 32 .. 256 steps are far above rounding (~1e-14), so the
  // ratios measure truncation. Theory: global O(h^4); accept 3.8 .. 4.2.
  const Helix h;
  const double sweep = 4 * pi;
  std::vector<double> e;
  for (int n : {32, 64, 128, 256})
    e.push_back(helix_error(h, sweep, n, RmfMethod::DoubleReflection));
  for (std::size_t k = 0; k + 1 < e.size(); ++k) {
    std::printf("double reflection: %4d steps %.3e rad, order %.3f\n", 32 << k, e[k],
                order(e[k], e[k + 1]));
    EXPECT_NEAR(order(e[k], e[k + 1]), 4.0, 0.2);
  }
  EXPECT_LT(e.back(), 1e-7);  // 256 steps over two turns: what the profile CVSF uses per curve
}

TEST(Frames, RotationMethodIsSecondOrderOnTheHelix) {
  // Bloomenthal's rotation: the rotation about t0 x t1 misses the chord's share of the turn, a
  // local O(h^3) error, O(h^2) globally. Accept 1.8 .. 2.2.
  const Helix h;
  const double sweep = 4 * pi;
  std::vector<double> e;
  for (int n : {32, 64, 128, 256}) e.push_back(helix_error(h, sweep, n, RmfMethod::Rotation));
  for (std::size_t k = 0; k + 1 < e.size(); ++k) {
    std::printf("rotation:          %4d steps %.3e rad, order %.3f\n", 32 << k, e[k],
                order(e[k], e[k + 1]));
    EXPECT_NEAR(order(e[k], e[k + 1]), 2.0, 0.2);
  }
  // At the same step count double reflection is far more accurate.
  EXPECT_LT(helix_error(h, sweep, 64, RmfMethod::DoubleReflection), 1e-2 * e[1]);
}

TEST(Frames, NoAngularVelocityAboutTheTangent) {
  // The twist rate (dr/ds) . s by central differences of consecutive frames: the Frenet frame
  // turns at the torsion (0.2 per unit length here); an RMF does not. The difference quotient has
  // its own O(h^2) error, so it is taken of the exact RMF too: the computed frames may show at
  // most that plus 1e-6 of the torsion (their angle error over one step is ~1e-9 rad).
  const Helix h;
  const int n = 256;
  const double sweep = 4 * pi, ds = h.c() * sweep / n;
  std::vector<Point> x(n + 1);
  std::vector<Vector> t(n + 1);
  for (int i = 0; i <= n; ++i) x[i] = h.x(sweep * i / n), t[i] = h.t(sweep * i / n);
  const auto twist = [&](const Vector& r0, const Vector& r1, const Vector& s0, const Vector& s1) {
    return std::abs(glm::dot(r1 - r0, s0 + s1) / (2 * ds));
  };
  double frenet = 0, exact = 0;
  for (int i = 0; i < n; ++i) {
    const double th0 = sweep * i / n, th1 = sweep * (i + 1) / n;
    frenet = std::max(frenet, twist(h.N(th0), h.N(th1), h.B(th0), h.B(th1)));
    const Vector r0 = h.exact_r(th0), r1 = h.exact_r(th1);
    exact = std::max(exact, twist(r0, r1, glm::cross(h.t(th0), r0), glm::cross(h.t(th1), r1)));
  }
  EXPECT_NEAR(frenet, h.torsion(), 1e-3 * h.torsion());  // the measure does see twist
  EXPECT_LT(exact, 1e-3 * h.torsion());                  // and resolves its absence
  for (RmfMethod m : {RmfMethod::DoubleReflection, RmfMethod::Rotation}) {
    const std::vector<Frame> f = rmf_frames(x, t, h.N(0), m);
    double worst = 0;
    for (int i = 0; i < n; ++i)
      worst = std::max(worst, twist(f[i].r, f[i + 1].r, f[i].s, f[i + 1].s));
    std::printf("%s: twist rate %.3e (exact RMF by the same quotient %.3e, Frenet %.3e)\n",
                m == RmfMethod::Rotation ? "rotation" : "double reflection", worst, exact, frenet);
    EXPECT_LT(worst, exact + 1e-6 * h.torsion())
        << (m == RmfMethod::Rotation ? "rotation" : "reflection");
  }
}

TEST(Frames, FramesAreOrthonormalAndRightHanded) {
  const Helix h;
  const int n = 100;
  std::vector<Point> x(n + 1);
  std::vector<Vector> t(n + 1);
  for (int i = 0; i <= n; ++i) x[i] = h.x(0.3 * i), t[i] = h.t(0.3 * i);
  for (RmfMethod m : {RmfMethod::DoubleReflection, RmfMethod::Rotation})
    for (const Frame& f : rmf_frames(x, t, Vector(0, 0, 1), m)) {
      // Rounding of a handful of products per step, re-orthonormalised every step.
      EXPECT_NEAR(glm::length(f.r), 1.0, 1e-14);
      EXPECT_NEAR(glm::dot(f.r, f.t), 0.0, 1e-14);
      EXPECT_NEAR(glm::dot(glm::cross(f.t, f.r), f.s), 1.0, 1e-14);
      EXPECT_NEAR(glm::determinant(f.matrix()), 1.0, 1e-13);
      const Vector p(0.3, -1.2, 2.5);
      EXPECT_LT(glm::length(f.to_local(f.to_world(p)) - p), 1e-14);
    }
}

TEST(Frames, InitialFrameIsDeterministic) {
  const Vector t = glm::normalize(Vector(1, 2, 3));
  const Frame f = initial_frame(t, Vector(5, 0, 0));
  // r is the projection of `towards`: in the plane of t and towards, on its side.
  EXPECT_NEAR(glm::dot(glm::cross(t, Vector(5, 0, 0)), f.r), 0.0, 1e-14);
  EXPECT_GT(glm::dot(f.r, Vector(1, 0, 0)), 0.0);
  // `towards` along t: the fallback axis is the one least aligned with t (x here).
  const Frame g = initial_frame(t, 2.0 * t);
  EXPECT_NEAR(glm::dot(g.r, t), 0.0, 1e-14);
  EXPECT_GT(glm::dot(g.r, Vector(1, 0, 0)), 0.9);
}

TEST(Frames, PlaneCurveKeepsThePlaneNormal) {
  // A B-spline through points of a circle arc in the plane z = 1: the exact RMF started with
  // r = (0, 0, 1) keeps it, at the samples and between them. Both rules reflect or rotate about
  // in-plane vectors / the plane normal, so only rounding remains (1e-12 over 256 steps).
  std::vector<Point> pts;
  for (int i = 0; i <= 12; ++i) {
    const double a = 1.5 * pi * i / 12;
    pts.push_back(Point(3 * std::cos(a), 3 * std::sin(a), 1));
  }
  const ArclengthCurve c(interpolate_curve(pts, 2, false));
  for (RmfMethod m : {RmfMethod::DoubleReflection, RmfMethod::Rotation}) {
    const RotationMinimizingFrames rmf(c, Vector(0, 0, 1), 256, m);
    for (int k = 0; k <= 1000; ++k) {
      const Frame f = rmf.frame(k / 1000.0);
      EXPECT_LT(glm::length(f.r - Vector(0, 0, 1)), 1e-12);
      EXPECT_LT(glm::length(f.t - c.tangent_at_fraction(k / 1000.0)), 1e-12);
    }
  }
}

TEST(Frames, FramesBetweenSamplesAreContinuous) {
  // On a B-spline helix the frame just below and just above a sample point agree to the step's
  // own accuracy: the between-samples step from sample i reaches sample i + 1 exactly.
  std::vector<Point> pts;
  const Helix h;
  for (int i = 0; i <= 24; ++i) pts.push_back(h.x(4 * pi * i / 24));
  const ArclengthCurve c(interpolate_curve(pts, 3, false));
  const RotationMinimizingFrames rmf(c, Vector(1, 0, 0), 64);
  for (int i = 1; i < 64; ++i) {
    const double f = i / 64.0, eps = 1e-9;
    const Frame a = rmf.frame(f - eps), b = rmf.frame(f + eps);
    // A change of 2e-9 in f moves the frame by ~2e-9 * length * curvature ~ 1e-8 rad.
    EXPECT_LT(glm::length(a.r - b.r), 1e-7);
    EXPECT_LT(glm::length(rmf.frame(f).r - rmf.samples()[i].r), 1e-15);
  }
  // And the interpolated field is itself rotation-minimising: compare against a run with 4x the
  // samples at points between the coarse samples (double reflection: error ratio ~ 4^4).
  const RotationMinimizingFrames fine(c, Vector(1, 0, 0), 1024);
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    const double f = (k + 0.37) / 200;
    worst = std::max(worst, angle(rmf.frame(f).r, fine.frame(f).r));
  }
  EXPECT_LT(worst, 1e-5);  // 64 steps over two turns: ~(2 pi / 32)^4 / 10 ~ 1e-4 at most, measured
}

}  // namespace
