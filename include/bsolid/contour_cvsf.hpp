#pragma once
// The contour-curve CVSF (Sect. 4.1): a stack of closed cross-section contours C_0 .. C_{n-1},
// ordered along the muscle, becomes a map from [0,1]^3 into the muscle:
//
//     CVSF(u, v, w) = axis(w) + u (profile_v(w) - axis(w)),     closed() = {false, true, false}
//
// - each contour is a closed B-spline curve (degree 2) fitted to its outline by least squares
//   with a smoothing length of the outline's own resolution (a pixel, a mesh edge;
//   approximate_closed_curve), traversed by arclength: C_i(v), v in [0, 1). Outlines are not
//   interpolated: pixel staircases and mesh slices with edges of 0.3 to 10 mm in one loop make
//   interpolation follow every step, or fail as singular;
// - every contour runs counter-clockwise seen from the top (about the local direction of the
// stack),
//   so u (out), v (around), w (up) is right-handed and det J > 0; reversed ones are recorded;
// - v = 0 sits on the first contour's first point; on each contour above, v is shifted by the
//   continuous cyclic shift that minimises the sum of distances between corresponding samples on it
//   and the contour below (the paper's re-indexing, which removes rotational twist);
// - then each contour's v is warped (monotone, periodic) so that C_i(v) corresponds to C_{i-1}(v):
//   the least-cost monotone matching of the two closed curves, by dynamic programming over their
//   samples (an optimal tiling in the sense of Fuchs, Kedem & Uselton 1977), the cost being the
//   distance between matched points plus a term for their normals disagreeing. A crescent whose
//   tips move, a sheet that narrows, a fan that widens: equal arclength fractions would pair a tip
//   with a point on the flank, and the profile curves would run slantwise along the surface
//   (shear), which is where such stacks folded; see ContourCvsfOptions::correspondence;
// - axis(w) runs through the contours' area centroids, profile_v(w) through C_i(v), i = 0 .. n-1,
//   both traversed by arclength (w in [0, 1]), both smoothing splines (approximate.hpp) of the
//   w degree with weight `smoothing` (0 = interpolate).
//
// Why smoothing is on by default: real contours are jagged at the pixel scale and the slices are
// re-indexed only up to that jaggedness, so C_i(v) zig-zags from slice to slice by a pixel or so.
// Interpolating profile curves overshoot between slices, their arclength runs unevenly, and a solid
// with a w control count near the contour count follows them and folds (det J < 0).
#include <bsolid/approximate.hpp>
#include <bsolid/arclength.hpp>
#include <bsolid/contour_correspondence.hpp>
#include <bsolid/cvsf.hpp>
#include <bsolid/detail/parallel.hpp>
#include <bsolid/detail/reindex.hpp>
#include <bsolid/interpolate.hpp>
#include <bsolid/planar_contour.hpp>
#include <bsolid/section_map.hpp>
#include <bsolid/solid.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace bsolid {

/// Triangulates a counter-clockwise section polygon for its mean-value map (the io layer's
/// bsolid::io::triangulate_section; the core has no triangulator).
using SectionTriangulator = std::function<SectionMesh(const std::vector<Point2>& polygon)>;

/// The smoothing weight ContourCvsf uses unless told otherwise; see ContourCvsfOptions::smoothing.
inline constexpr double kDefaultContourSmoothing = 2.0;

