#pragma once
// parallel_for over an index range: TBB when BSOLID_USE_TBB is defined, std::thread otherwise.
//
// BSOLID_USE_TBB is set by the CMake target: bsolid::core (in the build tree, or from
// find_package(bsolid)) defines it and links TBB::tbb when bsolid was configured with TBB found
// (find_package(TBB) in the top CMakeLists.txt; the package's config then finds TBB again). A
// program that only adds bsolid's include directory gets the std::thread fallback, unless it
// defines BSOLID_USE_TBB itself and links TBB. The fallback computes the same results (every
// parallel loop in bsolid writes disjoint outputs), but loses:
// - a thread pool: each call starts and joins up to hardware_concurrency() new threads (at most
//   one per `grain` of the range), a thread start-up on every call that small fits and grids feel;
// - load balancing: the range is cut into equal static pieces, so uneven work (curves of
//   different lengths, points clustered in a corner of a solid) waits for the slowest piece;
// - composition: a parallel loop inside another one starts its own threads (workers squared),
//   where TBB shares one pool;
// - exceptions: an exception thrown by the body on a worker thread ends the program
//   (std::terminate); with TBB it reaches the caller of parallel_for.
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
