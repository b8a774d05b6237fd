#pragma once
// The fold certificate as it was computed before the single-pass, allocation-free version
// (git history: fold_certificate.hpp before branch bounded-big), kept as the reference the new one
// must match bit for bit (tests/test_fold_certificate.cpp) and as the baseline of
// bench/bench_certificate.cpp. Only its own polynomial and driver live here; the shared steps
// (subdivision, face division, span certification) are the library's.
#include <bsolid/fold_certificate.hpp>

namespace bsolid::reference {
using namespace bsolid::detail;

// A tensor of coefficients in scaled Bernstein form (each times its binomials), so that the
// product of two polynomials is the plain convolution of their scaled coefficients.
struct Scaled {
  std::array<int, 3> n{1, 1, 1};
  std::vector<double> v;
  Scaled() = default;
  explicit Scaled(std::array<int, 3> dims)
      : n(dims), v(static_cast<std::size_t>(dims[0]) * dims[1] * dims[2], 0.0) {}
  double& at(int a, int b, int c) { return v[(static_cast<std::size_t>(c) * n[1] + b) * n[0] + a]; }
  double at(int a, int b, int c) const {
    return v[(static_cast<std::size_t>(c) * n[1] + b) * n[0] + a];
  }
};

// h += sign * f g (scaled forms).
inline void convolve_add(const Scaled& f, const Scaled& g, double sign, Scaled& h) {
  for (int c2 = 0; c2 < g.n[2]; ++c2)
    for (int c1 = 0; c1 < g.n[1]; ++c1)
      for (int c0 = 0; c0 < g.n[0]; ++c0) {
        const double gv = sign * g.at(c0, c1, c2);
        if (gv == 0) continue;
        for (int a2 = 0; a2 < f.n[2]; ++a2)
          for (int a1 = 0; a1 < f.n[1]; ++a1) {
            const double* fr = &f.v[(static_cast<std::size_t>(a2) * f.n[1] + a1) * f.n[0]];
            double* hr = &h.v[(static_cast<std::size_t>(a2 + c2) * h.n[1] + a1 + c1) * h.n[0] + c0];
            for (int a0 = 0; a0 < f.n[0]; ++a0) hr[a0] += fr[a0] * gv;
          }
      }
}

inline Scaled convolve_dims_ref(const Scaled& f, const Scaled& g) {
  return Scaled({f.n[0] + g.n[0] - 1, f.n[1] + g.n[1] - 1, f.n[2] + g.n[2] - 1});
}

// The three components of a derivative net, scaled, with their absolute values (plus the
// extraction error `delta` where the component is not exactly zero by construction).
struct DerivativeNet {
  std::array<Scaled, 3> x, abs, abs_delta;
};

// det J's Bernstein coefficients on one knot-span box, from its net `net` (u fastest), with error
// bounds; `delta` bounds the error of each net point (per coordinate). Bit d of snapped[i] marks a
// point taken as one with its neighbours along d (a collapsed face): differences along d between
// two such points are exactly zero by definition.
inline BernsteinBox jacobian_polynomial(const std::vector<Point>& net, std::array<int, 3> p,
                                        double delta, const std::vector<unsigned char>& snapped) {
  const auto& B = binomials();
  const int w0 = p[0] + 1, w1 = p[1] + 1;
  const auto P = [&](int a, int b, int c) -> const Point& {
    return net[(static_cast<std::size_t>(c) * w1 + b) * w0 + a];
  };
  DerivativeNet D[3];
  for (int d = 0; d < 3; ++d) {
    std::array<int, 3> dims{p[0] + 1, p[1] + 1, p[2] + 1};
    dims[d] = p[d];
    for (int comp = 0; comp < 3; ++comp) {
      D[d].x[comp] = Scaled(dims);
      D[d].abs[comp] = Scaled(dims);
      D[d].abs_delta[comp] = Scaled(dims);
    }
    for (int c = 0; c < dims[2]; ++c)
      for (int b = 0; b < dims[1]; ++b)
        for (int a = 0; a < dims[0]; ++a) {
          const int ijk[3] = {a, b, c};
          int next[3] = {a, b, c};
          ++next[d];
          const Vector diff = double(p[d]) * (P(next[0], next[1], next[2]) - P(a, b, c));
          const auto flat = [&](int i, int j, int k) {
            return (static_cast<std::size_t>(k) * w1 + j) * w0 + i;
          };
          const bool exact =
              (snapped[flat(a, b, c)] & snapped[flat(next[0], next[1], next[2])] & (1u << d)) != 0;
          const double scale =
              B[dims[0] - 1][ijk[0]] * B[dims[1] - 1][ijk[1]] * B[dims[2] - 1][ijk[2]];
          for (int comp = 0; comp < 3; ++comp) {
            const double e = exact ? 0.0 : 2 * p[d] * delta;
            D[d].x[comp].at(a, b, c) = scale * diff[comp];
            D[d].abs[comp].at(a, b, c) = scale * std::abs(diff[comp]);
            D[d].abs_delta[comp].at(a, b, c) = scale * (std::abs(diff[comp]) + e);
          }
        }
  }
  // C = x_v x x_w, then det = x_u . C, each with its absolute-value counterparts.
  const Scaled dims_c = convolve_dims_ref(D[1].x[0], D[2].x[0]);
  std::array<Scaled, 3> C, Ca, Cd;
  for (int comp = 0; comp < 3; ++comp) C[comp] = Ca[comp] = Cd[comp] = Scaled(dims_c.n);
  for (int comp = 0; comp < 3; ++comp) {
    const int i = (comp + 1) % 3, j = (comp + 2) % 3;
    convolve_add(D[1].x[i], D[2].x[j], 1.0, C[comp]);
    convolve_add(D[1].x[j], D[2].x[i], -1.0, C[comp]);
    convolve_add(D[1].abs[i], D[2].abs[j], 1.0, Ca[comp]);
    convolve_add(D[1].abs[j], D[2].abs[i], 1.0, Ca[comp]);
    convolve_add(D[1].abs_delta[i], D[2].abs_delta[j], 1.0, Cd[comp]);
    convolve_add(D[1].abs_delta[j], D[2].abs_delta[i], 1.0, Cd[comp]);
  }
  Scaled det = convolve_dims_ref(D[0].x[0], C[0]), A = det, E = det;
  for (int comp = 0; comp < 3; ++comp) {
    convolve_add(D[0].x[comp], C[comp], 1.0, det);
    convolve_add(D[0].abs[comp], Ca[comp], 1.0, A);
    convolve_add(D[0].abs_delta[comp], Cd[comp], 1.0, E);
  }
  BernsteinBox out;
  for (int d = 0; d < 3; ++d) out.deg[d] = det.n[d] - 1;
  // Arithmetic: at most `terms` products summed per coefficient through the two convolutions.
  const std::size_t terms = D[0].x[0].v.size() * 3 + D[1].x[0].v.size() * 2 + 16;
  const double gamma = 2.0 * static_cast<double>(terms) * std::numeric_limits<double>::epsilon();
  out.c.resize(det.v.size());
  out.err.resize(det.v.size());
  for (int c = 0; c < det.n[2]; ++c)
    for (int b = 0; b < det.n[1]; ++b)
      for (int a = 0; a < det.n[0]; ++a) {
        const double s = B[out.deg[0]][a] * B[out.deg[1]][b] * B[out.deg[2]][c];
        const std::size_t i = out.index(a, b, c);
        out.c[i] = det.at(a, b, c) / s;
        // (E - A) covers the extraction error of the net, gamma E the arithmetic.
        out.err[i] = ((E.at(a, b, c) - A.at(a, b, c)) + gamma * E.at(a, b, c)) / s * (1 + 1e-12);
      }
  return out;
}

/// The fold certificate, two passes of a Bernstein product per knot-span box (the old driver).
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