struct ContourCvsfOptions {
  /// Degree of each contour's closed curve (the paper: 2; a contour of 3 points allows at most 2).
  int contour_degree = 2;
  /// The outlines' own resolution, in the contours' units: the in-plane pixel of a label map, the
  /// mean edge of a mesh. 0 = each contour's median edge length. A contour's curve is fitted with
  /// smoothing length outline_smoothing * outline_scale and one control point per such length
  /// (more where needed to meet outline_tolerance); see approximate_closed_curve.
  double outline_scale = 0;
  double outline_smoothing = 0.5;
  /// RMS distance allowed between a contour's outline and its curve; 0 = half the outline scale.
  double outline_tolerance = 0;
  /// The geometric tolerance default_counts chooses the v count for: RMS distance of the contour
  /// points from their contour resampled at nv points. 0 = 1% of the contours' mean equivalent
  /// diameter.
  double tolerance = 0;
  /// Degree of the profile and axis curves along w (the plug-in uses the solid's w degree).
  int profile_degree = 2;
  /// lambda of smooth_curve for the profile and axis curves: the weight of the squared third
  /// differences of their control points, per contour spacing. A slice-to-slice zig-zag is damped
  /// roughly as 1 / (1 + 64 lambda); straight profiles are kept exactly and tapers and bends
  /// (locally quadratic) nearly so. 0 interpolates the contours (the paper). The default, 2, is
  /// chosen on real MRI contours (tibialis anterior, 1 mm pixels, 7 mm slices): there
  /// interpolating profiles fold the solid from 13 w control points up, while 0.5 to 16 keep it
  /// fold-free at every w count the data supports (10 to 37), volume within 0.3% and RMS distance
  /// to the contour points 0.36 to 0.50 mm; 2 leaves room on both sides.
  double smoothing = kDefaultContourSmoothing;
  /// Arclength samples per contour for the re-indexing search; 0 = the largest point count,
  /// clamped to [64, 128]. The shift is then refined continuously, so the result does not depend
  /// on where the input's samples start.
  int resolution = 0;
  /// How contour i's v corresponds to contour i - 1's. Shift: the paper's re-indexing alone (v is
  /// the arclength fraction from the shifted v = 0). Matched (the default): the shift, then the
  /// least-cost monotone matching of each contour to the one below (see the file comment), its
  /// slope between 1/4 and 4 of the arclength's, smoothed over a few samples.
  ContourCorrespondence correspondence = ContourCorrespondence::Matched;
  /// Matched: the cost of stretching v along a contour, per sample, as a multiple of the mean
  /// distance between the contours: a step of slope r against the arclength costs
  /// stretch * l * log2(r)^2. Without it the matching drifts from contour to contour (samples
  /// crowd where the least distances pull them, 16 to 1 by the middle of the lumbar quadratus
  /// lumborum), and resampling such a contour is ill-conditioned.
  double correspondence_stretch = 1.0;
  /// How w runs along the curves through the contours (profiles, the axis, with a mean-value map
  /// every curve through M_i(u, v)). True (the default): every such curve passes contour i at the
  /// same w_i, the chord-length parameter of the contours' centroids. Each curve is then the same
  /// linear combination of its points on the contours, so CVSF(., ., w) is the same blend of the
  /// slices' maps for every (u, v): iso-w surfaces run through the slices, and for parallel slices
  /// det J = z'(w) x the in-plane Jacobian of that blend (the solid's tensor fit keeps this), so a
  /// fold can only come from the sections, not from the curves' lengths differing. False: the
  /// paper's arclength along each curve (iso-w lines evenly spaced along every profile, surfaces
  /// that leave the slices wherever profiles differ in length: sheets and fans folded there).
  bool shared_slice_parameters = true;
  /// The map from u to each slice. Radial is the paper's CVSF (axis(w) + u (profile_v(w) -
  /// axis(w))), which folds wherever a section is not star-shaped about its centroid. With a
  /// mean-value map on any slice, CVSF(u, v, w) is the smoothing spline along w through the
  /// slices' points M_i(u, v) (the same construction as profile_v, which is the case u = 1), and
  /// u = 0 runs through the maps' centres.
  SectionMapKind section_map = SectionMapKind::Radial;
  /// Required unless section_map is Radial.
  SectionTriangulator triangulate = {};
  /// Arclength samples of each contour curve that bound its section polygon (the map's boundary
  /// is that polygon; the gap to the curve, a sagitta of O(1 / samples^2), is added back in
  /// proportion to u).
  int section_samples = 256;
};

/// A curve along w through the contours: evaluated at w in [0, 1] either by arclength fraction (the
/// paper) or at its own parameter, which is then shared by every curve through the same slices
/// (ContourCvsfOptions::shared_slice_parameters).
class CurveAlongW {
 public:
  CurveAlongW() = default;
  CurveAlongW(BSplineCurve curve, bool by_arclength) {
    if (by_arclength)
      arc_.emplace(std::move(curve));
    else
      curve_ = std::move(curve);
  }
  Point at(double w) const {
    w = std::clamp(w, 0.0, 1.0);
    return arc_ ? arc_->at_fraction(w) : curve_.evaluate(w);
  }
  /// w at the curve's own parameter t (its data parameters map to where it meets the contours).
  double w_of(double t) const { return arc_ ? arc_->arclength_at(t) / arc_->length() : t; }

 private:
  std::optional<ArclengthCurve> arc_;
  BSplineCurve curve_;
};

/// The contour CVSF. Construction orients, re-indexes and interpolates the contours and builds the
/// axis; each profile curve is built on demand (once per v sample by sample_grid).
class ContourCvsf {
 public:
  /// What became of one input contour.
  struct Contour {
    std::vector<Point> points;  ///< in the common orientation (first point kept first)
    PlanarContour plane;        ///< its normal points up the stack
    bool reversed = false;      ///< the input ran clockwise seen from the top
    /// Where v = 0 sits, as a fraction of the perimeter from the first point along `points`, in
    /// [-0.5, 0.5): the re-indexing shift (0 on the first contour).
    double shift = 0;
    ArclengthCurve curve;
    /// How the curve fits the outline: control points, RMS and largest vertex distance, and the
    /// outline scale and tolerance it was fitted for.
    int fit_count = 0;
    double fit_rms = 0, fit_max = 0, fit_scale = 0, fit_tolerance = 0;
    double offset = 0;                    ///< arclength fraction of v = 0 on `curve`
    std::vector<double> point_fractions;  ///< arclength fraction of each point on `curve`
    /// The correspondence's warp: the arclength fraction from v = 0 (i.e. from `offset`) at
    /// v = k / warp.size(), increasing from warp[0] = 0 to below 1, linear in between; empty: v is
    /// the arclength fraction itself (the first contour, Correspondence::Shift).
    std::vector<double> warp;
    /// How far corresponding points slide along the surface between this contour and the one
    /// below: the angle of the segment joining them from the normal between the two planes,
    /// counted in its component along the contour (degrees), median and largest over the samples;
    /// and the same for the shift alone (what the matching removed). 0 on the first contour.
    double slide_median = 0, slide_max = 0, shift_slide_median = 0, shift_slide_max = 0;
  };

