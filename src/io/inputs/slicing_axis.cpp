// The slicing axis of a label (slicing_axis.hpp): --slice-axis, the axis the field of view cuts
// it across, or the image axis nearest its principal axis.
#include "io/inputs/slicing_axis.hpp"

#include "io/inputs/fit_block.hpp"
#include "io/inputs/label_mask.hpp"

#include <bsolid/detail/symmetric_eigen3.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bsolid::io::detail {

SlicingAxis slicing_axis(const glm::dmat3& A, const std::array<int, 3>& dims,
                         const std::vector<unsigned char>& mask, const std::array<int, 3>& lo,
                         const std::array<int, 3>& hi, std::size_t kept, long long label,
                         const FitOptions& options) {
  // The principal axis; index offsets from lo keep the sums small.
  glm::dvec3 sum(0.0);
  glm::dmat3 outer(0.0);
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        if (!mask[(static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i]) continue;
        const glm::dvec3 d(i - lo[0], j - lo[1], k - lo[2]);
        sum += d;
        outer += glm::outerProduct(d, d);
      }
  const double n = static_cast<double>(kept);
  const glm::dvec3 mean = sum / n;
  const glm::dmat3 covariance = A * (outer / n - glm::outerProduct(mean, mean)) * glm::transpose(A);
  glm::dvec3 values;
  glm::dmat3 vectors;
  bsolid::detail::symmetric_eigen3(covariance, values, vectors);
  std::array<double, 3> degrees{};
  for (int a = 0; a < 3; ++a)
    degrees[a] = std::acos(std::min(1.0, std::abs(glm::dot(vectors[2], glm::normalize(A[a]))))) *
                 180 / std::numbers::pi;
  const int nearest =
      static_cast<int>(std::min_element(degrees.begin(), degrees.end()) - degrees.begin());
  const std::string oblique =
      degrees[nearest] > kObliqueDegrees
          ? "WARNING: label " + std::to_string(label) +
                " is oblique to the image: its principal axis is " + fixed(degrees[nearest], 1) +
                " degrees from the nearest image axis (" + kAxisName[nearest] +
                "), so the contours are oblique sections of the muscle"
          : std::string();
  if (options.slice_axis) return {*options.slice_axis, options.option_name("slice_axis"), oblique};

  // Each face's voxels against the label's mean section across its axis (a 26-connected piece
  // has voxels on every slice of its box, so that mean is kept / slices). Of the axes cut across,
  // the one nearest the principal axis: a broad sheet leaving the view at its side as well as at
  // its end (MuscleMap's latissimus dorsi, 5141: i = 511 at 1.52, k = 0 at 1.45) runs along k.
  // Only a face across a long extent of the label is an end of it: a face across a short extent
  // is its side, and a sheet or crescent that the view cuts at its side holds a long strip of its
  // face there (the hard-shape side cuts: 2 to 9 times the mean section across i, their extent
  // along i a tenth of their length).
  const FaceVoxels on_face = face_voxels(mask, dims, lo, hi);
  std::array<double, 3> extent{};
  for (int a = 0; a < 3; ++a) extent[a] = (hi[a] - lo[a] + 1) * glm::length(A[a]);
  const double longest = *std::max_element(extent.begin(), extent.end());
  int cut_axis = -1, cut_end = 0;
  double cut_fraction = 0;
  for (int a = 0; a < 3; ++a)
    for (int end = 0; end < 2; ++end) {
      if (extent[a] < 0.5 * longest) continue;
      const double fraction =
          static_cast<double>(on_face[a][end]) * (hi[a] - lo[a] + 1) / static_cast<double>(kept);
      if (fraction < kCutSection) continue;
      const bool nearer = cut_axis < 0 || degrees[a] < degrees[cut_axis];
      if (nearer || (a == cut_axis && fraction > cut_fraction))
        cut_axis = a, cut_end = end, cut_fraction = fraction;
    }
  if (cut_axis >= 0)
    return {cut_axis,
            "cut by the field of view across it at " + face_name(cut_axis, cut_end, dims) + ", " +
                std::to_string(on_face[cut_axis][cut_end]) + " voxels there, " +
                fixed(cut_fraction, 2) + " of its mean section across " + kAxisName[cut_axis],
            ""};
  return {nearest,
          "the image axis nearest the label's principal axis, " + fixed(degrees[nearest], 1) +
              " degrees from it",
          oblique};
}

}  // namespace bsolid::io::detail
