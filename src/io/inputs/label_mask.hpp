#pragma once
// Private (inputs/label_mask.cpp): one label's binary mask in a label volume's index grid (1 =
// the label, i fastest, then j, then k): its largest 26-connected piece, its voxels on the image's
// faces, and its branches (the pieces of each slice tracked from slice to slice). No VTK.
#include "io/inputs/branches.hpp"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace bsolid::io::detail {

/// The index axes' names, in notes and messages.
inline const char* const kAxisName[3] = {"i", "j", "k"};

/// Voxel (i, j, k) of a mask of `dims`.
inline std::size_t mask_index(const std::array<int, 3>& dims, int i, int j, int k) {
  return (static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i;
}

/// The two in-plane axes of a slice across `axis`, in order: (b, c).
inline std::array<int, 2> slice_axes(int axis) {
  return {axis == 0 ? 1 : 0, axis == 2 ? 1 : 2};
}

struct LargestPiece {
  std::size_t kept = 0;  ///< voxels of the largest piece
  int pieces = 0;
};

/// Keeps only the largest 26-connected piece of `mask` (1 = the label) and shrinks [lo, hi] to it.
LargestPiece keep_largest_piece(std::vector<unsigned char>& mask, const std::array<int, 3>& dims,
                                std::array<int, 3>& lo, std::array<int, 3>& hi);

/// The voxels of `mask` on each face of the image: [axis][0] on index 0, [axis][1] on the last
/// index. Only the faces the bounding box [lo, hi] reaches can hold any, so only those are visited.
using FaceVoxels = std::array<std::array<std::size_t, 2>, 3>;
FaceVoxels face_voxels(const std::vector<unsigned char>& mask, const std::array<int, 3>& dims,
                       const std::array<int, 3>& lo, const std::array<int, 3>& hi);

/// "k = 25" in notes, "k=25" in the outputs.
std::string face_name(int axis, int end, const std::array<int, 3>& dims, const char* eq = " = ");

/// Branching: a label whose slices hold several pieces. The pieces of each slice (4-connected, as
/// marching squares separates them) are tracked from slice to slice by overlap, 26-connected as
/// keep_largest_piece joins voxels: a piece and a piece of the next slice overlap when they come
/// within one pixel of each other. A branch is a run of pieces, one per slice, each overlapping
/// only the next and that one only it; where two merge into one, or one splits, the branches meet
/// at the slab boundary between their slices, as the voxels do (each solid runs half a slice
/// beyond its end contours), so no voxel is counted twice.
struct Branching : PieceGraph {
  /// Per slice from lo[axis], the piece of each pixel of the in-plane bounding box (-1: none).
  std::vector<std::vector<int>> piece_at;
  std::array<int, 3> lo{}, hi{};
  int axis = 2;
};

/// The branches of `mask` (`voxels` of them, in [lo, hi]) sliced along `axis`, pruned by
/// PieceGraph::prune (stray pieces left out; a branch's pieces average at least 9 pixels).
Branching find_branches(const std::vector<unsigned char>& mask, const std::array<int, 3>& dims,
                        const std::array<int, 3>& lo, const std::array<int, 3>& hi, int axis,
                        std::size_t voxels);

}  // namespace bsolid::io::detail
