// The "contours" input (Sect. 4): a stack of closed cross-section contours, bottom to top, fitted
// through the contour CVSF (include/bsolid/contour_cvsf.hpp).
//
//   { "type": "contours", "units": "mm", "name": "soleus",
//     "contours": [ { "points": [[x, y, z], ...] }, ... ],
//     "fit": { "control_points": [nu, nv, nw], "degree": [1, 2, 2], "smoothing": 1 } }  // optional
//
// Everything done to the data is said in the report's notes; data that cannot be made into a solid
// is a DataError naming the JSON path, and nothing is fitted.
#include "io/inputs/contour_resample.hpp"
#include "io/inputs/fit_block.hpp"
#include "io/plugins.hpp"

#include <bsolid/contour_cvsf.hpp>
#include <bsolid/fold_certificate.hpp>
#include <bsolid/inversion.hpp>
#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/section_mesh.hpp>
#include <bsolid/measures.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace bsolid::io::detail {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// "3, 7 and 12" (at most `most` of them, then "...").
std::string list(const std::vector<int>& idx, std::size_t most = 10) {
  std::string s;
  for (std::size_t k = 0; k < idx.size() && k < most; ++k) {
    if (k > 0) s += (k + 1 == idx.size() ? " and " : ", ");
    s += std::to_string(idx[k]);
  }
  if (idx.size() > most) s += ", ...";
  return s;
}

// One contour read from the file, with the repairs it needed.
struct ReadContour {
  std::vector<Point> points;     // distinct consecutive points, no closing repeat
  std::vector<int> input_index;  // index in the file of each kept point
  bool closing_dropped = false;
  int duplicates_dropped = 0;
};

ReadContour read_contour(const std::vector<Point>& raw, const ContourFail& fail) {
  ReadContour r;
  Point lo(INFINITY), hi(-INFINITY);
  for (const Point& p : raw) lo = glm::min(lo, p), hi = glm::max(hi, p);
  // Equal to rounding of the coordinates: writers that round to a few decimals repeat points
  // exactly.
  const double tol = raw.empty() ? 0.0 : 1e-12 * (glm::length(hi - lo) + glm::length(hi) + 1e-300);
  for (std::size_t j = 0; j < raw.size(); ++j) {
    if (!r.points.empty() && glm::length(raw[j] - r.points.back()) <= tol) {
      ++r.duplicates_dropped;
      continue;
    }
    r.points.push_back(raw[j]);
    r.input_index.push_back(static_cast<int>(j));
  }
  if (r.points.size() >= 2 && glm::length(r.points.back() - r.points.front()) <= tol) {
    r.points.pop_back();
    r.input_index.pop_back();
    r.closing_dropped = true;
  }
  if (r.points.size() < 3)
    fail("a contour needs at least 3 distinct points, this one has " +
         std::to_string(r.points.size()));
  return r;
}

// Throws unless the contour, seen in its best-fit plane, is a simple polygon enclosing some area.
void check_polygon(const ContourFail& fail, const ReadContour& r, const PlanarContour& plane) {
  const std::size_t n = r.points.size();
  std::vector<Kernel::Point_2> q(n);
  double absolute =
      0;  // area of the fan from the mean, unsigned: 0 only if every point is collinear
  for (std::size_t j = 0; j < n; ++j) {
    const auto a = plane.project(r.points[j]);
    q[j] = Kernel::Point_2(a[0], a[1]);
    const auto b = plane.project(r.points[(j + 1) % n]);
    absolute += 0.5 * std::abs(a[0] * b[1] - b[0] * a[1]);
  }
  if (!(absolute > 1e-9 * plane.perimeter * plane.perimeter))
    fail("the contour encloses no area (its points are collinear)");
  const CGAL::Polygon_2<Kernel> poly(q.begin(), q.end());
  // GCC 12 flags CGAL passing the polygon's traits, an empty class, by reference as maybe
  // uninitialised; there is nothing in it to initialise.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
  const bool simple = poly.is_simple();
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
  if (!simple) {
    // Name the first crossing for the message; is_simple only says whether there is one.
    std::string where;
    for (std::size_t a = 0; a < n && where.empty(); ++a)
      for (std::size_t b = a + 1; b < n && where.empty(); ++b) {
        const Kernel::Segment_2 sa(q[a], q[(a + 1) % n]), sb(q[b], q[(b + 1) % n]);
        if (b == a + 1 || (a == 0 && b == n - 1)) {
          // Adjacent edges share a point; they meet elsewhere only when they fold back on each
          // other along one line.
          const std::size_t first = b == a + 1 ? a : b, mid = (first + 1) % n,
                            last = (first + 2) % n;
          if (!CGAL::collinear(q[first], q[mid], q[last]) ||
              (q[mid] - q[first]) * (q[last] - q[mid]) > 0)
            continue;
        } else if (!CGAL::do_intersect(sa, sb)) {
          continue;
        }
        where = ": the edge from point " + std::to_string(r.input_index[a]) + " to " +
                std::to_string(r.input_index[(a + 1) % n]) + " meets the edge from point " +
                std::to_string(r.input_index[b]) + " to " +
                std::to_string(r.input_index[(b + 1) % n]);
      }
    fail("the contour intersects itself in its best-fit plane" + where);
  }
  if (!(plane.area > 1e-9 * plane.perimeter * plane.perimeter))
    fail("the contour encloses no area");
}

}  // namespace

