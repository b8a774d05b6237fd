#pragma once
// The profile-curve CVSF (Sect. 6.3): an origin loop, an insertion loop, an axial curve from one
// to the other and optionally a middle loop become a map from [0,1]^3 into the muscle:
//
//     CVSF(u, v, w) = axial(w) + u L(w) p'(v, w)                                   (Eq. 3)
//
// - origin(v), insertion(v), middle(v): closed degree-2 interpolating curves through the loops,
//   traversed by arclength from their first point (v in [0, 1));
// - axial(w): the open interpolating curve (degree 2, or 1 through two points), by arclength;
// - L(w): the rotation-minimising frame along axial (frames.hpp, double reflection), started
//   with its tangent along axial'(0) and its normal towards the origin loop's first point
//   (projected into the normal plane), so the frames depend on the data alone;
// - local coordinates (Eq. 3's p' = p L^T, taken about the axial point, since Eq. 3 adds
//   axial(w) back): p'_O(v) = L(0)^T (origin(v) - axial(0)), p'_I(v) = L(1)^T (insertion(v) -
//   axial(1)), p'_M(v) = L(m)^T (middle(v) - axial(m)) at the middle position m (0.5);
//   without a middle loop, p'_M = (p'_O + p'_I) / 2 (the paper: the average of the local
//   coordinates);
// - the quadratic bias towards the middle: with b(t) = t (2 - t),
//       w <= m: p' = p'_O + b(w / m) (p'_M - p'_O),
//       w >= m: p' = p'_I + b((1 - w) / (1 - m)) (p'_M - p'_I).
//   b(0) = 0 and b(1) = 1 give the end and middle sections; b'(1) = 0 makes dp'/dw vanish at the
//   middle from both sides, so p' is C1 there (linear interpolation would only be C0, the
//   paper's complaint), and b > t keeps the sections near the middle shape over a wider region
//   before they taper to the ends.
//
// The boundary properties of the paper hold by construction: CVSF(1, v, 0) = origin(v) and
// CVSF(1, v, 1) = insertion(v) since L L^T = 1, and CVSF(0, v, w) = axial(w).
//
// Orientation: every loop is made to run counter-clockwise about the axial tangent at its
// section (Newell's normal against the tangent), so u (out), v (around), w (along) is
// right-handed and det J > 0; reversed loops are recorded. v = 0 of the insertion and middle loops
// is moved (continuously) to line up with the origin's in the local frames, which removes the
// twist a different choice of first points would put in the solid; the shift is recorded.
//
// Leads (issue 29): a loop on bone that the muscle leaves along the bone is seen nearly edge-on
// from the axial curve through the given points, so its end section is nearly flat and the solid
// folds there. Where the caller gives the bone's normal under a loop and the loop's plane is more
// than lead_angle from the axial curve's normal plane, the axial curve is interpolated with an end
// leg instead (interpolate_curve_with_legs): it still passes every axial point, but leaves the
// attachment along the normal, so the end section lies across the axis. The leg's length is
// bounded by the data: a fraction of the loop's equivalent radius and of the chord to the next
// axial point, so the curve turns back to its points within the muscle's end.
#include <bsolid/arclength.hpp>
#include <bsolid/cvsf.hpp>
#include <bsolid/detail/parallel.hpp>
#include <bsolid/detail/reindex.hpp>
#include <bsolid/frames.hpp>
#include <bsolid/interpolate_legs.hpp>
#include <bsolid/planar_contour.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace bsolid {

/// Which input of the profile CVSF an error is about, for the io plug-in's JSON paths.
enum class ProfilePart { Origin, Insertion, Middle, Axial };

inline const char* profile_part_name(ProfilePart p) {
  return p == ProfilePart::Origin      ? "origin"
         : p == ProfilePart::Insertion ? "insertion"
         : p == ProfilePart::Middle    ? "middle"
                                       : "axial";
}

/// Bad profile data: says which curve and, where one point is to blame, which point (else -1).
class ProfileError : public Error {
 public:
  ProfileError(ProfilePart part, int point, const std::string& what)
      : Error(std::string(profile_part_name(part)) + ": " + what),
        part_(part),
        point_(point),
        reason_(what) {}
  ProfilePart part() const { return part_; }
  int point() const { return point_; }
  const std::string& reason() const { return reason_; }

 private:
  ProfilePart part_;
  int point_;
  std::string reason_;
};