  /// `contours` in order along the muscle, bottom to top; each a closed loop of distinct
  /// consecutive points without a repeated closing point (the io plug-in repairs and validates
  /// files; here a bad loop throws Error).
  explicit ContourCvsf(const std::vector<std::vector<Point>>& contours,
                       const ContourCvsfOptions& options = {})
      : options_(options) {
    const int n = static_cast<int>(contours.size());
    if (n < options.profile_degree + 1)
      throw Error("contour CVSF: " + std::to_string(n) +
                  " contours cannot carry profile curves of " + "degree " +
                  std::to_string(options.profile_degree) + " (need at least " +
                  std::to_string(options.profile_degree + 1) + ")");
    if (!(options.smoothing >= 0) || !std::isfinite(options.smoothing))
      throw Error("contour CVSF: smoothing must be finite and >= 0");
    contours_.resize(n);
    std::size_t most = 0;
    for (int i = 0; i < n; ++i) {
      if (contours[i].size() < 3)
        throw Error("contour CVSF: contour " + std::to_string(i) + " has fewer than 3 points");
      contours_[i].points = contours[i];
      contours_[i].plane = analyse_contour(contours[i]);
      const PlanarContour& pl = contours_[i].plane;
      if (!(pl.area > 1e-12 * pl.perimeter * pl.perimeter))
        throw Error("contour CVSF: contour " + std::to_string(i) + " encloses no area");
      most = std::max(most, contours[i].size());
    }
    resolution_ =
        options.resolution > 0 ? options.resolution : std::clamp(static_cast<int>(most), 64, 128);
    orient();
    for (int i = 0; i < n; ++i) build_curve(contours_[i]);
    reindex();
    if (options.correspondence == ContourCorrespondence::Matched) match();
    measure_slide();
    std::vector<Point> centroids(n);
    for (int i = 0; i < n; ++i) centroids[i] = contours_[i].plane.centroid;
    if (options.shared_slice_parameters)
      slice_w_ = detail::curve_parameters(centroids, false, Parameterization::ChordLength);
    axis_ = along_w(centroids);
    build_section_maps();
  }

  Axes3 closed() const { return {false, true, false}; }

  Point operator()(double u, double v, double w) const {
    if (mapped_) return mapped_curve(u, v).at(w);
    const Point a = axis(w);
    return a + u * (profile_curve(v).at(w) - a);
  }

  /// The grid us x vs x ws, u fastest, building each profile curve once.
  std::vector<Point> sample_grid(const std::vector<double>& us, const std::vector<double>& vs,
                                 const std::vector<double>& ws) const {
    const std::size_t nu = us.size(), nv = vs.size(), nw = ws.size();
    std::vector<Point> out(nu * nv * nw), a(nw);
    if (mapped_) {
      // One curve along w per (u, v).
      parallel_for(static_cast<std::ptrdiff_t>(nu * nv), 1,
                   [&](std::ptrdiff_t b, std::ptrdiff_t e) {
                     for (std::ptrdiff_t ij = b; ij < e; ++ij) {
                       const std::size_t i = static_cast<std::size_t>(ij) % nu,
                                         j = static_cast<std::size_t>(ij) / nu;
                       const CurveAlongW c = mapped_curve(us[i], vs[j]);
                       for (std::size_t k = 0; k < nw; ++k)
                         out[(k * nv + j) * nu + i] = c.at(ws[k]);
                     }
                   });
      return out;
    }
    for (std::size_t k = 0; k < nw; ++k) a[k] = axis(ws[k]);
    parallel_for(static_cast<std::ptrdiff_t>(nv), 1, [&](std::ptrdiff_t b, std::ptrdiff_t e) {
      for (std::ptrdiff_t j = b; j < e; ++j) {
        const CurveAlongW prof = profile_curve(vs[j]);
        for (std::size_t k = 0; k < nw; ++k) {
          const Point q = prof.at(ws[k]);
          for (std::size_t i = 0; i < nu; ++i)
            out[(k * nv + j) * nu + i] = a[k] + us[i] * (q - a[k]);
        }
      }
    });
    return out;
  }

