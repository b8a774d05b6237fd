#pragma once
// Private (inputs/surface_fidelity.cpp): how closely a fitted solid's boundary follows the surface
// it was fitted from, the two-sided distance that the label-volume (inputs/volume.cpp) and the
// surface-mesh (inputs/mesh.cpp) readers report.
#include <bsolid/io/fit_input.hpp>
#include <bsolid/solid.hpp>
#include <bsolid/types.hpp>

#include <array>
#include <vector>

namespace bsolid::io::detail {

/// Fills report.surface_* with the two-sided distance between the solid's boundary surface and
/// the triangle mesh (vertices, triangles) `source` (CGAL AABB trees).
void surface_fidelity(const BSplineSolid& solid, const std::vector<Point>& vertices,
                      const std::vector<std::array<int, 3>>& triangles, FitReport& report);
/// The same for the union of several solids (a branched muscle), leaving out the end caps that
/// lie inside it: inner_caps[r] = {w = 0 cap, w = 1 cap} of solids[r] where branches meet.
void surface_fidelity(const std::vector<const BSplineSolid*>& solids,
                      const std::vector<std::array<bool, 2>>& inner_caps,
                      const std::vector<Point>& vertices,
                      const std::vector<std::array<int, 3>>& triangles, FitReport& report);

}  // namespace bsolid::io::detail