struct ProfileCvsfOptions {
  int loop_degree = 2;     ///< degree of the closed origin, insertion and middle curves (paper: 2)
  int axial_degree = 2;    ///< degree of the axial curve (at most its point count - 1)
  double middle_at = 0.5;  ///< w of the middle section (the paper: halfway along the axial curve)
  /// How far an axial end may lie from its loop's area centroid, in equivalent radii of the loop
  /// (sqrt(area / pi)). The sweep from axial(0) out to origin(v) folds once axial(0) leaves the
  /// loop (seen along the tangent); half a radius keeps it well inside a round or moderately
  /// elongated loop while leaving room for a hand-sketched axial curve.
  double end_tolerance = 0.5;
  /// Move v = 0 of the insertion and middle loops to line up with the origin's (see above).
  bool align = true;
  /// Unit normals of the bone under the origin and insertion loops, away from the bone; without
  /// one, that end has no lead.
  std::optional<Vector> origin_normal, insertion_normal;
  /// Degrees between a loop's plane and the axial curve's normal plane above which the end gets
  /// a lead. gait2392's loops that fold lie at 75-88 degrees; the lateral gastrocnemius, at about
  /// 60, fits better without one (bench/profile_picks.py).
  double lead_angle = 70;
  /// The lead (the leg from the end point to the next control point) is at most this many
  /// equivalent radii of the loop ...
  double lead_radii = 1.0;
  /// ... and at most this fraction of the chord from the end to the next axial point.
  double lead_span = 0.5;
  int frame_steps = RotationMinimizingFrames::kDefaultSteps;
  RmfMethod frame_method = RmfMethod::DoubleReflection;
};

class ProfileCvsf {
 public:
  /// One closed loop as the CVSF uses it.
  struct Loop {
    std::vector<Point> points;  ///< oriented counter-clockwise about the tangent; first kept first
    bool reversed = false;      ///< the input ran clockwise
    PlanarContour plane;        ///< least-squares plane; normal along the tangent after orienting
    ArclengthCurve curve;
    double offset = 0;  ///< arclength fraction of v = 0 on `curve`
    double shift = 0;   ///< v = 0 moved by this fraction of the perimeter, in [-0.5, 0.5)
    /// Distance from the axial point of this section to the loop's area centroid, in equivalent
    /// radii (checked against end_tolerance at the ends).
    double end_distance = 0;
    double cos_tangent = 1;  ///< cosine of the angle between the loop's normal and the tangent
    /// |cos| of that angle on the axial curve without leads (what decides a lead).
    double cos_plain = 1;
    double lead = 0;  ///< length of the axial curve's leg along the bone's normal (0: none)
    std::vector<double> point_fractions;  ///< arclength fraction of each point on `curve`

    double equivalent_radius() const {
      return std::sqrt(std::max(plane.area, 0.0) / std::numbers::pi);
    }
  };

  ProfileCvsf(const std::vector<Point>& origin, const std::vector<Point>& insertion,
              const std::vector<Point>& axial,
              const std::optional<std::vector<Point>>& middle = std::nullopt,
              const ProfileCvsfOptions& options = {})
      : options_(options) {
    if (!(options.middle_at > 0 && options.middle_at < 1))
      throw Error("profile CVSF: the middle position must lie strictly between 0 and 1");
    if (!(options.end_tolerance > 0) || !std::isfinite(options.end_tolerance))
      throw Error("profile CVSF: the end tolerance must be a finite number > 0");
    check_loop(ProfilePart::Origin, origin);
    check_loop(ProfilePart::Insertion, insertion);
    if (middle) check_loop(ProfilePart::Middle, *middle);
    check_axial(axial);
    if (!(options.lead_angle >= 0 && options.lead_angle <= 90))
      throw Error("profile CVSF: the lead angle must lie between 0 and 90 degrees");
    const int pa = std::min(options.axial_degree, static_cast<int>(axial.size()) - 1);
    axial_ = ArclengthCurve(interpolate_curve(axial, pa, false));
    loops_[0] = make_loop(origin);
    loops_[1] = make_loop(insertion);
    add_leads(axial);
    frames_ = RotationMinimizingFrames(axial_, loops_[0].points[0] - axial_.at_fraction(0),
                                       options.frame_steps, options.frame_method);
    if (middle) loops_[2] = make_loop(*middle), has_middle_ = true;
    orient(0, 0.0);
    orient(1, 1.0);
    if (has_middle_) orient(2, options.middle_at);
    for (int i = 0; i < (has_middle_ ? 3 : 2); ++i) build_curve(loops_[i]);
    check_end(ProfilePart::Origin, 0, 0.0, 0);
    check_end(ProfilePart::Insertion, 1, 1.0, static_cast<int>(axial.size()) - 1);
    if (has_middle_) {
      Loop& m = loops_[2];
      m.end_distance =
          glm::length(this->axial(options.middle_at) - m.plane.centroid) / m.equivalent_radius();
    }
    if (options.align) {
      align(1, 1.0);
      if (has_middle_) align(2, options.middle_at);
    }
  }

