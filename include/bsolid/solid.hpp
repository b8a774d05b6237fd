#pragma once
// The B-spline solid of Eq. 1:  x(u, v, w) = sum_ijk B_i(u) B_j(v) B_k(w) q_ijk.
//
// A lattice of n_u x n_v x n_w control points, u index fastest, then v, then w; per direction a
// degree, a knot vector and a closed (periodic) flag. A closed direction stores its p wrapped
// control points written out (the last p equal the first p), as the solid file does. The domain is
// the product of the knot vectors' domains ([0, 1]^3 for every solid bsolid makes).
#include <bsolid/basis.hpp>
#include <bsolid/detail/form.hpp>
#include <bsolid/detail/parallel.hpp>
#include <bsolid/knots.hpp>
#include <bsolid/types.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string>
#include <vector>

namespace bsolid {

/// Position and first partial derivatives of a solid at a material point.
struct SolidDerivatives {
  Point x;
  Vector xu, xv, xw;
  /// det [x_u x_v x_w]: the local volume ratio; positive where the solid is not folded.
  double jacobian() const { return glm::dot(xu, glm::cross(xv, xw)); }
};

namespace detail {
// One direction's basis at a parameter: the span and the p + 1 values (and first derivatives).
struct BasisAt {
  int first;  // index of the first non-zero basis function
  double N[kMaxDegree + 1];
  double dN[kMaxDegree + 1];
};

// Fast span lookup for knot vectors that are uniform inside the domain.
struct SpanFinder {
  bool uniform = false;
  double a = 0, inv_h = 0;
  int p = 0, spans = 0;
  void init(const KnotVector& kv) {
    p = kv.degree;
    spans = kv.size() - p;
    a = kv.lower();
    const double h = (kv.upper() - kv.lower()) / spans;
    inv_h = 1.0 / h;
    uniform = true;
    for (int i = 0; i <= spans; ++i)
      if (std::abs(kv.knots[p + i] - (a + i * h)) > 1e-13 * (std::abs(a) + spans * h))
        uniform = false;
  }
  [[gnu::always_inline]] int find(std::span<const double> t, double u) const {
    if (!uniform) return find_span(t, p, u);
    int s = p + std::clamp(static_cast<int>((u - a) * inv_h), 0, spans - 1);
    while (s > p && u < t[s]) --s;  // rounding at knots
    while (s < p + spans - 1 && u >= t[s + 1]) ++s;
    return s;
  }
};

struct SolidInternals;  // evaluate_points' access to the span finders and polynomials
}  // namespace detail

class BSplineSolid {
 public:
  BSplineSolid() = default;

  /// `control` holds knots[0].size() * knots[1].size() * knots[2].size() points, u fastest.
  BSplineSolid(std::array<KnotVector, 3> knots, std::vector<Point> control)
      : knots_(std::move(knots)), control_(std::move(control)) {
    for (int d = 0; d < 3; ++d) {
      validate_knots(knots_[d]);
      finder_[d].init(knots_[d]);
      poly_[d] = SpanPolynomials(knots_[d]);
    }
    const std::size_t expected =
        static_cast<std::size_t>(stored_count(0)) * stored_count(1) * stored_count(2);
    if (control_.size() != expected)
      throw Error("solid: " + std::to_string(control_.size()) + " control points, expected " +
                  std::to_string(stored_count(0)) + " x " + std::to_string(stored_count(1)) +
                  " x " + std::to_string(stored_count(2)) + " = " + std::to_string(expected));
  }

