// bsolid::core_compiled: the definitions of <bsolid/detail/solvers.hpp>, compiled once. The target
// defines BSOLID_COMPILED_CORE for itself and for every program that links it, so the headers
// only declare these functions there.
#include <bsolid/detail/solvers.ipp>