  Axes3 closed() const { return {false, true, false}; }

  Point operator()(double u, double v, double w) const {
    w = std::clamp(w, 0.0, 1.0);
    const Vector p = local_profile(local(0, v), local(1, v), middle_local(v), w);
    return axial(w) + u * frames_.frame(w).to_world(p);
  }

  /// The grid us x vs x ws, u fastest: each loop evaluated once per v, each frame once per w.
  std::vector<Point> sample_grid(const std::vector<double>& us, const std::vector<double>& vs,
                                 const std::vector<double>& ws) const {
    const std::size_t nu = us.size(), nv = vs.size(), nw = ws.size();
    std::vector<Vector> lo(nv), li(nv), lm(nv);
    std::vector<Point> a(nw);
    std::vector<Frame> f(nw);
    detail::parallel_for(static_cast<std::ptrdiff_t>(nv), 1,
                         [&](std::ptrdiff_t b, std::ptrdiff_t e) {
                           for (std::ptrdiff_t j = b; j < e; ++j) {
                             lo[j] = local(0, vs[j]);
                             li[j] = local(1, vs[j]);
                             lm[j] = has_middle_ ? local(2, vs[j]) : 0.5 * (lo[j] + li[j]);
                           }
                         });
    for (std::size_t k = 0; k < nw; ++k) {
      const double w = std::clamp(ws[k], 0.0, 1.0);
      a[k] = axial(w);
      f[k] = frames_.frame(w);
    }
    std::vector<Point> out(nu * nv * nw);
    for (std::size_t k = 0; k < nw; ++k)
      for (std::size_t j = 0; j < nv; ++j) {
        const Vector d =
            f[k].to_world(local_profile(lo[j], li[j], lm[j], std::clamp(ws[k], 0.0, 1.0)));
        for (std::size_t i = 0; i < nu; ++i) out[(k * nv + j) * nu + i] = a[k] + us[i] * d;
      }
    return out;
  }

  /// p'(v, w) from the local points of the three sections: the quadratic bias towards the middle.
  Vector local_profile(const Vector& po, const Vector& pi, const Vector& pm, double w) const {
    const double m = options_.middle_at;
    const auto b = [](double t) { return t * (2 - t); };
    if (w <= m) return po + b(w / m) * (pm - po);
    return pi + b((1 - w) / (1 - m)) * (pm - pi);
  }

  Point axial(double w) const { return axial_.at_fraction(std::clamp(w, 0.0, 1.0)); }
  const ArclengthCurve& axial_curve() const { return axial_; }
  /// L(w), the rotation-minimising frame at w.
  Frame frame(double w) const { return frames_.frame(w); }
  const RotationMinimizingFrames& frames() const { return frames_; }

  Point origin(double v) const { return loop_point(0, v); }
  Point insertion(double v) const { return loop_point(1, v); }
  /// The middle loop: the given one, or the generated one (the average of the local coordinates
  /// of origin and insertion, placed at the middle position).
  Point middle(double v) const {
    const double m = options_.middle_at;
    return axial(m) + frames_.frame(m).to_world(middle_local(v));
  }
  bool middle_given() const { return has_middle_; }

  const Loop& origin_loop() const { return loops_[0]; }
  const Loop& insertion_loop() const { return loops_[1]; }
  /// Only when middle_given().
  const Loop& middle_loop() const { return loops_[2]; }
  const ProfileCvsfOptions& options() const { return options_; }

  /// v of each of a loop's points (0 origin, 1 insertion, 2 middle).
  std::vector<double> point_parameters(int which) const {
    const Loop& l = loops_[which];
    std::vector<double> v(l.point_fractions.size());
    for (std::size_t j = 0; j < v.size(); ++j)
      v[j] = detail::wrap01(l.point_fractions[j] - l.offset);
    return v;
  }

