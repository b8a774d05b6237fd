// A label's mask, alone (src/io/inputs/label_mask.cpp): its largest 26-connected piece, its voxels
// on the image's faces and the faces' names, and its branches, on small masks made here. Every
// quantity is a count of voxels or an index, so every comparison is exact.
#include "io/inputs/label_mask.hpp"

#include <gtest/gtest.h>

#include <array>
#include <vector>

using namespace bsolid;
using namespace bsolid::io::detail;

namespace {

struct Mask {
  std::array<int, 3> dims;
  std::vector<unsigned char> v;
  explicit Mask(std::array<int, 3> d)
      : dims(d), v(static_cast<std::size_t>(d[0]) * d[1] * d[2], 0) {}
  void set(int i, int j, int k) { v[mask_index(dims, i, j, k)] = 1; }
  void box(std::array<int, 3> lo, std::array<int, 3> hi) {
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) set(i, j, k);
  }
  std::size_t count() const { return static_cast<std::size_t>(std::count(v.begin(), v.end(), 1)); }
};

}  // namespace

TEST(LabelMask, IndexAndSliceAxes) {
  EXPECT_EQ(mask_index({3, 4, 5}, 2, 1, 3), static_cast<std::size_t>((3 * 4 + 1) * 3 + 2));
  EXPECT_EQ(slice_axes(0), (std::array<int, 2>{1, 2}));
  EXPECT_EQ(slice_axes(1), (std::array<int, 2>{0, 2}));
  EXPECT_EQ(slice_axes(2), (std::array<int, 2>{0, 1}));
}

TEST(KeepLargestPiece, JoinsCornersAndLeavesTheRest) {
  Mask m({8, 8, 8});
  m.box({1, 1, 1}, {2, 2, 2});  // 8 voxels
  m.set(3, 3, 3);               // touches (2, 2, 2) at a corner: the same 26-connected piece
  m.set(6, 6, 6);               // apart
  m.set(6, 1, 1);               // apart
  std::array<int, 3> lo{0, 0, 0}, hi{7, 7, 7};
  const LargestPiece p = keep_largest_piece(m.v, m.dims, lo, hi);
  EXPECT_EQ(p.pieces, 3);
  EXPECT_EQ(p.kept, 9u);
  EXPECT_EQ(m.count(), 9u);  // the mask holds 1 on the piece kept and 0 elsewhere
  EXPECT_EQ(m.v[mask_index(m.dims, 6, 6, 6)], 0);
  EXPECT_EQ(lo, (std::array<int, 3>{1, 1, 1}));
  EXPECT_EQ(hi, (std::array<int, 3>{3, 3, 3}));
}

TEST(KeepLargestPiece, AnEmptyMaskHasNoPiece) {
  Mask m({3, 3, 3});
  std::array<int, 3> lo{0, 0, 0}, hi{2, 2, 2};
  const LargestPiece p = keep_largest_piece(m.v, m.dims, lo, hi);
  EXPECT_EQ(p.pieces, 0);
  EXPECT_EQ(p.kept, 0u);
}

TEST(FaceVoxels, CountsTheVoxelsOnEachFaceTheBoxReaches) {
  Mask m({5, 6, 7});
  m.box({0, 2, 1}, {2, 3, 6});  // on i = 0 (2 x 6 voxels) and on k = 6 (3 x 2)
  const FaceVoxels f = face_voxels(m.v, m.dims, {0, 2, 1}, {2, 3, 6});
  EXPECT_EQ(f[0][0], 12u);
  EXPECT_EQ(f[0][1], 0u);
  EXPECT_EQ(f[1][0], 0u);
  EXPECT_EQ(f[1][1], 0u);
  EXPECT_EQ(f[2][0], 0u);
  EXPECT_EQ(f[2][1], 6u);
  EXPECT_EQ(face_name(2, 1, m.dims), "k = 6");
  EXPECT_EQ(face_name(0, 0, m.dims, "="), "i=0");
}

TEST(FindBranches, AYSplitsIntoATrunkAndTwoArms) {
  // Along k: a 3 x 3 trunk on slices 0 to 9, then two 3 x 3 arms far apart on slices 10 to 19.
  Mask m({12, 5, 20});
  m.box({4, 1, 0}, {6, 3, 9});
  m.box({0, 1, 10}, {2, 3, 19});
  m.box({9, 1, 10}, {11, 3, 19});
  // The arms join the trunk's last slice within one pixel: the trunk spreads there.
  m.box({2, 1, 9}, {9, 3, 9});
  const std::size_t voxels = m.count();
  const Branching br = find_branches(m.v, m.dims, {0, 1, 0}, {11, 3, 19}, 2, voxels);
  ASSERT_EQ(br.branches.size(), 3u);
  EXPECT_EQ(br.axis, 2);
  EXPECT_EQ(br.piece_at.size(), 20u);  // one map per slice of the box
  // The trunk is branch 0 (its pieces come first, slice by slice), going into both arms.
  EXPECT_EQ(br.branches[0].size(), 10u);
  const auto [from, into] = br.neighbours(0);
  EXPECT_TRUE(from.empty());
  EXPECT_EQ(into.size(), 2u);
  for (std::size_t k = 1; k < 3; ++k) {
    EXPECT_EQ(br.branches[k].size(), 10u);
    EXPECT_EQ(br.neighbours(k).first, std::vector<int>{0});
  }
  // Every voxel is in one piece.
  double total = 0;
  for (const auto& p : br.pieces) total += p.size;
  EXPECT_EQ(total, static_cast<double>(voxels));
}

TEST(FindBranches, AStraySmallPieceFormsNoBranch) {
  // A rod of 3 x 3 on slices 0 to 11 and one voxel beside it on slices 4 to 5, apart from it.
  Mask m({8, 3, 12});
  m.box({0, 0, 0}, {2, 2, 11});
  m.set(6, 1, 4);
  m.set(6, 1, 5);
  const Branching br = find_branches(m.v, m.dims, {0, 0, 0}, {7, 2, 11}, 2, m.count());
  EXPECT_EQ(br.branches.size(), 1u);
  int left_out = 0;
  for (const auto& p : br.pieces) left_out += p.kept ? 0 : 1;
  EXPECT_EQ(left_out, 2);
}
