#pragma once
// Private (inputs/slicing_axis.cpp): the image axis a label volume's label is sliced along.
// No VTK.
#include <bsolid/io/fit_input.hpp>
#include <bsolid/types.hpp>

#include <glm/mat3x3.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace bsolid::io::detail {

/// A face section of at least this fraction of the label's mean section across that axis is a cut
/// across the muscle (slice along that axis); below it, a graze of its side or of a tapering end.
/// Measured (docs/formats/volumes.md): the shared real muscles cut by the view have 0.52 to 2.07
/// on those faces, the real grazes 0.01 to 0.09, a long label poking one pixel column out 0.18.
inline constexpr double kCutSection = 0.25;
/// A principal axis farther than this from every image axis makes the slices oblique sections.
inline constexpr double kObliqueDegrees = 30;

struct SlicingAxis {
  int axis = 2;
  std::string why;      ///< for the "sliced along" note
  std::string warning;  ///< the muscle is oblique to the image, or empty
};

/// The image axis to slice a label along (its largest piece `mask` in [lo, hi], `kept` voxels,
/// in an image of `dims` whose index steps are the columns of `A`, mm): --slice-axis; else the
/// axis the field of view cuts it across (its voxels on a face across that axis are a sizeable
/// section, kCutSection: the muscle runs on beyond the face, so it runs along that axis, whatever
/// its part in view looks like); else the image axis nearest its principal axis (the
/// largest-eigenvalue eigenvector of its voxel centres' covariance in millimetres).
SlicingAxis slicing_axis(const glm::dmat3& A, const std::array<int, 3>& dims,
                         const std::vector<unsigned char>& mask, const std::array<int, 3>& lo,
                         const std::array<int, 3>& hi, std::size_t kept, long long label,
                         const FitOptions& options);

}  // namespace bsolid::io::detail