  /// Control counts from the data, for degrees (pu, pv, pw):
  /// - u: 3. The CVSF is linear in u, so any count >= 2 reproduces it; 3 leaves one interior
  ///   layer of control points to deform.
  /// - v: twice the largest loop's point count, even, in [8, 64]: a closed quadratic through m
  ///   points has m spans, and two control points per span follow it closely.
  /// - w: 2 per axial span plus 5, in [7, 41]: the sections change quadratically on each half
  ///   (two pieces), and the axial curve's own bends need about two controls per span.
  std::array<int, 3> default_counts(const std::array<int, 3>& degrees = {1, 2, 2}) const {
    std::size_t most = std::max(loops_[0].points.size(), loops_[1].points.size());
    if (has_middle_) most = std::max(most, loops_[2].points.size());
    int nv = std::clamp(2 * static_cast<int>(most), 8, 64);
    nv += nv % 2;
    const int spans = axial_.curve().knots().size() - axial_.curve().degree();
    const int nw = std::clamp(2 * spans + 5, 7, 41);
    return {std::max(3, degrees[0] + 1), std::max(nv, degrees[1] + 1),
            std::max(nw, degrees[2] + 1)};
  }

 private:
  Vector local(int which, double v) const {
    const double w = which == 0 ? 0.0 : which == 1 ? 1.0 : options_.middle_at;
    return frames_.frame(w).to_local(loop_point(which, v) - axial(w));
  }
  Vector middle_local(double v) const {
    return has_middle_ ? local(2, v) : 0.5 * (local(0, v) + local(1, v));
  }
  Point loop_point(int which, double v) const {
    const Loop& l = loops_[which];
    return l.curve.at_fraction(detail::wrap01(l.offset + v));
  }

  static void check_loop(ProfilePart part, const std::vector<Point>& p) {
    const int n = static_cast<int>(p.size());
    if (n < 3)
      throw ProfileError(part, -1,
                         "a closed loop needs at least 3 points, got " + std::to_string(n));
    Point lo(INFINITY), hi(-INFINITY);
    for (const Point& x : p) lo = glm::min(lo, x), hi = glm::max(hi, x);
    const double tol = 1e-9 * glm::length(hi - lo);
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (!(glm::length(p[i] - p[j]) > tol))
          throw ProfileError(
              part, j, "points " + std::to_string(i) + " and " + std::to_string(j) + " coincide");
    const PlanarContour pl = analyse_contour(p);
    if (!(pl.area > 1e-9 * pl.perimeter * pl.perimeter))
      throw ProfileError(part, -1, "the loop encloses no area (its points are collinear)");
  }

  static void check_axial(const std::vector<Point>& p) {
    const int n = static_cast<int>(p.size());
    if (n < 2)
      throw ProfileError(ProfilePart::Axial, -1,
                         "the axial curve needs at least 2 points, got " + std::to_string(n));
    Point lo(INFINITY), hi(-INFINITY);
    for (const Point& x : p) lo = glm::min(lo, x), hi = glm::max(hi, x);
    const double tol = 1e-9 * glm::length(hi - lo);
    if (!(glm::length(hi - lo) > 0))
      throw ProfileError(ProfilePart::Axial, -1, "all points of the axial curve coincide");
    for (int i = 1; i < n; ++i)
      if (!(glm::length(p[i] - p[i - 1]) > tol))
        throw ProfileError(
            ProfilePart::Axial, i,
            "points " + std::to_string(i - 1) + " and " + std::to_string(i) + " coincide");
  }

  Loop make_loop(const std::vector<Point>& p) const {
    Loop l;
    l.points = p;
    l.plane = analyse_contour(p);
    return l;
  }

  // The lead of end `which` (0 origin, 1 insertion) along `normal`, or none: its length, 0 when
  // the loop is not edge-on (see lead_angle). Records the loop's angle to the plain axial curve.
  double lead_length(int which, const std::optional<Vector>& normal,
                     const std::vector<Point>& axial) {
    Loop& l = loops_[which];
    l.cos_plain = std::abs(glm::dot(l.plane.normal, axial_.tangent_at_fraction(which)));
    const double edge_on = std::cos(options_.lead_angle * std::numbers::pi / 180);
    if (!normal || !(l.cos_plain < edge_on)) return 0;
    const std::size_t n = axial.size();
    const double chord =
        which == 0 ? glm::length(axial[1] - axial[0]) : glm::length(axial[n - 1] - axial[n - 2]);
    return std::min(options_.lead_radii * l.equivalent_radius(), options_.lead_span * chord);
  }

