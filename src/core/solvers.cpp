// bsolid::core_compiled: the definitions of the core's solvers (detail/sparse_lu.hpp,
// detail/sparse_ldlt.hpp, detail/symmetric_eigen3.hpp), compiled once. The target defines
// BSOLID_COMPILED_CORE for itself and for every program that links it, so there the headers only
// declare these functions.
#include <bsolid/detail/sparse_ldlt.ipp>
#include <bsolid/detail/sparse_lu.ipp>
#include <bsolid/detail/symmetric_eigen3.ipp>
