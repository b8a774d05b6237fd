#pragma once
// Private to the contour inputs (src/io/inputs/contours.cpp): contours far denser than the fit's
// tolerance needs are resampled before fitting (issue 28: one contour of 5,000 points among
// 12-point ones ran for minutes), and the fit's notes say so.
#include <bsolid/types.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace bsolid::io::detail {

/// The median over the contours of each contour's median edge: one contour far denser than the
/// others does not set it (the median of all edges together would be that contour's).
double median_contour_edge(const std::vector<std::vector<Point>>& contours);

/// The closed polygon `c` resampled to `m` points evenly spaced by arclength, the first kept.
std::vector<Point> resample_closed(const std::vector<Point>& c, std::size_t m);

/// What resample_dense_contours did.
struct DenseResampling {
  std::vector<int> contours;        // the contours resampled (0-based, as in the file)
  std::vector<std::size_t> before;  // their point counts before
  std::vector<std::size_t> after;   // and after
  double spacing = 0;               // the spacing they were resampled to
  bool empty() const { return contours.empty(); }
  /// The note for the fit report ("" when nothing was resampled).
  std::string note(double tolerance, const std::string& tolerance_what,
                   const std::string& units) const;
};

/// A contour whose mean edge is under a quarter of `tolerance` (more than 4 points per tolerance
/// length of outline) holds far more points than a fit to that tolerance needs: it is resampled,
/// in place, by arclength to half the tolerance apart (at least 8 points). Contours at most that
/// dense are left exactly as they are (label outlines, at half a pixel's tolerance, have edges of
/// about 1.4 tolerances; mesh slices about 5).
DenseResampling resample_dense_contours(std::vector<std::vector<Point>>& contours,
                                        double tolerance);

}  // namespace bsolid::io::detail
