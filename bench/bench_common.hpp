#pragma once
// Shared by the benchmarks: the test shape (a closed tube, degree 2) and peak-memory reading.
#include <bsolid/fit.hpp>

#include <atomic>

#include <cmath>
#include <numbers>
#include <vector>

namespace bsolid::bench {

// Degree 2 in every direction, v closed: the shape of a muscle fit.
inline FitSpec tube_spec(int n) {
  return FitSpec{{n, n, n}, {2, 2, 2}, {false, true, false}};
}

// Samples of a wavy elliptic tube on the n^3 grid (u fastest): a 3-vector field to fit.
inline std::vector<Point> tube_samples(int n) {
  std::vector<Point> x(static_cast<std::size_t>(n) * n * n);
  std::size_t at = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double u = (i + 1.0) / n, t = 2 * std::numbers::pi * j / n, w = double(k) / (n - 1);
        x[at++] = Point(u * (3 + std::sin(5 * w)) * std::cos(t), u * 2 * std::sin(t),
                        10 * w + 0.2 * std::cos(3 * t));
      }
  return x;
}

// Heap bytes in use and their peak since the last reset (alloc_counter.cpp).
extern std::atomic<long long> g_in_use, g_peak;
inline void reset_peak() {
  g_peak.store(g_in_use.load());
}
inline double heap_in_use() {
  return static_cast<double>(g_in_use.load());
}
inline double heap_peak() {
  return static_cast<double>(g_peak.load());
}

}  // namespace bsolid::bench
