#pragma once
// Implemented in src/io/invert.cpp.
//
// Point inversion (inversion.hpp) solved by Ceres: the bounded nonlinear least-squares problem
// min |x(u, v, w) - x|^2 with the open directions bounded to their domain (Ceres' parameter bounds)
// and the closed ones left free and wrapped afterwards; the residual's Jacobian is the solid's
// exact [x_u x_v x_w]. Starts from the same coarse grid as the core solver. This header includes
// no Ceres.
#include <bsolid/inversion.hpp>

#include <span>
#include <vector>

namespace bsolid::io {

/// Material coordinates of one point, by Ceres from the grid's nearest samples.
MaterialPoint invert_point_ceres(const BSplineSolid& solid, const InversionGrid& grid,
                                 const Point& x, const InversionOptions& options = {});

/// The same for many points (one grid for all).
std::vector<MaterialPoint> invert_points_ceres(const BSplineSolid& solid,
                                               std::span<const Point> points,
                                               const InversionOptions& options = {});

}  // namespace bsolid::io
