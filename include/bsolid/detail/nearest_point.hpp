#pragma once
// The nearest of a fixed set of points, exactly, by a uniform grid of buckets: the fibre link a
// contraction's output fields sample at each point of every frame (contraction/fibres.hpp), where a
// scan of every link per output point was a third of a simulation's time.
#include <bsolid/types.hpp>

#include <glm/common.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace bsolid::detail {

class NearestPoint {
 public:
  NearestPoint() = default;

  /// About one point per bucket; the points are copied.
  explicit NearestPoint(std::span<const Point> points) : points_(points.begin(), points.end()) {
    if (points.empty()) return;
    lo_ = hi_ = points[0];
    for (const Point& p : points) lo_ = glm::min(lo_, p), hi_ = glm::max(hi_, p);
    const int per_axis =
        std::max(1, static_cast<int>(std::cbrt(static_cast<double>(points.size()))));
    double size = 0;
    for (int a = 0; a < 3; ++a) {
      const double extent = hi_[a] - lo_[a];
      n_[a] = extent > 0 ? per_axis : 1;
      cell_[a] = extent > 0 ? extent / n_[a] : 1.0;
      size = std::max({size, std::abs(lo_[a]), std::abs(hi_[a]), cell_[a]});
    }
    // A point's bucket (a rounded division) and the bucket faces (a rounded product) may disagree
    // by a few ulps of the coordinates: the stopping bound is lowered by far more than that.
    slack_ = 1e-12 * size;
    start_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2] + 1, 0);
    std::vector<std::size_t> bucket(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto c = cell_of(points[i]);
      bucket[i] = flat(c[0], c[1], c[2]);
      ++start_[bucket[i] + 1];
    }
    for (std::size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
    order_.resize(points.size());
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i) order_[fill[bucket[i]]++] = i;
  }

  /// The index of the point nearest m (Euclidean), the lowest index among equally near ones: the
  /// answer of a scan that keeps the first strictly nearer point. Buckets are searched in growing
  /// shells until no unsearched bucket can hold a point as near.
  std::size_t nearest(const Point& m) const {
    std::size_t best = 0;
    double bd = std::numeric_limits<double>::infinity();
    if (points_.empty()) return best;
    const auto c = cell_of(m);
    const int most = std::max({n_[0], n_[1], n_[2]});
    for (int r = 0; r < most; ++r) {
      std::array<int, 3> lo, hi;
      for (int a = 0; a < 3; ++a)
        lo[a] = std::max(c[a] - r, 0), hi[a] = std::min(c[a] + r, n_[a] - 1);
      for (int k = lo[2]; k <= hi[2]; ++k)
        for (int j = lo[1]; j <= hi[1]; ++j)
          for (int i = lo[0]; i <= hi[0]; ++i) {
            // The shell only: buckets at Chebyshev distance r from c.
            if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2])}) != r)
              continue;
            const std::size_t b = flat(i, j, k);
            for (std::size_t s = start_[b]; s < start_[b + 1]; ++s) {
              const std::size_t f = order_[s];
              const Vector d = points_[f] - m;
              const double dd = glm::dot(d, d);
              if (dd < bd || (dd == bd && f < best)) bd = dd, best = f;
            }
          }
      // Unsearched buckets lie beyond a face of the block searched so far; the nearest such face
      // (one with buckets beyond it) bounds their distance from below.
      double bound = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        if (lo[a] > 0) bound = std::min(bound, m[a] - (lo_[a] + lo[a] * cell_[a]));
        if (hi[a] < n_[a] - 1) bound = std::min(bound, (lo_[a] + (hi[a] + 1) * cell_[a]) - m[a]);
      }
      if (bound == std::numeric_limits<double>::infinity()) break;  // every bucket searched
      bound -= slack_ + 1e-12 * std::max({std::abs(m[0]), std::abs(m[1]), std::abs(m[2])});
      if (bound > 0 && bound * bound > bd) break;
    }
    return best;
  }

 private:
  std::array<int, 3> cell_of(const Point& p) const {
    std::array<int, 3> c;
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(static_cast<int>(std::floor((p[a] - lo_[a]) / cell_[a])), 0, n_[a] - 1);
    return c;
  }
  std::size_t flat(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * n_[1] + j) * n_[0] + i;
  }

  std::vector<Point> points_;
  Point lo_{0.0}, hi_{0.0};
  double slack_ = 0;
  std::array<int, 3> n_{1, 1, 1};
  std::array<double, 3> cell_{1, 1, 1};
  std::vector<std::size_t> start_, order_;  // bucket b holds order_[start_[b] .. start_[b + 1])
};

}  // namespace bsolid::detail
