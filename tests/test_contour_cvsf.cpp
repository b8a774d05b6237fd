// The contour CVSF (contour_cvsf.hpp, Sect. 4.1) on contour stacks of analytic shapes whose volume
// is known in closed form: volumes at default and growing counts, invariance to rotated sample
// order and to orientation, oblique slices, the boundary properties of the construction, det J.
#include <bsolid/contour_cvsf.hpp>
#include <bsolid/fit.hpp>
#include <bsolid/measures.hpp>
#include <bsolid/planar_contour.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace {

using namespace bsolid;
using Stack = std::vector<std::vector<Point>>;
constexpr double pi = std::numbers::pi;

// Elliptic cylinder x^2/a^2 + y^2/b^2 <= 1, 0 <= z <= H: `n` contours of `m` points, each
// starting at angle `start` (radians).
Stack elliptic_cylinder(double a, double b, double H, int n, int m) {
  Stack s(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double t = 2 * pi * j / m;
      s[i].push_back(Point(a * std::cos(t), b * std::sin(t), H * i / (n - 1)));
    }
  return s;
}

// Cone frustum, radius r0 at z = 0 to r1 at z = H.
Stack frustum(double r0, double r1, double H, int n, int m) {
  Stack s(n);
  for (int i = 0; i < n; ++i) {
    const double f = double(i) / (n - 1), r = r0 + (r1 - r0) * f;
    for (int j = 0; j < m; ++j) {
      const double t = 2 * pi * j / m;
      s[i].push_back(Point(r * std::cos(t), r * std::sin(t), H * f));
    }
  }
  return s;
}

// A bent tube: the torus segment of tube radius r about a centre circle of radius R in the x-z
// plane, over the angle `sweep`; contours in its meridian planes (not parallel).
Stack torus_segment(double R, double r, double sweep, int n, int m) {
  Stack s(n);
  for (int i = 0; i < n; ++i) {
    const double phi = sweep * i / (n - 1);
    const Vector radial(std::cos(phi), 0, std::sin(phi)), tangent(-std::sin(phi), 0, std::cos(phi));
    for (int j = 0; j < m; ++j) {
      const double t = 2 * pi * j / m;
      // (radial, y, tangent) is right-handed, so the contour runs counter-clockwise about the
      // tangent.
      s[i].push_back((R + r * std::cos(t)) * radial + Point(0, r * std::sin(t), 0));
    }
  }
  return s;
}

// A sheared cylinder: circles of radius r in horizontal planes, centres moving by `shear` in x per
// unit of z. Cavalieri: the volume is pi r^2 H whatever the shear.
Stack sheared_cylinder(double r, double H, double shear, int n, int m) {
  Stack s(n);
  for (int i = 0; i < n; ++i) {
    const double z = H * i / (n - 1);
    for (int j = 0; j < m; ++j) {
      const double t = 2 * pi * j / m;
      s[i].push_back(Point(shear * z + r * std::cos(t), r * std::sin(t), z));
    }
  }
  return s;
}

// A straight circular cylinder cut by planes tilted alternately by +-tilt about the y axis (the
// first and last horizontal): ellipses in non-parallel planes. The volume between the end planes
// is pi r^2 H.
Stack tilted_slices(double r, double H, double tilt, int n, int m) {
  Stack s(n);
  for (int i = 0; i < n; ++i) {
    const double z = H * i / (n - 1);
    const double a = (i == 0 || i == n - 1) ? 0.0 : (i % 2 ? tilt : -tilt);
    for (int j = 0; j < m; ++j) {
      const double t = 2 * pi * j / m, x = r * std::cos(t);
      s[i].push_back(Point(x, r * std::sin(t), z - std::tan(a) * x));
    }
  }
  return s;
}

// A flattened, bent, tapering section with no symmetry, so that a wrong shift shows.
Stack lopsided(int n, int m) {
  Stack s(n);
  for (int i = 0; i < n; ++i) {
    const double f = double(i) / (n - 1), a = 3 + 1.5 * std::sin(pi * f), b = 1.2 + 0.4 * f;
    for (int j = 0; j < m; ++j) {
      const double t = 2 * pi * j / m;
      const double x = a * std::cos(t) + 0.6 * std::cos(2 * t),
                   y = b * std::sin(t) + 0.3 * std::sin(3 * t);
      s[i].push_back(Point(x + 1.5 * std::sin(pi * f), y, 10 * f));
    }
  }
  return s;
}

