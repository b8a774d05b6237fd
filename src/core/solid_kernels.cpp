// bsolid::core_compiled: evaluate_points and its point kernels (solid.hpp), compiled once.
#include <bsolid/solid.hpp>

#include <bsolid/detail/solid_kernels.ipp>
