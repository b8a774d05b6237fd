#pragma once
// The fold certificate: det J of a B-spline solid bounded over every knot-span box from its control
// points, so that "no fold" is a proof and a fold has a place.
//
// On a knot-span box with local coordinates t in [0, 1]^3 the solid is a Bezier volume of degrees
// (p0, p1, p2) (bezier.hpp). Its local derivatives are Bezier volumes of one degree less in their
// own direction, so det J = x_u . (x_v x x_w) is a Bernstein polynomial of degrees
// (3 p0 - 1, 3 p1 - 1, 3 p2 - 1), whose coefficients follow from the net by products of Bernstein
// polynomials, B^m_i B^n_j = C(m, i) C(n, j) / C(m + n, i + j) B^(m+n)_(i+j). Bernstein polynomials
// are non-negative and sum to one: the smallest and largest coefficient bound det J on the box, and
// the corner coefficients are values of det J. Where the bounds straddle zero, de Casteljau
// subdivision of the coefficients tightens them until the sign is proven or the box is below a
// size limit (Johnen, Remacle, Geuzaine, J. Comput. Phys. 2013).
//
// Rounding is part of the proof: each coefficient carries a bound on its error that covers the
// Bezier extraction (at the magnitude of the coordinates, so a model far from the origin is bounded
// honestly), the products and the subdivisions. A sign counts as proven only beyond that margin.
//
// A collapsed face -- the axis u = 0 of a contour or profile solid, where the face's points
// coincide along v -- makes det J vanish there by construction. It is recognised from the Bezier
// net (points coincident to 1e-9 of the model's size; their spread is reported), the face's
// coincident points are taken as one, and det J = t^k g(t) is factored: the sign of g is
// certified, and det J on the face is exactly 0, reported as such and never as a fold.
//
// Units: det J in model units^3 per unit^3 of the material coordinates (as BSplineSolid::
// derivatives gives it).
#include <bsolid/bezier.hpp>
#include <bsolid/detail/parallel.hpp>
#include <bsolid/quadrature.hpp>
#include <bsolid/solid.hpp>
#include <bsolid/types.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace bsolid {

/// A face of the solid's domain that degenerates: direction `direction` at its lower (end 0) or
/// upper (end 1) bound, with the points of the face coinciding along the directions in `along`
/// (one direction: the face is a curve, e.g. the axis; two: a point).
struct CollapsedFace {
  int direction = 0;
  int end = 0;
  std::array<bool, 3> along{false, false, false};
  double spread = 0;  ///< largest distance of a face point from its line's mean, model units
};

/// The sign of det J over the whole solid, proven.
enum class JacobianSign {
  Positive,      ///< det J > 0 everywhere (= 0 only on collapsed faces)
  Negative,      ///< det J < 0 everywhere (a left-handed parameterisation; no fold)
  Folded,        ///< det J takes both signs: the solid folds
  Undetermined,  ///< no fold found, but det J comes within rounding of 0 somewhere
};

inline const char* to_string(JacobianSign s) {
  switch (s) {
    case JacobianSign::Positive:
      return "positive";
    case JacobianSign::Negative:
      return "negative";
    case JacobianSign::Folded:
      return "folded";
    case JacobianSign::Undetermined:
      return "undetermined";
  }
  return "?";
}

/// A knot-span box in which det J has the sign opposite to the solid's orientation.
struct FoldBox {
  std::array<int, 3> span{0, 0, 0};  ///< knot-span box index per direction
  /// Material coordinates (lower, upper) per direction enclosing the sub-boxes of this knot-span
  /// box where the opposite sign is proven over the whole sub-box (the knot-span box when only
  /// points were proven).
  std::array<std::array<double, 2>, 3> range{};
  MaterialCoords point;  ///< (u, v, w) of the most folded value found in the box
  double det_j = 0;      ///< det J there (exact value at that point, to rounding)
  double volume = 0;     ///< integral of |det J| where det J has the opposite sign, model units^3
};

struct FoldCertificate {
  JacobianSign sign = JacobianSign::Undetermined;
  /// Certified bounds: lower <= det J(u, v, w) <= upper everywhere in the domain.
  double lower = 0, upper = 0;
  /// Values of det J attained (at corners of the boxes examined): lower <= min_value and
  /// max_value <= upper; with the gap they say how tight the bounds are.
  double min_value = 0, max_value = 0;
  MaterialCoords argmin, argmax;  ///< their material coordinates
  double volume = 0;              ///< signed integral of det J, model units^3 (exact to rounding)
  /// Folded fraction: integral of |det J| where det J has the sign opposite to the orientation,
  /// over the integral of |det J|. 0 for a fold-free solid.
  double folded_volume_fraction = 0;
  std::vector<CollapsedFace> collapsed;
  std::vector<FoldBox> folds;  ///< one per knot-span box that folds, most folded first
  /// Proven sign per knot-span box, u fastest: +1 det J > 0 (0 only on a collapsed face), -1
  /// det J < 0, 0 both signs proven inside, 2 not proven either way.
  std::array<int, 3> spans{0, 0, 0};
  std::vector<signed char> span_sign;
  std::size_t boxes_examined =
      0;  ///< knot-span boxes and sub-boxes whose coefficients were bounded
  std::size_t unresolved_boxes = 0;  ///< sub-boxes left at the size limit or budget with no proof

  bool fold_free() const {
    return sign == JacobianSign::Positive || sign == JacobianSign::Negative;
  }
  bool folded() const { return sign == JacobianSign::Folded; }
  bool collapsed_axis() const { return !collapsed.empty(); }
  int span_index(int i, int j, int k) const { return (k * spans[1] + j) * spans[0] + i; }
};