// Rotates each contour but the first by a different number of samples (a twisted input).
Stack twist(Stack s) {
  for (std::size_t i = 1; i < s.size(); ++i) {
    const std::size_t r = (i * 7 + 3) % s[i].size();
    std::rotate(s[i].begin(), s[i].begin() + r, s[i].end());
  }
  return s;
}

// Reverses the orientation of contours i % 3 == 1, keeping their first point first.
Stack reverse_some(Stack s) {
  for (std::size_t i = 1; i < s.size(); i += 3) std::reverse(s[i].begin() + 1, s[i].end());
  return s;
}

double relative_volume_error(const BSplineSolid& solid, double exact) {
  return std::abs(volume(solid) - exact) / exact;
}

BSplineSolid fit_default(const ContourCvsf& f) {
  return fit_solid(f, SolidShape{f.default_counts(), {1, 2, 2}});
}

double max_control_distance(const BSplineSolid& a, const BSplineSolid& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.control_points().size(); ++i)
    d = std::max(d, glm::length(a.control_points()[i] - b.control_points()[i]));
  return d;
}

struct Case {
  const char* name;
  Stack stack;
  double exact;
};

std::vector<Case> analytic_cases() {
  const double R = 10, r = 2, sweep = pi / 2;
  return {
      {"elliptic cylinder", elliptic_cylinder(3, 2, 10, 11, 48), pi * 3 * 2 * 10},
      {"cone frustum", frustum(3, 1.5, 12, 13, 40), pi * 12 * (9 + 4.5 + 2.25) / 3},
      // Pappus: the area times the path of its centroid.
      {"torus segment", torus_segment(R, r, sweep, 16, 40), pi * r * r * R * sweep},
      {"sheared cylinder", sheared_cylinder(2, 10, 0.5, 11, 40), pi * 4 * 10},
      {"tilted slices", tilted_slices(2, 10, 8 * pi / 180, 11, 48), pi * 4 * 10},
  };
}

}  // namespace

// The brief's accuracy target at default counts and smoothing: 0.5% of the closed-form volume.
// What remains is the v resolution (a quadratic through nv samples of a conic) and, for the bent
// tube, the smoothing's pull on the arcs; both far below the target.
TEST(ContourCvsf, AnalyticVolumesWithinHalfPercentAtDefaults) {
  for (const Case& c : analytic_cases()) {
    const ContourCvsf f(c.stack);
    const BSplineSolid s = fit_default(f);
    const double err = relative_volume_error(s, c.exact);
    EXPECT_LT(err, 5e-3) << c.name;
    // det J > 0 on a cell-centre grid of every knot span (a fold shows as a sign change there).
    const JacobianRange J = jacobian_range(s, 6);
    EXPECT_GT(J.min, 0) << c.name;
    std::printf("%-18s counts %d x %d x %d  volume error %.4f%%  det J min %.4g\n", c.name,
                s.distinct(0), s.distinct(1), s.distinct(2), 100 * err, J.min);
  }
}

// Convergence: the volume error falls as nv grows (the sections' interpolation error goes as
// nv^-2 or faster) until it meets the floor of the contours' own 48-point curves (least squares
// without in-plane smoothing here, as near to interpolation as the fit goes: the default smoothing
// of half an edge takes ~0.1% off this ellipse's area, a floor above 1e-4); along w the cylinder is
// exact at any count and the bent tube converges with nw.
TEST(ContourCvsf, VolumeConvergesAsCountsGrow) {
  {
    const ContourCvsf f(elliptic_cylinder(3, 2, 10, 11, 48), {.outline_smoothing = 0});
    double prev = INFINITY;
    for (int nv : {8, 16, 32}) {
      const double err =
          relative_volume_error(fit_solid(f, SolidShape{{3, nv, 6}, {1, 2, 2}}), pi * 60);
      EXPECT_LT(err, 0.5 * prev) << "nv " << nv;  // at least halves as the count doubles
      prev = err;
    }
    EXPECT_LT(prev, 1e-4);
  }
  {
    const double R = 10, r = 2, sweep = pi / 2, exact = pi * r * r * R * sweep;
    const ContourCvsf f(torus_segment(R, r, sweep, 16, 40),
                        {.outline_smoothing = 0, .smoothing = 0});
    double prev = INFINITY;
    for (int n : {4, 8, 16}) {
      const double err =
          relative_volume_error(fit_solid(f, SolidShape{{3, 4 * n, n}, {1, 2, 2}}), exact);
      EXPECT_LT(err, 0.5 * prev) << "counts " << 4 * n << " x " << n;
      prev = err;
    }
    EXPECT_LT(prev, 1e-4);
  }
}

