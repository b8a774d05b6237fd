// The compiled form of the core's solvers and evaluate_points seen from a program whose other files
// use the header-only form (test_solvers.cpp): this file is built with BSOLID_COMPILED_CORE and its
// calls reach bsolid::core_compiled's definitions.
#include "compiled_form.hpp"

#include <bsolid/detail/sparse_ldlt.hpp>
#include <bsolid/detail/sparse_lu.hpp>
#include <bsolid/detail/symmetric_eigen3.hpp>

#ifndef BSOLID_COMPILED_CORE
#error "compiled_form.cpp must be built with BSOLID_COMPILED_CORE"
#endif

namespace solvers_test {

bool compiled_lu(int n, std::span<const bsolid::detail::SparseEntry> A,
                 const bsolid::detail::DenseColumns& B, bsolid::detail::DenseColumns& X) {
  return bsolid::detail::sparse_lu_solve(n, A, B, X);
}

bool compiled_ldlt(int n, std::span<const bsolid::detail::SparseEntry> A,
                   const bsolid::detail::DenseColumns& B, bsolid::detail::DenseColumns& X,
                   bool natural) {
  return bsolid::detail::sparse_ldlt_solve(
      n, A, B, X, natural ? bsolid::detail::Ordering::Natural : bsolid::detail::Ordering::Amd);
}

void compiled_eigen3(const glm::dmat3& A, glm::dvec3& values, glm::dmat3& vectors) {
  bsolid::detail::symmetric_eigen3(A, values, vectors);
}

std::vector<bsolid::Point> compiled_evaluate_points(
    const bsolid::BSplineSolid& solid, std::span<const bsolid::MaterialCoords> params) {
  return bsolid::evaluate_points(solid, params);
}

}  // namespace solvers_test