struct FoldCertificateOptions {
  /// Sub-boxes are not split below this fraction of their knot span per direction.
  double min_size = 1.0 / 4096;
  /// Most sub-boxes examined per knot-span box to prove its sign; beyond, it is left unresolved.
  int max_boxes_per_span = 4096;
  /// Splits per knot-span box spent tightening the bounds towards the attained extremes.
  int tighten_splits = 48;
  /// Relative gap between a bound and the attained value at which tightening stops.
  double tighten_gap = 0.02;
  /// Points of a face within this fraction of the model's size of each other count as coincident.
  double collapse_tolerance = 1e-9;
};

namespace detail {

// Binomial coefficients C(n, k), exact in double up to n = 3 * kMaxDegree.
inline const std::vector<std::vector<double>>& binomials() {
  static const std::vector<std::vector<double>> rows = [] {
    std::vector<std::vector<double>> r(3 * kMaxDegree + 2);
    for (std::size_t n = 0; n < r.size(); ++n) {
      r[n].assign(n + 1, 1.0);
      for (std::size_t k = 1; k < n; ++k) r[n][k] = r[n - 1][k - 1] + r[n - 1][k];
    }
    return r;
  }();
  return rows;
}

// A scalar tensor-product Bernstein polynomial of degrees `deg` on a box, with a bound on the
// error of each coefficient; coefficient (a, b, c) at (c * (deg1 + 1) + b) * (deg0 + 1) + a.
struct BernsteinBox {
  std::array<int, 3> deg{0, 0, 0};
  std::vector<double> c, err;
  std::array<double, 3> lo{0, 0, 0}, hi{1, 1, 1};  // the sub-box, in the knot-span box's t
  int n(int d) const { return deg[d] + 1; }
  std::size_t index(int a, int b, int k) const {
    return (static_cast<std::size_t>(k) * n(1) + b) * n(0) + a;
  }
};

// A tensor of coefficients in scaled Bernstein form (each times its binomials), so that the
// product of two polynomials is the plain convolution of their scaled coefficients.
struct Scaled {
  std::array<int, 3> n{1, 1, 1};
  std::vector<double> v;
  // Zeroed at these dimensions, keeping the storage: a buffer reused box after box allocates once.
  void reshape(std::array<int, 3> dims) {
    n = dims;
    v.assign(static_cast<std::size_t>(dims[0]) * dims[1] * dims[2], 0.0);
  }
  double& at(int a, int b, int c) { return v[(static_cast<std::size_t>(c) * n[1] + b) * n[0] + a]; }
  double at(int a, int b, int c) const {
    return v[(static_cast<std::size_t>(c) * n[1] + b) * n[0] + a];
  }
};

inline std::array<int, 3> convolve_dims(const Scaled& f, const Scaled& g) {
  return {f.n[0] + g.n[0] - 1, f.n[1] + g.n[1] - 1, f.n[2] + g.n[2] - 1};
}

// A polynomial with its two error companions (absolute values; absolute values plus the
// extraction error), which are multiplied alongside it.
struct ScaledTriple {
  const Scaled* value;
  const Scaled* abs;
  const Scaled* abs_delta;
};
struct ScaledTripleOut {
  Scaled* value;
  Scaled* abs;
  Scaled* abs_delta;
};

// h += f g for each of the three (scaled forms), the value's product with `sign` (+1 or -1), the
// companions' with +1. Each coefficient of h sums its products in the order of g's index,
// lexicographic from the last direction (the order the certificate has always used, so that its
// bounds stay bit-identical: tests/fold_certificate_reference.hpp); for a fixed coefficient that
// is f's index in the reverse order, so f runs outside, descending, and g's rows inside,
// contiguous. A zero product adds nothing: h starts at +0 and never becomes -0.
inline void convolve_add(const ScaledTriple& f, const ScaledTriple& g, double sign,
                         const ScaledTripleOut& h) {
  const std::array<int, 3> fn = f.value->n, gn = g.value->n, hn = h.value->n;
  for (int a2 = fn[2] - 1; a2 >= 0; --a2)
    for (int a1 = fn[1] - 1; a1 >= 0; --a1)
      for (int a0 = fn[0] - 1; a0 >= 0; --a0) {
        // f (sign g) = (sign f) g exactly.
        const double fv = sign * f.value->at(a0, a1, a2), fa = f.abs->at(a0, a1, a2),
                     fd = f.abs_delta->at(a0, a1, a2);
        for (int c2 = 0; c2 < gn[2]; ++c2)
          for (int c1 = 0; c1 < gn[1]; ++c1) {
            const std::size_t gi = (static_cast<std::size_t>(c2) * gn[1] + c1) * gn[0];
            const std::size_t hi =
                (static_cast<std::size_t>(a2 + c2) * hn[1] + a1 + c1) * hn[0] + a0;
            const double* gv = &g.value->v[gi];
            const double* ga = &g.abs->v[gi];
            const double* gd = &g.abs_delta->v[gi];
            double* hv = &h.value->v[hi];
            double* ha = &h.abs->v[hi];
            double* hd = &h.abs_delta->v[hi];
            for (int c0 = 0; c0 < gn[0]; ++c0) {
              hv[c0] += fv * gv[c0];
              ha[c0] += fa * ga[c0];
              hd[c0] += fd * gd[c0];
            }
          }
      }
}

// Every buffer jacobian_polynomial needs, kept from one knot-span box to the next (one per
// thread): a 100^3 lattice has ~10^6 boxes, and allocating these per box cost more page faults
// and malloc than arithmetic.
struct JacobianWorkspace {
  // Per derivative direction and component: the scaled net, its absolute values, and those plus
  // the extraction error.
  std::array<std::array<Scaled, 3>, 3> x, abs, abs_delta;
  std::array<Scaled, 3> C, Ca, Cd;  // x_v x x_w, with its absolute-value counterparts
  Scaled det, A, E;                 // det J, and its two error polynomials
};

// det J's Bernstein coefficients on one knot-span box into `out`, from its net `net` (u fastest),
// with error bounds; `delta` bounds the error of each net point (per coordinate). Bit d of
// snapped[i] marks a point taken as one with its neighbours along d (a collapsed face):
// differences along d between two such points are exactly zero by definition.
inline void jacobian_polynomial(const std::vector<Point>& net, std::array<int, 3> p, double delta,
                                const std::vector<unsigned char>& snapped, JacobianWorkspace& ws,
                                BernsteinBox& out) {
  const auto& B = binomials();
  const int w0 = p[0] + 1, w1 = p[1] + 1;
  const auto flat = [&](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * w1 + j) * w0 + i;
  };
  for (int d = 0; d < 3; ++d) {
    std::array<int, 3> dims{p[0] + 1, p[1] + 1, p[2] + 1};
    dims[d] = p[d];
    for (int comp = 0; comp < 3; ++comp) {
      ws.x[d][comp].reshape(dims);
      ws.abs[d][comp].reshape(dims);
      ws.abs_delta[d][comp].reshape(dims);
    }
    const double e = 2 * p[d] * delta;
    for (int c = 0; c < dims[2]; ++c)
      for (int b = 0; b < dims[1]; ++b)
        for (int a = 0; a < dims[0]; ++a) {
          int next[3] = {a, b, c};
          ++next[d];
          const std::size_t here = flat(a, b, c), there = flat(next[0], next[1], next[2]);
          const Vector diff = double(p[d]) * (net[there] - net[here]);
          const bool exact = (snapped[here] & snapped[there] & (1u << d)) != 0;
          const double scale = B[dims[0] - 1][a] * B[dims[1] - 1][b] * B[dims[2] - 1][c];
          for (int comp = 0; comp < 3; ++comp) {
            ws.x[d][comp].at(a, b, c) = scale * diff[comp];
            ws.abs[d][comp].at(a, b, c) = scale * std::abs(diff[comp]);
            ws.abs_delta[d][comp].at(a, b, c) = scale * (std::abs(diff[comp]) + (exact ? 0.0 : e));
          }
        }
  }
  // C = x_v x x_w, then det = x_u . C, each with its absolute-value counterparts.
  const auto derivative = [&](int d, int comp) {
    return ScaledTriple{&ws.x[d][comp], &ws.abs[d][comp], &ws.abs_delta[d][comp]};
  };
  const std::array<int, 3> dims_c = convolve_dims(ws.x[1][0], ws.x[2][0]);
  for (int comp = 0; comp < 3; ++comp) {
    ws.C[comp].reshape(dims_c);
    ws.Ca[comp].reshape(dims_c);
    ws.Cd[comp].reshape(dims_c);
    const int i = (comp + 1) % 3, j = (comp + 2) % 3;
    const ScaledTripleOut out_c{&ws.C[comp], &ws.Ca[comp], &ws.Cd[comp]};
    convolve_add(derivative(1, i), derivative(2, j), 1.0, out_c);
    convolve_add(derivative(1, j), derivative(2, i), -1.0, out_c);
  }
  const std::array<int, 3> dims_det = convolve_dims(ws.x[0][0], ws.C[0]);
  ws.det.reshape(dims_det);
  ws.A.reshape(dims_det);
  ws.E.reshape(dims_det);
  for (int comp = 0; comp < 3; ++comp)
    convolve_add(derivative(0, comp), {&ws.C[comp], &ws.Ca[comp], &ws.Cd[comp]}, 1.0,
                 {&ws.det, &ws.A, &ws.E});
  for (int d = 0; d < 3; ++d) out.deg[d] = dims_det[d] - 1;
  out.lo = {0, 0, 0};
  out.hi = {1, 1, 1};
  // Arithmetic: at most `terms` products summed per coefficient through the two convolutions.
  const std::size_t terms = ws.x[0][0].v.size() * 3 + ws.x[1][0].v.size() * 2 + 16;
  const double gamma = 2.0 * static_cast<double>(terms) * std::numeric_limits<double>::epsilon();
  out.c.resize(ws.det.v.size());
  out.err.resize(ws.det.v.size());
  for (int c = 0; c < dims_det[2]; ++c)
    for (int b = 0; b < dims_det[1]; ++b)
      for (int a = 0; a < dims_det[0]; ++a) {
        const double s = B[out.deg[0]][a] * B[out.deg[1]][b] * B[out.deg[2]][c];
        const std::size_t i = out.index(a, b, c);
        out.c[i] = ws.det.at(a, b, c) / s;
        // (E - A) covers the extraction error of the net, gamma E the arithmetic.
        out.err[i] =
            ((ws.E.at(a, b, c) - ws.A.at(a, b, c)) + gamma * ws.E.at(a, b, c)) / s * (1 + 1e-12);
      }
}