  /// Which map each slice uses (Radial or MeanValue; all Radial unless options().section_map says
  /// otherwise).
  const std::vector<SectionMapKind>& section_maps_used() const { return used_; }
  /// Slice i's mean-value map in its plane's (e1, e2) coordinates about plane.mean, if it has one.
  const std::optional<SectionMap>& section_map(std::size_t i) const { return maps_[i]; }
  /// M_i(u, v): the point of slice i at (u, v) under the map it uses (u = 1: C_i(v)).
  Point slice_point(std::size_t i, double u, double v) const {
    const Contour& c = contours_[i];
    const Point rim = contour_point(i, v);
    if (!maps_[i]) return c.plane.centroid + u * (rim - c.plane.centroid);
    const auto lift = [&](const Point2& p) {
      return c.plane.mean + p[0] * c.plane.e1 + p[1] * c.plane.e2;
    };
    const SectionMap& m = *maps_[i];
    return lift(m(u, v)) + u * (rim - lift(m(1.0, v)));
  }
  /// The curve along w through M_i(u, v), i = 0 .. n - 1, as profile_curve builds it (with a
  /// mean-value map, CVSF(u, v, w) is this curve at arclength fraction w).
  CurveAlongW mapped_curve(double u, double v) const {
    std::vector<Point> p(contours_.size());
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = slice_point(i, u, v);
    return along_w(p);
  }

  std::size_t size() const { return contours_.size(); }
  const Contour& contour(std::size_t i) const { return contours_[i]; }
  const std::vector<Contour>& contours() const { return contours_; }
  const ContourCvsfOptions& options() const { return options_; }
  int resolution() const { return resolution_; }

  /// C_i(v): contour i at v (arclength fraction from its v = 0).
  Point contour_point(std::size_t i, double v) const {
    const Contour& c = contours_[i];
    return c.curve.at_fraction(detail::wrap01(c.offset + warped(c, detail::wrap01(v))));
  }
  /// v of each of contour i's points.
  std::vector<double> point_parameters(std::size_t i) const {
    const Contour& c = contours_[i];
    std::vector<double> v(c.point_fractions.size());
    for (std::size_t j = 0; j < v.size(); ++j)
      v[j] = unwarped(c, detail::wrap01(c.point_fractions[j] - c.offset));
    return v;
  }

  Point axis(double w) const { return axis_.at(w); }
  const CurveAlongW& axis_curve() const { return axis_; }

  /// profile_v along w (at(w) is profile_v(w)); `params` receives the data parameters t_i of its
  /// points on the contours (slice_positions maps them to w).
  CurveAlongW profile_curve(double v, std::vector<double>* params = nullptr) const {
    std::vector<Point> p(contours_.size());
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = contour_point(i, v);
    return along_w(p, params);
  }

  /// w_i(v): where profile_v meets contour i (its data parameter as an arclength fraction); with no
  /// smoothing CVSF(1, v, w_i(v)) = C_i(v) exactly.
  std::vector<double> slice_positions(double v) const {
    std::vector<double> t;
    const CurveAlongW prof = profile_curve(v, &t);
    for (double& x : t) x = prof.w_of(x);
    return t;
  }

  /// The distance between consecutive contours' planes (n - 1 of them), along their mean normal:
  /// an oblique muscle's centroids are further apart than its slices (the centroid distance
  /// overestimated TotalSegmentator's label 88 by 21%).
  std::vector<double> slice_gaps() const {
    std::vector<double> h;
    for (std::size_t i = 0; i + 1 < contours_.size(); ++i) {
      const PlanarContour &a = contours_[i].plane, &b = contours_[i + 1].plane;
      const Vector gap = b.centroid - a.centroid;
      const Vector axis =
          glm::dot(a.normal, b.normal) >= 0 ? a.normal + b.normal : a.normal - b.normal;
      const double len = glm::length(axis);
      h.push_back(len > 1e-6 ? std::abs(glm::dot(gap, axis / len)) : glm::length(gap));
    }
    return h;
  }

  /// The most control points the data supports in v (the largest contour's point count: more
  /// would invent detail no contour has) and in w (the contour count: one layer per slice).
  std::array<int, 3> count_limits() const {
    int most = 0;
    for (const auto& c : contours_) most = std::max(most, static_cast<int>(c.points.size()));
    return {std::numeric_limits<int>::max(), most, static_cast<int>(contours_.size())};
  }

