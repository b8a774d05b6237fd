#pragma once
// Fibres as streamlines of a solid (Sect. 5.2): the curves that follow the fibre direction field
// dx/dw through seed points (u, v) on the face w = 0.
//
// dx/dw at (u, v, w) is tangent to the curve w -> x(u, v, w), so the streamline through (u, v, 0)
// is that w-isoparametric curve itself: material coordinates u and v stay constant along it. It is
// a B-spline curve with the solid's w knots and control points sum_ab N_a(u) N_b(v) q_ab,k, so it
// is taken exactly, with no step-size error, and its length comes from ArclengthCurve's quadrature.
#include <bsolid/arclength.hpp>
#include <bsolid/curve.hpp>
#include <bsolid/detail/parallel.hpp>
#include <bsolid/seeds.hpp>
#include <bsolid/solid.hpp>

#include <vector>

namespace bsolid {

/// The curve w -> x(u, v, w) of a solid, exactly: same degree and knots as the solid's w direction.
inline BSplineCurve w_isocurve(const BSplineSolid& solid, double u, double v) {
  detail::BasisAt bu, bv;
  solid.basis(0, u, false, bu);
  solid.basis(1, v, false, bv);
  const int nw = solid.stored_count(2);
  std::vector<Point> c(static_cast<std::size_t>(nw), Point(0.0));
  for (int k = 0; k < nw; ++k)
    for (int b = 0; b <= solid.degree(1); ++b)
      for (int a = 0; a <= solid.degree(0); ++a)
        c[k] += bu.N[a] * bv.N[b] * solid.control_point(bu.first + a, bv.first + b, k);
  return BSplineCurve(solid.knots(2), std::move(c));
}

/// One streamline: the fibre through seed (u, v).
struct TracedFibre {
  double u = 0, v = 0;   ///< the seed, material coordinates
  ArclengthCurve curve;  ///< w_isocurve(solid, u, v) with its arclength
  double length = 0;     ///< model units
  /// `samples` points evenly spaced along the length (model units), from w = 0 to w = 1.
  std::vector<Point> points;
  std::vector<double> w;  ///< material w of each point
  /// Unit tangents dx/dw at w = 0 (the origin end) and w = 1 (the insertion end); zero where dx/dw
  /// vanishes (a fibre of no length).
  Vector start_tangent{0.0}, end_tangent{0.0};
};

/// The fibre through (u, v) with `samples` >= 2 points along it.
inline TracedFibre trace_fibre(const BSplineSolid& solid, double u, double v, int samples = 64) {
  TracedFibre f;
  f.u = u, f.v = v;
  f.curve = ArclengthCurve(w_isocurve(solid, u, v), std::nothrow);  // no length is an answer here
  f.length = f.curve.length();
  const BSplineCurve& c = f.curve.curve();
  const auto unit = [](const Vector& t) {
    const double n = glm::length(t);
    return n > 0 ? t / n : Vector(0.0);
  };
  f.start_tangent = unit(c.tangent(c.lower()));
  f.end_tangent = unit(c.tangent(c.upper()));
  const int n = std::max(samples, 2);
  f.points.resize(n);
  f.w.resize(n);
  for (int i = 0; i < n; ++i) {
    // Evenly in arclength; a fibre of no length falls back to even steps in w.
    const double s = f.length * i / (n - 1);
    const double w =
        f.length > 0 ? f.curve.parameter_at(s) : c.lower() + (c.upper() - c.lower()) * i / (n - 1);
    f.w[i] = w;
    f.points[i] = c.evaluate(w);
  }
  return f;
}

/// The fibres through every seed, in parallel.
inline std::vector<TracedFibre> trace_fibres(const BSplineSolid& solid,
                                             const std::vector<Seed2>& seeds, int samples = 64) {
  std::vector<TracedFibre> out(seeds.size());
  detail::parallel_for(static_cast<std::ptrdiff_t>(seeds.size()), 16,
                       [&](std::ptrdiff_t b, std::ptrdiff_t e) {
                         for (std::ptrdiff_t i = b; i < e; ++i)
                           out[i] = trace_fibre(solid, seeds[i][0], seeds[i][1], samples);
                       });
  return out;
}

}  // namespace bsolid
