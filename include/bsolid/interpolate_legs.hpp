#pragma once
// Open curve interpolation with end legs (The NURBS Book, Sect. 9.2.2): the profile CVSF's axial
// curve leaving an attachment along the bone's normal (issue 29). Kept apart from
// interpolate.hpp, which every fitting path includes, since only the profile CVSF needs it.
#include <bsolid/interpolate.hpp>

#include <optional>
#include <string>
#include <vector>

namespace bsolid {

/// The open B-spline curve of degree p through `points` (in order) that leaves its first point
/// along `start_leg` and arrives at its last along -`end_leg` (The NURBS Book, Sect. 9.2.2, with
/// the end derivatives given as legs): its second control point is points.front() + start_leg and
/// its second-to-last points.back() + end_leg, so the leg's length bounds how far the curve runs
/// along it before turning to the next point. A missing leg leaves that end free, as
/// interpolate_curve does. Knots average the parameters with each legged end's parameter taken
/// twice (Eq. 9.22), which keeps the collocation system well posed. Needs degree >= 2 where there
/// is a leg (a line cannot bend after it) and at least degree + 1 points and legs together.
inline BSplineCurve interpolate_curve_with_legs(
    const std::vector<Point>& points, int degree, const std::optional<Vector>& start_leg,
    const std::optional<Vector>& end_leg, Parameterization kind = Parameterization::ChordLength) {
  if (!start_leg && !end_leg) return interpolate_curve(points, degree, false, kind);
  const int m = static_cast<int>(points.size());
  const int c = m + (start_leg ? 1 : 0) + (end_leg ? 1 : 0);  // control points
  const int p = degree;
  if (p < 2 || m < 2 || c < p + 1)
    throw Error("interpolation with end legs: degree " + std::to_string(p) +
                " needs degree >= 2 and at least " + std::to_string(p + 1) +
                " points and legs, got " + std::to_string(c));
  const std::vector<double> s = detail::curve_parameters(points, false, kind);
  std::vector<double> doubled;  // the parameters with each legged end counted twice
  doubled.reserve(c);
  if (start_leg) doubled.push_back(0.0);
  doubled.insert(doubled.end(), s.begin(), s.end());
  if (end_leg) doubled.push_back(1.0);
  KnotVector kv;
  kv.degree = p;
  kv.knots.assign(c + p + 1, 0.0);
  for (int j = 1; j <= c - 1 - p; ++j) {
    double acc = 0;
    for (int i = j; i < j + p; ++i) acc += doubled[i];
    kv.knots[j + p] = acc / p;
  }
  for (int i = c; i <= c + p; ++i) kv.knots[i] = 1.0;
  validate_knots(kv);
  const std::span<const double> t(kv.knots);
  std::vector<EnvelopeLU::Entry> entries;
  std::vector<Point> rhs(c);
  int row = 0;
  const auto collocate = [&](double u, const Point& q) {
    const int sp = find_span(t, p, u);
    double N[kMaxDegree + 1];
    basis_functions(sp, u, p, t, N);
    for (int k = 0; k <= p; ++k)
      if (N[k] != 0) entries.push_back({row, sp - p + k, N[k]});
    rhs[row++] = q;
  };
  // A leg row: control `next` minus control `end` is the leg (its diagonal is +1 at `row`).
  const auto leg = [&](int end, const Vector& l) {
    entries.push_back({row, row, 1.0});
    entries.push_back({row, end, -1.0});
    rhs[row++] = Point(l);
  };
  collocate(0.0, points.front());
  if (start_leg) leg(0, *start_leg);
  for (int j = 1; j + 1 < m; ++j) collocate(s[j], points[j]);
  if (end_leg) leg(c - 1, *end_leg);
  collocate(1.0, points.back());
  detail::solve_points(c, entries, rhs, "curve interpolation with end legs");
  return BSplineCurve(std::move(kv), std::move(rhs));
}

}  // namespace bsolid
