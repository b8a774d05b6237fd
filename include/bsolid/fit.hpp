#pragma once
// Fitting a solid to spatial points (Eq. 2): x = B(u_max) q.
//
// Material coordinates u_max are where each basis function peaks. On a tensor grid of samples
// B = Bu (x) Bv (x) Bw, so the solve is three sets of 1-D solves with one factored collocation
// matrix per direction (banded; cyclic banded for a closed direction): O(N p) for N control points.
// Arbitrary material coordinates go through a sparse B instead: fit_scattered.hpp (kept apart so
// that this header includes no Eigen).
#include <bsolid/cvsf.hpp>
#include <bsolid/detail/parallel.hpp>
#include <bsolid/envelope_lu.hpp>
#include <bsolid/errors.hpp>
#include <bsolid/solid.hpp>

#include <glm/common.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace bsolid {

/// The complete description of a tensor fit (TensorFit, fit_knots, fit_scattered): distinct
/// control points, degree and closed flag per direction. fit_solid takes a SolidShape instead,
/// because there closedness is a property of the data (the CVSF's closed()), which a FitSpec
/// given alongside could contradict; fit_spec(shape, closed) joins the two.
struct FitSpec {
  std::array<int, 3> counts{4, 8, 4};  ///< distinct control points (BSplineSolid::distinct)
  std::array<int, 3> degrees{1, 2, 2};
  Axes3 closed{false, true, false};
};

/// Counts and degrees of the solid to fit to a CVSF: a FitSpec without `closed`, which fit_solid
/// reads from the CVSF (closedness is a property of the data, so the call cannot contradict it).
struct SolidShape {
  std::array<int, 3> counts{4, 8, 4};  ///< distinct control points (BSplineSolid::distinct)
  std::array<int, 3> degrees{1, 2, 2};
};

/// The FitSpec of fitting `shape` to data closed in the directions `closed` (a CVSF's closed()).
inline FitSpec fit_spec(const SolidShape& shape, const Axes3& closed) {
  return FitSpec{shape.counts, shape.degrees, closed};
}

inline const char* direction_name(int d) {
  return d == 0 ? "u" : d == 1 ? "v" : "w";
}

/// Knots for direction d: clamped uniform, or periodic uniform t_i = (i - p) / count when closed.
inline KnotVector fit_knots(const FitSpec& spec, int d) {
  const int n = spec.counts[d], p = spec.degrees[d];
  const int need = p + 1;
  if (p < 1 || p > kMaxDegree || n < need)
    throw Error(std::string("direction ") + direction_name(d) + ": " + std::to_string(n) +
                " control points cannot carry degree " + std::to_string(p) + " (need at least " +
                std::to_string(need) + (spec.closed[d] ? " around a closed direction)" : ")"));
  return spec.closed[d] ? periodic_uniform_knots(n, p) : clamped_uniform_knots(n, p);
}

/// Material coordinates of the samples in one direction: the u_max of every basis function
/// (clamped), or the `distinct()` maxima in [lower, upper), in increasing order (closed).
inline std::vector<double> collocation_parameters(const KnotVector& kv) {
  if (!kv.periodic) return basis_maxima(kv);
  // One maximum per distinct control point: basis functions c and c + m repeat each other a
  // period apart, so take function c's maximum wrapped into [lower, upper). Snapping to the seam
  // keeps a maximum that rounding puts a hair below `upper` (or below `lower`) from counting twice.
  const int m = kv.distinct();
  const double a = kv.lower(), T = kv.period(), snap = 1e-12 * T;
  std::vector<double> in(m);
  for (int c = 0; c < m; ++c) {
    double x = basis_maximum(kv, c);
    x -= std::floor((x - a) / T) * T;
    if (x >= a + T - snap || x < a + snap) x = a;
    in[c] = x;
  }
  std::sort(in.begin(), in.end());
  return in;
}

