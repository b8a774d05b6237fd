#pragma once
// Point inversion: the material coordinates (u, v, w) of a spatial point x in a solid, i.e. the
// solution of x(u, v, w) = x, the inverse of Eq. 1. Nesting (Sect. 7) needs it: a model embedded in
// an enveloping solid is stored by the material coordinates of its points.
//
// A coarse grid of samples gives the starting points (the nearest few samples to x), then a
// bounded Gauss-Newton iteration with Levenberg damping solves min |x(u) - x|^2 with the solid's
// exact first derivatives: open directions are bounded to their domain (a coordinate at its bound
// whose step points outwards is held there), closed directions wrap. A point outside the solid
// ends on the boundary at a local minimum of the distance with a residual above the tolerance, and
// is reported as outside. io/invert.hpp solves the same problem with Ceres.
//
// Beside it, the closest point on a solid's side face u = 1 (closest_boundary_point), the distance
// the contour and profile plug-ins measure a fit's fidelity by.
#include <bsolid/detail/parallel.hpp>
#include <bsolid/solid.hpp>
#include <bsolid/types.hpp>

#include <glm/mat3x3.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace bsolid {

struct InversionOptions {
  /// Coarse grid samples per knot span in each direction (plus the far end of an open direction).
  int samples_per_span = 3;
  /// Starting points: the nearest grid samples to the target, each refined; the best wins.
  int starts = 3;
  int max_iterations = 50;
  /// A point is inside when |x(u) - x| <= tolerance, in model units; <= 0 means 1e-9 model sizes.
  double tolerance = 0;
};

/// The result of inverting one spatial point.
struct MaterialPoint {
  MaterialCoords material;  ///< (u, v, w) in the solid's domain (parameter units)
  double residual = 0;      ///< |x(material) - target|, model units
  bool inside = false;      ///< residual <= the tolerance
  int iterations = 0;       ///< Gauss-Newton steps of the winning start
};

/// The coarse grid of samples that seeds the iteration, built once per solid.
class InversionGrid {
 public:
  InversionGrid() = default;
  InversionGrid(const BSplineSolid& solid, int samples_per_span) {
    for (int d = 0; d < 3; ++d) {
      const KnotVector& kv = solid.knots(d);
      for (int s = kv.degree; s < kv.size(); ++s) {
        const double a = kv.knots[s], b = kv.knots[s + 1];
        if (!(b > a)) continue;
        for (int i = 0; i < samples_per_span; ++i)
          params_[d].push_back(a + (b - a) * i / samples_per_span);
      }
      if (!kv.periodic) params_[d].push_back(kv.upper());
    }
    x_ = evaluate_grid(solid, params_[0], params_[1], params_[2]).x;
    eps_ = 1e-12 * solid.model_size();
    build_buckets();
  }

  /// The material coordinates of the `k` samples nearest to p, nearest first; samples at one
  /// position (a collapsed axis or face: every v of u = 0) count once, so that the starts differ
  /// in space. The answer is that of scanning every sample in index order (consider), found
  /// by scanning only the buckets within a radius that doubles until the answer lies well inside.
  std::vector<MaterialCoords> nearest(const Point& p, int k) const {
    const std::size_t kk = static_cast<std::size_t>(std::max(k, 1));
    std::vector<std::pair<double, std::size_t>> best;
    if (!buckets_.empty() && std::isfinite(p.x + p.y + p.z)) {
      std::vector<std::uint32_t> near;
      for (double radius = cell_;; radius *= 2) {
        std::array<int, 3> lo, hi;
        bool covers_all = true;
        for (int d = 0; d < 3; ++d) {
          lo[d] = cell_index(p[d] - radius, d);
          hi[d] = cell_index(p[d] + radius, d);
          covers_all = covers_all && lo[d] == 0 && hi[d] == cells_[d] - 1;
        }
        if (covers_all) break;
        near.clear();
        for (int c = lo[2]; c <= hi[2]; ++c)
          for (int b = lo[1]; b <= hi[1]; ++b)
            for (int a = lo[0]; a <= hi[0]; ++a) {
              const std::size_t cell = (std::size_t(c) * cells_[1] + b) * cells_[0] + a;
              for (std::uint32_t i = buckets_[cell]; i < buckets_[cell + 1]; ++i) {
                const Vector d = x_[order_[i]] - p;
                if (glm::dot(d, d) < radius * radius) near.push_back(order_[i]);
              }
            }
        std::sort(near.begin(), near.end());  // the full scan's order
        best.clear();
        for (std::uint32_t n : near) consider(p, kk, n, best);
        // A sample beyond the radius can neither displace these nor, over 2 eps_ away, hide one
        // (coincident samples come in clusters far narrower than eps_): the full scan keeps them.
        if (best.size() == kk && std::sqrt(best.back().first) + 4 * eps_ < radius)
          return coords(best);
      }
      best.clear();
    }
    for (std::size_t n = 0; n < x_.size(); ++n) consider(p, kk, n, best);
    return coords(best);
  }

