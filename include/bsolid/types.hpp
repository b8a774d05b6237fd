#pragma once
// Points and vectors of the library: GLM double-precision 3-vectors, so that frames and picking
// (GLM) and linear algebra (Eigen, through Eigen::Map) share one memory layout. Material
// coordinates (u, v, w), a place in a solid's parameter domain, have a type of their own.
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstddef>
#include <type_traits>

namespace bsolid {

using Point = glm::dvec3;   ///< a position in model units (e.g. mm)
using Vector = glm::dvec3;  ///< a displacement or derivative in model units

/// The three material directions of a solid: u (radial), v (around), w (along the muscle).
using Axes3 = std::array<bool, 3>;

/// Material coordinates (u, v, w): a place in a solid's parameter domain, in parameter units
/// ([0, 1]^3 for the solids bsolid makes), where a Point is a place in space. It has no arithmetic
/// and converts to and from glm::dvec3 only explicitly (the constructor, as_vec()), so that the two
/// cannot be passed for each other. Arrays of it are n x 3 doubles (the static_asserts below),
/// which the point kernels and the Python bindings view as such.
struct MaterialCoords {
  double u = 0, v = 0, w = 0;

  constexpr MaterialCoords() = default;
  constexpr MaterialCoords(double u_, double v_, double w_) : u(u_), v(v_), w(w_) {}
  /// From a 3-vector holding (u, v, w) (x, y, z = u, v, w).
  constexpr explicit MaterialCoords(const glm::dvec3& t) : u(t.x), v(t.y), w(t.z) {}
  /// As a 3-vector (u, v, w), for arithmetic in parameter space.
  constexpr glm::dvec3 as_vec() const { return {u, v, w}; }
  /// Coordinate of direction d: 0 = u, 1 = v, 2 = w.
  constexpr double& operator[](int d) { return d == 0 ? u : d == 1 ? v : w; }
  constexpr const double& operator[](int d) const { return d == 0 ? u : d == 1 ? v : w; }
  friend constexpr bool operator==(const MaterialCoords&, const MaterialCoords&) = default;
};
static_assert(std::is_standard_layout_v<MaterialCoords> &&
                  std::is_trivially_copyable_v<MaterialCoords>,
              "MaterialCoords is plain data");
static_assert(sizeof(MaterialCoords) == 3 * sizeof(double) && offsetof(MaterialCoords, u) == 0 &&
                  offsetof(MaterialCoords, v) == sizeof(double) &&
                  offsetof(MaterialCoords, w) == 2 * sizeof(double),
              "MaterialCoords is three contiguous doubles, so an array of n is n x 3 doubles");

}  // namespace bsolid