/// The collocation matrix B_d(u_max) of one direction as entries: columns are distinct control
/// points (wrapped basis functions add to the control point they repeat), sample r goes to row
/// (r + row_shift) mod m. With row_shift = periodic_column_shift(kv, params[0]) every row's largest
/// entry sits on the diagonal, which the unpivoted envelope LU needs in a closed direction.
inline std::vector<EnvelopeLU::Entry> collocation_entries(const KnotVector& kv,
                                                          std::span<const double> params,
                                                          int row_shift = 0) {
  std::vector<EnvelopeLU::Entry> e;
  const std::span<const double> t(kv.knots);
  const int p = kv.degree, m = kv.distinct();
  for (std::size_t r = 0; r < params.size(); ++r) {
    const int s = find_span(t, p, params[r]);
    double N[kMaxDegree + 1];
    basis_functions(s, params[r], p, t, N);
    const int row = (static_cast<int>(r) + row_shift) % m;
    for (int q = 0; q <= p; ++q)
      if (N[q] != 0.0) e.push_back({row, (s - p + q) % m, N[q]});
  }
  return e;
}

/// Eq. 2 on a tensor grid: factors each direction's collocation matrix once; solve() then maps a
/// grid of spatial points (one per distinct control point, u fastest) to the solid that
/// interpolates them at u_max. Reusable for many fits of the same shape.
///
/// The solve works in place in the solid's own lattice (wrapped copies are filled last), so its
/// peak memory is the samples plus the control points.
class TensorFit {
 public:
  explicit TensorFit(const FitSpec& spec) : spec_(spec) {
    for (int d = 0; d < 3; ++d) {
      knots_[d] = fit_knots(spec, d);
      params_[d] = collocation_parameters(knots_[d]);
      const int m = knots_[d].distinct();
      shift_[d] = knots_[d].periodic ? periodic_column_shift(knots_[d], params_[d][0]) : 0;
      lu_[d] = EnvelopeLU(m, collocation_entries(knots_[d], params_[d], shift_[d]),
                          std::string("direction ") + direction_name(d) + " collocation matrix (" +
                              std::to_string(m) + " control points, degree " +
                              std::to_string(spec.degrees[d]) + (spec.closed[d] ? ", closed" : "") +
                              ")");
    }
  }

  const FitSpec& spec() const { return spec_; }
  const KnotVector& knots(int d) const { return knots_[d]; }
  /// u_max in direction d: the material coordinate that sample index i is assigned to.
  const std::vector<double>& parameters(int d) const { return params_[d]; }
  std::size_t sample_count() const {
    return static_cast<std::size_t>(spec_.counts[0]) * spec_.counts[1] * spec_.counts[2];
  }