  std::size_t size() const { return x_.size(); }

 private:
  // One step of the scan: sample n enters `best` (the kk nearest so far, as (distance^2,
  // sample), sorted) unless it is farther than all of them or at the position of one of them.
  void consider(const Point& p, std::size_t kk, std::size_t n,
                std::vector<std::pair<double, std::size_t>>& best) const {
    const Vector d = x_[n] - p;
    const double d2 = glm::dot(d, d);
    if (best.size() == kk && d2 >= best.back().first) return;
    for (const auto& b : best)
      if (glm::length(x_[b.second] - x_[n]) <= eps_) return;
    best.insert(std::upper_bound(best.begin(), best.end(), std::make_pair(d2, n)), {d2, n});
    if (best.size() > kk) best.pop_back();
  }

  std::vector<MaterialCoords> coords(
      const std::vector<std::pair<double, std::size_t>>& best) const {
    std::vector<MaterialCoords> out;
    const std::size_t nu = params_[0].size(), nv = params_[1].size();
    for (const auto& [d2, n] : best)
      out.push_back(
          MaterialCoords(params_[0][n % nu], params_[1][(n / nu) % nv], params_[2][n / (nu * nv)]));
    return out;
  }

  int cell_index(double x, int d) const {
    const double c = std::floor((x - origin_[d]) / cell_);
    return c < 0 ? 0 : c >= cells_[d] - 1 ? cells_[d] - 1 : int(c);
  }

  // Cubic buckets of about 8 samples over the samples' bounding box, the samples sorted by
  // bucket; none (every query scans all) for few samples, or a flat or non-finite box.
  void build_buckets() {
    if (x_.size() < 4096 || x_.size() >= UINT32_MAX) return;
    Point lo(INFINITY), hi(-INFINITY);
    for (const Point& x : x_) lo = glm::min(lo, x), hi = glm::max(hi, x);
    const Vector extent = hi - lo;
    const double largest = std::max({extent.x, extent.y, extent.z});
    if (!std::isfinite(largest) || !(largest > 0)) return;
    double volume = 1;
    for (int d = 0; d < 3; ++d) volume *= std::max(extent[d], 1e-3 * largest);
    cell_ = std::cbrt(volume * 8 / double(x_.size()));
    double total = 1;
    for (int d = 0; d < 3; ++d) total *= std::floor(extent[d] / cell_) + 1;
    if (!(total <= double(x_.size()))) return;
    for (int d = 0; d < 3; ++d) cells_[d] = int(std::floor(extent[d] / cell_)) + 1;
    origin_ = lo;
    const auto cell_of = [&](const Point& x) {
      return (std::size_t(cell_index(x[2], 2)) * cells_[1] + cell_index(x[1], 1)) * cells_[0] +
             cell_index(x[0], 0);
    };
    buckets_.assign(static_cast<std::size_t>(total) + 1, 0);
    for (const Point& x : x_) ++buckets_[cell_of(x) + 1];
    for (std::size_t c = 0; c + 1 < buckets_.size(); ++c) buckets_[c + 1] += buckets_[c];
    order_.resize(x_.size());
    std::vector<std::uint32_t> fill(buckets_.begin(), buckets_.end() - 1);
    for (std::size_t n = 0; n < x_.size(); ++n) order_[fill[cell_of(x_[n])]++] = std::uint32_t(n);
  }

  std::array<std::vector<double>, 3> params_;
  std::vector<Point> x_;
  double eps_ = 0;
  // The buckets (none: scan every sample): samples order_[buckets_[c] .. buckets_[c + 1]) lie in
  // bucket c (x fastest), cubes of edge cell_ from origin_.
  std::vector<std::uint32_t> buckets_, order_;
  std::array<int, 3> cells_{1, 1, 1};
  double cell_ = 0;
  Point origin_{0.0};
};

/// The tolerance `options` asks for on `solid` (model units).
inline double inversion_tolerance(const BSplineSolid& solid, const InversionOptions& options) {
  return options.tolerance > 0 ? options.tolerance : 1e-9 * solid.model_size();
}