// The same, returned (for callers that certify one box).
inline BernsteinBox jacobian_polynomial(const std::vector<Point>& net, std::array<int, 3> p,
                                        double delta, const std::vector<unsigned char>& snapped) {
  JacobianWorkspace ws;
  BernsteinBox out;
  jacobian_polynomial(net, p, delta, snapped, ws, out);
  return out;
}

// Divides a polynomial whose coefficients vanish on the face t_d = end (0 or 1) by t_d (end 0) or
// 1 - t_d (end 1): B^n_i = t (n / i) B^(n-1)_(i-1) = (1 - t) (n / (n - i)) B^(n-1)_i.
inline BernsteinBox divide_face(const BernsteinBox& f, int d, int end) {
  BernsteinBox g = f;
  const int n = f.deg[d];
  g.deg[d] = n - 1;
  g.c.assign(static_cast<std::size_t>(g.n(0)) * g.n(1) * g.n(2), 0.0);
  g.err = g.c;
  for (int c = 0; c < g.n(2); ++c)
    for (int b = 0; b < g.n(1); ++b)
      for (int a = 0; a < g.n(0); ++a) {
        int src[3] = {a, b, c};
        const int i = src[d];
        double factor;
        if (end == 0) {
          src[d] = i + 1;
          factor = double(n) / double(i + 1);
        } else {
          factor = double(n) / double(n - i);
        }
        const std::size_t s = f.index(src[0], src[1], src[2]), t = g.index(a, b, c);
        g.c[t] = f.c[s] * factor;
        g.err[t] = f.err[s] * factor * (1 + 4 * std::numeric_limits<double>::epsilon());
      }
  return g;
}

