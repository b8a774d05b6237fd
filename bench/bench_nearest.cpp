// The fibre link a contraction's output fields sample at each output point
// (contraction/fibres.hpp): the bucket grid of detail/nearest_point.hpp against the scan of every
// link it replaced, the baseline run alongside. The links' midpoints of a 10 x 16 x 20 control
// lattice (v closed: 10 x 16 x 19 links along w, in material coordinates); the queries, the points
// of a 4 x 33 x 41 tessellation of [0,1]^3 as bssim writes them per frame.
#include <bsolid/detail/nearest_point.hpp>

#include <benchmark/benchmark.h>

#include <vector>

using namespace bsolid;

namespace {
const std::vector<Point>& midpoints() {
  static const std::vector<Point> m = [] {
    std::vector<Point> p;
    for (int k = 0; k < 19; ++k)
      for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 10; ++i) p.emplace_back(i / 9.0, j / 16.0, (k + 0.5) / 19.0);
    return p;
  }();
  return m;
}
const std::vector<Point>& queries() {
  static const std::vector<Point> q = [] {
    std::vector<Point> p;
    for (int k = 0; k < 41; ++k)
      for (int j = 0; j < 33; ++j)
        for (int i = 0; i < 4; ++i) p.emplace_back(i / 3.0, j / 32.0, k / 40.0);
    return p;
  }();
  return q;
}
}  // namespace

static void BM_NearestFibre_Scan(benchmark::State& state) {
  const auto& pts = midpoints();
  for (auto _ : state)
    for (const Point& m : queries()) {
      std::size_t best = 0;
      double bd = INFINITY;
      for (std::size_t f = 0; f < pts.size(); ++f) {
        const Vector d = pts[f] - m;
        const double dd = glm::dot(d, d);
        if (dd < bd) bd = dd, best = f;
      }
      benchmark::DoNotOptimize(best);
    }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(queries().size()));
}
BENCHMARK(BM_NearestFibre_Scan)->Unit(benchmark::kMillisecond);

static void BM_NearestFibre_Grid(benchmark::State& state) {
  const detail::NearestPoint grid(midpoints());
  for (auto _ : state)
    for (const Point& m : queries()) benchmark::DoNotOptimize(grid.nearest(m));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(queries().size()));
}
BENCHMARK(BM_NearestFibre_Grid)->Unit(benchmark::kMillisecond);
