#pragma once
// The index space that the parts of a contraction (contraction.hpp) share: the distinct control
// points of a solid as nodes, their positions in metres, and the nodes that coincide at rest.
#include <bsolid/solid.hpp>
#include <bsolid/types.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace bsolid::contraction {

/// The distinct control points of a solid as m[0] x m[1] x m[2] nodes, u fastest:
/// node(i, j, k) = (k m[1] + j) m[0] + i. A closed direction stores p wrapped copies of its first
/// control points; `distinct_index` maps a stored index (as a basis function's `first + p`) onto
/// its distinct one.
struct Lattice {
  std::array<int, 3> m{};
  std::array<bool, 3> closed{};

  Lattice() = default;
  explicit Lattice(const BSplineSolid& solid) {
    for (int d = 0; d < 3; ++d) m[d] = solid.distinct(d), closed[d] = solid.closed(d);
  }
  std::size_t size() const { return static_cast<std::size_t>(m[0]) * m[1] * m[2]; }
  std::size_t node(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * m[1] + j) * m[0] + i;
  }
  int distinct_index(int d, int i) const { return closed[d] ? i % m[d] : i; }
  /// The node of stored control point (i, j, k).
  std::size_t stored_node(int i, int j, int k) const {
    return node(distinct_index(0, i), distinct_index(1, j), distinct_index(2, k));
  }
};

/// The nodes' positions (metres, one per node): the solid's control points (model units) times
/// `unit` (metres per model unit).
inline std::vector<Point> node_positions(const BSplineSolid& solid, const Lattice& lattice,
                                         double unit) {
  std::vector<Point> x(lattice.size());
  for (int k = 0; k < lattice.m[2]; ++k)
    for (int j = 0; j < lattice.m[1]; ++j)
      for (int i = 0; i < lattice.m[0]; ++i)
        x[lattice.node(i, j, k)] = solid.control_point(i, j, k) * unit;
  return x;
}

/// Sets the solid's control points (model units) to the nodes' positions `x` (metres) / `unit`.
inline void set_control_points(BSplineSolid& solid, const Lattice& lattice,
                               const std::vector<Point>& x, double unit) {
  for (int k = 0; k < lattice.m[2]; ++k)
    for (int j = 0; j < lattice.m[1]; ++j)
      for (int i = 0; i < lattice.m[0]; ++i)
        solid.set_control_point(i, j, k, x[lattice.node(i, j, k)] / unit);
}

/// Control points that coincide at rest (a collapsed axis u = 0 has one per v) move as one point:
/// for each node I, the node rep[I] <= I whose degrees of freedom it shares, the first node of its
/// layer k (in node order) within `tiny` metres of it that is its own representative; I if none.
inline std::vector<std::size_t> coincident_representatives(const Lattice& lattice,
                                                           const std::vector<Point>& x,
                                                           double tiny) {
  std::vector<std::size_t> rep(lattice.size());
  for (int k = 0; k < lattice.m[2]; ++k)
    for (int j = 0; j < lattice.m[1]; ++j)
      for (int i = 0; i < lattice.m[0]; ++i) {
        const std::size_t I = lattice.node(i, j, k);
        rep[I] = I;
        for (std::size_t J = lattice.node(0, 0, k); J < I && rep[I] == I; ++J)
          if (rep[J] == J && glm::length(x[J] - x[I]) <= tiny) rep[I] = J;
      }
  return rep;
}

/// The centroid of layer k's nodes (the lattice face w = k; k = 0 the origin face), metres.
inline Point layer_centroid(const Lattice& lattice, const std::vector<Point>& x, int k) {
  Point c(0.0);
  for (int j = 0; j < lattice.m[1]; ++j)
    for (int i = 0; i < lattice.m[0]; ++i) c += x[lattice.node(i, j, k)];
  return c / double(lattice.m[0] * lattice.m[1]);
}

}  // namespace bsolid::contraction