// Twist: an input whose sample order is rotated from slice to slice must give the same solid as the
// untwisted one. Each contour's curve is a least-squares fit on knots that start at its first
// point, so a rotated input gives a slightly different curve: the two solids agree to the fits'
// own residual (each contour's largest vertex distance, here ~1% of the size; bound: twice the
// worst of them). With whole-sample shifts alone the two differ by a third of the model size
// (measured), so this test still fails without the refinement.
TEST(ContourCvsf, TwistedAndUntwistedInputsFitTheSameSolid) {
  const Stack plain = lopsided(15, 37);
  const ContourCvsf a(plain), b(twist(plain));
  const SolidShape shape{{3, 16, 8}, {1, 2, 2}};
  const BSplineSolid sa = fit_solid(a, shape), sb = fit_solid(b, shape);
  double residual = 0;
  for (const ContourCvsf* f : {&a, &b})
    for (const auto& c : f->contours()) residual = std::max(residual, c.fit_max);
  EXPECT_LT(residual, 0.02 * sa.model_size());
  EXPECT_LT(max_control_distance(sa, sb), 2 * residual);
  // The untwisted stack of a shape that only changes smoothly needs no large shift.
  for (std::size_t i = 1; i < a.size(); ++i) EXPECT_LT(std::abs(a.contour(i).shift), 0.05) << i;
}

// On a circular cylinder with evenly spaced points the arclength fraction of point r is r / m, so
// the shift that undoes a rotation by r samples is known exactly. Tolerance 1e-4 of the perimeter:
// the fitted curves are not exact circles (a wobble of period 1/m, which the 64 re-indexing
// samples do not resolve symmetrically), which moves the minimum by up to ~4e-5 (measured).
TEST(ContourCvsf, ShiftUndoesAKnownRotation) {
  const int m = 40;
  const ContourCvsf f(twist(elliptic_cylinder(2, 2, 10, 9, m)));
  for (std::size_t i = 1; i < f.size(); ++i) {
    const double r = static_cast<double>((i * 7 + 3) % m) / m;
    double expect = -r;
    if (expect < -0.5) expect += 1;
    EXPECT_NEAR(f.contour(i).shift, expect, 1e-4) << "contour " << i;
  }
}

// Orientation: reversed contours are put back and recorded; the solid is the same to rounding
// (the reversal keeps the first point first, so the repaired input is the original).
TEST(ContourCvsf, EitherOrientationFitsTheSameSolid) {
  const Stack plain = lopsided(13, 31);
  const ContourCvsf a(plain), b(reverse_some(plain));
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_EQ(b.contour(i).reversed, i % 3 == 1) << i;
  const SolidShape shape{{3, 14, 7}, {1, 2, 2}};
  const BSplineSolid sa = fit_solid(a, shape), sb = fit_solid(b, shape);
  EXPECT_LT(max_control_distance(sa, sb), 1e-12 * sa.model_size());
  // Every contour clockwise: all reversed, still right-handed.
  Stack cw = plain;
  for (auto& c : cw) std::reverse(c.begin() + 1, c.end());
  const ContourCvsf d(cw);
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_TRUE(d.contour(i).reversed);
  const BSplineSolid sd = fit_solid(d, shape);
  EXPECT_LT(max_control_distance(sa, sd), 1e-12 * sa.model_size());
  EXPECT_GT(jacobian_range(sd).min, 0);
}

