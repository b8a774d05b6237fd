#pragma once
// Points and vectors of the library: GLM double-precision 3-vectors, so that frames and picking
// (GLM) and linear algebra (Eigen, through Eigen::Map) share one memory layout.
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <array>

namespace bsolid {

using Point = glm::dvec3;   ///< a position in model units (e.g. mm)
using Vector = glm::dvec3;  ///< a displacement or derivative in model units

/// The three material directions of a solid: u (radial), v (around), w (along the muscle).
using Axes3 = std::array<bool, 3>;

}  // namespace bsolid