FitResult fit_contours_input(const Node& root, const FitOptions& options) {
  const std::string& file = root.file;
  for (const auto& [key, value] : options.settings)
    if (key != "smoothing")
      throw DataError(file, "",
                      "unknown setting \"" + key + "\" for a contours input (known: smoothing)");

  // ---- the fit block and the command line: degrees, counts, smoothing ----
  const bool has_fit = root.has("fit");
  const Node fit = has_fit ? root["fit"] : root;
  if (has_fit && !fit.value.is_object()) fit.fail("expected an object");
  FitBlock block;
  check_fit_keys(root, {"smoothing"});
  read_fit_block(root, block);
  ContourStack stack;
  stack.file = file;
  if (root.has("units")) stack.units = root["units"].string();
  stack.shape = choose_shape(block, options, kAxialDefaultDegrees, file);
  stack.smoothing = contour_smoothing(options, file);
  if (!options.settings.count("smoothing") && has_fit && fit.has("smoothing")) {
    stack.smoothing = fit["smoothing"].number();
    if (stack.smoothing < 0) fit["smoothing"].fail("smoothing must be >= 0");
  }

  // ---- the contours ----
  const Node list_node = root["contours"];
  list_node.array();
  const int n = static_cast<int>(list_node.size());
  stack.contours.resize(n);
  for (int i = 0; i < n; ++i) {
    const Node c = list_node[static_cast<std::size_t>(i)];
    if (!c.value.is_object())
      c.fail(std::string("expected a contour object, got ") + c.value.type_name());
    stack.contours[i] = c["points"].points();
  }
  stack.fail_contour = [&list_node](int i, const std::string& why) {
    list_node[static_cast<std::size_t>(i)]["points"].fail(why);
  };
  stack.fail_stack = [&list_node](const std::string& why) { list_node.fail(why); };
  return fit_contour_stack(stack, options);
}

double contour_smoothing(const FitOptions& options, const std::string& file) {
  if (auto it = options.settings.find("smoothing"); it != options.settings.end()) {
    if (!(it->second >= 0) || !std::isfinite(it->second))
      throw DataError(file, "", options.option_name("smoothing") + " must be a finite number >= 0");
    return it->second;
  }
  return kDefaultContourSmoothing;
}

