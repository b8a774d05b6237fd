#pragma once
// Activation as a field over a solid's material domain: a B-spline scalar field with the solid's
// knots and one value per control point, a(u, v, w) = sum_ijk B_i(u) B_j(v) B_k(w) a_ijk. A
// muscle of several regions takes one field per region (a constant per region is the simplest).
// Values in [0, 1] at the control points keep the field in [0, 1] everywhere (convex hull).
#include <bsolid/errors.hpp>
#include <bsolid/solid.hpp>

#include <array>
#include <span>
#include <string>
#include <vector>

namespace bsolid {

/// Greville abscissae (t_{i+1} + ... + t_{i+p}) / p of every stored control point of direction d,
/// in the domain (a closed direction's are wrapped into it): where a control point "sits".
inline std::vector<double> greville_abscissae(const BSplineSolid& solid, int d) {
  const KnotVector& kv = solid.knots(d);
  std::vector<double> g(kv.size());
  for (int i = 0; i < kv.size(); ++i) {
    double s = 0;
    for (int r = 1; r <= kv.degree; ++r) s += kv.knots[i + r];
    g[i] = solid.to_domain(d, s / kv.degree);
  }
  return g;
}

class ScalarField {
 public:
  ScalarField() = default;
  /// `values`: one per stored control point of `solid` (u fastest; a closed direction's wrapped
  /// copies equal their originals).
  ScalarField(const BSplineSolid& solid, std::span<const double> values) {
    if (values.size() != solid.control_points().size())
      throw Error("scalar field: " + std::to_string(values.size()) + " values for " +
                  std::to_string(solid.control_points().size()) + " control points");
    std::vector<Point> q(values.size());
    for (std::size_t n = 0; n < q.size(); ++n) q[n] = Point(values[n], 0, 0);
    // The field is a solid whose control points are (a_ijk, 0, 0): its evaluation is the field's.
    field_ = BSplineSolid(solid.knot_vectors(), std::move(q));
  }

  double operator()(double u, double v, double w) const { return field_.evaluate(u, v, w).x; }
  double operator()(const MaterialCoords& m) const { return (*this)(m.u, m.v, m.w); }
  /// (u, v, w) held in a Point: kept while contraction/fibres.hpp holds its link midpoints so.
  double operator()(const Point& m) const { return (*this)(m.x, m.y, m.z); }
  double value(std::size_t n) const { return field_.control_points()[n].x; }
  std::size_t size() const { return field_.control_points().size(); }
  bool empty() const { return field_.control_points().empty(); }

 private:
  BSplineSolid field_;
};

/// The same activation everywhere.
inline ScalarField uniform_field(const BSplineSolid& solid, double level) {
  return ScalarField(solid, std::vector<double>(solid.control_points().size(), level));
}

/// `level` at the control points whose Greville abscissae lie in the material box [lo, hi], 0
/// elsewhere: a regional activation (the field falls off over about one knot span at the box's
/// edges).
inline ScalarField box_field(const BSplineSolid& solid, const MaterialCoords& lo,
                             const MaterialCoords& hi, double level = 1) {
  std::array<std::vector<double>, 3> g;
  for (int d = 0; d < 3; ++d) g[d] = greville_abscissae(solid, d);
  std::vector<double> a(solid.control_points().size(), 0.0);
  for (int k = 0; k < solid.stored_count(2); ++k)
    for (int j = 0; j < solid.stored_count(1); ++j)
      for (int i = 0; i < solid.stored_count(0); ++i) {
        const double t[3] = {g[0][i], g[1][j], g[2][k]};
        bool in = true;
        for (int d = 0; d < 3; ++d) in = in && t[d] >= lo[d] && t[d] <= hi[d];
        if (in) a[solid.index(i, j, k)] = level;
      }
  return ScalarField(solid, a);
}

/// One constant field per region (a region's activation level).
inline std::vector<ScalarField> region_fields(std::span<const BSplineSolid* const> regions,
                                              std::span<const double> levels) {
  if (regions.size() != levels.size())
    throw Error("region activation: " + std::to_string(levels.size()) + " levels for " +
                std::to_string(regions.size()) + " regions");
  std::vector<ScalarField> out;
  for (std::size_t r = 0; r < regions.size(); ++r)
    out.push_back(uniform_field(*regions[r], levels[r]));
  return out;
}

}  // namespace bsolid