// de Casteljau at 1/2 along direction d: the two halves, with their error bounds.
inline std::array<BernsteinBox, 2> split(const BernsteinBox& f, int d) {
  std::array<BernsteinBox, 2> h{f, f};
  const int n = f.deg[d];
  const double mid = 0.5 * (f.lo[d] + f.hi[d]);
  h[0].hi[d] = mid;
  h[1].lo[d] = mid;
  std::array<int, 3> lines{f.n(0), f.n(1), f.n(2)};
  lines[d] = 1;
  double big = 0;
  for (double x : f.c) big = std::max(big, std::abs(x));
  const double round = (n + 2) * std::numeric_limits<double>::epsilon() * big;
  std::vector<double> c(n + 1), e(n + 1);
  for (int z = 0; z < lines[2]; ++z)
    for (int y = 0; y < lines[1]; ++y)
      for (int x = 0; x < lines[0]; ++x) {
        const auto at = [&](int i) {
          int idx[3] = {x, y, z};
          idx[d] = i;
          return f.index(idx[0], idx[1], idx[2]);
        };
        for (int i = 0; i <= n; ++i) c[i] = f.c[at(i)], e[i] = f.err[at(i)];
        // Left half gets the first point of each level, right half the last.
        for (int level = 0; level <= n; ++level) {
          h[0].c[at(level)] = c[0], h[0].err[at(level)] = e[0] + round;
          h[1].c[at(n - level)] = c[n - level], h[1].err[at(n - level)] = e[n - level] + round;
          for (int i = 0; i < n - level; ++i) {
            c[i] = 0.5 * (c[i] + c[i + 1]);
            e[i] = 0.5 * (e[i] + e[i + 1]);
          }
        }
      }
  return h;
}

// Bernstein basis B^n_i(x) for i = 0..n.
inline void bernstein_basis(int n, double x, double* out) {
  const auto& B = binomials();
  double xp = 1;
  for (int i = 0; i <= n; ++i) out[i] = B[n][i] * xp, xp *= x;
  double yp = 1;
  for (int i = n; i >= 0; --i) out[i] *= yp, yp *= 1 - x;
}

// Values of a Bernstein polynomial on the tensor grid x[0] x x[1] x x[2] of local points of its
// sub-box (first index fastest), by sum factorisation.
inline std::vector<double> bernstein_grid(const BernsteinBox& f,
                                          const std::array<std::vector<double>, 3>& x) {
  std::array<std::vector<double>, 3> basis;
  for (int d = 0; d < 3; ++d) {
    basis[d].resize(x[d].size() * f.n(d));
    for (std::size_t i = 0; i < x[d].size(); ++i)
      bernstein_basis(f.deg[d], x[d][i], &basis[d][i * f.n(d)]);
  }
  const std::size_t q0 = x[0].size(), q1 = x[1].size(), q2 = x[2].size();
  const int n0 = f.n(0), n1 = f.n(1), n2 = f.n(2);
  std::vector<double> a(q0 * n1 * n2, 0.0), b(q0 * q1 * n2, 0.0), out(q0 * q1 * q2, 0.0);
  for (int k = 0; k < n2; ++k)
    for (int j = 0; j < n1; ++j)
      for (std::size_t i = 0; i < q0; ++i) {
        double s = 0;
        for (int r = 0; r < n0; ++r) s += basis[0][i * n0 + r] * f.c[f.index(r, j, k)];
        a[(static_cast<std::size_t>(k) * n1 + j) * q0 + i] = s;
      }
  for (int k = 0; k < n2; ++k)
    for (std::size_t j = 0; j < q1; ++j)
      for (std::size_t i = 0; i < q0; ++i) {
        double s = 0;
        for (int r = 0; r < n1; ++r)
          s += basis[1][j * n1 + r] * a[(static_cast<std::size_t>(k) * n1 + r) * q0 + i];
        b[(static_cast<std::size_t>(k) * q1 + j) * q0 + i] = s;
      }
  for (std::size_t k = 0; k < q2; ++k)
    for (std::size_t j = 0; j < q1; ++j)
      for (std::size_t i = 0; i < q0; ++i) {
        double s = 0;
        for (int r = 0; r < n2; ++r)
          s += basis[2][k * n2 + r] * b[(static_cast<std::size_t>(r) * q1 + j) * q0 + i];
        out[(k * q1 + j) * q0 + i] = s;
      }
  return out;
}

// The q-point Gauss-Legendre rule on [0, 1], nodes and weights, for q = 1 to 8: built once, as
// every knot-span box asks for one.
inline const std::array<std::vector<double>, 2>& unit_gauss_rule(int q) {
  static const std::array<std::array<std::vector<double>, 2>, 9> rules = [] {
    std::array<std::array<std::vector<double>, 2>, 9> r;
    for (int n = 1; n <= 8; ++n) {
      const GaussRule g = gauss_legendre(n);
      for (int i = 0; i < n; ++i) {
        r[n][0].push_back(0.5 * (1 + g.nodes[i]));
        r[n][1].push_back(0.5 * g.weights[i]);
      }
    }
    return r;
  }();
  return rules[q];
}

