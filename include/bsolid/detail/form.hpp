#pragma once
// Which form of the core a file is compiled against (docs/api.md, "Which core"): header-only
// (bsolid::core) or compiled (bsolid::core_compiled, which defines BSOLID_COMPILED_CORE). The few
// functions the compiled core defines once (the solvers of detail/sparse_lu.hpp, sparse_ldlt.hpp
// and symmetric_eigen3.hpp; evaluate_points in solid.hpp) are declared BSOLID_CORE_INLINE inside
// `inline namespace BSOLID_CORE_FORM`: inline and defined in the header when header-only, declared
// only when compiled. Each form's functions have their own names, so a program whose files mix the
// forms still links, each call reaching its own form.
#if defined(BSOLID_COMPILED_CORE)
#define BSOLID_CORE_FORM compiled
#define BSOLID_CORE_INLINE
#else
#define BSOLID_CORE_FORM header_only
#define BSOLID_CORE_INLINE inline
#endif