// The construction of Sect. 4.1 with interpolating profiles (smoothing 0): the u = 0 face is the
// axis, and the u = 1 face passes through every contour at that contour's arclength position along
// each profile. Tolerance 1e-9 of the size: arclength inversion is accurate to ~1e-13 of a length.
TEST(ContourCvsf, BoundaryProperties) {
  const Stack st = lopsided(9, 29);
  const ContourCvsf f(st, {.smoothing = 0});
  const double size = 10;
  // v = 0 at point 0, to the contour fit's own residual there.
  EXPECT_LE(glm::length(f.contour_point(0, 0.0) - st[0][0]), f.contour(0).fit_max * (1 + 1e-9));
  for (double v : {0.0, 0.13, 0.5, 0.77}) {
    for (double w : {0.0, 0.3, 1.0}) EXPECT_LT(glm::length(f(0, v, w) - f.axis(w)), 1e-12 * size);
    const std::vector<double> wi = f.slice_positions(v);
    EXPECT_NEAR(wi.front(), 0.0, 1e-12);
    EXPECT_NEAR(wi.back(), 1.0, 1e-12);
    for (std::size_t i = 0; i < f.size(); ++i)
      EXPECT_LT(glm::length(f(1, v, wi[i]) - f.contour_point(i, v)), 1e-9 * size)
          << "v " << v << " contour " << i;
  }
  // Points map to their own v: C_i(v_j) is point j up to the fit's residual (the largest vertex
  // distance it records, itself independent: computed by the fit at its own parameters), and that
  // residual is small for this smooth shape (under 1% of the size).
  const std::vector<double> vs = f.point_parameters(4);
  EXPECT_LT(f.contour(4).fit_max, 0.01 * size);
  for (std::size_t j = 0; j < vs.size(); ++j)
    EXPECT_LE(glm::length(f.contour_point(4, vs[j]) - f.contour(4).points[j]),
              f.contour(4).fit_max * (1 + 1e-6) + 1e-9 * size);
}

// Shared slice parameters on parallel slices: every curve along w is the same blend of its points
// on the contours, so every point at one w has the same height, and the fitted solid (a tensor
// interpolation, linear in the samples the same way for every (u, v)) too. Then det J = z'(w) x
// the in-plane Jacobian. With the paper's arclength along each profile the heights differ (by
// over 1e-3 of the size here), so this test fails without the shared parameters. Tolerance 1e-11
// of the size: a banded solve per curve, and the solid's tensor solve.
TEST(ContourCvsf, SharedSliceParametersKeepIsoWSurfacesInPlanes) {
  const Stack st = lopsided(11, 33);
  const double size = 10;
  const auto spread = [&](const auto& f, double w) {
    double lo = INFINITY, hi = -INFINITY;
    for (double u : {0.0, 0.4, 1.0})
      for (double v : {0.0, 0.2, 0.45, 0.7, 0.9}) {
        const double z = f(u, v, w).z;
        lo = std::min(lo, z), hi = std::max(hi, z);
      }
    return hi - lo;
  };
  const ContourCvsf shared(st), paper(st, {.shared_slice_parameters = false});
  const BSplineSolid solid = fit_solid(shared, SolidShape{{3, 16, 8}, {1, 2, 2}});
  const auto at = [&](double u, double v, double w) { return solid.evaluate(u, v, w); };
  double paper_most = 0;
  for (double w : {0.0, 0.13, 0.5, 0.81, 1.0}) {
    EXPECT_LT(spread(shared, w), 1e-11 * size) << "w " << w;
    EXPECT_LT(spread(at, w), 1e-11 * size) << "solid, w " << w;
    paper_most = std::max(paper_most, spread(paper, w));
  }
  EXPECT_GT(paper_most, 1e-3 * size);
  // Each contour lies at one w for every v.
  const std::vector<double> w0 = shared.slice_positions(0.1), w1 = shared.slice_positions(0.6);
  for (std::size_t i = 0; i < w0.size(); ++i) EXPECT_DOUBLE_EQ(w0[i], w1[i]);
}