  // Re-interpolates the axial curve with legs along the bone normals at the edge-on ends.
  void add_leads(const std::vector<Point>& axial) {
    loops_[0].lead = lead_length(0, options_.origin_normal, axial);
    loops_[1].lead = lead_length(1, options_.insertion_normal, axial);
    if (!(loops_[0].lead > 0) && !(loops_[1].lead > 0)) return;
    const auto leg = [&](int which, const std::optional<Vector>& normal) -> std::optional<Vector> {
      if (!(loops_[which].lead > 0)) return std::nullopt;
      return loops_[which].lead * glm::normalize(*normal);
    };
    axial_ = ArclengthCurve(interpolate_curve_with_legs(axial, std::max(2, options_.axial_degree),
                                                        leg(0, options_.origin_normal),
                                                        leg(1, options_.insertion_normal)));
  }

  void orient(int which, double w) {
    Loop& l = loops_[which];
    const Vector t = axial_.tangent_at_fraction(w);
    if (glm::dot(l.plane.normal, t) < 0) {
      l.reversed = true;
      std::reverse(l.points.begin() + 1, l.points.end());
      l.plane = analyse_contour(l.points);
    }
    l.cos_tangent = glm::dot(l.plane.normal, t);
  }

  void build_curve(Loop& l) const {
    const std::vector<double> s =
        detail::curve_parameters(l.points, true, Parameterization::ChordLength);
    l.curve = ArclengthCurve(interpolate_curve(
        l.points, std::min(options_.loop_degree, static_cast<int>(l.points.size()) - 1), true));
    const BSplineCurve& bc = l.curve.curve();
    l.point_fractions.resize(s.size());
    for (std::size_t j = 0; j < s.size(); ++j)
      l.point_fractions[j] = l.curve.arclength_at(bc.to_domain(s[j])) / l.curve.length();
    l.offset = l.point_fractions[0];
  }

  void check_end(ProfilePart part, int which, double w, int axial_point) {
    Loop& l = loops_[which];
    l.end_distance = glm::length(axial(w) - l.plane.centroid) / l.equivalent_radius();
    if (l.end_distance > options_.end_tolerance) {
      const char* end = which == 0 ? "start" : "end";
      throw ProfileError(ProfilePart::Axial, axial_point,
                         std::string("the axial curve does not ") + end + " near the " +
                             profile_part_name(part) + " loop: it " + end + "s " +
                             fmt(glm::length(axial(w) - l.plane.centroid)) +
                             " from the loop's centroid, " + fmt(l.end_distance) +
                             " times the loop's equivalent radius " + fmt(l.equivalent_radius()) +
                             " (allowed: " + fmt(options_.end_tolerance) + ")");
    }
  }
  static std::string fmt(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", x);
    return b;
  }

  // v = 0 of loop `which` moves by the continuous cyclic shift that minimises the summed squared
  // distance, in the normal planes of the local frames and about each loop's own mean, between
  // its samples and the origin's at the same v: a search over whole samples finds the basin,
  // Brent's method the minimum.
  void align(int which, double w) {
    constexpr int N = 128;
    std::vector<Vector> ref(N);
    Vector ref_mean(0.0), cur_mean(0.0);
    const Frame f = frames_.frame(w);
    const auto in_plane = [](Vector p) { return Vector(0, p.y, p.z); };
    for (int k = 0; k < N; ++k) ref_mean += (ref[k] = in_plane(local(0, double(k) / N)));
    ref_mean /= N;
    Loop& l = loops_[which];
    const auto at = [&](double v) {
      return in_plane(f.to_local(l.curve.at_fraction(detail::wrap01(l.offset + v)) - axial(w)));
    };
    for (int k = 0; k < N; ++k) cur_mean += at(double(k) / N);
    cur_mean /= N;
    const auto cost = [&](double s) {
      double sum = 0;
      for (int k = 0; k < N; ++k) {
        const Vector d = (at(s + double(k) / N) - cur_mean) - (ref[k] - ref_mean);
        sum += glm::dot(d, d);
      }
      return sum;
    };
    int best_j = 0;
    double best = INFINITY;
    for (int j = 0; j < N; ++j) {
      const double c = cost(double(j) / N);
      if (c < best) best = c, best_j = j;
    }
    const double s = detail::wrap01(
        detail::brent_minimize(cost, double(best_j - 1) / N, double(best_j + 1) / N, 1e-10));
    l.offset = detail::wrap01(l.offset + s);
    l.shift = s >= 0.5 ? s - 1 : s;
  }

  ProfileCvsfOptions options_;
  ArclengthCurve axial_;
  RotationMinimizingFrames frames_;
  std::array<Loop, 3> loops_;
  bool has_middle_ = false;
};

}  // namespace bsolid