  struct Prepared {
    detail::BernsteinBox g;
    detail::FaceFactor factor;
    double integral = 0, scale = 1;  // scale: 1 / (span lengths' product), local -> physical
  };
  const auto prepare = [&](std::size_t index) {
    const std::array<int, 3> box{int(index % cert.spans[0]),
                                 int(index / cert.spans[0] % cert.spans[1]),
                                 int(index / cert.spans[0] / cert.spans[1])};
    std::vector<Point> net = b.net(box);
    std::vector<unsigned char> snapped(net.size(), 0);
    const std::array<int, 3> p = b.degree;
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
    Prepared pr;
    pr.g = reference::jacobian_polynomial(net, p, delta, snapped);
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
    return pr;
  };

  // Targets for tightening: the extremes over the knot-span boxes' corners, a cheap first look.
  // Each box's polynomial is built again in the second pass rather than kept: a 100^3 lattice has
  // ~10^6 boxes, whose coefficients would need gigabytes.
  std::vector<detail::SpanResult> results(total);
  std::vector<double> scales(total), box_min(total), box_max(total);
  detail::parallel_for(
      static_cast<std::ptrdiff_t>(total), 64, [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {
        for (std::ptrdiff_t i = lo; i < hi; ++i) {
          const Prepared pr = prepare(i);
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
        }
      });
  const double target_min = *std::min_element(box_min.begin(), box_min.end());
  const double target_max = *std::max_element(box_max.begin(), box_max.end());
  detail::parallel_for(
      static_cast<std::ptrdiff_t>(total), 4, [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {
        for (std::ptrdiff_t i = lo; i < hi; ++i) {
          const Prepared pr = prepare(i);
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

}  // namespace bsolid::reference
