#pragma once
// Curve interpolation through points (The NURBS Book, Sect. 9.2.1), open or closed, any degree.
//
// Open: parameters by chord length or centripetal spacing, knots by averaging (Eq. 9.8).
// Closed: the same parameters around the loop; periodic knots at the parameters (odd degree) or at
// their midpoints (even degree), which keeps the cyclic collocation system well posed.
#include <bsolid/curve.hpp>
#include <bsolid/envelope_lu.hpp>

#include <string>
#include <vector>

namespace bsolid {

enum class Parameterization { ChordLength, Centripetal, Uniform };

namespace detail {
// Normalised cumulative parameters of the points (closed: around the loop, period 1).
inline std::vector<double> curve_parameters(const std::vector<Point>& P, bool closed,
                                            Parameterization kind) {
  const int m = static_cast<int>(P.size());
  const int segs = closed ? m : m - 1;
  std::vector<double> d(segs);
  double total = 0;
  for (int j = 0; j < segs; ++j) {
    const double len = glm::length(P[(j + 1) % m] - P[j]);
    d[j] = kind == Parameterization::ChordLength   ? len
           : kind == Parameterization::Centripetal ? std::sqrt(len)
                                                   : 1.0;
    if (!(d[j] > 0))
      throw Error("interpolation: points " + std::to_string(j) + " and " +
                  std::to_string((j + 1) % m) + " coincide");
    total += d[j];
  }
  std::vector<double> s(closed ? m : m);
  s[0] = 0;
  for (int j = 1; j < m; ++j) s[j] = s[j - 1] + d[j - 1] / total;
  if (!closed) s[m - 1] = 1.0;
  return s;
}

// Solves the collocation system for control points in place.
inline void solve_points(int m, const std::vector<EnvelopeLU::Entry>& entries,
                         std::vector<Point>& rhs, const std::string& what) {
  const EnvelopeLU lu(m, entries, what);
  lu.solve_in_place(&rhs[0].x, 3, 3);
}
}  // namespace detail

/// The B-spline curve of degree p through `points` (in order) at the chosen parameters.
/// A closed curve takes the points as one loop (do not repeat the first point at the end).
/// Throws Error when there are too few points for the degree or two consecutive points coincide.
inline BSplineCurve interpolate_curve(const std::vector<Point>& points, int degree, bool closed,
                                      Parameterization kind = Parameterization::ChordLength) {
  const int m = static_cast<int>(points.size());
  const int p = degree;
  if (p < 1 || m < p + 1)
    throw Error("interpolation: degree " + std::to_string(p) + " needs at least " +
                std::to_string(p + 1) + " points, got " + std::to_string(m));
  const std::vector<double> s = detail::curve_parameters(points, closed, kind);
  std::vector<EnvelopeLU::Entry> entries;
  entries.reserve(static_cast<std::size_t>(m) * (p + 1));
  std::vector<Point> ctrl(points.size());
  KnotVector kv;
  if (!closed) {
    kv.degree = p;
    kv.knots.assign(m + p + 1, 0.0);
    for (int j = 1; j <= m - 1 - p; ++j) {
      double acc = 0;
      for (int i = j; i < j + p; ++i) acc += s[i];
      kv.knots[j + p] = acc / p;
    }
    for (int i = m; i <= m + p; ++i) kv.knots[i] = 1.0;
    validate_knots(kv);
  } else {
    std::vector<double> breaks(m);
    for (int j = 0; j < m; ++j)
      breaks[j] = (p % 2 == 1) ? s[j] : 0.5 * (s[j] + (j + 1 < m ? s[j + 1] : 1.0));
    kv = periodic_knots(breaks, 1.0, p);
  }
  const std::span<const double> t(kv.knots);
  const auto wrap = [&](double u) {
    return closed ? kv.lower() + (u - kv.lower() - std::floor(u - kv.lower())) : u;
  };
  const int shift = closed ? periodic_column_shift(kv, wrap(s[0])) : 0;
  for (int r = 0; r < m; ++r) ctrl[(r + shift) % m] = points[r];
  for (int r = 0; r < m; ++r) {
    const double u = wrap(s[r]);
    const int sp = find_span(t, p, u);
    double N[kMaxDegree + 1];
    basis_functions(sp, u, p, t, N);
    for (int q = 0; q <= p; ++q) {
      // Wrapped basis functions share a control point; rows shifted to put peaks on the diagonal.
      entries.push_back({(r + shift) % m, (sp - p + q) % m, N[q]});
    }
  }
  detail::solve_points(m, entries, ctrl,
                       closed ? "closed curve interpolation" : "curve interpolation");
  if (closed) return BSplineCurve::from_distinct(std::move(kv), std::move(ctrl));
  return BSplineCurve(std::move(kv), std::move(ctrl));
}

}  // namespace bsolid
