#pragma once
// Definition of detail/symmetric_eigen3.hpp: included by that header when header-only, and compiled
// once into bsolid::core_compiled (src/core/solvers.cpp) otherwise.
#include <bsolid/detail/symmetric_eigen3.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace bsolid::detail {
inline namespace BSOLID_CORE_FORM {

BSOLID_CORE_INLINE void symmetric_eigen3(const glm::dmat3& A, glm::dvec3& values,
                                         glm::dmat3& vectors) {
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = A[c][r];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M);
  for (int i = 0; i < 3; ++i) {
    values[i] = es.eigenvalues()[i];
    for (int r = 0; r < 3; ++r) vectors[i][r] = es.eigenvectors()(r, i);
  }
}

}  // namespace BSOLID_CORE_FORM
}  // namespace bsolid::detail