  /// Control counts from the data, for degrees (pu, pv, pw):
  /// - u: 3. The CVSF is linear in u, so any count >= 2 reproduces it exactly; 3 gives one layer
  ///   of interior control points to deform. 5 when a slice has a mean-value map (not linear in u).
  /// - v: the contours' complexity: the smallest even count from 8 at which every contour, replaced
  ///   by the closed degree-pv interpolant of that many arclength samples, keeps its points within
  ///   options().tolerance (RMS over all points; default 1% of the contours' mean equivalent
  ///   diameter 2 sqrt(area / pi)) and
  ///   the stack its area within 0.1% (the volume). Elongated, lobed or cornered sections need
  ///   more; capped by count_limits().
  /// - w: about one control layer per two contour spacings, ceil((n + 1) / 2), at least pw + 1:
  ///   the slices are the finest feature along w, and the smoothing removes what is shorter.
  std::array<int, 3> default_counts(const std::array<int, 3>& degrees = {1, 2, 2}) const {
    const auto lim = count_limits();
    const int n = static_cast<int>(contours_.size());
    // A mean-value map bends the u lines (around a bone, into an L's arm): 5 layers with degree
    // 2 keep the crescent and L stacks of tests/io_section_mesh.cpp fold-free, 3 fold.
    const int nu = std::max(mapped_ ? 5 : 3, degrees[0] + 1);
    int nv = std::max(8, degrees[1] + 1);
    nv += nv % 2;
    // The reference is the area inside the contour curves (a polygon's vertices lie on its curve,
    // whose area is larger by O(1/m^2): for a 40-gon of a circle, by 0.4%).
    double total = 0;
    for (const auto& c : contours_)
      total += curve_area(c.curve.curve(), c.plane, 16 * static_cast<int>(c.points.size()));
    const double diameter = 2 * std::sqrt(total / n / std::numbers::pi);
    const double tol = options_.tolerance > 0 ? options_.tolerance : 0.01 * diameter;
    for (; nv < lim[1]; nv += 2) {
      const auto [rms, area] = resampled_error(nv, degrees[1]);
      if (rms <= tol && std::abs(area - total) <= 1e-3 * total) break;
    }
    nv = std::max(std::min(nv, lim[1]), degrees[1] + 1);
    const int nw = std::clamp((n + 2) / 2, std::min(degrees[2] + 1, n), n);
    return {nu, nv, nw};
  }

