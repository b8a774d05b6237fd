// One label's mask (label_mask.hpp): its largest piece, its voxels on the image's faces, its
// branches.
#include "io/inputs/label_mask.hpp"

#include <algorithm>
#include <utility>

namespace bsolid::io::detail {

LargestPiece keep_largest_piece(std::vector<unsigned char>& mask, const std::array<int, 3>& dims,
                                std::array<int, 3>& lo, std::array<int, 3>& hi) {
  const auto at = [&](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i;
  };
  // Flood from `seed`, setting every voxel of its piece from `from` to `to`; returns its size.
  std::vector<std::array<int, 3>> stack;
  const auto flood = [&](std::array<int, 3> seed, unsigned char from, unsigned char to) {
    std::size_t size = 0;
    stack.assign(1, seed);
    mask[at(seed[0], seed[1], seed[2])] = to;
    while (!stack.empty()) {
      const auto [i, j, k] = stack.back();
      stack.pop_back();
      ++size;
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int x = i + di, y = j + dj, z = k + dk;
            if (x < lo[0] || y < lo[1] || z < lo[2] || x > hi[0] || y > hi[1] || z > hi[2])
              continue;
            unsigned char& v = mask[at(x, y, z)];
            if (v != from) continue;
            v = to;
            stack.push_back({x, y, z});
          }
    }
    return size;
  };
  LargestPiece r;
  std::array<int, 3> best{};
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i)
        if (mask[at(i, j, k)] == 1) {
          const std::size_t size = flood({i, j, k}, 1, 2);
          ++r.pieces;
          if (size > r.kept) r.kept = size, best = {i, j, k};
        }
  if (r.pieces == 0) return r;
  flood(best, 2, 3);
  std::array<int, 3> nlo{dims}, nhi{-1, -1, -1};
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        unsigned char& v = mask[at(i, j, k)];
        v = v == 3;
        if (!v) continue;
        const int ijk[3] = {i, j, k};
        for (int a = 0; a < 3; ++a)
          nlo[a] = std::min(nlo[a], ijk[a]), nhi[a] = std::max(nhi[a], ijk[a]);
      }
  lo = nlo, hi = nhi;
  return r;
}

FaceVoxels face_voxels(const std::vector<unsigned char>& mask, const std::array<int, 3>& dims,
                       const std::array<int, 3>& lo, const std::array<int, 3>& hi) {
  FaceVoxels n{};
  for (int a = 0; a < 3; ++a)
    for (int end = 0; end < 2; ++end) {
      const int plane = end == 0 ? 0 : dims[a] - 1;
      if (plane != (end == 0 ? lo[a] : hi[a])) continue;
      const int b = a == 0 ? 1 : 0, c = a == 2 ? 1 : 2;
      for (int y = lo[c]; y <= hi[c]; ++y)
        for (int x = lo[b]; x <= hi[b]; ++x) {
          int ijk[3];
          ijk[a] = plane, ijk[b] = x, ijk[c] = y;
          n[a][end] +=
              mask[(static_cast<std::size_t>(ijk[2]) * dims[1] + ijk[1]) * dims[0] + ijk[0]];
        }
    }
  return n;
}

std::string face_name(int axis, int end, const std::array<int, 3>& dims, const char* eq) {
  return kAxisName[axis] + std::string(eq) + std::to_string(end == 0 ? 0 : dims[axis] - 1);
}

Branching find_branches(const std::vector<unsigned char>& mask, const std::array<int, 3>& dims,
                        const std::array<int, 3>& lo, const std::array<int, 3>& hi, int axis,
                        std::size_t voxels) {
  Branching br;
  br.lo = lo, br.hi = hi, br.axis = axis;
  const int b = axis == 0 ? 1 : 0, c = axis == 2 ? 1 : 2;
  const int w = hi[b] - lo[b] + 1, h = hi[c] - lo[c] + 1;
  const auto voxel = [&](int s, int x, int y) {
    int ijk[3];
    ijk[axis] = s, ijk[b] = lo[b] + x, ijk[c] = lo[c] + y;
    return mask[(static_cast<std::size_t>(ijk[2]) * dims[1] + ijk[1]) * dims[0] + ijk[0]];
  };
  std::vector<std::pair<int, int>> stack;
  for (int s = lo[axis]; s <= hi[axis]; ++s) {
    std::vector<int> at(static_cast<std::size_t>(w) * h, -1);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (!voxel(s, x, y) || at[static_cast<std::size_t>(y) * w + x] >= 0) continue;
        const int id = static_cast<int>(br.pieces.size());
        br.pieces.push_back({s, 0.0, {}, {}, true});
        stack.assign(1, {x, y});
        at[static_cast<std::size_t>(y) * w + x] = id;
        while (!stack.empty()) {
          const auto [px, py] = stack.back();
          stack.pop_back();
          br.pieces[id].size += 1;
          const int nx[4] = {px - 1, px + 1, px, px}, ny[4] = {py, py, py - 1, py + 1};
          for (int q = 0; q < 4; ++q) {
            if (nx[q] < 0 || ny[q] < 0 || nx[q] >= w || ny[q] >= h) continue;
            int& a = at[static_cast<std::size_t>(ny[q]) * w + nx[q]];
            if (a >= 0 || !voxel(s, nx[q], ny[q])) continue;
            a = id;
            stack.push_back({nx[q], ny[q]});
          }
        }
      }
    // Overlaps with the slice below, within one pixel.
    if (!br.piece_at.empty()) {
      const auto& down = br.piece_at.back();
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const int a = at[static_cast<std::size_t>(y) * w + x];
          if (a < 0) continue;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int X = x + dx, Y = y + dy;
              if (X < 0 || Y < 0 || X >= w || Y >= h) continue;
              const int d = down[static_cast<std::size_t>(Y) * w + X];
              if (d >= 0) br.link(d, a);
            }
        }
    }
    br.piece_at.push_back(std::move(at));
  }
  br.prune(static_cast<double>(voxels), 9);
  return br;
}

}  // namespace bsolid::io::detail
