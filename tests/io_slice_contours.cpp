// Slice contours of a label's mask, alone (src/io/inputs/slice_contours.cpp): marching squares on
// small masks made here, the pixel-area match, the largest loop of each slice with the pieces,
// holes and gaps it leaves out, and the tip and dropout rules on outlines made here.
// Marching-squares vertices are edge midpoints (halves of whole numbers) and the shoelace sums of
// such small polygons are exact in double, so those areas are compared exactly. The pixel-area
// match steps by (count - area) / perimeter for at most six rounds; the perimeter overstates the
// area's growth where vertices move along corner bisectors (by 1.41 at a diamond's corners), so
// it converges linearly and stops short: its areas are compared to 1e-3 pixel^2 of the count
// (a diamond is the worst case, 1.7e-4 short) and its move to 1e-4 pixel of the exact one.
#include "io/inputs/slice_contours.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace bsolid;
using namespace bsolid::io::detail;

namespace {

// A mask of nb x nc pixels (b fastest) with the pixels of `set` on.
std::vector<unsigned char> pixels(int nb, int nc, const std::vector<std::array<int, 2>>& set) {
  std::vector<unsigned char> m(static_cast<std::size_t>(nb) * nc, 0);
  for (const auto& p : set) m[static_cast<std::size_t>(p[1]) * nb + p[0]] = 1;
  return m;
}

// Every pixel of the block [b0, b1] x [c0, c1].
std::vector<std::array<int, 2>> block(int b0, int b1, int c0, int c1) {
  std::vector<std::array<int, 2>> v;
  for (int c = c0; c <= c1; ++c)
    for (int b = b0; b <= b1; ++b) v.push_back({b, c});
  return v;
}

double shoelace(const std::vector<std::array<double, 2>>& p) {
  double a = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto &u = p[k], &v = p[(k + 1) % p.size()];
    a += 0.5 * (u[0] * v[1] - v[0] * u[1]);
  }
  return a;
}

// A counter-clockwise square of half side h centred at (x, y).
std::vector<std::array<double, 2>> square(double x, double y, double h) {
  return {{x - h, y - h}, {x + h, y - h}, {x + h, y + h}, {x - h, y + h}};
}

SliceContour slice(int s, std::vector<std::array<double, 2>> outline, std::size_t voxels = 1) {
  SliceContour c;
  c.slice = s;
  c.outline = std::move(outline);
  c.voxels = voxels;
  return c;
}

}  // namespace

TEST(MarchingSquares, OnePixelIsADiamondThroughItsEdgeMidpoints) {
  const auto loops = marching_squares(pixels(1, 1, {{0, 0}}), 1, 1);
  ASSERT_EQ(loops.size(), 1u);
  const auto& p = loops[0].points;
  ASSERT_EQ(p.size(), 4u);
  // It starts at the highest point (largest c) and runs counter-clockwise.
  EXPECT_EQ(p[0], (std::array<double, 2>{0, 0.5}));
  for (const auto& q : p) EXPECT_EQ(std::abs(q[0]) + std::abs(q[1]), 0.5);
  EXPECT_EQ(loops[0].area, 0.5);
  EXPECT_EQ(shoelace(p), 0.5);
}

TEST(MarchingSquares, ABlockCutsItsFourCorners) {
  const auto loops = marching_squares(pixels(5, 4, block(1, 3, 1, 2)), 5, 4);
  ASSERT_EQ(loops.size(), 1u);
  // 3 x 2 pixels less four corner triangles of 1/8.
  EXPECT_EQ(loops[0].area, 6 - 0.5);
  // The start: the largest c, and of those the largest b.
  EXPECT_EQ(loops[0].points[0], (std::array<double, 2>{3, 2.5}));
  for (const auto& q : loops[0].points) {
    EXPECT_GE(q[0], 0.5);
    EXPECT_LE(q[0], 3.5);
    EXPECT_GE(q[1], 0.5);
    EXPECT_LE(q[1], 2.5);
  }
}

TEST(MarchingSquares, AHoleRunsClockwise) {
  std::vector<std::array<int, 2>> ring = block(0, 2, 0, 2);
  ring.erase(std::find(ring.begin(), ring.end(), std::array<int, 2>{1, 1}));
  const auto loops = marching_squares(pixels(3, 3, ring), 3, 3);
  ASSERT_EQ(loops.size(), 2u);
  std::vector<double> areas = {loops[0].area, loops[1].area};
  std::sort(areas.begin(), areas.end());
  EXPECT_EQ(areas[0], -0.5);     // the hole: the unset pixel's diamond
  EXPECT_EQ(areas[1], 9 - 0.5);  // the outer boundary
}

