#pragma once
// How the points of neighbouring contours in a stack correspond (the contour CVSF, Sect. 4.1):
// which point of contour i - 1 the profile curve through C_i(v) comes from.
namespace bsolid {

enum class ContourCorrespondence {
  /// The paper's re-indexing alone: v is the arclength fraction from a v = 0 shifted to minimise
  /// the distance to the contour below.
  Shift,
  /// The shift, then the least-cost monotone matching of each contour to the one below (distance,
  /// normals and stretch; see ContourCvsfOptions::correspondence).
  Matched,
};

}  // namespace bsolid