  /// How much of the contours' shape m samples around keep: the RMS distance of all contour points
  /// from their contour's closed degree-p interpolant of m arclength samples, and the total area
  /// of those interpolants (in the contours' planes).
  std::array<double, 2> resampled_error(int m, int p) const {
    double sum2 = 0, area = 0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < contours_.size(); ++i) {
      std::vector<Point> s(m);
      for (int k = 0; k < m; ++k) s[k] = contour_point(i, double(k) / m);
      const std::vector<double> t =
          detail::curve_parameters(s, true, Parameterization::ChordLength);
      const BSplineCurve c = interpolate_curve(s, p, true);
      area += curve_area(c, contours_[i].plane, 16 * m);
      const std::vector<double> vs = point_parameters(i);
      for (std::size_t j = 0; j < vs.size(); ++j) {
        // The point lies between samples k and k + 1; search that stretch, then polish by Newton.
        const double x = vs[j] * m;
        const int k = std::min(static_cast<int>(x), m - 1);
        const double t1 = k + 1 < m ? t[k + 1] : 1.0;
        const double u0 = t[k] + (x - k) * (t1 - t[k]), h = 1.5 * (t1 - t[k]);
        const Point& q = contours_[i].points[j];
        double best = u0, best_d = INFINITY;
        for (int a = -16; a <= 16; ++a) {
          const double u = u0 + h * a / 16;
          const double d = glm::length(c.evaluate(u) - q);
          if (d < best_d) best_d = d, best = u;
        }
        for (int it = 0; it < 4; ++it) {
          Point d[3];
          c.derivatives(best, 2, d);
          const double g = glm::dot(d[0] - q, d[1]),
                       H = glm::dot(d[1], d[1]) + glm::dot(d[0] - q, d[2]);
          if (!(H > 0)) break;
          const double u = best - g / H;
          const double dist = glm::length(c.evaluate(u) - q);
          if (!(dist < best_d)) break;
          best = u, best_d = dist;
        }
        sum2 += best_d * best_d;
        ++count;
      }
    }
    return {std::sqrt(sum2 / static_cast<double>(std::max<std::size_t>(count, 1))), area};
  }

  /// Area inside a closed curve, seen in a contour's plane: a polygon of `dense` points evenly
  /// spaced in the parameter (16 per span leaves ~1e-5 of the area, far below what is asked of it).
  static double curve_area(const BSplineCurve& c, const PlanarContour& pl, int dense) {
    auto prev = pl.project(c.evaluate(c.lower()));
    double A2 = 0;
    for (int k = 1; k <= dense; ++k) {
      const auto cur = pl.project(c.evaluate(c.lower() + (c.upper() - c.lower()) * k / dense));
      A2 += prev[0] * cur[1] - cur[0] * prev[1];
      prev = cur;
    }
    return 0.5 * A2;
  }

 private:
  template <class Body>
  static void parallel_for(std::ptrdiff_t n, std::ptrdiff_t grain, const Body& body) {
    detail::parallel_for(n, grain, body);
  }

  // Every contour counter-clockwise about the local direction of the stack (from the centroid below
  // to the one above), which follows a bent stack where one global axis would not.
  void orient() {
    const int n = static_cast<int>(contours_.size());
    const Vector global = contours_[n - 1].plane.centroid - contours_[0].plane.centroid;
    double size = 0;
    for (const auto& c : contours_) size = std::max(size, std::sqrt(c.plane.area));
    for (int i = 0; i < n; ++i) {
      const int lo = std::max(i - 1, 0), hi = std::min(i + 1, n - 1);
      Vector up = contours_[hi].plane.centroid - contours_[lo].plane.centroid;
      if (!(glm::length(up) > 1e-9 * size)) up = global;
      // Contours stacked in one plane: the first one's normal decides.
      if (!(glm::length(up) > 1e-9 * size)) up = contours_[0].plane.normal;
      Contour& c = contours_[i];
      if (glm::dot(c.plane.normal, up) < 0) {
        c.reversed = true;
        std::reverse(c.points.begin() + 1, c.points.end());
        c.plane = analyse_contour(c.points);
      }
    }
  }

  // The median edge: the outline's own resolution where none is given (robust to a few long or
  // crowded edges).
  static double median_edge(const std::vector<Point>& pts) {
    std::vector<double> e(pts.size());
    for (std::size_t j = 0; j < pts.size(); ++j)
      e[j] = glm::length(pts[(j + 1) % pts.size()] - pts[j]);
    std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
    return e[e.size() / 2];
  }

  void build_curve(Contour& c) const {
    c.fit_scale = options_.outline_scale > 0 ? options_.outline_scale : median_edge(c.points);
    c.fit_tolerance =
        options_.outline_tolerance > 0 ? options_.outline_tolerance : 0.5 * c.fit_scale;
    ClosedCurveFit fit = approximate_closed_curve(
        c.points, std::min<int>(options_.contour_degree, c.points.size() - 1),
        options_.outline_smoothing * c.fit_scale, c.fit_tolerance);
    c.fit_count = fit.count, c.fit_rms = fit.rms, c.fit_max = fit.max;
    const std::vector<double>& s = fit.params;
    c.curve = ArclengthCurve(std::move(fit.curve));
    const BSplineCurve& bc = c.curve.curve();
    c.point_fractions.resize(s.size());
    for (std::size_t j = 0; j < s.size(); ++j)
      c.point_fractions[j] = c.curve.arclength_at(bc.to_domain(s[j])) / c.curve.length();
    c.offset = c.point_fractions[0];
  }

  // The paper's re-indexing, from the first contour up: contour i's v = 0 moves by the cyclic shift
  // that minimises the sum of distances between its samples and the (already shifted) samples of
  // contour i - 1 at the same v. A search over whole samples finds the basin; Brent's method then
  // finds the continuous minimum, so rotating an input's sample order changes nothing but rounding.
  void reindex() {
    const int N = resolution_;
    std::vector<Point> ref(N), cur(N);
    for (int k = 0; k < N; ++k) ref[k] = contour_point(0, double(k) / N);
    for (std::size_t i = 1; i < contours_.size(); ++i) {
      Contour& c = contours_[i];
      for (int k = 0; k < N; ++k)
        cur[k] = c.curve.at_fraction(detail::wrap01(c.offset + double(k) / N));
      std::vector<double> cost(N, 0.0);
      for (int j = 0; j < N; ++j)
        for (int k = 0; k < N; ++k) cost[j] += glm::length(cur[(k + j) % N] - ref[k]);
      // Refine the deepest whole-sample basin, and the second one on a near-tie: there a grid
      // offset (a rotated input) could otherwise pick the other basin.
      std::vector<int> minima;
      for (int j = 0; j < N; ++j)
        if (cost[j] <= cost[(j + N - 1) % N] && cost[j] <= cost[(j + 1) % N]) minima.push_back(j);
      std::sort(minima.begin(), minima.end(), [&](int a, int b) { return cost[a] < cost[b]; });
      if (minima.size() > 2) minima.resize(2);
      if (minima.size() == 2 && cost[minima[1]] > 1.05 * cost[minima[0]]) minima.resize(1);
      const auto f = [&](double s) {
        double sum = 0;
        for (int k = 0; k < N; ++k)
          sum += glm::length(c.curve.at_fraction(detail::wrap01(c.offset + s + double(k) / N)) -
                             ref[k]);
        return sum;
      };
      double best = 0, best_f = INFINITY;
      for (int j : minima) {
        const double s = detail::brent_minimize(f, double(j - 1) / N, double(j + 1) / N, 1e-10);
        const double fs = f(s);
        if (fs < best_f) best_f = fs, best = s;
      }
      best = detail::wrap01(best);
      c.offset = detail::wrap01(c.offset + best);
      c.shift = best >= 0.5 ? best - 1 : best;
      for (int k = 0; k < N; ++k) ref[k] = contour_point(i, double(k) / N);
    }
  }

  // The curve along w through one point per contour.
  CurveAlongW along_w(const std::vector<Point>& p, std::vector<double>* params = nullptr) const {
    const bool shared = options_.shared_slice_parameters;
    return CurveAlongW(smooth_curve(p, options_.profile_degree, options_.smoothing, params,
                                    Parameterization::ChordLength, shared ? &slice_w_ : nullptr),
                       !shared);
  }

  // The warp of v on one contour: arclength fraction from v = 0 at v (both in [0, 1)), and back.
  static double warped(const Contour& c, double v) {
    if (c.warp.empty()) return v;
    const std::size_t K = c.warp.size();
    const double x = v * static_cast<double>(K);
    const std::size_t k = std::min(static_cast<std::size_t>(x), K - 1);
    const double a = c.warp[k], b = k + 1 < K ? c.warp[k + 1] : 1.0;
    return a + (x - static_cast<double>(k)) * (b - a);
  }
  static double unwarped(const Contour& c, double f) {
    if (c.warp.empty()) return f;
    const std::size_t K = c.warp.size();
    const std::size_t k = static_cast<std::size_t>(
        std::upper_bound(c.warp.begin(), c.warp.end(), f) - c.warp.begin() - 1);
    const double a = c.warp[k], b = k + 1 < K ? c.warp[k + 1] : 1.0;
    return detail::wrap01((static_cast<double>(k) + (f - a) / (b - a)) / static_cast<double>(K));
  }

  // Outward unit normals of a closed loop of samples, in its plane (the loops run counter-clockwise
  // about `up`).
  static std::vector<Vector> outward_normals(const std::vector<Point>& p, const Vector& up) {
    const std::size_t n = p.size();
    std::vector<Vector> out(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Vector t = p[(k + 1) % n] - p[(k + n - 1) % n];
      const Vector o = glm::cross(t, up);
      const double len = glm::length(o);
      out[k] = len > 0 ? o / len : Vector(0.0);
    }
    return out;
  }

  // The correspondence (see the file comment), from the first contour up: contour i's samples Q_m
  // (M = 4N of them, from its shifted v = 0) are matched to contour i - 1's R_k = C_{i-1}(k / N)
  // by the monotone assignment k -> m(k) of least total cost |R_k - Q_m| + l (1 - n_R . n_Q), l the
  // mean distance under the shift alone (so pairing a sheet's front with its back costs twice the
  // typical step between slices). m(0) may move by up to half a reference sample; each step
  // m(k + 1) - m(k) is 1 to 16 (slope 1/4 to 4 of the uniform 4), and m(k) stays within a quarter
  // of the perimeter of the uniform diagonal. The assignment is smoothed (a binomial filter on its
  // departure from the diagonal, which keeps it monotone) and becomes the contour's warp.
  void match() {
    const int N = resolution_, M = 4 * N, B = M / 4, S = 16, W = 2;
    const int width = 2 * B + 1;
    std::array<double, S + 1> stretch{};
    for (int st = 1; st <= S; ++st) stretch[st] = std::pow(std::log2(st / 4.0), 2);
    std::vector<Point> R(N), Q(M);
    std::vector<double> cost(static_cast<std::size_t>(N) * width), D(cost.size());
    std::vector<unsigned char> step(cost.size());
    for (std::size_t i = 1; i < contours_.size(); ++i) {
      Contour& c = contours_[i];
      for (int k = 0; k < N; ++k) R[k] = contour_point(i - 1, double(k) / N);
      for (int m = 0; m < M; ++m)
        Q[m] = c.curve.at_fraction(detail::wrap01(c.offset + double(m) / M));
      const std::vector<Vector> nR = outward_normals(R, contours_[i - 1].plane.normal),
                                nQ = outward_normals(Q, c.plane.normal);
      double ell = 0;
      for (int k = 0; k < N; ++k) ell += glm::length(R[k] - Q[4 * k]);
      ell /= N;
      const double pull = options_.correspondence_stretch * ell;
      const auto q_at = [&](int m) { return ((m % M) + M) % M; };
      double best_total = INFINITY;
      std::vector<int> best_path(N), path(N);
      for (int m0 = -W; m0 <= W; ++m0) {
        // D[k][d]: least cost of matching R_0 .. R_k with m(k) = m0 + 4k + (d - B).
        for (int k = 0; k < N; ++k)
          for (int d = 0; d < width; ++d) {
            const int m = q_at(m0 + 4 * k + d - B);
            cost[static_cast<std::size_t>(k) * width + d] =
                glm::length(R[k] - Q[m]) + ell * (1 - glm::dot(nR[k], nQ[m]));
          }
        std::fill(D.begin(), D.end(), INFINITY);
        D[B] = cost[B];
        for (int k = 1; k < N; ++k)
          for (int d = 0; d < width; ++d) {
            double low = INFINITY;
            int arg = 0;
            for (int st = 1; st <= S; ++st) {
              const int dp = d + 4 - st;  // m(k - 1) = m(k) - st
              if (dp < 0 || dp >= width) continue;
              const double v = D[static_cast<std::size_t>(k - 1) * width + dp] + pull * stretch[st];
              if (v < low) low = v, arg = st;
            }
            const std::size_t at = static_cast<std::size_t>(k) * width + d;
            D[at] = low + cost[at];
            step[at] = static_cast<unsigned char>(arg);
          }
        // The closing step, m0 + M - m(N - 1) = 4 - (d - B), is 1 to S as well.
        double total = INFINITY;
        int end = -1;
        for (int d = 0; d < width; ++d) {
          const int close = 4 - (d - B);
          if (close < 1 || close > S) continue;
          const double v = D[static_cast<std::size_t>(N - 1) * width + d] + pull * stretch[close];
          if (v < total) total = v, end = d;
        }
        if (end < 0 || !(total < best_total)) continue;
        best_total = total;
        for (int k = N - 1, d = end; k >= 0; --k) {
          best_path[k] = m0 + 4 * k + d - B;
          if (k > 0) d = d + 4 - step[static_cast<std::size_t>(k) * width + d];
        }
      }
      if (!(best_total < INFINITY)) continue;  // no admissible matching: the shift alone
      // Departure from the diagonal, smoothed twice by [1 4 6 4 1] / 16 around the loop.
      std::vector<double> dev(N), tmp(N);
      for (int k = 0; k < N; ++k) dev[k] = double(best_path[k]) / M - double(k) / N;
      for (int pass = 0; pass < 2; ++pass) {
        for (int k = 0; k < N; ++k) {
          const auto at = [&](int j) { return dev[((k + j) % N + N) % N]; };
          tmp[k] = (at(-2) + 4 * at(-1) + 6 * at(0) + 4 * at(1) + at(2)) / 16;
        }
        dev.swap(tmp);
      }
      const auto [med, most] = slide(i);  // under the shift alone, before the warp changes v
      c.shift_slide_median = med, c.shift_slide_max = most;
      const double f0 = dev[0];
      c.warp.resize(N);
      for (int k = 0; k < N; ++k) c.warp[k] = double(k) / N + dev[k] - f0;
      c.offset = detail::wrap01(c.offset + f0);
      const double sh = detail::wrap01(c.shift + f0);
      c.shift = sh >= 0.5 ? sh - 1 : sh;
    }
  }

  // Median and largest slide (degrees; see Contour::slide_median) between contours i - 1 and i at
  // the resolution's samples of v.
  std::array<double, 2> slide(std::size_t i) const {
    const int N = resolution_;
    const Contour &a = contours_[i - 1], &b = contours_[i];
    Vector e = a.plane.normal + b.plane.normal;
    e = glm::length(e) > 0 ? glm::normalize(e) : a.plane.normal;
    std::vector<double> angle(N);
    for (int k = 0; k < N; ++k) {
      const double v = double(k) / N, h = 0.25 / N;
      const Point p = contour_point(i - 1, v), q = contour_point(i, v);
      Vector t = contour_point(i - 1, v + h) - contour_point(i - 1, v - h);
      t = glm::length(t) > 0 ? glm::normalize(t) : Vector(0.0);
      const Vector d = q - p;
      angle[k] =
          std::atan2(std::abs(glm::dot(d, t)), std::abs(glm::dot(d, e))) * 180 / std::numbers::pi;
    }
    std::sort(angle.begin(), angle.end());
    return {angle[N / 2], angle.back()};
  }

  // The slide each contour's correspondence leaves (with the shift alone, as the shift's too).
  void measure_slide() {
    for (std::size_t i = 1; i < contours_.size(); ++i) {
      Contour& c = contours_[i];
      const auto [med, most] = slide(i);
      c.slide_median = med, c.slide_max = most;
      if (c.warp.empty()) c.shift_slide_median = med, c.shift_slide_max = most;
    }
  }

  // Each slice's map (after the re-indexing, so the polygon's first vertex is v = 0 and vertex k
  // sits at v = k / samples, at angle 2 pi k / samples on the disk).
  void build_section_maps() {
    const std::size_t n = contours_.size();
    maps_.assign(n, std::nullopt);
    used_.assign(n, SectionMapKind::Radial);
    mapped_ = false;
    if (options_.section_map == SectionMapKind::Radial) return;
    if (!options_.triangulate)
      throw Error("contour CVSF: a mean-value section map needs a triangulator");
    const int m = options_.section_samples;
    if (m < 8) throw Error("contour CVSF: section_samples must be at least 8");
    for (std::size_t i = 0; i < n; ++i) {
      const PlanarContour& pl = contours_[i].plane;
      std::vector<Point2> poly(m);
      std::vector<double> t(m);
      for (int k = 0; k < m; ++k) {
        t[k] = double(k) / m;
        poly[k] = pl.project(contour_point(i, t[k]));
      }
      if (options_.section_map == SectionMapKind::Auto &&
          star_shaped_about(poly, pl.project(pl.centroid)))
        continue;
      try {
        maps_[i].emplace(poly, options_.triangulate(poly), t);
      } catch (const Error& e) {
        throw Error("contour CVSF: section map of contour " + std::to_string(i) + ": " + e.what());
      }
      used_[i] = SectionMapKind::MeanValue;
      mapped_ = true;
    }
  }

  ContourCvsfOptions options_;
  std::vector<Contour> contours_;
  std::vector<std::optional<SectionMap>> maps_;
  std::vector<SectionMapKind> used_;
  bool mapped_ = false;  ///< some slice has a mean-value map
  CurveAlongW axis_;
  std::vector<double> slice_w_;  // shared_slice_parameters: w_i of every curve along w
  int resolution_ = 64;
};

}  // namespace bsolid