TEST(MarchingSquares, ASaddleKeepsDiagonalPixelsApart) {
  // 4-connected: (0, 0) and (1, 1) touch only at a corner, so they are two loops.
  const auto loops = marching_squares(pixels(2, 2, {{0, 0}, {1, 1}}), 2, 2);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[0].area, 0.5);
  EXPECT_EQ(loops[1].area, 0.5);
}

TEST(MarchingSquares, NoPixelNoLoop) {
  EXPECT_TRUE(marching_squares(pixels(3, 3, {}), 3, 3).empty());
}

TEST(MatchPixelArea, GrowsTheOutlineToThePixelCount) {
  // A pixel's diamond (area 1/2) encloses one pixel centre: its vertices move out along the axes
  // by d with 2 (1/2 + d)^2 = 1.
  Loop one = marching_squares(pixels(1, 1, {{0, 0}}), 1, 1)[0];
  const double d = match_pixel_area(one);
  EXPECT_NEAR(d, std::sqrt(0.5) - 0.5, 1e-4);
  EXPECT_NEAR(one.area, 1.0, 1e-3);
  EXPECT_NEAR(shoelace(one.points), one.area, 1e-15);  // the area is the moved outline's

  Loop blk = marching_squares(pixels(5, 4, block(1, 3, 1, 2)), 5, 4)[0];
  const double e = match_pixel_area(blk);
  EXPECT_GT(e, 0);
  EXPECT_LT(e, 0.5);
  EXPECT_NEAR(blk.area, 6.0, 1e-3);
}

TEST(MatchPixelArea, RefusesAMoveOfMoreThanHalfAPixel) {
  // A tiny triangle around one pixel centre would have to grow by far more than half a pixel.
  Loop tiny;
  tiny.points = {{-0.01, -0.01}, {0.02, -0.01}, {-0.01, 0.02}};
  tiny.area = shoelace(tiny.points);
  const auto before = tiny.points;
  EXPECT_EQ(match_pixel_area(tiny), 0);
  EXPECT_EQ(tiny.points, before);
  // Fewer than three points: nothing to move.
  Loop two;
  two.points = {{0, 0}, {1, 0}};
  EXPECT_EQ(match_pixel_area(two), 0);
}

TEST(SliceContours, LargestLoopPerSliceWithWhatItLeavesOut) {
  // 4 x 4 x 5 voxels, sliced along k: k = 0 a block, k = 1 nothing (a gap), k = 2 a block and a
  // stray pixel (another piece), k = 3 a ring (a hole), k = 4 a block.
  const std::array<int, 3> dims{4, 4, 5};
  std::vector<unsigned char> mask(4 * 4 * 5, 0);
  const auto set = [&](int i, int j, int k) { mask[(k * 4 + j) * 4 + i] = 1; };
  for (const auto& p : block(0, 1, 0, 1)) set(p[0], p[1], 0);
  for (const auto& p : block(0, 1, 0, 1)) set(p[0], p[1], 2);
  set(3, 3, 2);
  for (const auto& p : block(0, 2, 0, 2))
    if (p != std::array<int, 2>{1, 1}) set(p[0], p[1], 3);
  for (const auto& p : block(1, 2, 1, 2)) set(p[0], p[1], 4);
  const SliceContours s = slice_contours(mask, dims, 2, 0, 4, 2.0);
  ASSERT_EQ(s.slices.size(), 4u);
  EXPECT_EQ(s.gaps, std::vector<int>{1});
  EXPECT_EQ(s.pieces_dropped, std::vector<int>{2});
  EXPECT_EQ(s.holes_dropped, std::vector<int>{3});
  // The stray pixel's and the hole's diamonds, 1/2 pixel each, at 2 mm^2 a pixel.
  EXPECT_EQ(s.dropped_area, 2.0);
  const std::vector<int> slices = {s.slices[0].slice, s.slices[1].slice, s.slices[2].slice,
                                   s.slices[3].slice};
  EXPECT_EQ(slices, (std::vector<int>{0, 2, 3, 4}));
  // Voxels count every set pixel of the slice, the pieces left out too.
  EXPECT_EQ(s.slices[1].voxels, 5u);
  EXPECT_EQ(s.slices[2].voxels, 8u);
  // Each outline is the pixel-area match of its largest loop (a 2 x 2 block: 4 pixel centres).
  EXPECT_NEAR(shoelace(s.slices[0].outline), 4.0, 1e-3);
  EXPECT_GT(s.slices[0].offset, 0);
  // The ring's outline is its outer boundary, grown to its 9 pixel centres (the hole is filled).
  EXPECT_NEAR(shoelace(s.slices[2].outline), 9.0, 1e-3);
}