  /// The solid interpolating `samples` (counts[0] x counts[1] x counts[2], u fastest) at u_max.
  BSplineSolid solve(std::span<const Point> samples) const {
    if (samples.size() != sample_count())
      throw Error("tensor fit: " + std::to_string(samples.size()) + " samples for " +
                  std::to_string(spec_.counts[0]) + " x " + std::to_string(spec_.counts[1]) +
                  " x " + std::to_string(spec_.counts[2]) + " control points");
    const std::array<int, 3> m = spec_.counts;
    const std::array<int, 3> n{knots_[0].size(), knots_[1].size(), knots_[2].size()};
    std::vector<Point> q(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
    const auto at = [&](int k, int j) { return (static_cast<std::size_t>(k) * n[1] + j) * n[0]; };
    // Scatter the samples to their rows (see collocation_entries), line by line.
    detail::parallel_for(m[2], 1, [&](std::ptrdiff_t kb, std::ptrdiff_t ke) {
      for (std::ptrdiff_t k = kb; k < ke; ++k)
        for (int j = 0; j < m[1]; ++j) {
          const Point* src = &samples[(static_cast<std::size_t>(k) * m[1] + j) * m[0]];
          Point* dst = &q[at((k + shift_[2]) % m[2], (j + shift_[1]) % m[1])];
          if (shift_[0] == 0)
            std::copy(src, src + m[0], dst);
          else
            for (int i = 0; i < m[0]; ++i) dst[(i + shift_[0]) % m[0]] = src[i];
        }
    });
    solve_lattice(&q[0].x, m, n);
    // Wrapped copies: u within lines, then whole lines in v, then whole planes in w.
    if (spec_.closed[0])
      for (int k = 0; k < m[2]; ++k)
        for (int j = 0; j < m[1]; ++j) std::copy_n(&q[at(k, j)], n[0] - m[0], &q[at(k, j) + m[0]]);
    if (spec_.closed[1])
      for (int k = 0; k < m[2]; ++k)
        std::copy_n(&q[at(k, 0)], (n[1] - m[1]) * std::size_t(n[0]), &q[at(k, m[1])]);
    if (spec_.closed[2]) std::copy_n(&q[0], (n[2] - m[2]) * at(1, 0), &q[at(m[2], 0)]);
    return BSplineSolid(knots_, std::move(q));
  }

 private:
  // Three sets of 1-D solves on the distinct part (m) of a lattice stored with n points per
  // direction: u lines (stride one point), then v (rows of u lines), then w (rows of planes).
  void solve_lattice(double* data, const std::array<int, 3>& m, const std::array<int, 3>& n) const {
    const std::ptrdiff_t L = 3 * std::ptrdiff_t(n[0]), P = L * n[1];
    // Grains keep each task at >= ~16k points: below that, thread hand-off costs more than it
    // saves.
    constexpr std::ptrdiff_t kTaskPoints = 16384;
    // u and v per w-slab, while the slab is in cache: one pass over memory instead of two.
    detail::parallel_for(m[2],
                         std::max<std::ptrdiff_t>(1, kTaskPoints / (std::ptrdiff_t(m[0]) * m[1])),
                         [&](std::ptrdiff_t b, std::ptrdiff_t e) {
                           for (std::ptrdiff_t k = b; k < e; ++k) {
                             for (int j = 0; j < m[1]; ++j)
                               lu_[0].solve_in_place(data + k * P + j * L, 3, 3);
                             lu_[1].solve_in_place(data + k * P, L, 3 * m[0]);
                           }
                         });
    // w: columns of the plane in chunks that stay in cache across the m[2] rows.
    const std::ptrdiff_t width = 3 * std::ptrdiff_t(m[0]),
                         chunk = std::min<std::ptrdiff_t>(width, 768);
    const std::ptrdiff_t per_line = (width + chunk - 1) / chunk;
    detail::parallel_for(
        per_line * m[1], std::max<std::ptrdiff_t>(1, 3 * kTaskPoints / (chunk * m[2])),
        [&](std::ptrdiff_t b, std::ptrdiff_t e) {
          for (std::ptrdiff_t c = b; c < e; ++c) {
            const std::ptrdiff_t j = c / per_line, lo = (c % per_line) * chunk;
            lu_[2].solve_in_place(data + j * L + lo, P, std::min(chunk, width - lo));
          }
        });
  }

  FitSpec spec_;
  std::array<KnotVector, 3> knots_;
  std::array<std::vector<double>, 3> params_;
  std::array<EnvelopeLU, 3> lu_;
  std::array<int, 3> shift_{0, 0, 0};
};

/// Which CVSF parameters the fit pairs with the u_max material coordinates (Stage 3 of Sect. 3.1).
/// What Uniform costs (README, "Stage 3 sampling"): on a smooth analytic CVSF it converges at
/// second order against AtMaxima's fourth (a torus segment at 3 x 32 x 16: boundary error 1.7e-3
/// against 2.0e-5 of the tube radius); on the shared real muscles, whose data noise dominates, the
/// two are within 10% of RMS of each other. Uniform stays the default, as the paper has it.
enum class CvsfSampling {
  Uniform,   ///< the paper: a uniform grid on [0,1]^3 (closed directions: j / count)
  AtMaxima,  ///< the CVSF sampled at u_max itself
};

/// CVSF parameters for `count` samples in one direction.
inline std::vector<double> cvsf_parameters(const TensorFit& fit, int d, CvsfSampling sampling) {
  const int m = fit.spec().counts[d];
  if (sampling == CvsfSampling::AtMaxima) return fit.parameters(d);
  std::vector<double> s(m);
  const bool closed = fit.spec().closed[d];
  for (int i = 0; i < m; ++i) s[i] = closed ? double(i) / m : (m > 1 ? double(i) / (m - 1) : 0.0);
  return s;
}

namespace detail {

inline std::string material_point_text(double u, double v, double w) {
  char text[96];
  std::snprintf(text, sizeof text, "(u, v, w) = (%.6g, %.6g, %.6g)", u, v, w);
  return text;
}

// A closed direction must close: the CVSF at 0 and at 1 in it the same point (to 1e-6 of the
// samples' extent: a periodic CVSF closes to rounding, a slip of a sample spacing is far above).
// Sampled as a grid with {0, 1} in that direction, so a GridCvsf builds its curves once.
template <Cvsf F>
void check_cvsf_closes(const F& cvsf, std::array<std::vector<double>, 3> p, int d, double extent) {
  p[d] = {0.0, 1.0};
  const std::vector<Point> x = sample_cvsf(cvsf, p[0], p[1], p[2]);
  const std::size_t n0 = p[0].size(), n1 = p[1].size();
  double worst = 0;
  std::size_t at = 0;
  for (std::size_t n = 0; n < x.size(); ++n) {
    const std::size_t idx[3] = {n % n0, n / n0 % n1, n / n0 / n1};
    if (idx[d] != 0) continue;
    const std::size_t stride = d == 0 ? 1 : d == 1 ? n0 : n0 * n1;
    const double gap = glm::length(x[n + stride] - x[n]);
    if (!(gap <= worst)) worst = gap, at = n;
  }
  if (!(worst <= 1e-6 * extent)) {
    const char* name[3] = {"u", "v", "w"};
    throw Error(std::string("fit: the CVSF is closed in ") + name[d] + " but does not close: " +
                name[d] + " = 0 and 1 are " + std::to_string(worst) + " apart at " +
                material_point_text(p[0][at % n0], p[1][at / n0 % n1], p[2][at / n0 / n1]) +
                " (the samples span " + std::to_string(extent) + ")");
  }
}

}  // namespace detail

/// Stages 3 and 4 of the pipeline: sample the CVSF on a grid, assign the samples to u_max, solve.
/// Throws Error, naming the material point, for a CVSF that returns a non-finite point or whose
/// closed direction does not close (its points at 0 and 1 in that direction apart by more than
/// 1e-6 of the samples' extent): the solid of such samples would be NaN or tear along the seam.
template <Cvsf F>
BSplineSolid fit_solid(const F& cvsf, const SolidShape& shape,
                       CvsfSampling sampling = CvsfSampling::Uniform) {
  const Axes3 closed = cvsf.closed();
  const TensorFit fit(fit_spec(shape, closed));
  const std::array<std::vector<double>, 3> p{cvsf_parameters(fit, 0, sampling),
                                             cvsf_parameters(fit, 1, sampling),
                                             cvsf_parameters(fit, 2, sampling)};
  std::vector<Point> x = sample_cvsf(cvsf, p[0], p[1], p[2]);
  Point lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (std::size_t n = 0; n < x.size(); ++n) {
    if (!std::isfinite(x[n].x) || !std::isfinite(x[n].y) || !std::isfinite(x[n].z)) {
      const std::size_t nu = p[0].size(), nv = p[1].size();
      throw Error("fit: the CVSF returned a non-finite point at " +
                  detail::material_point_text(p[0][n % nu], p[1][n / nu % nv], p[2][n / nu / nv]));
    }
    lo = glm::min(lo, x[n]), hi = glm::max(hi, x[n]);
  }
  for (int d = 0; d < 3; ++d)
    if (closed[d]) detail::check_cvsf_closes(cvsf, p, d, glm::length(hi - lo));
  return fit.solve(std::move(x));
}

}  // namespace bsolid
