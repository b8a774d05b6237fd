// The profile CVSF (profile_cvsf.hpp, Sect. 6.3): the three boundary properties of the paper
// checked against the input points and an independent interpolation of the axial curve, the
// generated middle curve and the quadratic bias (in closed form on a frustum), C1 continuity at
// the middle, orientation and alignment of the loops, volumes of shapes known in closed form, and
// the bad inputs.
#include <bsolid/fit.hpp>
#include <bsolid/measures.hpp>
#include <bsolid/profile_cvsf.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace {

using namespace bsolid;
using Points = std::vector<Point>;
constexpr double pi = std::numbers::pi;

// A loop of m points about centre c in the plane spanned by e1, e2 (counter-clockwise about
// e1 x e2), semi-axes a (along e1) and b, starting at angle `start`.
Points loop(Point c, Vector e1, Vector e2, double a, double b, int m, double start = 0) {
  Points p;
  for (int j = 0; j < m; ++j) {
    const double t = start + 2 * pi * j / m;
    p.push_back(c + a * std::cos(t) * e1 + b * std::sin(t) * e2);
  }
  return p;
}

// A bent muscle: axial curve through four points, an oblique elliptic origin loop, a smaller
// insertion loop tilted the other way, first points in unrelated directions.
struct Bent {
  Points axial{{0, 0, 0}, {1, 0.5, 4}, {2.5, 0.8, 8}, {4, 0, 11}};
  Points origin = loop({0, 0, 0}, glm::normalize(Vector(1, 0, 0.3)), Vector(0, 1, 0), 2.0, 1.4, 7);
  Points insertion =
      loop({4, 0, 11}, glm::normalize(Vector(1, 0, -0.5)), Vector(0, 1, 0), 1.2, 0.9, 6, 2.0);
  Points middle = loop({2.4, 0.8, 6.2}, Vector(1, 0, 0), Vector(0, 1, 0), 2.5, 1.8, 8, 0.5);
};

double scale_of(const Points& p) {
  Point lo(INFINITY), hi(-INFINITY);
  for (const Point& x : p) lo = glm::min(lo, x), hi = glm::max(hi, x);
  return glm::length(hi - lo);
}

TEST(ProfileCvsf, BoundaryPropertiesHoldAtTheInputPoints) {
  // The curves interpolate their points, the frames are orthonormal to rounding (~1e-15) and the
  // arclength inversion is accurate to ~1e-13 of a length: 1e-10 of the size is far above all
  // of that and far below any construction error.
  const Bent b;
  for (bool with_middle : {false, true}) {
    const ProfileCvsf f(b.origin, b.insertion, b.axial,
                        with_middle ? std::optional<Points>(b.middle) : std::nullopt);
    const double tol = 1e-10 * scale_of(b.axial);
    // CVSF(1, v, 0) = origin(v): at each input point's own v.
    const auto vo = f.point_parameters(0);
    for (std::size_t j = 0; j < vo.size(); ++j)
      EXPECT_LT(glm::length(f(1, vo[j], 0) - f.origin_loop().points[j]), tol) << j;
    const auto vi = f.point_parameters(1);
    for (std::size_t j = 0; j < vi.size(); ++j)
      EXPECT_LT(glm::length(f(1, vi[j], 1) - f.insertion_loop().points[j]), tol) << j;
    if (with_middle) {
      const auto vm = f.point_parameters(2);
      for (std::size_t j = 0; j < vm.size(); ++j)
        EXPECT_LT(glm::length(f(1, vm[j], 0.5) - f.middle_loop().points[j]), tol) << j;
    }
    // Between the points too: the face w = 0 is the origin curve, w = 1 the insertion curve.
    for (int k = 0; k < 50; ++k) {
      const double v = (k + 0.3) / 50;
      EXPECT_LT(glm::length(f(1, v, 0) - f.origin(v)), tol);
      EXPECT_LT(glm::length(f(1, v, 1) - f.insertion(v)), tol);
    }
    // CVSF(0, v, w) = axial(w) for every v: against an independent interpolation of the points.
    const ArclengthCurve axial(interpolate_curve(b.axial, 2, false));
    for (int k = 0; k <= 20; ++k) {
      const double w = k / 20.0;
      for (double v : {0.0, 0.37, 0.81})
        EXPECT_LT(glm::length(f(0, v, w) - axial.at_fraction(w)), tol) << w;
    }
    EXPECT_LT(glm::length(f(0, 0.2, 0) - b.axial.front()), tol);
    EXPECT_LT(glm::length(f(0, 0.2, 1) - b.axial.back()), tol);
  }
}

