#pragma once
// Calls into the compiled form of the core's solvers and of evaluate_points, for test_solvers.cpp
// (header-only form).
#include <bsolid/detail/sparse_ldlt.hpp>
#include <bsolid/detail/sparse_lu.hpp>
#include <bsolid/detail/symmetric_eigen3.hpp>
#include <bsolid/solid.hpp>

#include <span>

namespace solvers_test {

bool compiled_lu(int n, std::span<const bsolid::detail::SparseEntry> A,
                 const bsolid::detail::DenseColumns& B, bsolid::detail::DenseColumns& X);
bool compiled_ldlt(int n, std::span<const bsolid::detail::SparseEntry> A,
                   const bsolid::detail::DenseColumns& B, bsolid::detail::DenseColumns& X,
                   bool natural);
void compiled_eigen3(const glm::dmat3& A, glm::dvec3& values, glm::dmat3& vectors);
std::vector<bsolid::Point> compiled_evaluate_points(const bsolid::BSplineSolid& solid,
                                                    std::span<const bsolid::MaterialCoords> params);

}  // namespace solvers_test
