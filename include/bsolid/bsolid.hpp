#pragma once
// bsolid: B-spline solids for anatomical muscle models (Ng-Thow-Hing & Fiume 2002).
// The umbrella header of bsolid::core, in the order of the paper's mathematics.
// Every public header but fit_scattered.hpp (the sparse reference fit, which parses Eigen's
// SparseQR: include it where it is used).
// Kept in the order of the paper, not sorted:
// clang-format off
#include <bsolid/types.hpp>
#include <bsolid/errors.hpp>
#include <bsolid/knots.hpp>
#include <bsolid/basis.hpp>
#include <bsolid/envelope_lu.hpp>
#include <bsolid/curve.hpp>
#include <bsolid/interpolate.hpp>
#include <bsolid/quadrature.hpp>
#include <bsolid/arclength.hpp>
#include <bsolid/solid.hpp>
#include <bsolid/cvsf.hpp>
#include <bsolid/fit.hpp>
#include <bsolid/measures.hpp>
#include <bsolid/centroid_curve.hpp>
#include <bsolid/tessellate.hpp>
#include <bsolid/bezier.hpp>
#include <bsolid/fold_certificate.hpp>
#include <bsolid/approximate.hpp>
#include <bsolid/planar_contour.hpp>
#include <bsolid/section_map.hpp>
#include <bsolid/contour_cvsf.hpp>
#include <bsolid/fibre_cvsf.hpp>
#include <bsolid/seeds.hpp>
#include <bsolid/streamlines.hpp>
#include <bsolid/architecture.hpp>
#include <bsolid/frames.hpp>
#include <bsolid/profile_cvsf.hpp>
#include <bsolid/picking.hpp>
#include <bsolid/inversion.hpp>
#include <bsolid/nesting.hpp>
#include <bsolid/activation.hpp>
#include <bsolid/hill.hpp>
#include <bsolid/contraction.hpp>
// clang-format on