TEST(ProfileCvsf, FramesStartAlongTheTangentTowardsTheOriginLoop) {
  const Bent b;
  const ProfileCvsf f(b.origin, b.insertion, b.axial);
  const Frame L0 = f.frame(0);
  const Vector t = glm::normalize(b.axial[1] - b.axial[0]);  // rough direction only
  EXPECT_GT(glm::dot(L0.t, t), 0.9);
  const Vector d = b.origin[0] - b.axial[0];
  const Vector want = glm::normalize(d - glm::dot(d, L0.t) * L0.t);
  EXPECT_LT(glm::length(L0.r - want), 1e-12);
}

TEST(ProfileCvsf, GeneratedMiddleAndQuadraticBiasOnAFrustum) {
  // Straight axis along z, origin circle radius 2 at z = 0, insertion circle radius 4 at
  // z = 10, the same first direction. The generated middle is the average of the local
  // coordinates: the circle of radius 3 at z = 5. The section radius at w is then
  // 2 + b(2w) (3 - 2) for w <= 1/2 and 4 + b(2 - 2w) (3 - 4) above, b(t) = t (2 - t): at
  // w = 1/4 it is 2.75 where linear interpolation gives 2.5. Everything is exact but the
  // circles' interpolation by quadratics: 24 points leave their radius within 1e-3.
  const Points o = loop({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 2, 2, 24);
  const Points i = loop({0, 0, 10}, {1, 0, 0}, {0, 1, 0}, 4, 4, 24);
  const ProfileCvsf f(o, i, {{0, 0, 0}, {0, 0, 10}});
  EXPECT_FALSE(f.middle_given());
  for (int k = 0; k < 16; ++k) {
    const double v = k / 16.0;
    const Point m = f.middle(v);
    EXPECT_NEAR(m.z, 5.0, 1e-12);
    EXPECT_NEAR(std::hypot(m.x, m.y), 3.0, 3e-3);
  }
  const auto bias = [](double t) { return t * (2 - t); };
  for (double w : {0.1, 0.25, 0.4, 0.5, 0.6, 0.75, 0.9}) {
    const double want = w <= 0.5 ? 2 + bias(2 * w) : 4 - bias(2 - 2 * w);
    for (double v : {0.0, 0.3, 0.55}) {
      const Point x = f(1, v, w);
      EXPECT_NEAR(x.z, 10 * w, 1e-9);
      EXPECT_NEAR(std::hypot(x.x, x.y), want, 4e-3) << w;
    }
  }
  EXPECT_GT(std::hypot(f(1, 0, 0.25).x, f(1, 0, 0.25).y), 2.7);  // not linear (2.5)
}

TEST(ProfileCvsf, ContinuouslyDifferentiableAtTheMiddle) {
  // One-sided difference quotients of x_w at w = 1/2 with h = 1e-6: their rounding error is
  // ~1e-16 * 10 / 1e-6 = 1e-9 and their truncation error h |x_ww| ~ 1e-5. A kink (linear
  // interpolation between the sections) would differ by |p'_M - p'_O| / (1/2) ~ 1.
  const Bent b;
  for (bool with_middle : {false, true}) {
    const ProfileCvsf f(b.origin, b.insertion, b.axial,
                        with_middle ? std::optional<Points>(b.middle) : std::nullopt);
    const double h = 1e-6;
    for (double v : {0.0, 0.2, 0.7}) {
      const Vector left = (f(1, v, 0.5) - f(1, v, 0.5 - h)) / h;
      const Vector right = (f(1, v, 0.5 + h) - f(1, v, 0.5)) / h;
      EXPECT_LT(glm::length(left - right), 1e-3 * glm::length(left)) << v;
    }
    // The local profile itself is flat in w there: dp'/dw = 0 from both sides.
    const Vector po(1, 2, 3), pi(0, -1, 2), pm(4, 0, 1);
    const Vector l = (f.local_profile(po, pi, pm, 0.5) - f.local_profile(po, pi, pm, 0.5 - h)) / h;
    const Vector r = (f.local_profile(po, pi, pm, 0.5 + h) - f.local_profile(po, pi, pm, 0.5)) / h;
    EXPECT_LT(glm::length(l), 1e-4);
    EXPECT_LT(glm::length(r), 1e-4);
  }
}

TEST(ProfileCvsf, SampleGridMatchesPointwise) {
  const Bent b;
  const ProfileCvsf f(b.origin, b.insertion, b.axial, b.middle);
  const std::vector<double> us{0, 0.5, 1}, vs{0, 0.1, 0.5, 0.93}, ws{0, 0.3, 0.5, 0.77, 1};
  const std::vector<Point> g = f.sample_grid(us, vs, ws);
  std::size_t n = 0;
  for (double w : ws)
    for (double v : vs)
      for (double u : us) EXPECT_LT(glm::length(g[n++] - f(u, v, w)), 1e-12);
}

TEST(ProfileCvsf, ClockwiseLoopsAreReversedAndTheSolidIsRightHanded) {
  // The same loops given clockwise: reversed (first point kept), so the CVSF is the same map
  // to rounding, and the fitted solid has det J > 0 everywhere.
  const Bent b;
  Points cw_o = b.origin, cw_i = b.insertion;
  std::reverse(cw_o.begin() + 1, cw_o.end());
  std::reverse(cw_i.begin() + 1, cw_i.end());
  const ProfileCvsf ccw(b.origin, b.insertion, b.axial), cw(cw_o, cw_i, b.axial);
  EXPECT_FALSE(ccw.origin_loop().reversed);
  EXPECT_FALSE(ccw.insertion_loop().reversed);
  EXPECT_TRUE(cw.origin_loop().reversed);
  EXPECT_TRUE(cw.insertion_loop().reversed);
  for (double w : {0.0, 0.4, 1.0})
    for (double v : {0.1, 0.6}) EXPECT_LT(glm::length(cw(1, v, w) - ccw(1, v, w)), 1e-9);
  const BSplineSolid s = fit_solid(cw, SolidShape{cw.default_counts(), {1, 2, 2}});
  const JacobianRange J = jacobian_range(s);
  EXPECT_GT(J.min, 0);
  EXPECT_GT(volume(s), 0);
}

TEST(ProfileCvsf, AlignmentRemovesTheChoiceOfFirstPoint) {
  // Rotating the insertion loop's point order moves its first point by a sixth of the loop;
  // the continuous alignment puts v = 0 back at the same place, so the CVSF agrees to the
  // optimiser's tolerance (1e-10 in v, times the loop's perimeter ~ 7).
  const Bent b;
  Points rotated(b.insertion.begin() + 2, b.insertion.end());
  rotated.insert(rotated.end(), b.insertion.begin(), b.insertion.begin() + 2);
  const ProfileCvsf f(b.origin, b.insertion, b.axial), g(b.origin, rotated, b.axial);
  for (double w : {0.3, 0.9, 1.0})
    for (double v : {0.0, 0.25, 0.6}) EXPECT_LT(glm::length(f(1, v, w) - g(1, v, w)), 1e-7);
  // Without alignment the first points stay where the file put them: the solid twists.
  ProfileCvsfOptions keep;
  keep.align = false;
  const ProfileCvsf h(b.origin, rotated, b.axial, std::nullopt, keep);
  EXPECT_DOUBLE_EQ(h.insertion_loop().shift, 0.0);
  EXPECT_GT(glm::length(h(1, 0, 1) - f(1, 0, 1)), 0.5);
}

TEST(ProfileCvsf, BentTubeVolumeByPappus) {
  // A torus segment: circles of radius r = 1 perpendicular to a centre arc of radius R = 6 over
  // 90 degrees; the axial curve through 7 points of that arc. Pappus: V = pi r^2 R sweep. The
  // axial interpolant and the circles' quadratics are within ~1e-4 of the exact shapes and the
  // solid (3 x 24 x 15 controls) within ~1e-4 of the CVSF (measured: -0.03%): allow 0.1%.
  const double R = 6, r = 1, sweep = pi / 2;
  Points axial;
  for (int i = 0; i < 7; ++i) {
    const double a = sweep * i / 6;
    axial.push_back(Point(R * std::cos(a), 0, R * std::sin(a)));
  }
  const auto section = [&](double a, double start) {
    const Vector radial(std::cos(a), 0, std::sin(a));
    return loop(Point(R * std::cos(a), 0, R * std::sin(a)), radial, Vector(0, 1, 0), r, r, 16,
                start);
  };
  const ProfileCvsf f(section(0, 0), section(sweep, 1.0), axial);
  const BSplineSolid s = fit_solid(f, SolidShape{{3, 24, 15}, {1, 2, 2}});
  const double V = volume(s), exact = pi * r * r * R * sweep;
  std::printf("torus segment: volume %.6f, exact %.6f (%.3f%%)\n", V, exact, 100 * (V / exact - 1));
  EXPECT_NEAR(V, exact, 1e-3 * exact);
  EXPECT_GT(jacobian_range(s).min, 0);
  // The generated middle is the circle at 45 degrees.
  for (double v : {0.0, 0.3, 0.7}) {
    const Point m = f.middle(v);
    EXPECT_NEAR(std::hypot(std::hypot(m.x, m.z) - R, m.y), r, 2e-3);
  }
}

TEST(ProfileCvsf, BadInput) {
  const Bent b;
  const auto fails = [&](const Points& o, const Points& i, const Points& a, ProfilePart part,
                         int point, const char* words) {
    try {
      const ProfileCvsf f(o, i, a);
      ADD_FAILURE() << "no error for " << words;
    } catch (const ProfileError& e) {
      EXPECT_EQ(e.part(), part) << e.what();
      EXPECT_EQ(e.point(), point) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  fails(Points(b.origin.begin(), b.origin.begin() + 2), b.insertion, b.axial, ProfilePart::Origin,
        -1, "at least 3 points");
  fails(b.origin, Points(b.insertion.begin(), b.insertion.begin() + 2), b.axial,
        ProfilePart::Insertion, -1, "at least 3 points");
  Points dup = b.origin;
  dup[4] = dup[1];
  fails(dup, b.insertion, b.axial, ProfilePart::Origin, 4, "points 1 and 4 coincide");
  fails(b.origin, {{4, 0, 11}, {5, 0, 11}, {6, 0, 11}}, b.axial, ProfilePart::Insertion, -1,
        "encloses no area");
  fails(b.origin, b.insertion, {{0, 0, 0}}, ProfilePart::Axial, -1, "at least 2 points");
  fails(b.origin, b.insertion, {{0, 0, 0}, {0, 0, 0}, {4, 0, 11}}, ProfilePart::Axial, 1,
        "coincide");
  // The axial curve starts 3 units from the origin loop (equivalent radius sqrt(2 * 1.4) = 1.7).
  Points off = b.axial;
  off[0] = Point(3, 0, 0);
  fails(b.origin, b.insertion, off, ProfilePart::Axial, 0, "does not start near the origin loop");
  off = b.axial;
  off.back() = Point(4, 0, 14);
  fails(b.origin, b.insertion, off, ProfilePart::Axial, 3, "does not end near the insertion loop");
  // The tolerance is an option: 3 / 1.67 = 1.8 equivalent radii passes at 2.
  ProfileCvsfOptions loose;
  loose.end_tolerance = 2;
  off = b.axial;
  off[0] = Point(3, 0, 0);
  EXPECT_NO_THROW(ProfileCvsf(b.origin, b.insertion, off, std::nullopt, loose));
}

}  // namespace