TEST(SliceContours, InPlaneAxesAreTheOtherTwoInOrder) {
  // Sliced along i, a slice's pixels are (j, k): one voxel at j = 1, k = 2 on every slice.
  const std::array<int, 3> dims{3, 3, 4};
  std::vector<unsigned char> mask(3 * 3 * 4, 0);
  for (int i = 0; i < 3; ++i) mask[(2 * 3 + 1) * 3 + i] = 1;
  const SliceContours s = slice_contours(mask, dims, 0, 0, 2, 1.0);
  ASSERT_EQ(s.slices.size(), 3u);
  double b = 0, c = 0;
  for (const auto& p : s.slices[1].outline) b += p[0], c += p[1];
  const double n = static_cast<double>(s.slices[1].outline.size());
  EXPECT_NEAR(b / n, 1.0, 1e-12);  // the diamond's vertices are symmetric about its pixel
  EXPECT_NEAR(c / n, 2.0, 1e-12);
}

TEST(DropTips, ASmallEndSectionOffTheNextIsLeftOut) {
  const Vector b(1, 0, 0), c(0, 1, 0);
  // Sections of 4 x 4 pixels; slice 0 a 0.6-pixel square centred outside the next section.
  std::vector<SliceContour> s = {slice(0, square(3, 0, 0.3), 1), slice(1, square(0, 0, 2), 16),
                                 slice(2, square(0, 0, 2), 16), slice(3, square(0, 0, 2), 16),
                                 slice(4, square(0, 0, 2), 16)};
  const Tips t = drop_tips(s, b, c, 1.0);
  EXPECT_EQ(t.slices, std::vector<int>{0});
  EXPECT_EQ(t.voxels, 1u);
  EXPECT_TRUE(t.at_end[0]);
  EXPECT_FALSE(t.at_end[1]);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s.front().slice, 1);
}

TEST(DropTips, InsideTheNextSectionOnlyWhenFarToItsSide) {
  const Vector b(1, 0, 0), c(0, 1, 0);
  // A small last section centred 1.9 pixels off the axis, inside the next section: aside only
  // when 1.9 exceeds sqrt(3) times the step between slices.
  const auto stack = [] {
    return std::vector<SliceContour>{slice(0, square(0, 0, 2)), slice(1, square(0, 0, 2)),
                                     slice(2, square(0, 0, 2)), slice(3, square(0, 0, 2)),
                                     slice(4, square(1.9, 0, 0.05))};
  };
  auto near = stack();
  const Tips kept = drop_tips(near, b, c, 2.0);  // 1.9 < 3.46: the axis leans less than 60 deg
  EXPECT_TRUE(kept.slices.empty());
  EXPECT_EQ(near.size(), 5u);
  auto far = stack();
  const Tips left = drop_tips(far, b, c, 1.0);  // 1.9 > 1.73
  EXPECT_EQ(left.slices, std::vector<int>{4});
  EXPECT_TRUE(left.at_end[1]);
  EXPECT_EQ(far.back().slice, 3);
  // A tapering end centred on the axis is no tip, however small.
  std::vector<SliceContour> taper = {slice(0, square(0, 0, 0.1)), slice(1, square(0, 0, 2)),
                                     slice(2, square(0, 0, 2)), slice(3, square(0, 0, 2))};
  EXPECT_TRUE(drop_tips(taper, b, c, 1.0).slices.empty());
  // Three slices or fewer are left as they are.
  std::vector<SliceContour> short_stack = {slice(0, square(3, 0, 0.3)), slice(1, square(0, 0, 2)),
                                           slice(2, square(0, 0, 2))};
  EXPECT_TRUE(drop_tips(short_stack, b, c, 1.0).slices.empty());
}

TEST(DropDropouts, ASectionUnderATenthOfBothNeighboursIsLeftOut) {
  // Neighbours of 16 pixel^2: 1.44 (under 1.6) goes, 1.69 stays; an end slice is never one.
  std::vector<SliceContour> s = {slice(0, square(0, 0, 0.1)),  slice(1, square(0, 0, 2)),
                                 slice(2, square(0, 0, 0.6)),  slice(3, square(0, 0, 2)),
                                 slice(4, square(0, 0, 0.65)), slice(5, square(0, 0, 2))};
  EXPECT_EQ(drop_dropouts(s), std::vector<int>{2});
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s[2].slice, 3);
  EXPECT_EQ(s[3].slice, 4);
}