  const KnotVector& knots(int d) const { return knots_[d]; }
  const std::array<KnotVector, 3>& knot_vectors() const { return knots_; }
  int degree(int d) const { return knots_[d].degree; }
  bool closed(int d) const { return knots_[d].periodic; }
  /// Stored control points in direction d: the distinct ones plus, in a closed direction, the
  /// degree(d) wrapped copies written out after them (the lattice's extent, the solid file's
  /// "counts"). Index control points with this.
  int stored_count(int d) const { return knots_[d].size(); }
  /// Distinct control points in direction d: stored_count(d) - degree(d) when closed, else
  /// stored_count(d). What FitSpec::counts, SolidShape::counts and bsfit's --control mean.
  int distinct(int d) const { return knots_[d].distinct(); }
  [[deprecated(
      "count(d) is stored_count(d) (wrapped copies included); for the distinct control "
      "points, as FitSpec::counts and --control mean, call distinct(d)")]] int
  count(int d) const {
    return stored_count(d);
  }
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * stored_count(1) + j) * stored_count(0) + i;
  }
  const Point& control_point(int i, int j, int k) const { return control_[index(i, j, k)]; }
  const std::vector<Point>& control_points() const { return control_; }

  /// Moves a control point (distinct indices); in a closed direction its wrapped copies move too.
  void set_control_point(int i, int j, int k, const Point& q) {
    const int ijk[3] = {i, j, k};
    int lo[3], step[3];
    for (int d = 0; d < 3; ++d) {
      lo[d] = closed(d) ? ijk[d] % distinct(d) : ijk[d];
      step[d] = closed(d) ? distinct(d) : stored_count(d);  // one pass when open
    }
    for (int kk = lo[2]; kk < stored_count(2); kk += step[2])
      for (int jj = lo[1]; jj < stored_count(1); jj += step[1])
        for (int ii = lo[0]; ii < stored_count(0); ii += step[0]) control_[index(ii, jj, kk)] = q;
  }

  /// Parameter mapped into direction d's domain: wrapped when closed, clamped otherwise.
  double to_domain(int d, double u) const {
    const double a = knots_[d].lower(), b = knots_[d].upper();
    if (!closed(d)) return std::clamp(u, a, b);
    if (u >= a && u < b) return u;  // the usual case: no division
    const double T = b - a;
    double x = u - a;
    x -= std::floor(x / T) * T;
    return x >= T ? a : a + x;
  }

  /// Basis of direction d at u (values, and first derivatives when `derivs`).
  void basis(int d, double u, bool derivs, detail::BasisAt& out) const {
    u = to_domain(d, u);
    const std::span<const double> t(knots_[d].knots);
    const int p = degree(d), s = finder_[d].find(t, u);
    out.first = s - p;
    if (poly_[d].usable()) {
      poly_[d].evaluate(s, u, out.N, derivs ? out.dN : nullptr);
      return;
    }
    if (!derivs) {
      basis_functions(s, u, p, t, out.N);
      return;
    }
    double dd[2 * (kMaxDegree + 1)];
    basis_derivatives(s, u, p, 1, t, dd);
    for (int r = 0; r <= p; ++r) out.N[r] = dd[r], out.dN[r] = dd[p + 1 + r];
  }

  /// x(u, v, w).
  Point evaluate(double u, double v, double w) const {
    detail::BasisAt bu, bv, bw;
    basis(0, u, false, bu);
    basis(1, v, false, bv);
    basis(2, w, false, bw);
    const int pu = degree(0), pv = degree(1), pw = degree(2);
    Point x(0.0);
    for (int c = 0; c <= pw; ++c) {
      Point xv(0.0);
      for (int b = 0; b <= pv; ++b) {
        const Point* q = &control_[index(bu.first, bv.first + b, bw.first + c)];
        Point xu(0.0);
        for (int a = 0; a <= pu; ++a) xu += bu.N[a] * q[a];
        xv += bv.N[b] * xu;
      }
      x += bw.N[c] * xv;
    }
    return x;
  }

  /// x and its first partial derivatives.
  SolidDerivatives derivatives(double u, double v, double w) const {
    detail::BasisAt bu, bv, bw;
    basis(0, u, true, bu);
    basis(1, v, true, bv);
    basis(2, w, true, bw);
    const int pu = degree(0), pv = degree(1), pw = degree(2);
    SolidDerivatives r{Point(0.0), Vector(0.0), Vector(0.0), Vector(0.0)};
    for (int c = 0; c <= pw; ++c) {
      Point s0(0.0), su(0.0), sv(0.0);
      for (int b = 0; b <= pv; ++b) {
        const Point* q = &control_[index(bu.first, bv.first + b, bw.first + c)];
        Point x(0.0), xu(0.0);
        for (int a = 0; a <= pu; ++a) x += bu.N[a] * q[a], xu += bu.dN[a] * q[a];
        s0 += bv.N[b] * x;
        su += bv.N[b] * xu;
        sv += bv.dN[b] * x;
      }
      r.x += bw.N[c] * s0;
      r.xu += bw.N[c] * su;
      r.xv += bw.N[c] * sv;
      r.xw += bw.dN[c] * s0;
    }
    return r;
  }

  double jacobian_determinant(double u, double v, double w) const {
    return derivatives(u, v, w).jacobian();
  }

  /// Model size: the diagonal of the control points' bounding box (for relative tolerances).
  double model_size() const {
    Point lo(INFINITY), hi(-INFINITY);
    for (const auto& q : control_) lo = glm::min(lo, q), hi = glm::max(hi, q);
    return control_.empty() ? 0.0 : glm::length(hi - lo);
  }

 private:
  friend struct detail::SolidInternals;
  std::array<KnotVector, 3> knots_;
  std::array<detail::SpanFinder, 3> finder_;
  std::array<SpanPolynomials, 3> poly_;
  std::vector<Point> control_;
};

