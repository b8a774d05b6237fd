#pragma once
// parallel_for over an index range: TBB when bsolid is built with it, std::thread otherwise.
#include <algorithm>
#include <cstddef>

#ifdef BSOLID_USE_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#else
#include <thread>
#include <vector>
#endif

namespace bsolid::detail {

/// Calls body(begin, end) on disjoint sub-ranges of [0, n); ranges smaller than `grain` stay whole.
template <class Body>
void parallel_for(std::ptrdiff_t n, std::ptrdiff_t grain, const Body& body) {
  if (n <= 0) return;
  if (n <= grain) {
    body(std::ptrdiff_t(0), n);
    return;
  }
#ifdef BSOLID_USE_TBB
  tbb::parallel_for(tbb::blocked_range<std::ptrdiff_t>(0, n, std::max<std::ptrdiff_t>(1, grain)),
                    [&](const tbb::blocked_range<std::ptrdiff_t>& r) { body(r.begin(), r.end()); });
#else
  const std::ptrdiff_t workers =
      std::max<std::ptrdiff_t>(1, std::min<std::ptrdiff_t>(std::thread::hardware_concurrency(),
                                                           n / std::max<std::ptrdiff_t>(1, grain)));
  std::vector<std::thread> pool;
  for (std::ptrdiff_t w = 0; w < workers; ++w)
    pool.emplace_back([&, w] { body(n * w / workers, n * (w + 1) / workers); });
  for (auto& th : pool) th.join();
#endif
}

}  // namespace bsolid::detail