// A lobe that grows and travels round a section, slice by slice: equal arclength fractions pair
// the lobe's crest on one contour with its flank on the next, so the profile curves run slantwise
// (slide); the matching follows the crest. Its warp keeps the contract (monotone, slope 1/4 to 4
// of the arclength), and the slide it leaves is at most 0.6 of the shift's (measured: 2.5 against
// 4.8 degrees median over the contours).
TEST(ContourCvsf, MatchingFollowsATravellingLobe) {
  Stack st(12);
  for (int i = 0; i < 12; ++i) {
    const double centre = 0.25 * i, height = 0.5 + 0.25 * i;
    for (int j = 0; j < 90; ++j) {
      const double t = 2 * pi * j / 90;
      double d = std::remainder(t - centre, 2 * pi);
      const double r = 3 + height * std::exp(-d * d / 0.08);
      st[i].push_back(Point(r * std::cos(t), r * std::sin(t), 1.0 * i));
    }
  }
  const ContourCvsf matched(st), shift(st, {.correspondence = ContourCorrespondence::Shift});
  std::vector<double> med_matched, med_shift;
  for (std::size_t i = 1; i < matched.size(); ++i) {
    const auto& c = matched.contour(i);
    ASSERT_FALSE(c.warp.empty()) << i;
    EXPECT_EQ(c.warp.front(), 0.0);
    for (std::size_t k = 0; k < c.warp.size(); ++k) {
      const double next = k + 1 < c.warp.size() ? c.warp[k + 1] : 1.0;
      const double slope = (next - c.warp[k]) * static_cast<double>(c.warp.size());
      EXPECT_GE(slope, 0.25 - 1e-12) << i << " " << k;
      EXPECT_LE(slope, 4 + 1e-12) << i << " " << k;
    }
    // point_parameters inverts the warp: each point's v maps back onto it.
    const std::vector<double> vs = matched.point_parameters(i);
    for (std::size_t j = 0; j < vs.size(); j += 7)
      EXPECT_LE(glm::length(matched.contour_point(i, vs[j]) - c.points[j]),
                c.fit_max * (1 + 1e-6) + 1e-9);
    med_matched.push_back(c.slide_median);
    med_shift.push_back(shift.contour(i).slide_median);
    EXPECT_TRUE(shift.contour(i).warp.empty());
  }
  std::sort(med_matched.begin(), med_matched.end());
  std::sort(med_shift.begin(), med_shift.end());
  const double a = med_matched[med_matched.size() / 2], b = med_shift[med_shift.size() / 2];
  std::printf("median slide: matched %.2f, shift %.2f degrees\n", a, b);
  EXPECT_LT(a, 0.6 * b);
  // Both fit fold-free solids of nearly the same volume (the matching moves points along the
  // surface, not off it): within 0.5%.
  const SolidShape shape{{3, 24, 8}, {1, 2, 2}};
  const BSplineSolid sm = fit_solid(matched, shape), ss = fit_solid(shift, shape);
  EXPECT_GT(jacobian_range(sm).min, 0);
  EXPECT_NEAR(volume(sm) / volume(ss), 1.0, 0.005);
}

// A straight profile is a polynomial the smoothing penalty leaves alone, so with smoothing on the
// boundary of a frustum still passes through its contours.
TEST(ContourCvsf, SmoothingKeepsStraightProfiles) {
  const ContourCvsf f(frustum(3, 1.5, 12, 7, 24), {.smoothing = 50});
  for (double v : {0.1, 0.6}) {
    const std::vector<double> wi = f.slice_positions(v);
    for (std::size_t i = 0; i < f.size(); ++i)
      // 1e-8 of the size: with a large penalty the normal equations lose digits.
      EXPECT_LT(glm::length(f(1, v, wi[i]) - f.contour_point(i, v)), 1e-8 * 12) << i;
  }
}

// The axis runs through area centroids in the contour's best-fit plane, not vertex means: a
// square, tilted out of the horizontal, with 30 extra points crowded on one edge.
TEST(ContourCvsf, AreaCentroidNotVertexMean) {
  std::vector<Point> sq;
  for (int k = 0; k < 31; ++k) sq.push_back(Point(2.0 * k / 31, 0, 0));
  sq.push_back(Point(2, 0, 0));
  sq.push_back(Point(2, 2, 0));
  sq.push_back(Point(0, 2, 0));
  const double c = std::cos(0.4), s = std::sin(0.4);
  for (auto& p : sq) p = Point(p.x, c * p.y, s * p.y + 5);  // tilted by 0.4 rad about x
  const PlanarContour pl = analyse_contour(sq);
  EXPECT_NEAR(pl.area, 4.0, 1e-12);
  EXPECT_LT(glm::length(pl.centroid - Point(1, c, s + 5)), 1e-12);
  EXPECT_LT(glm::length(pl.normal - Vector(0, -s, c)), 1e-12);  // counter-clockwise about it
  EXPECT_NEAR(pl.off_plane, 0.0, 1e-12);
}

