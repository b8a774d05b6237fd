#pragma once
// Calls into the compiled form of detail/solvers.hpp, for test_solvers.cpp (header-only form).
#include <bsolid/detail/solvers.hpp>

#include <span>

namespace solvers_test {

bool compiled_lu(int n, std::span<const bsolid::detail::SparseEntry> A,
                 const bsolid::detail::DenseColumns& B, bsolid::detail::DenseColumns& X);
bool compiled_ldlt(int n, std::span<const bsolid::detail::SparseEntry> A,
                   const bsolid::detail::DenseColumns& B, bsolid::detail::DenseColumns& X,
                   bool natural);
void compiled_eigen3(const glm::dmat3& A, glm::dvec3& values, glm::dmat3& vectors);

}  // namespace solvers_test