// What a knot-span box contributes to the certificate.
struct SpanResult {
  signed char sign = 2;
  double lower = INFINITY, upper = -INFINITY;
  double min_value = INFINITY, max_value = -INFINITY;
  std::array<double, 3> argmin{}, argmax{};  // local t of the knot-span box
  double integral = 0;                       // of det J (local units: per unit t^3)
  double negative = 0, positive = 0;         // integrals of det J's negative and positive parts
                                             // over the boxes not proven of one sign
  bool has_negative = false, has_positive = false;         // a value of each sign proven
  std::array<double, 3> neg_lo{1, 1, 1}, neg_hi{0, 0, 0};  // hull of proven-negative sub-boxes
  std::array<double, 3> pos_lo{1, 1, 1}, pos_hi{0, 0, 0};  // hull of proven-positive sub-boxes
  std::size_t boxes = 0, unresolved = 0;
};

// det J = factor(t) g(t) on the knot-span box, factor = prod t_d^lo_d (1 - t_d)^hi_d.
struct FaceFactor {
  std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
  double at(const std::array<double, 3>& t) const {
    double f = 1;
    for (int d = 0; d < 3; ++d) f *= std::pow(t[d], lo[d]) * std::pow(1 - t[d], hi[d]);
    return f;
  }
  // Range of the factor over a sub-box (each term is monotone in t_d).
  std::array<double, 2> range(const std::array<double, 3>& a,
                              const std::array<double, 3>& b) const {
    double fmin = 1, fmax = 1;
    for (int d = 0; d < 3; ++d) {
      fmin *= std::pow(a[d], lo[d]) * std::pow(1 - b[d], hi[d]);
      fmax *= std::pow(b[d], lo[d]) * std::pow(1 - a[d], hi[d]);
    }
    return {fmin, fmax};
  }
  bool any() const {
    for (int d = 0; d < 3; ++d)
      if (lo[d] || hi[d]) return true;
    return false;
  }
};

// Whether certify_span with these targets would tighten a box that `r` (certify_span's result
// without targets: -INFINITY, INFINITY) describes: the test its tightening loop makes first, on
// the same bounds and attained values.
inline bool would_tighten(const SpanResult& r, const FoldCertificateOptions& opt, double target_min,
                          double target_max) {
  if (opt.tighten_splits <= 0) return false;
  const double low = std::min(target_min, r.min_value), high = std::max(target_max, r.max_value);
  const double low_gap = opt.tighten_gap * std::max(std::abs(low), 1e-300);
  const double high_gap = opt.tighten_gap * std::max(std::abs(high), 1e-300);
  return !(r.lower >= low - low_gap) || !(r.upper <= high + high_gap);
}

inline void certify_span(const BernsteinBox& root, const FaceFactor& factor, double root_integral,
                         const FoldCertificateOptions& opt, double target_min, double target_max,
                         SpanResult& r) {
  r.integral = root_integral;
  std::vector<BernsteinBox> stack{root}, leaves;
  const auto corners = [&](const BernsteinBox& f) {
    for (int k = 0; k < 8; ++k) {
      const int ijk[3] = {k & 1 ? f.deg[0] : 0, k & 2 ? f.deg[1] : 0, k & 4 ? f.deg[2] : 0};
      const std::size_t i = f.index(ijk[0], ijk[1], ijk[2]);
      std::array<double, 3> t;
      for (int d = 0; d < 3; ++d) t[d] = ijk[d] ? f.hi[d] : f.lo[d];
      const double fac = factor.at(t), value = fac * f.c[i];
      if (value < r.min_value) r.min_value = value, r.argmin = t;
      if (value > r.max_value) r.max_value = value, r.argmax = t;
      if (fac > 0 && f.c[i] < -f.err[i]) r.has_negative = true;
      if (fac > 0 && f.c[i] > f.err[i]) r.has_positive = true;
    }
  };
  const auto bounds = [&](const BernsteinBox& f) {
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < f.c.size(); ++i) {
      lo = std::min(lo, f.c[i] - f.err[i]);
      hi = std::max(hi, f.c[i] + f.err[i]);
    }
    return std::array<double, 2>{lo, hi};
  };
  // det J's bounds on a sub-box from g's, through the factor's range.
  const auto det_bounds = [&](const BernsteinBox& f) {
    const auto [lo, hi] = bounds(f);
    const auto [fmin, fmax] = factor.range(f.lo, f.hi);
    return std::array<double, 2>{std::min(lo * fmin, lo * fmax), std::max(hi * fmin, hi * fmax)};
  };
  const auto split_direction = [&](const BernsteinBox& f) {
    int best = -1;
    double best_var = -1;
    for (int d = 0; d < 3; ++d) {
      if (f.hi[d] - f.lo[d] <= opt.min_size || f.deg[d] == 0) continue;
      double var = 0;
      for (std::size_t i = 0; i < f.c.size(); ++i) {
        int ijk[3] = {int(i % f.n(0)), int(i / f.n(0) % f.n(1)), int(i / f.n(0) / f.n(1))};
        if (ijk[d] == f.deg[d]) continue;
        int nx[3] = {ijk[0], ijk[1], ijk[2]};
        ++nx[d];
        var = std::max(var, std::abs(f.c[f.index(nx[0], nx[1], nx[2])] - f.c[i]));
      }
      if (var > best_var) best_var = var, best = d;
    }
    return best;
  };
  // Sign: split every box whose bounds straddle zero.
  while (!stack.empty()) {
    BernsteinBox f = std::move(stack.back());
    stack.pop_back();
    ++r.boxes;
    corners(f);
    const auto [lo, hi] = bounds(f);
    const int d = (lo > 0 || hi < 0) ? -1 : split_direction(f);
    // Once both signs are proven in this knot-span box its verdict is settled: refine only a
    // little further, to place the fold.
    const std::size_t budget = r.has_negative && r.has_positive
                                   ? std::min<std::size_t>(opt.max_boxes_per_span, 256)
                                   : static_cast<std::size_t>(opt.max_boxes_per_span);
    if (d < 0 || r.boxes + stack.size() >= budget) {
      leaves.push_back(std::move(f));
      continue;
    }
    auto halves = split(f, d);
    stack.push_back(std::move(halves[0]));
    stack.push_back(std::move(halves[1]));
  }
  // Tighten the bounds where they stand further from the attained values than asked.
  const auto tighten = [&](bool low) {
    for (int s = 0; s < opt.tighten_splits; ++s) {
      std::size_t worst = 0;
      double wb = low ? INFINITY : -INFINITY;
      for (std::size_t i = 0; i < leaves.size(); ++i) {
        const auto b = det_bounds(leaves[i]);
        if (low ? b[0] < wb : b[1] > wb) wb = low ? b[0] : b[1], worst = i;
      }
      const double attained =
          low ? std::min(target_min, r.min_value) : std::max(target_max, r.max_value);
      const double gap = opt.tighten_gap * std::max(std::abs(attained), 1e-300);
      if (low ? wb >= attained - gap : wb <= attained + gap) break;
      const int d = split_direction(leaves[worst]);
      if (d < 0) break;
      auto halves = split(leaves[worst], d);
      ++r.boxes;
      corners(halves[0]);
      corners(halves[1]);
      leaves[worst] = std::move(halves[0]);
      leaves.push_back(std::move(halves[1]));
    }
  };
  tighten(true);
  tighten(false);
  // Classify the leaves; integrate det J's parts on the ones not proven of one sign (Gauss,
  // exact on a box of one sign for these degrees).
  bool all_pos = true, all_neg = true;
  const int q = std::min(8, (*std::max_element(root.deg.begin(), root.deg.end()) + 2) / 2 + 1);
  const auto& [gx, gw] = unit_gauss_rule(q);
  for (const BernsteinBox& f : leaves) {
    const auto [lo, hi] = bounds(f);
    r.lower = std::min(r.lower, det_bounds(f)[0]);
    r.upper = std::max(r.upper, det_bounds(f)[1]);
    const bool pos = lo > 0, neg = hi < 0;
    all_pos = all_pos && pos;
    all_neg = all_neg && neg;
    if (pos)
      for (int d = 0; d < 3; ++d)
        r.pos_lo[d] = std::min(r.pos_lo[d], f.lo[d]), r.pos_hi[d] = std::max(r.pos_hi[d], f.hi[d]);
    if (neg) {
      r.has_negative = true;
      for (int d = 0; d < 3; ++d)
        r.neg_lo[d] = std::min(r.neg_lo[d], f.lo[d]), r.neg_hi[d] = std::max(r.neg_hi[d], f.hi[d]);
    }
    if (pos) {
      r.has_positive = true;
      continue;
    }
    if (!neg) ++r.unresolved;
    double vol = 1;
    for (int d = 0; d < 3; ++d) vol *= f.hi[d] - f.lo[d];
    const std::vector<double> values = bernstein_grid(f, {gx, gx, gx});
    for (int c = 0; c < q; ++c)
      for (int b = 0; b < q; ++b)
        for (int a = 0; a < q; ++a) {
          std::array<double, 3> t;
          const int abc[3] = {a, b, c};
          for (int d = 0; d < 3; ++d) t[d] = f.lo[d] + gx[abc[d]] * (f.hi[d] - f.lo[d]);
          const double value = factor.at(t) * values[(c * q + b) * q + a];
          if (value < 0) r.negative -= gw[a] * gw[b] * gw[c] * vol * value;
        }
  }
  r.positive = r.integral + r.negative;  // over the whole box: integral = positive - negative
  r.sign = all_pos ? 1 : all_neg ? -1 : (r.has_negative && r.has_positive) ? 0 : 2;
}

}  // namespace detail

