// TEMPORARY during development: replaced by the contour plug-in.
#include "plugins.hpp"
namespace bsolid::io::detail {
FitResult fit_contours_input(const Node& root, const FitOptions&) { root.fail("contours: not built yet"); }
}