namespace {

// ---- stage 1: every contour read and checked, with what was repaired (said in the notes) ----
struct CheckedStack {
  std::vector<std::vector<Point>> contours;
  std::vector<int> closed, duplicated, nonplanar;  // contours with each repair
  int duplicates = 0;                              // repeated points dropped in all
  double worst_off_plane = 0;
};

CheckedStack check_stack(const ContourStack& stack) {
  const int n = static_cast<int>(stack.contours.size());
  CheckedStack out;
  out.contours.resize(n);
  for (int i = 0; i < n; ++i) {
    const ContourFail fail = [&stack, i](const std::string& why) {
      stack.fail_contour(i, why);
      throw DataError(stack.file, "", why);
    };
    ReadContour r = read_contour(stack.contours[i], fail);
    const PlanarContour plane = analyse_contour(r.points);
    check_polygon(fail, r, plane);
    if (r.closing_dropped) out.closed.push_back(i);
    if (r.duplicates_dropped) out.duplicated.push_back(i), out.duplicates += r.duplicates_dropped;
    if (plane.off_plane > 0.01 * std::sqrt(plane.area)) {
      out.nonplanar.push_back(i);
      out.worst_off_plane = std::max(out.worst_off_plane, plane.off_plane);
    }
    out.contours[i] = std::move(r.points);
  }
  return out;
}

// ---- stage 2: the local frame, centred on the points and scaled to unit size ----
// Geometry far from the origin (scanner or Visible Human coordinates, z ~ 1.6 m) then fits as it
// does at the origin: the same solid, translated; every tolerance is scaled with it.
struct LocalFrame {
  Point centre{0.0};
  double scale = 1;  // the largest distance of a point from the centre
  double median_edge = 0;
  std::vector<std::vector<Point>> contours;  // (x - centre) / scale
};

LocalFrame local_frame(const std::vector<std::vector<Point>>& contours) {
  LocalFrame f;
  std::size_t count = 0;
  for (const auto& c : contours)
    for (const Point& x : c) f.centre += x, ++count;
  f.centre /= static_cast<double>(count);
  double S = 0;
  for (const auto& c : contours)
    for (const Point& x : c) S = std::max(S, glm::length(x - f.centre));
  f.scale = S;
  std::vector<double> edges;
  for (const auto& c : contours)
    for (std::size_t j = 0; j < c.size(); ++j)
      edges.push_back(glm::length(c[(j + 1) % c.size()] - c[j]));
  std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
  f.median_edge = edges[edges.size() / 2];
  f.contours.resize(contours.size());
  for (std::size_t i = 0; i < contours.size(); ++i)
    for (const Point& x : contours[i]) f.contours[i].push_back((x - f.centre) / S);
  return f;
}

// The geometric tolerance (RMS distance of the contour points from the boundary) and what it is:
// --tolerance, else the stack's own (the pixel of a label volume), else half the median edge.
std::pair<double, std::string> fit_tolerance(const ContourStack& stack, const FitOptions& options,
                                             double median_edge) {
  if (options.tolerance) {
    if (!(*options.tolerance > 0) || !std::isfinite(*options.tolerance))
      throw DataError(stack.file, "",
                      options.option_name("tolerance") + " must be a finite number > 0");
    return {*options.tolerance, options.option_name("tolerance")};
  }
  if (stack.tolerance > 0) return {stack.tolerance, stack.tolerance_what};
  return {median_edge / 2, "half the contours' median edge"};
}

// Distance of the contour points (every `stride`-th) from the boundary u = 1 of a solid in the
// local frame, in the input's units: max and RMS. Each projection starts at the point's own v and
// where that v's profile meets its slice; the slice positions vary slowly with v, so a table of
// them is interpolated.
class BoundaryFidelity {
 public:
  BoundaryFidelity(const ContourCvsf& cvsf, double scale) : cvsf_(cvsf), scale_(scale) {
    for (int t = 0; t < T; ++t) table_[t] = cvsf.slice_positions(double(t) / T);
  }
  std::array<double, 2> operator()(const BSplineSolid& solid, std::size_t stride) const {
    double worst = 0, sum2 = 0;
    std::size_t count = 0, seen = 0;
    for (std::size_t i = 0; i < cvsf_.size(); ++i) {
      const std::vector<double> vs = cvsf_.point_parameters(i);
      const auto& pts = cvsf_.contour(i).points;
      for (std::size_t j = 0; j < vs.size(); ++j) {
        if (seen++ % stride) continue;
        const double x = vs[j] * T;
        const int a = static_cast<int>(std::floor(x)) % T;
        const double f = x - std::floor(x);
        const double w0 = (1 - f) * table_[a][i] + f * table_[(a + 1) % T][i];
        const BoundaryPoint bp = closest_boundary_point(solid, pts[j], vs[j], w0);
        worst = std::max(worst, bp.distance);
        sum2 += bp.distance * bp.distance;
        ++count;
      }
    }
    return {worst * scale_,
            scale_ * std::sqrt(sum2 / static_cast<double>(std::max<std::size_t>(count, 1)))};
  }