/// The faces of the solid's domain whose points coincide along another direction (see the file
/// comment), found on the Bezier net.
inline std::vector<CollapsedFace> collapsed_faces(const BezierSolid& b, double tolerance = 1e-9) {
  std::vector<CollapsedFace> out;
  Point lo(INFINITY), hi(-INFINITY);
  for (const Point& p : b.points) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const double tol = tolerance * std::max(glm::length(hi - lo), 1e-300);
  for (int d = 0; d < 3; ++d) {
    if (b.closed[d]) continue;
    for (int end = 0; end < 2; ++end) {
      CollapsedFace face{d, end, {false, false, false}, 0.0};
      for (int f = 0; f < 3; ++f) {
        if (f == d) continue;
        const int g = 3 - d - f;
        double spread = 0;
        for (int ig = 0; ig < b.dim(g) && spread <= tol; ++ig) {
          Point mean(0.0);
          const auto at = [&](int i_f) {
            int idx[3];
            idx[d] = end ? b.dim(d) - 1 : 0;
            idx[f] = i_f;
            idx[g] = ig;
            return b.points[b.index(idx[0], idx[1], idx[2])];
          };
          for (int i = 0; i < b.dim(f); ++i) mean += at(i);
          mean /= double(b.dim(f));
          for (int i = 0; i < b.dim(f); ++i) spread = std::max(spread, glm::length(at(i) - mean));
        }
        if (spread <= tol) {
          face.along[f] = true;
          face.spread = std::max(face.spread, spread);
        }
      }
      if (face.along[0] || face.along[1] || face.along[2]) out.push_back(face);
    }
  }
  return out;
}