/// The compiled kernels evaluate_points runs for degrees 1-3: all give the same values.
enum class PointsKernel {
  automatic,  ///< AVX2 when this CPU has it, else baseline
  baseline,   ///< two points per SSE2 register on x86-64, scalar elsewhere
  avx2,       ///< one point per AVX2 register (falls back to baseline without AVX2)
};

// Defined in detail/solid_kernels.ipp: in this header when header-only, once in
// bsolid::core_compiled otherwise (detail/form.hpp).
inline namespace BSOLID_CORE_FORM {

/// Whether this build and CPU run the AVX2 kernels (checked once).
BSOLID_CORE_INLINE bool points_avx2_available();

/// x at many material points (params[i] = (u, v, w)), in parallel; the same values as evaluate(),
/// whichever `kernel_choice`. Points are summed in blocks grouped by coarse (w, v) cells, so that
/// each cell's control points stay in cache (detail/solid_kernels.ipp).
BSOLID_CORE_INLINE std::vector<Point> evaluate_points(
    const BSplineSolid& solid, std::span<const MaterialCoords> params,
    PointsKernel kernel_choice = PointsKernel::automatic);

}  // namespace BSOLID_CORE_FORM

/// The former signature, material coordinates held in Points: copies them into MaterialCoords.
[[deprecated(
    "pass the material coordinates as MaterialCoords (types.hpp)")]] inline std::vector<Point>
evaluate_points(const BSplineSolid& solid, std::span<const Point> params,
                PointsKernel kernel_choice = PointsKernel::automatic) {
  std::vector<MaterialCoords> m;
  m.reserve(params.size());
  for (const Point& p : params) m.emplace_back(p);
  return evaluate_points(solid, std::span<const MaterialCoords>(m), kernel_choice);
}

/// Samples of a solid on a tensor grid of parameters, u fastest. Derivatives are filled only when
/// asked for.
struct GridSamples {
  std::array<std::vector<double>, 3> params;
  std::vector<Point> x;
  std::vector<Vector> xu, xv, xw;
  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const {
    return (k * params[1].size() + j) * params[0].size() + i;
  }
  double jacobian(std::size_t n) const { return glm::dot(xu[n], glm::cross(xv[n], xw[n])); }
};

