#pragma once
// The eigen decomposition of a symmetric 3 x 3 matrix (Eigen's SelfAdjointEigenSolver) behind a
// plain function on GLM types: the planes of contours (planar_contour.hpp), the chord axis of fibre
// sets (fibre_cvsf.hpp) and the long axis of an inertia tensor (architecture.hpp). Defined in
// symmetric_eigen3.ipp: in this header when header-only, once in bsolid::core_compiled otherwise
// (detail/form.hpp).
#include <bsolid/detail/form.hpp>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace bsolid::detail {
inline namespace BSOLID_CORE_FORM {

/// Eigen decomposition of a symmetric 3 x 3 matrix (A[c][r], GLM's column-major order; read as
/// symmetric from its lower triangle): eigenvalues ascending, and the unit eigenvectors as the
/// columns of `vectors` in the same order (vectors[i] belongs to values[i]).
BSOLID_CORE_INLINE void symmetric_eigen3(const glm::dmat3& A, glm::dvec3& values,
                                         glm::dmat3& vectors);

}  // namespace BSOLID_CORE_FORM
}  // namespace bsolid::detail

#if !defined(BSOLID_COMPILED_CORE)
#include <bsolid/detail/symmetric_eigen3.ipp>
#endif