/// The fold certificate of a solid (see the file comment). Cost: one Bernstein product per
/// knot-span box (again for the few whose bounds are tightened) plus the subdivisions where det J
/// nears zero; the boxes run in parallel.
inline FoldCertificate certify_jacobian(const BSplineSolid& solid,
                                        const FoldCertificateOptions& options = {}) {
  const BezierSolid b = bezier_solid(solid);
  FoldCertificate cert;
  cert.collapsed = collapsed_faces(b, options.collapse_tolerance);
  for (int d = 0; d < 3; ++d) cert.spans[d] = b.spans(d);
  const std::size_t total = static_cast<std::size_t>(cert.spans[0]) * cert.spans[1] * cert.spans[2];
  double magnitude = 0;
  for (const Point& p : b.points)
    magnitude = std::max({magnitude, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  int degree_sum = 0;
  for (int d = 0; d < 3; ++d) degree_sum += b.degree[d];
  // Each Bezier point: up to 3 p levels of convex combinations of the control points, each adding
  // at most a few ulps of the coordinates' magnitude; doubled for safety.
  const double delta =
      2.0 * (3 * degree_sum + 4) * std::numeric_limits<double>::epsilon() * magnitude;

  // One thread's buffers, reused box after box.
  struct Buffers {
    detail::JacobianWorkspace ws;
    std::vector<Point> net;
    std::vector<unsigned char> snapped;
  };
  struct Prepared {
    detail::BernsteinBox g;
    detail::FaceFactor factor;
    double integral = 0, scale = 1;  // scale: 1 / (span lengths' product), local -> physical
  };
  const std::array<int, 3> p = b.degree;
  const auto prepare = [&](std::size_t index, Buffers& buf, Prepared& pr) {
    const std::array<int, 3> box{int(index % cert.spans[0]),
                                 int(index / cert.spans[0] % cert.spans[1]),
                                 int(index / cert.spans[0] / cert.spans[1])};
    std::vector<Point>& net = buf.net;
    net.clear();
    for (int c = 0; c <= p[2]; ++c)
      for (int bb = 0; bb <= p[1]; ++bb)
        for (int a = 0; a <= p[0]; ++a) net.push_back(b.points[b.index(box, a, bb, c)]);
    std::vector<unsigned char>& snapped = buf.snapped;
    snapped.assign(net.size(), 0);
    detail::FaceFactor factor;
    for (const CollapsedFace& face : cert.collapsed) {
      const int d = face.direction;
      if (box[d] != (face.end ? cert.spans[d] - 1 : 0)) continue;
      // Take the face's coincident points as one (their mean), line by line.
      for (int f = 0; f < 3; ++f) {
        if (!face.along[f]) continue;
        const int g = 3 - d - f;
        for (int ig = 0; ig <= p[g]; ++ig) {
          const auto flat = [&](int i_f) {
            int idx[3];
            idx[d] = face.end ? p[d] : 0;
            idx[f] = i_f;
            idx[g] = ig;
            return (static_cast<std::size_t>(idx[2]) * (p[1] + 1) + idx[1]) * (p[0] + 1) + idx[0];
          };
          Point mean(0.0);
          for (int i = 0; i <= p[f]; ++i) mean += net[flat(i)];
          mean /= double(p[f] + 1);
          for (int i = 0; i <= p[f]; ++i) net[flat(i)] = mean, snapped[flat(i)] |= 1u << f;
        }
        (face.end ? factor.hi : factor.lo)[d] += 1;
      }
    }
    detail::jacobian_polynomial(net, p, delta, snapped, buf.ws, pr.g);
    double sum = 0;
    for (double c : pr.g.c) sum += c;
    pr.integral = sum / double(pr.g.c.size());
    for (int d = 0; d < 3; ++d) {
      for (int k = 0; k < factor.lo[d]; ++k) pr.g = detail::divide_face(pr.g, d, 0);
      for (int k = 0; k < factor.hi[d]; ++k) pr.g = detail::divide_face(pr.g, d, 1);
    }
    pr.factor = factor;
    double h = 1;
    for (int d = 0; d < 3; ++d) h *= b.breaks[d][box[d] + 1] - b.breaks[d][box[d]];
    pr.scale = 1 / h;
  };

  // One pass certifies every box with no tightening, and takes the extremes over the boxes'
  // corners as the targets for tightening. Tightening then acts only on the boxes whose bounds
  // stand further from those targets than asked (near the extremes, a few): they are certified
  // again from scratch with the targets, so the result is the one a second full pass gave, at
  // the cost of those few. (The polynomials are not kept: a 100^3 lattice has ~10^6 boxes, whose
  // coefficients would need gigabytes.)
  std::vector<detail::SpanResult> results(total);
  std::vector<double> scales(total), box_min(total), box_max(total);
  detail::parallel_for(
      static_cast<std::ptrdiff_t>(total), 64, [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {
        Buffers buf;
        Prepared pr;
        for (std::ptrdiff_t i = lo; i < hi; ++i) {
          prepare(i, buf, pr);
          scales[i] = pr.scale;
          double mn = INFINITY, mx = -INFINITY;
          const auto& g = pr.g;
          for (int k = 0; k < 8; ++k) {
            const int ijk[3] = {k & 1 ? g.deg[0] : 0, k & 2 ? g.deg[1] : 0, k & 4 ? g.deg[2] : 0};
            const std::array<double, 3> t{double(ijk[0] != 0), double(ijk[1] != 0),
                                          double(ijk[2] != 0)};
            const double v = pr.factor.at(t) * g.c[g.index(ijk[0], ijk[1], ijk[2])] * pr.scale;
            mn = std::min(mn, v), mx = std::max(mx, v);
          }
          box_min[i] = mn, box_max[i] = mx;
          detail::certify_span(pr.g, pr.factor, pr.integral, options, -INFINITY, INFINITY,
                               results[i]);
        }
      });
  const double target_min = *std::min_element(box_min.begin(), box_min.end());
  const double target_max = *std::max_element(box_max.begin(), box_max.end());
  std::vector<std::size_t> to_tighten;
  for (std::size_t i = 0; i < total; ++i)
    if (detail::would_tighten(results[i], options, target_min / scales[i], target_max / scales[i]))
      to_tighten.push_back(i);
  detail::parallel_for(
      static_cast<std::ptrdiff_t>(to_tighten.size()), 4, [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {
        Buffers buf;
        Prepared pr;
        for (std::ptrdiff_t k = lo; k < hi; ++k) {
          const std::size_t i = to_tighten[k];
          prepare(i, buf, pr);
          results[i] = detail::SpanResult{};
          detail::certify_span(pr.g, pr.factor, pr.integral, options, target_min / pr.scale,
                               target_max / pr.scale, results[i]);
        }
      });
  // Combine: physical units, material coordinates, the orientation and the folds.
  cert.span_sign.resize(total);
  cert.lower = INFINITY, cert.upper = -INFINITY;
  cert.min_value = INFINITY, cert.max_value = -INFINITY;
  bool any_neg = false, any_pos = false, all_pos = true, all_neg = true;
  const auto material = [&](std::size_t index, const std::array<double, 3>& t) {
    const int box[3] = {int(index % cert.spans[0]), int(index / cert.spans[0] % cert.spans[1]),
                        int(index / cert.spans[0] / cert.spans[1])};
    MaterialCoords x;
    for (int d = 0; d < 3; ++d) {
      const double a = b.breaks[d][box[d]], c = b.breaks[d][box[d] + 1];
      x[d] = a + t[d] * (c - a);
    }
    return x;
  };
  for (std::size_t i = 0; i < total; ++i) {
    const detail::SpanResult& r = results[i];
    const double s = scales[i];
    cert.boxes_examined += r.boxes;
    cert.unresolved_boxes += r.unresolved;
    cert.span_sign[i] = r.sign;
    cert.lower = std::min(cert.lower, r.lower * s);
    cert.upper = std::max(cert.upper, r.upper * s);
    if (r.min_value * s < cert.min_value)
      cert.min_value = r.min_value * s, cert.argmin = material(i, r.argmin);
    if (r.max_value * s > cert.max_value)
      cert.max_value = r.max_value * s, cert.argmax = material(i, r.argmax);
    cert.volume += r.integral;  // integral of det_local dt = integral of det J dx
    any_neg = any_neg || r.has_negative;
    any_pos = any_pos || r.has_positive;
    all_pos = all_pos && r.sign == 1;
    all_neg = all_neg && r.sign == -1;
  }
  // A value exactly zero by construction (a collapsed face) belongs inside both bounds.
  if (!cert.collapsed.empty()) {
    cert.lower = std::min(cert.lower, 0.0);
    cert.upper = std::max(cert.upper, 0.0);
  }
  if (all_pos)
    cert.sign = JacobianSign::Positive;
  else if (all_neg)
    cert.sign = JacobianSign::Negative;
  else if (any_neg && any_pos)
    cert.sign = JacobianSign::Folded;
  else
    cert.sign = JacobianSign::Undetermined;
  const bool left_handed = cert.volume < 0;
  if (cert.sign == JacobianSign::Folded) {
    // The fold is where det J has the sign opposite to the orientation (the volume's).
    double fold_part = 0;
    for (std::size_t i = 0; i < total; ++i) {
      const detail::SpanResult& r = results[i];
      const double s = scales[i];
      const bool folds_here = left_handed ? r.has_positive : r.has_negative;
      if (!folds_here) continue;
      FoldBox fb;
      fb.span = {int(i % cert.spans[0]), int(i / cert.spans[0] % cert.spans[1]),
                 int(i / cert.spans[0] / cert.spans[1])};
      const auto& lo = left_handed ? r.pos_lo : r.neg_lo;
      const auto& hi = left_handed ? r.pos_hi : r.neg_hi;
      const bool have = lo[0] <= hi[0];
      const MaterialCoords a = material(i, have ? lo : std::array<double, 3>{0, 0, 0});
      const MaterialCoords c = material(i, have ? hi : std::array<double, 3>{1, 1, 1});
      for (int d = 0; d < 3; ++d) fb.range[d] = {a[d], c[d]};
      fb.point = material(i, left_handed ? r.argmax : r.argmin);
      fb.det_j = (left_handed ? r.max_value : r.min_value) * s;
      fb.volume = left_handed ? r.positive : r.negative;
      fold_part += fb.volume;
      cert.folds.push_back(fb);
    }
    std::sort(cert.folds.begin(), cert.folds.end(), [&](const FoldBox& x, const FoldBox& y) {
      return left_handed ? x.det_j > y.det_j : x.det_j < y.det_j;
    });
    const double total_abs = std::abs(cert.volume) + 2 * fold_part;
    cert.folded_volume_fraction = total_abs > 0 ? fold_part / total_abs : 0;
  }
  return cert;
}

/// One line for a report: "det J in [lo, hi] mm^3 (certified), positive, exactly 0 on the
/// collapsed face u = 0: no fold (proven)", or the fold with its worst point and folded volume.
inline std::string describe(const FoldCertificate& c, const std::string& units = "") {
  const auto num = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", x);
    return std::string(buf);
  };
  static const char* names = "uvw";
  std::string s = "det J in [" + num(c.lower) + ", " + num(c.upper) + "]" +
                  (units.empty() ? "" : " " + units + "^3") + " (certified)";
  switch (c.sign) {
    case JacobianSign::Positive:
    case JacobianSign::Negative:
      s += c.sign == JacobianSign::Positive ? ", positive" : ", negative (left-handed)";
      for (const auto& f : c.collapsed)
        s += std::string(", exactly 0 on the collapsed face ") + names[f.direction] + " = " +
             (f.end ? "1" : "0");
      s += ": no fold (proven)";
      break;
    case JacobianSign::Folded: {
      const FoldBox& w = c.folds.front();
      s += ": WARNING: FOLDED (proven) in " + std::to_string(c.folds.size()) + " knot-span box" +
           (c.folds.size() == 1 ? "" : "es") + "; worst det J " + num(w.det_j) +
           " at (u, v, w) = (" + num(w.point.u) + ", " + num(w.point.v) + ", " + num(w.point.w) +
           "); folded volume " + num(100 * c.folded_volume_fraction) + "%";
      break;
    }
    case JacobianSign::Undetermined:
      s += ": WARNING: no fold found but none ruled out: det J is within rounding of 0 in " +
           std::to_string(c.unresolved_boxes) + " sub-boxes";
      break;
  }
  return s;
}

}  // namespace bsolid
