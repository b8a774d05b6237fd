// The slicing axis of a label, alone (src/io/inputs/slicing_axis.cpp), on small masks made here:
// the image axis nearest the principal axis (in millimetres, so anisotropic voxels count), an axis
// the field of view cuts the label across, --slice-axis, and the oblique warning. The choices are
// indices and the texts are compared as they are written; the angle in a note is a rounded
// acos of an eigenvector, so only its printed form with one decimal is compared.
#include "io/inputs/slicing_axis.hpp"

#include "io/inputs/label_mask.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

using namespace bsolid;
using namespace bsolid::io;
using namespace bsolid::io::detail;

namespace {

struct Label {
  std::array<int, 3> dims;
  std::vector<unsigned char> mask;
  std::array<int, 3> lo{1 << 20, 1 << 20, 1 << 20}, hi{-1, -1, -1};
  std::size_t kept = 0;
  explicit Label(std::array<int, 3> d)
      : dims(d), mask(static_cast<std::size_t>(d[0]) * d[1] * d[2], 0) {}
  void set(int i, int j, int k) {
    unsigned char& v = mask[mask_index(dims, i, j, k)];
    if (v) return;
    v = 1, ++kept;
    const int ijk[3] = {i, j, k};
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], ijk[a]), hi[a] = std::max(hi[a], ijk[a]);
  }
  void box(std::array<int, 3> a, std::array<int, 3> b) {
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int i = a[0]; i <= b[0]; ++i) set(i, j, k);
  }
  SlicingAxis choose(const glm::dmat3& A, const FitOptions& options = {}) const {
    return slicing_axis(A, dims, mask, lo, hi, kept, 7, options);
  }
};

}  // namespace

TEST(SlicingAxis, TheImageAxisNearestThePrincipalAxis) {
  Label rod({8, 20, 8});
  rod.box({3, 2, 3}, {4, 17, 4});  // along j, off every face
  const SlicingAxis s = rod.choose(glm::dmat3(1.0));
  EXPECT_EQ(s.axis, 1);
  EXPECT_EQ(s.why, "the image axis nearest the label's principal axis, 0.0 degrees from it");
  EXPECT_TRUE(s.warning.empty());
}

TEST(SlicingAxis, ThePrincipalAxisIsInMillimetres) {
  // 10 voxels along i, 4 along k: in index units along i, but k's voxels are 5 mm deep.
  Label block({14, 6, 8});
  block.box({2, 2, 2}, {11, 3, 5});
  EXPECT_EQ(block.choose(glm::dmat3(1.0)).axis, 0);
  glm::dmat3 A(1.0);
  A[2] = Vector(0, 0, 5);
  EXPECT_EQ(block.choose(A).axis, 2);
}

TEST(SlicingAxis, AFaceCutAcrossTheLabelWins) {
  // A block 6 x 6 x 10 on the face i = 0: its 60 voxels there are its whole section across i
  // (fraction 1.00), and i's extent is over half the longest, so it runs on beyond that face.
  Label cut({12, 8, 12});
  cut.box({0, 1, 1}, {5, 6, 10});
  const SlicingAxis s = cut.choose(glm::dmat3(1.0));
  EXPECT_EQ(s.axis, 0);
  EXPECT_EQ(s.why,
            "cut by the field of view across it at i = 0, 60 voxels there, 1.00 of its mean "
            "section across i");
  EXPECT_TRUE(s.warning.empty());
  // Across a short extent the face is the label's side, not its end: the principal axis wins.
  Label side({12, 8, 24});
  side.box({0, 1, 1}, {3, 6, 20});
  EXPECT_EQ(side.choose(glm::dmat3(1.0)).axis, 2);
}

TEST(SlicingAxis, TheOptionChoosesAndTheWarningStays) {
  // A rod along the diagonal of i and j: 45 degrees from both, oblique to the image.
  Label diagonal({16, 16, 6});
  for (int t = 2; t < 14; ++t) diagonal.box({t, t, 2}, {t + 1, t, 3});
  const SlicingAxis nearest = diagonal.choose(glm::dmat3(1.0));
  EXPECT_NE(nearest.axis, 2);
  EXPECT_NE(nearest.warning.find("WARNING: label 7 is oblique to the image"), std::string::npos)
      << nearest.warning;
  FitOptions o;
  o.slice_axis = 2;
  const SlicingAxis chosen = diagonal.choose(glm::dmat3(1.0), o);
  EXPECT_EQ(chosen.axis, 2);
  EXPECT_EQ(chosen.why, o.option_name("slice_axis"));
  EXPECT_EQ(chosen.warning, nearest.warning);
}