// Slices of an oblique muscle (the contours of a tilted cylinder cut by parallel planes 2 apart):
// their centroids are further apart than the slices (2 / cos 0.6 along the axis); the gaps are
// the planes' distance. 1e-9: the planes are exact to rounding, the tilt moves nothing else.
TEST(ContourCvsf, SliceGapsAreBetweenThePlanesNotTheCentroids) {
  Stack s(4);
  const double tilt = 0.6, z[4] = {0, 2, 4, 7};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 24; ++j) {
      const double t = 2 * pi * j / 24;
      // A circle of radius 3 in the plane z = z[i], its centre sliding along x with z.
      s[i].push_back(Point(3 * std::cos(t) + z[i] * std::tan(tilt), 3 * std::sin(t), z[i]));
    }
  const ContourCvsf cvsf(s);
  const std::vector<double> h = cvsf.slice_gaps();
  ASSERT_EQ(h.size(), 3u);
  EXPECT_NEAR(h[0], 2.0, 1e-9);
  EXPECT_NEAR(h[1], 2.0, 1e-9);
  EXPECT_NEAR(h[2], 3.0, 1e-9);
  EXPECT_GT(glm::length(cvsf.contour(1).plane.centroid - cvsf.contour(0).plane.centroid), 2.3);
}

// The pixel-jagged case the smoothing exists for: contours with +-0.3 deterministic noise around a
// circle of radius 5, 21 slices. Interpolating profiles zig-zag; smoothing straightens them, so
// the boundary is closer to the noise-free cylinder.
TEST(ContourCvsf, SmoothingRemovesSliceToSliceNoise) {
  Stack st = elliptic_cylinder(5, 5, 20, 21, 60);
  for (std::size_t i = 0; i < st.size(); ++i)
    for (std::size_t j = 0; j < st[i].size(); ++j) {
      const double e = 0.3 * std::sin(12.9898 * i + 78.233 * j + 0.5 * i * j);  // in [-0.3, 0.3]
      Point& p = st[i][j];
      const double r = std::hypot(p.x, p.y);
      p.x *= (r + e) / r, p.y *= (r + e) / r;
    }
  double rough[2];
  for (int k = 0; k < 2; ++k) {
    const ContourCvsf f(st, {.smoothing = k == 0 ? 0.0 : 2.0});
    const BSplineSolid s = fit_solid(f, SolidShape{{3, 24, 21}, {1, 2, 2}});
    double sum2 = 0;
    int cnt = 0;
    for (int a = 0; a < 40; ++a)
      for (int b = 0; b < 97; ++b) {
        const Point x = s.evaluate(1, a / 40.0, b / 96.0);
        sum2 += std::pow(std::hypot(x.x, x.y) - 5, 2), ++cnt;
      }
    rough[k] = std::sqrt(sum2 / cnt);
  }
  // The noise is 0.21 RMS; smoothing at 2 must take off a clear part of what the interpolating
  // solid keeps (measured: about 40%), not just rounding.
  EXPECT_LT(rough[1], 0.8 * rough[0]) << rough[0] << " " << rough[1];
}

// Default counts follow the data: an elongated section needs more control points around than a
// circle; w follows the contour count; all within the limits the data supports.
TEST(ContourCvsf, DefaultCountsFollowTheData) {
  const ContourCvsf round(elliptic_cylinder(2, 2, 10, 11, 64));
  const ContourCvsf flat(elliptic_cylinder(8, 1, 10, 21, 64));
  const auto cr = round.default_counts(), cf = flat.default_counts();
  EXPECT_LT(cr[1], cf[1]);
  EXPECT_EQ(cr[2], 6);  // ceil((11 + 1) / 2)
  EXPECT_EQ(cf[2], 11);
  EXPECT_EQ(cr[0], 3);
  for (int d = 1; d < 3; ++d) EXPECT_LE(cf[d], flat.count_limits()[d]);
  EXPECT_EQ(flat.count_limits()[1], 64);
  EXPECT_EQ(flat.count_limits()[2], 21);
}

// Bad stacks throw (the io plug-in turns these into DataErrors with JSON paths before they get
// here).
TEST(ContourCvsf, RejectsStacksItCannotUse) {
  EXPECT_THROW(ContourCvsf(elliptic_cylinder(2, 2, 10, 2, 16)), Error);  // 2 contours, degree 2
  Stack st = elliptic_cylinder(2, 2, 10, 4, 16);
  st[2].resize(2);
  EXPECT_THROW(ContourCvsf{st}, Error);
  Stack flat = elliptic_cylinder(2, 2, 10, 4, 16);
  for (auto& p : flat[1]) p.y = 0;  // collinear: no area
  EXPECT_THROW(ContourCvsf{flat}, Error);
  EXPECT_THROW(ContourCvsf(elliptic_cylinder(2, 2, 10, 4, 16), {.smoothing = -1}), Error);
}