/// Refines one start by bounded Gauss-Newton with Levenberg damping (see the file comment).
inline MaterialPoint refine_material_point(const BSplineSolid& solid, const Point& target,
                                           const MaterialCoords& start, int max_iterations) {
  const double size = std::max(solid.model_size(), std::numeric_limits<double>::min());
  glm::dvec3 u = start.as_vec();  // (u, v, w) as a vector: the steps are vector arithmetic
  for (int d = 0; d < 3; ++d) u[d] = solid.to_domain(d, u[d]);
  SolidDerivatives D = solid.derivatives(u.x, u.y, u.z);
  double r2 = glm::dot(D.x - target, D.x - target);
  double lambda = 1e-12;  // relative to the largest diagonal of J^T J
  MaterialPoint out{MaterialCoords(u), std::sqrt(r2), false, 0};
  for (int it = 0; it < max_iterations; ++it) {
    out.iterations = it + 1;
    if (std::sqrt(r2) <= 1e-15 * size) break;
    const glm::dmat3 J(D.xu, D.xv, D.xw);  // columns
    const Vector r = D.x - target;
    const glm::dmat3 JtJ = glm::transpose(J) * J;
    const Vector g = glm::transpose(J) * r;  // gradient of |r|^2 / 2
    // A coordinate on an open bound whose descent direction leaves the domain is held there.
    bool fixed[3];
    for (int d = 0; d < 3; ++d) {
      const KnotVector& kv = solid.knots(d);
      fixed[d] =
          !kv.periodic && ((u[d] <= kv.lower() && g[d] > 0) || (u[d] >= kv.upper() && g[d] < 0));
    }
    double diag = 0;
    for (int d = 0; d < 3; ++d) diag = std::max(diag, JtJ[d][d]);
    if (!(diag > 0)) break;
    bool improved = false;
    for (int tries = 0; tries < 30 && !improved; ++tries) {
      glm::dmat3 A = JtJ;
      Vector b = -g;
      for (int d = 0; d < 3; ++d) {
        A[d][d] += lambda * diag;
        if (fixed[d]) {
          for (int e = 0; e < 3; ++e) A[d][e] = A[e][d] = 0;
          A[d][d] = 1, b[d] = 0;
        }
      }
      if (!(std::abs(glm::determinant(A)) > 0)) {
        lambda *= 10;
        continue;
      }
      const Vector step = glm::inverse(A) * b;
      glm::dvec3 trial = u + step;
      for (int d = 0; d < 3; ++d) trial[d] = solid.to_domain(d, trial[d]);
      const SolidDerivatives T = solid.derivatives(trial.x, trial.y, trial.z);
      const double t2 = glm::dot(T.x - target, T.x - target);
      if (t2 <= r2) {
        // Converged when the step no longer moves the parameters (to rounding).
        const bool tiny = glm::length(step) <= 1e-15;
        improved = true;
        u = trial, D = T;
        // No progress at a near-Newton step: the minimum (inside, or on the boundary outside).
        const bool stalled = t2 >= r2 * (1 - 1e-14) && lambda <= 1e-9;
        r2 = t2;
        lambda = std::max(lambda / 10, 1e-15);
        if (tiny || stalled) it = max_iterations;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  out.material = MaterialCoords(u);
  out.residual = std::sqrt(r2);
  return out;
}

/// The starting points of round `round` (0, 1, 2) for x: the nearest `starts` samples; then the
/// next 3 `starts`; then, for the nearest `starts` samples, the same u and w a quarter of the way
/// into the domain's first span in u, at 8 values of v: a point near a collapsed axis (u = 0 of
/// a contour solid, where x_v = 0 and no step can turn v) is reached from the side it lies on.
inline std::vector<MaterialCoords> inversion_starts(const BSplineSolid& solid,
                                                    const InversionGrid& grid, const Point& x,
                                                    int starts, int round) {
  if (round == 0) return grid.nearest(x, starts);
  if (round == 1) {
    std::vector<MaterialCoords> s = grid.nearest(x, 4 * starts);
    s.erase(s.begin(),
            s.begin() + std::min<std::ptrdiff_t>(starts, static_cast<std::ptrdiff_t>(s.size())));
    return s;
  }
  const KnotVector& ku = solid.knots(0);
  const KnotVector& kv = solid.knots(1);
  double first = ku.upper();
  for (int i = ku.degree; i < ku.size(); ++i)
    if (ku.knots[i + 1] > ku.knots[i]) {
      first = ku.knots[i + 1];
      break;
    }
  std::vector<MaterialCoords> s;
  for (const MaterialCoords& p : grid.nearest(x, starts))
    for (int j = 0; j < 8; ++j) {
      const double u = p.u <= ku.lower() ? ku.lower() + 0.25 * (first - ku.lower()) : p.u;
      s.push_back(MaterialCoords(u, kv.lower() + kv.period() * j / 8, p.w));
    }
  return s;
}

/// The search around a local solver: refine(start) -> MaterialPoint from each of the grid's
/// nearest samples, round by round while the point is not found inside (inversion_starts); the
/// best wins. Shared by invert_point and the Ceres adapter (io/invert.hpp).
template <class Refine>
MaterialPoint invert_point_using(const BSplineSolid& solid, const InversionGrid& grid,
                                 const Point& x, const InversionOptions& options, Refine&& refine) {
  MaterialPoint best;
  best.residual = INFINITY;
  const double tol = inversion_tolerance(solid, options);
  for (int round = 0; round < 3 && !(best.residual <= tol); ++round)
    for (const MaterialCoords& start : inversion_starts(solid, grid, x, options.starts, round)) {
      const MaterialPoint m = refine(start);
      if (m.residual < best.residual) best = m;
      if (best.residual <= 1e-15 * solid.model_size()) break;
    }
  best.inside = best.residual <= tol;
  return best;
}

/// Material coordinates of one point, starting from the grid's nearest samples (and, for a point
/// not found inside, from more: inversion_starts).
inline MaterialPoint invert_point(const BSplineSolid& solid, const InversionGrid& grid,
                                  const Point& x, const InversionOptions& options = {}) {
  return invert_point_using(solid, grid, x, options, [&](const MaterialCoords& start) {
    return refine_material_point(solid, x, start, options.max_iterations);
  });
}

inline MaterialPoint invert_point(const BSplineSolid& solid, const Point& x,
                                  const InversionOptions& options = {}) {
  return invert_point(solid, InversionGrid(solid, options.samples_per_span), x, options);
}

/// Material coordinates of many points, in parallel, one grid for all.
inline std::vector<MaterialPoint> invert_points(const BSplineSolid& solid,
                                                std::span<const Point> points,
                                                const InversionOptions& options = {}) {
  const InversionGrid grid(solid, options.samples_per_span);
  std::vector<MaterialPoint> out(points.size());
  detail::parallel_for(static_cast<std::ptrdiff_t>(points.size()), 64,
                       [&](std::ptrdiff_t b, std::ptrdiff_t e) {
                         for (std::ptrdiff_t i = b; i < e; ++i)
                           out[i] = invert_point(solid, grid, points[i], options);
                       });
  return out;
}

/// Closest point on the face u = 1 of a solid (v closed, w clamped to [0, 1]) to p: damped
/// Gauss-Newton (Levenberg-Marquardt) on (v, w) from (v0, w0), so the local minimum near that
/// start.
struct BoundaryPoint {
  double v = 0, w = 0;
  Point x{0.0};
  double distance = 0;
};

inline BoundaryPoint closest_boundary_point(const BSplineSolid& s, const Point& p, double v0,
                                            double w0) {
  double v = v0, w = std::clamp(w0, 0.0, 1.0);
  SolidDerivatives d = s.derivatives(1.0, v, w);
  double f = glm::dot(d.x - p, d.x - p), mu = 1e-3;
  for (int it = 0; it < 100; ++it) {
    const Vector r = d.x - p;
    const double a = glm::dot(d.xv, d.xv), b = glm::dot(d.xv, d.xw), c = glm::dot(d.xw, d.xw);
    const double gv = glm::dot(d.xv, r), gw = glm::dot(d.xw, r);
    bool moved = false;
    for (int tries = 0; tries < 30; ++tries) {
      const double A = a * (1 + mu), C = c * (1 + mu), det = A * C - b * b;
      if (!(det > 0)) {
        mu *= 4;
        continue;
      }
      double dv = -(C * gv - b * gw) / det, dw = -(A * gw - b * gv) / det;
      // At a bound of w, a step that pushes out moves along v alone.
      if ((w <= 0 && dw < 0) || (w >= 1 && dw > 0)) dw = 0, dv = -gv / A;
      const double nv = v + dv, nw = std::clamp(w + dw, 0.0, 1.0);
      const SolidDerivatives e = s.derivatives(1.0, nv, nw);
      const double g = glm::dot(e.x - p, e.x - p);
      if (g <= f) {
        const double step = std::abs(nv - v) + std::abs(nw - w);
        v = nv, w = nw, d = e, mu = std::max(mu / 3, 1e-12);
        moved = step > 1e-13;
        f = g;
        break;
      }
      mu *= 4;
    }
    if (!moved) break;
  }
  BoundaryPoint out;
  out.v = v - std::floor(v);
  out.w = w;
  out.x = d.x;
  out.distance = std::sqrt(f);
  return out;
}

}  // namespace bsolid