/// Evaluates on the grid us x vs x ws by sum factorisation: one 1-D basis table per direction, then
/// contraction along w, v and u in turn, O(n_w n_v n_u p) instead of O(N p^3). Parallel over w.
inline GridSamples evaluate_grid(const BSplineSolid& solid, std::vector<double> us,
                                 std::vector<double> vs, std::vector<double> ws,
                                 bool derivs = false) {
  GridSamples g;
  g.params = {std::move(us), std::move(vs), std::move(ws)};
  std::array<std::vector<detail::BasisAt>, 3> table;
  for (int d = 0; d < 3; ++d) {
    table[d].resize(g.params[d].size());
    for (std::size_t i = 0; i < g.params[d].size(); ++i)
      solid.basis(d, g.params[d][i], derivs, table[d][i]);
  }
  const std::size_t Nu = g.params[0].size(), Nv = g.params[1].size(), Nw = g.params[2].size();
  const std::size_t total = Nu * Nv * Nw;
  g.x.resize(total);
  if (derivs) g.xu.resize(total), g.xv.resize(total), g.xw.resize(total);
  const int pu = solid.degree(0), pv = solid.degree(1), pw = solid.degree(2);
  const int nu = solid.stored_count(0), nv = solid.stored_count(1);
  const auto& q = solid.control_points();
  const std::size_t plane = static_cast<std::size_t>(nu) * nv;
  detail::parallel_for(static_cast<std::ptrdiff_t>(Nw), 1,
                       [&](std::ptrdiff_t kb, std::ptrdiff_t ke) {
                         // A[s] (s = 0: value, 1: d/dw) holds sum_c N_c(w) q_{i j c} for the whole
                         // (i, j) plane.
                         std::vector<Point> A0(plane), A1(derivs ? plane : 0);
                         std::vector<Point> R0(nu), R1(derivs ? nu : 0), R2(derivs ? nu : 0);
                         for (std::ptrdiff_t k = kb; k < ke; ++k) {
                           const auto& bw = table[2][k];
                           std::fill(A0.begin(), A0.end(), Point(0.0));
                           if (derivs) std::fill(A1.begin(), A1.end(), Point(0.0));
                           for (int c = 0; c <= pw; ++c) {
                             const Point* layer = &q[(bw.first + c) * plane];
                             for (std::size_t n = 0; n < plane; ++n) A0[n] += bw.N[c] * layer[n];
                             if (derivs)
                               for (std::size_t n = 0; n < plane; ++n) A1[n] += bw.dN[c] * layer[n];
                           }
                           for (std::size_t j = 0; j < Nv; ++j) {
                             const auto& bv = table[1][j];
                             // R0: value in v and w; R1: d/dv; R2: d/dw, for each i.
                             std::fill(R0.begin(), R0.end(), Point(0.0));
                             if (derivs)
                               std::fill(R1.begin(), R1.end(), Point(0.0)),
                                   std::fill(R2.begin(), R2.end(), Point(0.0));
                             for (int b = 0; b <= pv; ++b) {
                               const std::size_t row = static_cast<std::size_t>(bv.first + b) * nu;
                               for (int i = 0; i < nu; ++i) R0[i] += bv.N[b] * A0[row + i];
                               if (derivs)
                                 for (int i = 0; i < nu; ++i)
                                   R1[i] += bv.dN[b] * A0[row + i], R2[i] += bv.N[b] * A1[row + i];
                             }
                             for (std::size_t i = 0; i < Nu; ++i) {
                               const auto& bu = table[0][i];
                               const std::size_t out = g.index(i, j, k);
                               Point x(0.0);
                               for (int a = 0; a <= pu; ++a) x += bu.N[a] * R0[bu.first + a];
                               g.x[out] = x;
                               if (derivs) {
                                 Vector xu(0.0), xv(0.0), xw(0.0);
                                 for (int a = 0; a <= pu; ++a) {
                                   xu += bu.dN[a] * R0[bu.first + a];
                                   xv += bu.N[a] * R1[bu.first + a];
                                   xw += bu.N[a] * R2[bu.first + a];
                                 }
                                 g.xu[out] = xu, g.xv[out] = xv, g.xw[out] = xw;
                               }
                             }
                           }
                         }
                       });
  return g;
}

/// n evenly spaced parameters over direction d's domain (a closed direction leaves out the end,
/// which repeats the start, unless `include_end`).
inline std::vector<double> uniform_parameters(const KnotVector& kv, int n,
                                              bool include_end = true) {
  std::vector<double> t(n);
  const double a = kv.lower(), b = kv.upper();
  const int div = (kv.periodic && !include_end) ? n : std::max(n - 1, 1);
  for (int i = 0; i < n; ++i) t[i] = a + (b - a) * i / div;
  if (n == 1) t[0] = a;
  return t;
}

}  // namespace bsolid

// The point kernels behind evaluate_points (SSE2, AVX2, any degree) and its definition.
#if !defined(BSOLID_COMPILED_CORE)
#include <bsolid/detail/solid_kernels.ipp>
#endif
