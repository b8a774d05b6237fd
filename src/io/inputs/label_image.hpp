#pragma once
// Private (inputs/label_image.cpp): a label volume read (segmentations from 3D Slicer, ITK-SNAP,
// ...: .nrrd .nii .nii.gz .mha .mhd .vti through VTK's readers). The header checks made before a
// reader runs, the reader each extension of io::volume_extensions() takes, and the geometry:
// index (i, j, k) sits at origin + A (i, j, k), A's columns the axes' directions times their
// spacing, in mm. Also the labels the volume holds.
#include <bsolid/types.hpp>

#include <glm/mat3x3.hpp>

#include <vtkDataArray.h>
#include <vtkSmartPointer.h>

#include <array>
#include <climits>
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace bsolid::io::detail {

/// The voxels and where they are.
struct LabelImage {
  std::array<int, 3> dims{};
  Point origin{0.0};
  glm::dmat3 A{1.0};  ///< column a: the step of index a, in physical units
  vtkSmartPointer<vtkDataArray> scalars;
  int components = 1;   ///< > 1 only where a reader split a short first axis into components
  bool flip_j = false;  ///< the reader stored rows bottom-up (vtkNrrdReader for LAS spaces)
  double to_mm = 1;     ///< NIfTI in metres or microns
  std::string frame;    ///< "LPS" or "RAS" when the file says (FitReport::frame)
  std::vector<std::string> notes;  ///< what reading the file did
  std::size_t index(int i, int j, int k) const {
    if (flip_j) j = dims[1] - 1 - j;
    return (static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i;
  }
  Point physical(double i, double j, double k) const { return origin + A * Vector(i, j, k); }
  double value(std::size_t n) const {
    return scalars->GetComponent(static_cast<vtkIdType>(n / components),
                                 static_cast<int>(n % components));
  }
};

/// The readers of label volumes.
enum class ImageFormat { Nrrd, Nifti, NiftiGz, MetaImage, Vti };

/// The reader of each extension of io::volume_extensions(), the one table of input kinds
/// (fit_input.cpp): that table decides what a label volume is, this one only which reader reads
/// it, and holds an entry for each of its extensions, no more (tests/io_label_image.cpp).
const std::vector<std::pair<std::string, ImageFormat>>& image_readers();

/// The reader of `path` by its name, any case: none unless io::input_file_kind calls it a label
/// volume.
std::optional<ImageFormat> image_format(const std::filesystem::path& path);

/// Reads a label volume: DataError (file, "", reason) for a file no reader takes, a header that
/// fails its checks (sizes, spacing, geometry, data length; the readers trust them), no voxels,
/// or a geometry that is not finite or has dependent axes.
LabelImage read_image(const std::filesystem::path& path);

/// Each nonzero label's voxel count and index bounding box.
struct LabelStats {
  std::size_t voxels = 0;
  std::array<int, 3> lo{INT_MAX, INT_MAX, INT_MAX}, hi{-1, -1, -1};
};

/// The volume's labels, with a DataError for a voxel that holds no whole number or for no label.
std::map<long long, LabelStats> label_stats(const LabelImage& im, const std::string& file);

/// "3 (10 voxels), 7 (2 voxels)": the labels present, for messages.
std::string labels_present(const std::map<long long, LabelStats>& stats);

/// The image must be 3-D for any label: DataError when an axis has one slice.
void require_3d(const LabelImage& im, const std::string& file);

}  // namespace bsolid::io::detail