 private:
  static constexpr int T = 64;
  const ContourCvsf& cvsf_;
  double scale_;
  std::array<std::vector<double>, T> table_;
};

// The stack's own volume by the trapezoid rule on the contour areas and the distances between
// their planes (ContourCvsf::slice_gaps).
double stack_volume(const ContourCvsf& cvsf) {
  const std::vector<double> h = cvsf.slice_gaps();
  double v = 0;
  for (std::size_t i = 0; i + 1 < cvsf.size(); ++i)
    v += 0.5 * (cvsf.contour(i).plane.area + cvsf.contour(i + 1).plane.area) * h[i];
  return v;
}

// ---- stage 3: the w count, the fewest whose solid meets the tolerance unfolded ----
struct CountChoice {
  std::array<int, 3> counts;
  BSplineSolid solid;
  std::string note;
};

using StackFit = std::function<BSplineSolid(const std::array<int, 3>&)>;

// The w counts tried, fewest first: from the degree's least (at least 4) up by a factor of 1.4,
// ending at the most the stack supports.
std::vector<int> w_counts_to_try(const ContourCvsf& cvsf, const std::array<int, 3>& degrees) {
  const int limit = cvsf.count_limits()[2];
  const int lo = std::min(std::max(degrees[2] + 1, 4), limit);
  std::vector<int> tries;
  for (double w = lo; static_cast<int>(w) < limit; w = std::ceil(w * 1.4))
    tries.push_back(static_cast<int>(w));
  tries.push_back(limit);
  return tries;
}

// One w count tried: its solid, the RMS distance of the contour points, the volume against the
// stack's (relative) and whether sampled det J finds no fold.
struct CountTry {
  int nw;
  double rms, dv;
  bool unfolded;
  BSplineSolid solid;
  // A count whose solid differs from the stack's volume by more than 0.5% has lost shape along w
  // (smoothed away a taper) even where the RMS distance is within the tolerance.
  bool meets(double tol) const { return rms <= tol && std::abs(dv) <= 0.005; }
};

CountTry try_count(const StackFit& fit, const std::array<int, 3>& counts,
                   const BoundaryFidelity& fidelity, std::size_t stride, double stack) {
  BSplineSolid sol = fit(counts);
  const double rms = fidelity(sol, stride)[1];
  // Counts are compared by sampled det J (8 points per span), cheap enough for every try; the
  // chosen solid is certified (and untangled if it folds) afterwards.
  const bool unfolded = jacobian_range(sol, 8).min > 0;
  const double dv = std::abs(volume(sol)) / stack - 1;
  return {counts[2], rms, dv, unfolded, std::move(sol)};
}

// The tries so far, the one picked once one is, and why (for the note) where a rule says.
struct CountSearch {
  std::vector<CountTry> done;
  std::optional<std::size_t> pick;
  std::string why;
  int meets_but_folds = 0;
};

// Whether the search ends after its last try, picking it or the one before where a rule does.
bool search_ends(CountSearch& s, double tolerance, const FitOptions& options,
                 const std::string& units) {
  const std::vector<CountTry>& done = s.done;
  if (done.back().meets(tolerance) && done.back().unfolded) {
    s.pick = done.size() - 1;
    return true;
  }
  // The RMS levels off above the tolerance (the outlines' own fit and the slices' spacing set
  // its floor): more layers buy under 5%, so the previous count is kept. On the anconeus mesh
  // 19 layers give RMS 0.150 mm and 40 give 0.143, both above a fifth of the mean edge.
  if (done.size() >= 2) {
    const CountTry &before = done[done.size() - 2], &now = done.back();
    if (!now.meets(tolerance) && before.unfolded && std::abs(before.dv) <= 0.005 &&
        now.rms > 0.95 * before.rms) {
      s.pick = done.size() - 2;
      s.why = std::string(options.tolerance ? "WARNING: " : "") + "the RMS levels off at " +
              fixed(before.rms, 3) + " " + units + ", above the tolerance (" +
              std::to_string(now.nw) + " layers give " + fixed(now.rms, 3) + "): kept " +
              std::to_string(before.nw);
      return true;
    }
  }
  // More layers follow the slices more closely and fold more readily: two folded tries that
  // meet the tolerance end the search.
  if (done.back().meets(tolerance) && ++s.meets_but_folds >= 2) return true;
  // Where every try so far folds and the RMS levels off above the tolerance, more layers only
  // give untangling more to move (see the last fallback in pick_fallback).
  return done.size() >= 2 && !done.back().meets(tolerance) &&
         std::none_of(done.begin(), done.end(), [](const CountTry& t) { return t.unfolded; }) &&
         done.back().rms > 0.95 * done[done.size() - 2].rms;
}

// The pick where the search ended without one.
void pick_fallback(CountSearch& s, double tolerance) {
  const std::vector<CountTry>& done = s.done;
  // The fewest that meet the tolerance, folded: the certificate and untangling follow, and
  // moving a few control points costs less fidelity than a count too coarse for the shape
  // (TotalSegmentator's label 87: 6 layers unfolded lost 1.7% of the volume, 9 met it folded).
  for (std::size_t k = 0; k < done.size() && !s.pick; ++k)
    if (done[k].meets(tolerance)) s.pick = k;
  if (s.pick) {
    s.why =
        "the fewest that meet the tolerance fold (sampled det J <= 0): kept, for the fold "
        "certificate and untangling that follow";
    return;
  }
  // No try meets the tolerance: the closest unfolded one, else the one closest to the
  // tolerance.
  for (std::size_t k = 0; k < done.size(); ++k)
    if (done[k].unfolded && (!s.pick || done[k].rms < done[*s.pick].rms)) s.pick = k;
  if (s.pick) {
    s.why =
        "WARNING: no count meets the tolerance (RMS and the stack's volume); kept the "
        "closest unfolded one";
    return;
  }
  // Every try folds and none meets the tolerance: the fewest layers within 5% of the best
  // RMS tried (the level-off rule in search_ends). The closest alone took the most layers: a
  // noisy 1,807-voxel blob got 22 where 6 are within 4% of them, and untangling its 3,520
  // control points took 28 s.
  double best = INFINITY;
  for (const CountTry& t : done) best = std::min(best, t.rms);
  s.pick = 0;
  while (0.95 * done[*s.pick].rms > best) ++*s.pick;
  s.why =
      "WARNING: every count tried folds (sampled det J <= 0); kept the fewest within 5% "
      "of the best RMS (the fold certificate and untangling follow)";
}

// The note on the counts chosen: the rule, every count tried and why the pick where a
// fallback made it.
std::string count_note(const std::array<int, 3>& counts, double tolerance,
                       const std::string& tolerance_what, const CountSearch& s,
                       const FitOptions& options, const std::string& units) {
  std::string tried;
  for (const CountTry& t : s.done)
    tried += (tried.empty() ? "" : ", ") + std::to_string(t.nw) + " (RMS " + fixed(t.rms, 3) +
             ", volume " + (t.dv >= 0 ? "+" : "") + fixed(100 * t.dv, 2) + "%" +
             (t.unfolded ? "" : ", folds") + ")";
  return "control points " + std::to_string(counts[0]) + " x " + std::to_string(counts[1]) + " x " +
         std::to_string(counts[2]) + " chosen for a tolerance of " + fixed(tolerance, 3) + " " +
         units + " RMS (" + tolerance_what + "; " + options.option_name("tolerance") +
         "): v the fewest whose resampled contours keep it, w the fewest "
         "whose solid keeps it, keeps the stack's trapezoid volume within 0.5% and has no "
         "sampled fold (det J at 8 points per span), of " +
         tried + (s.why.empty() ? "" : "; " + s.why) + "; override with " +
         options.option_name("control") + " or fit.control_points";
}

CountChoice choose_counts(const ContourCvsf& cvsf, const std::array<int, 3>& degrees,
                          double tolerance, const std::string& tolerance_what, const StackFit& fit,
                          const BoundaryFidelity& fidelity, std::size_t point_count,
                          const FitOptions& options, const std::string& units) {
  const std::array<int, 3> base = cvsf.default_counts(degrees);
  // 1 in `stride` of the points is enough to compare counts (at most ~1500 projections a try).
  const std::size_t stride = std::max<std::size_t>(1, point_count / 1500);
  const double stack = stack_volume(cvsf);
  CountSearch s;
  for (int nw : w_counts_to_try(cvsf, degrees)) {
    s.done.push_back(try_count(fit, {base[0], base[1], nw}, fidelity, stride, stack));
    if (search_ends(s, tolerance, options, units)) break;
  }
  if (!s.pick) pick_fallback(s, tolerance);
  CountChoice c;
  c.counts = {base[0], base[1], s.done[*s.pick].nw};
  c.solid = std::move(s.done[*s.pick].solid);
  c.note = count_note(c.counts, tolerance, tolerance_what, s, options, units);
  return c;
}

// Counts given by the file or the command line, checked against what the data supports.
void check_counts(const ContourStack& stack, const std::array<int, 3>& counts,
                  const std::array<int, 3>& degrees, const std::array<int, 3>& limits) {
  for (int d = 0; d < 3; ++d) {
    const int c = counts[d], p = degrees[d];
    if (c < p + 1)
      stack.shape.count_origin.fail(stack.file, d,
                                    std::to_string(c) + " control points in " + direction_name(d) +
                                        " cannot carry degree " + std::to_string(p) +
                                        " (need at least " + std::to_string(p + 1) + ")");
    if (c > limits[d])
      stack.shape.count_origin.fail(
          stack.file, d,
          std::to_string(c) + " control points in " + direction_name(d) +
              " are more than the data supports: at most " + std::to_string(limits[d]) +
              (d == 1 ? " (the most points on any contour)" : " (one per contour)"));
  }
}

// ---- the notes: every repair and choice ----
void repair_notes(const CheckedStack& checked, const std::string& units,
                  std::vector<std::string>& notes) {
  const auto& closed = checked.closed;
  const auto& dup = checked.duplicated;
  const int dup_total = checked.duplicates;
  if (!closed.empty())
    notes.push_back("dropped the closing point that repeats the first in " +
                    std::to_string(closed.size()) + " contour" + (closed.size() > 1 ? "s" : "") +
                    " (" + list(closed) + ")");
  if (!dup.empty())
    notes.push_back("dropped " + std::to_string(dup_total) + " repeated consecutive point" +
                    (dup_total > 1 ? "s" : "") + " in contour" + (dup.size() > 1 ? "s " : " ") +
                    list(dup));
  if (!checked.nonplanar.empty())
    notes.push_back(std::to_string(checked.nonplanar.size()) + " contour" +
                    (checked.nonplanar.size() > 1 ? "s are" : " is") + " not planar (up to " +
                    fixed(checked.worst_off_plane, 3) + " " + units + " off the best-fit plane: " +
                    list(checked.nonplanar) + "); areas and centroids are taken in that plane");
}

// Orientation, re-indexing and correspondence: how the contours were put in step.
void correspondence_notes(const ContourCvsf& cvsf, double scale, const FitOptions& options,
                          const std::string& units, std::vector<std::string>& notes) {
  const int n = static_cast<int>(cvsf.size());
  std::vector<int> reversed;
  for (int i = 0; i < n; ++i)
    if (cvsf.contour(i).reversed) reversed.push_back(i);
  if (!reversed.empty())
    notes.push_back("reversed " + std::to_string(reversed.size()) + " contour" +
                    (reversed.size() > 1 ? "s" : "") + " (" + list(reversed) +
                    ") to run counter-clockwise seen from the top like the others");
  {
    // A shift below half the contour's mean point spacing moves v = 0 less than the input's own
    // sampling resolves: not counted as re-indexed, though the continuous shift is applied.
    std::vector<int> moved;
    double largest = 0, largest_mm = 0;
    int largest_at = 0;
    std::vector<double> fractions;
    for (int i = 1; i < n; ++i) {
      const auto& c = cvsf.contour(i);
      const double f = std::abs(c.shift);
      if (f > 0.5 / static_cast<double>(c.points.size())) {
        moved.push_back(i);
        fractions.push_back(f);
        if (f > largest) largest = f, largest_at = i, largest_mm = f * c.curve.length() * scale;
      }
    }
    if (moved.empty()) {
      notes.push_back(
          "re-indexing: no contour needed a shift of v = 0 (all within half a point "
          "spacing of the first point)");
    } else {
      std::sort(fractions.begin(), fractions.end());
      notes.push_back("re-indexed " + std::to_string(moved.size()) + " of " +
                      std::to_string(n - 1) +
                      " contours to remove rotational twist (v = 0 moved by the cyclic shift that "
                      "minimises the distance to the contour below): median " +
                      fixed(100 * fractions[fractions.size() / 2], 1) + "%, largest " +
                      fixed(100 * largest, 1) + "% of the perimeter (contour " +
                      std::to_string(largest_at) + ", " + fixed(largest_mm, 2) + " " + units + ")");
    }
  }
  if (n > 1) {
    // The slide of corresponding points along the surface between neighbouring contours: what
    // shears the boundary (and folded crescents and sheets where it was large).
    std::vector<double> med, med_shift;
    double most = 0, most_shift = 0;
    int most_at = 1;
    for (int i = 1; i < n; ++i) {
      const auto& c = cvsf.contour(i);
      med.push_back(c.slide_median), med_shift.push_back(c.shift_slide_median);
      if (c.slide_max > most) most = c.slide_max, most_at = i;
      most_shift = std::max(most_shift, c.shift_slide_max);
    }
    std::sort(med.begin(), med.end());
    std::sort(med_shift.begin(), med_shift.end());
    const bool matched = cvsf.options().correspondence == ContourCorrespondence::Matched;
    notes.push_back(
        std::string("correspondence: ") +
        (matched ? "each contour's points matched to the one below's by the least-cost monotone "
                   "matching (distance and normals; "
                 : "equal arclength from the shifted v = 0 (") +
        options.option_name("correspondence") +
        "): corresponding points slide along the "
        "surface by " +
        fixed(med[med.size() / 2], 1) + " degrees (median over the contours), " + fixed(most, 1) +
        " at most (contour " + std::to_string(most_at) + ")" +
        (matched ? "; the shift alone: " + fixed(med_shift[med_shift.size() / 2], 1) + " and " +
                       fixed(most_shift, 1)
                 : std::string()));
  }
}

// The section maps, the curves along w and the outlines' fit.
void shape_notes(const ContourCvsf& cvsf, const ContourStack& stack, double scale, bool raised_u,
                 const FitOptions& options, std::vector<std::string>& notes) {
  const int n = static_cast<int>(cvsf.size());
  const ContourCvsfOptions& o = cvsf.options();
  std::vector<int> mapped;
  for (int i = 0; i < n; ++i)
    if (cvsf.section_maps_used()[i] == SectionMapKind::MeanValue) mapped.push_back(i);
  if (!mapped.empty())
    notes.push_back("section map: " + std::to_string(mapped.size()) + " of " + std::to_string(n) +
                    " contours (" + list(mapped) +
                    ") use a one-to-one mean-value map of the disk (u = 0 at its centre), " +
                    (o.section_map == SectionMapKind::Auto
                         ? "since they are not star-shaped about their centroid; the others the "
                           "radial map"
                         : "as " + options.option_name("section_map") + " asked") +
                    (raised_u ? "; degree 2 in u" : ""));
  else if (o.section_map == SectionMapKind::Auto)
    notes.push_back("section map: radial (every contour is star-shaped about its centroid)");
  if (o.smoothing > 0)
    notes.push_back("profile and axis curves are smoothing splines along w (smoothing " +
                    fixed(o.smoothing, 3) +
                    "): they pass near, not through, the contours; 0 interpolates them");
  else
    notes.push_back("profile and axis curves interpolate the contours (smoothing 0)");
  // How the outlines were fitted (least squares, not interpolation).
  int most = 0, least = std::numeric_limits<int>::max(), over = 0;
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const auto& c = cvsf.contour(i);
    most = std::max(most, c.fit_count), least = std::min(least, c.fit_count);
    worst = std::max(worst, c.fit_rms * scale);
    over += c.fit_rms > c.fit_tolerance * (1 + 1e-9);
  }
  notes.push_back(
      "contours fitted by closed least-squares splines (" + std::to_string(least) + " to " +
      std::to_string(most) + " control points), smoothed over half of " +
      (stack.outline_scale > 0
           ? stack.outline_what + " (" + fixed(stack.outline_scale, 3) + " " + stack.units + ")"
           : std::string("each contour's median edge")) +
      ": outline RMS up to " + fixed(worst, 3) + " " + stack.units +
      (over ? "; WARNING: " + std::to_string(over) +
                  " contours miss their outline tolerance at the most control "
                  "points they allow"
            : std::string()));
}

}  // namespace

