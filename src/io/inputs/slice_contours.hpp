#pragma once
// Private (inputs/slice_contours.cpp): a label's contour on every slice of its mask. Marching
// squares at 0.5 of the slice's binary mask (our own, so that its vertices are exactly the edge
// midpoints), the largest loop of each slice kept (the other pieces and the holes counted), each
// outline moved to enclose the slice's pixel centres, and the end tips and inner dropouts that
// would fold a solid left out. In the slice's pixel coordinates (b, c) (label_mask.hpp's
// slice_axes); no VTK, no physical geometry but the few lengths the rules need.
#include <bsolid/types.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace bsolid::io::detail {

/// One closed loop of a slice's mask, in the slice's index coordinates (b, c).
struct Loop {
  std::vector<std::array<double, 2>> points;
  double area = 0;  ///< > 0 counter-clockwise: an outer boundary; < 0 a hole
};

/// Marching squares at 0.5 on a binary mask of nb x nc pixels (b fastest): every loop, each
/// running with the mask on its left, starting at its highest point (largest c; of those the
/// largest b). Saddle cells keep their two set corners apart (the mask is 4-connected), as
/// scikit-image's find_contours does by default.
std::vector<Loop> marching_squares(const std::vector<unsigned char>& mask, int nb, int nc);

/// Moves a counter-clockwise `loop` along its vertex normals by the one distance (in pixels) that
/// makes its area the count of pixel centres inside it (marching squares cuts every convex corner,
/// so its outline encloses less than the pixels do); returns the distance. 0, and the loop
/// unchanged, when the count is already met or a move of more than half a pixel would be needed.
double match_pixel_area(Loop& loop);

/// A slice's contour: the largest loop of its mask, moved by match_pixel_area.
struct SliceContour {
  int slice = 0;                               ///< index along the slicing axis
  std::vector<std::array<double, 2>> outline;  ///< (b, c) pixels
  double offset = 0;                           ///< match_pixel_area's move, pixels
  std::size_t voxels = 0;                      ///< the slice's set pixels
};

struct SliceContours {
  std::vector<SliceContour> slices;  ///< the slices that hold voxels, ascending
  std::vector<int> gaps;             ///< slices between them that hold none
  std::vector<int> pieces_dropped;   ///< slices whose other pieces were left out
  std::vector<int> holes_dropped;    ///< slices whose holes were left out
  double dropped_area = 0;           ///< the loops left out, |area| x `pixel_area` summed
};

/// The contour of every slice of `mask` (a volume of `dims`, 1 = the label) across `axis` from
/// slice `from` to `to`; `pixel_area` scales dropped_area (the in-plane pixel's area, mm^2).
SliceContours slice_contours(const std::vector<unsigned char>& mask, const std::array<int, 3>& dims,
                             int axis, int from, int to, double pixel_area);

/// The end tips left out by drop_tips.
struct Tips {
  std::vector<int> slices;       ///< their slices, the first end's first
  std::size_t voxels = 0;        ///< their voxels
  std::array<bool, 2> at_end{};  ///< [0]: the first slice was one, [1]: the last
};

/// A tip: an end slice whose section is under a quarter of the next one's and whose centroid lies
/// outside it, or so far to its side (more than sqrt(3) x `spacing`, the step between slices)
/// that the axis would lean past 60 degrees (TotalSegmentator's label 88 ends in one voxel 17 mm
/// to the side of the next slice's centroid). Following it bends the end of the solid sideways by
/// more than the slice spacing, which folds it: each end's is removed from `slices` while more
/// than three remain. `step_b` and `step_c` are the in-plane pixel steps (mm).
Tips drop_tips(std::vector<SliceContour>& slices, const Vector& step_b, const Vector& step_c,
               double spacing);

/// A dropout: a slice inside the stack whose section is under a tenth of both neighbours' (the
/// lumbar quadratus lumborum has a slice of 2 voxels between sections of 190 and 160); a solid
/// through it pinches to a waist, loses volume and folds. Removes them from `slices`; returns
/// their slice indices.
std::vector<int> drop_dropouts(std::vector<SliceContour>& slices);

}  // namespace bsolid::io::detail
