#pragma once
// Knot vectors (The NURBS Book, Sect. 2.2): clamped uniform, clamped user-given, periodic.
//
// A KnotVector of degree p holds m + 1 knots t_0 <= ... <= t_m and defines n = m - p basis
// functions. The domain is [t_p, t_n]. A periodic (closed) knot vector has `distinct() = n - p`
// control points of its own; the last p control points repeat the first p, so a plain de Boor
// evaluator reads it as is.
#include <bsolid/errors.hpp>

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

namespace bsolid {

struct KnotVector {
  int degree = 1;
  std::vector<double> knots;
  bool periodic = false;

  /// Number of basis functions n (= stored control points in this direction, wrapped ones
  /// included).
  int size() const { return static_cast<int>(knots.size()) - degree - 1; }
  /// Number of distinct control points: n, or n - p for a periodic vector.
  int distinct() const { return size() - (periodic ? degree : 0); }
  double lower() const { return knots[degree]; }
  double upper() const { return knots[size()]; }
  double period() const { return upper() - lower(); }
};

namespace detail {
inline std::string knot_context(int degree, std::size_t count) {
  return "knot vector of degree " + std::to_string(degree) + " with " + std::to_string(count) +
         " knots";
}
}  // namespace detail

/// Throws InvalidKnots unless `t` is a knot vector of degree p: p >= 1, at least 2p + 2 knots,
/// non-decreasing, no multiplicity above p + 1, and a non-empty domain [t_p, t_n]. A periodic
/// vector must also repeat its spacing: t_{i+n-p} - t_i equals the period for the p knots at each
/// end.
inline void validate_knots(const KnotVector& kv) {
  const auto& t = kv.knots;
  const int p = kv.degree;
  const auto ctx = [&] { return detail::knot_context(p, t.size()) + ": "; };
  if (p < 1) throw InvalidKnots("degree " + std::to_string(p) + " is below 1");
  if (t.size() < static_cast<std::size_t>(2 * p + 2))
    throw InvalidKnots(ctx() + "too few knots (need at least " + std::to_string(2 * p + 2) + ")");
  int mult = 1;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]))
      throw InvalidKnots(ctx() + "knot " + std::to_string(i) + " is not finite");
    if (i == 0) continue;
    if (t[i] < t[i - 1])
      throw InvalidKnots(ctx() + "knots decrease at index " + std::to_string(i) + " (" +
                         std::to_string(t[i - 1]) + " > " + std::to_string(t[i]) + ")");
    mult = t[i] == t[i - 1] ? mult + 1 : 1;
    if (mult > p + 1)
      throw InvalidKnots(ctx() + "knot " + std::to_string(t[i]) + " at index " + std::to_string(i) +
                         " has multiplicity " + std::to_string(mult) + ", above degree + 1");
  }
  if (!(kv.upper() > kv.lower())) throw InvalidKnots(ctx() + "empty domain [t_p, t_n]");
  if (kv.periodic) {
    const int n = kv.size(), m = n - p;
    if (m < p + 1)
      throw InvalidKnots(ctx() +
                         "a periodic vector needs at least degree + 1 distinct control points");
    const double T = kv.period(), tol = 1e-12 * (std::abs(T) + std::abs(kv.lower()));
    for (int i = 0; i < 2 * p + 1; ++i)
      if (std::abs(t[i + m] - t[i] - T) > tol)
        throw InvalidKnots(ctx() + "periodic knots do not repeat the period at index " +
                           std::to_string(i));
  }
}

/// Clamped uniform knots on [0, 1] for `count` control points of degree p (count >= p + 1).
inline KnotVector clamped_uniform_knots(int count, int degree) {
  if (degree < 1 || count < degree + 1)
    throw InvalidKnots("clamped knots of degree " + std::to_string(degree) + " need at least " +
                       std::to_string(degree + 1) + " control points, got " +
                       std::to_string(count));
  KnotVector kv{degree, std::vector<double>(count + degree + 1), false};
  const int spans = count - degree;
  for (int i = 0; i < count + degree + 1; ++i) {
    const int k = std::clamp(i - degree, 0, spans);
    kv.knots[i] = static_cast<double>(k) / spans;
  }
  return kv;
}

/// Clamped knots from the full user-given vector (first and last p + 1 knots equal); validated.
inline KnotVector clamped_knots(std::vector<double> knots, int degree) {
  KnotVector kv{degree, std::move(knots), false};
  validate_knots(kv);
  const auto& t = kv.knots;
  const int n = kv.size();
  for (int i = 0; i < degree; ++i)
    if (t[i] != t[degree] || t[n + 1 + i] != t[n])
      throw InvalidKnots(detail::knot_context(degree, t.size()) +
                         ": not clamped (the first and last degree + 1 knots must be equal)");
  return kv;
}

/// Periodic knots from one period of breakpoints b_0 < ... < b_{m-1} (and b_m = b_0 + period):
/// m distinct control points, domain [b_0, b_0 + period], p knots of periodic extension per end.
inline KnotVector periodic_knots(std::span<const double> breaks, double period, int degree) {
  const int m = static_cast<int>(breaks.size());
  if (degree < 1 || m < degree + 1)
    throw InvalidKnots("periodic knots of degree " + std::to_string(degree) + " need at least " +
                       std::to_string(degree + 1) + " distinct control points, got " +
                       std::to_string(m));
  KnotVector kv{degree, std::vector<double>(m + 2 * degree + 1), true};
  for (int i = 0; i < m + 2 * degree + 1; ++i) {
    const int j = i - degree;  // index into breaks, extended periodically
    const int q = (j >= 0) ? j / m : -((-j + m - 1) / m);  // floor(j / m)
    kv.knots[i] = breaks[j - q * m] + q * period;
  }
  validate_knots(kv);
  return kv;
}

/// Uniform periodic knots t_i = (i - p) / count: `count` distinct control points, domain [0, 1].
inline KnotVector periodic_uniform_knots(int count, int degree) {
  if (degree < 1 || count < degree + 1)
    throw InvalidKnots("periodic knots of degree " + std::to_string(degree) + " need at least " +
                       std::to_string(degree + 1) + " distinct control points, got " +
                       std::to_string(count));
  KnotVector kv{degree, std::vector<double>(count + 2 * degree + 1), true};
  for (int i = 0; i < count + 2 * degree + 1; ++i)
    kv.knots[i] = static_cast<double>(i - degree) / count;
  return kv;
}

}  // namespace bsolid