FitResult fit_contour_stack(const ContourStack& stack, const FitOptions& options) {
  const auto fail_stack = [&](const std::string& why) {
    stack.fail_stack(why);
    throw DataError(stack.file, "", why);  // fail_stack throws; this keeps the compiler sure of it
  };
  std::array<int, 3> degrees = stack.shape.degrees;
  const int n = static_cast<int>(stack.contours.size());
  if (n < degrees[2] + 1)
    fail_stack(std::to_string(n) + " contours cannot carry degree " + std::to_string(degrees[2]) +
               " along w (need at least " + std::to_string(degrees[2] + 1) + ")");
  CheckedStack checked = check_stack(stack);
  // Contours far denser than the tolerance needs are resampled first (contour_resample.hpp); the
  // tolerance they were resampled for is then the fit's.
  const auto dense_tolerance = fit_tolerance(stack, options, median_contour_edge(checked.contours));
  const DenseResampling resampled =
      resample_dense_contours(checked.contours, dense_tolerance.first);
  const LocalFrame frame = local_frame(checked.contours);
  const double S = frame.scale;
  const auto [tolerance, tolerance_what] =
      resampled.empty() ? fit_tolerance(stack, options, frame.median_edge) : dense_tolerance;

  // ---- the CVSF and the degrees it needs ----
  ContourCvsfOptions cvsf_options;
  cvsf_options.profile_degree = degrees[2];
  cvsf_options.smoothing = stack.smoothing;
  cvsf_options.section_map = options.section_map;
  cvsf_options.correspondence = options.correspondence;
  cvsf_options.triangulate = [](const std::vector<Point2>& p) { return triangulate_section(p); };
  cvsf_options.outline_scale = stack.outline_scale / S;
  cvsf_options.tolerance = tolerance / S;
  std::optional<ContourCvsf> cvsf;
  try {
    cvsf.emplace(frame.contours, cvsf_options);
  } catch (const DataError&) {
    throw;
  } catch (const Error& e) {
    fail_stack(e.what());
  }
  // A mean-value map is not linear in u: degree 1 would need many more layers (measured in
  // tests/io_section_mesh.cpp), so u becomes quadratic unless the degrees were given.
  bool mapped = false;
  for (SectionMapKind k : cvsf->section_maps_used()) mapped |= k == SectionMapKind::MeanValue;
  const bool raised_u = mapped && degrees[0] < 2 && stack.shape.degree_origin.path.empty() &&
                        stack.shape.degree_origin.option.empty();
  if (raised_u) degrees[0] = 2;

  // ---- the counts: given and checked, or chosen from the tolerance ----
  const BoundaryFidelity fidelity(*cvsf, S);
  const StackFit fit = [&](const std::array<int, 3>& c) {
    try {
      return fit_solid(*cvsf, SolidShape{c, degrees}, options.sampling);
    } catch (const DataError&) {
      throw;
    } catch (const Error& e) {
      fail_stack(std::string("fitting the solid: ") + e.what());
    }
    return BSplineSolid{};
  };
  std::size_t point_count = 0;
  for (const auto& c : checked.contours) point_count += c.size();
  std::optional<CountChoice> chosen;
  if (!stack.shape.counts)
    chosen = choose_counts(*cvsf, degrees, tolerance, tolerance_what, fit, fidelity, point_count,
                           options, stack.units);
  const std::array<int, 3> counts = chosen ? chosen->counts : *stack.shape.counts;
  check_counts(stack, counts, degrees, cvsf->count_limits());
  const BSplineSolid local_solid = chosen ? std::move(chosen->solid) : fit(counts);

  FitResult result;
  // A contour stack's parameterisation is the paper's construction, not data: untangling may move
  // it (the boundary moves by a measured amount, said in the notes).
  result.untangle_policy.allowed = true;
  {
    std::vector<Point> world = local_solid.control_points();
    for (Point& x : world) x = frame.centre + S * x;
    result.solid = BSplineSolid(local_solid.knot_vectors(), std::move(world));
  }
  FitReport& report = result.report;
  report.units = stack.units;
  repair_notes(checked, stack.units, report.notes);
  if (!resampled.empty())
    report.notes.push_back(resampled.note(tolerance, tolerance_what, stack.units));
  correspondence_notes(*cvsf, S, options, stack.units, report.notes);
  shape_notes(*cvsf, stack, S, raised_u, options, report.notes);
  if (chosen) report.notes.push_back(chosen->note);

  // ---- fidelity: every kept contour point to the boundary u = 1 ----
  const auto [worst, rms] = fidelity(local_solid, 1);
  report.data_distance_what = "contour points to the boundary";
  report.data_distance_max = worst;
  report.data_distance_rms = rms;
  result.contours = std::move(checked.contours);
  return result;
}

}  // namespace bsolid::io::detail

namespace bsolid::io {

void write_contours_file(const std::filesystem::path& path,
                         const std::vector<std::vector<Point>>& contours, const std::string& units,
                         const std::string& name, const std::string& source) {
  nlohmann::json j = {{"type", "contours"}, {"units", units}};
  if (!name.empty()) j["name"] = name;
  if (!source.empty()) j["source"] = source;
  j["contours"] = nlohmann::json::array();
  for (const auto& c : contours) {
    nlohmann::json pts = nlohmann::json::array();
    for (const Point& p : c) pts.push_back({p.x, p.y, p.z});
    j["contours"].push_back({{"points", std::move(pts)}});
  }
  const std::string text = j.dump() + "\n";
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    f.close();
    if (!f) throw Error("cannot write " + tmp.string());
  });
}

}  // namespace bsolid::io
