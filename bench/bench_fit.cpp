// Eq. 2 on a tensor grid: the direction-by-direction banded solve (TensorFit) against the same B
// assembled and solved by Eigen's SparseLU (fit_scattered), the baseline run alongside.
#include "bench_common.hpp"

#include <bsolid/fit_scattered.hpp>

#include <benchmark/benchmark.h>

using namespace bsolid;

static void BM_FitTensor(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<Point> x = bench::tube_samples(n);
  double err = 0, extra = 0;
  for (auto _ : state) {
    const double before = bench::heap_in_use();
    bench::reset_peak();
    const TensorFit fit(bench::tube_spec(n));
    const BSplineSolid s = fit.solve(x);
    extra = bench::heap_peak() - before;
    benchmark::DoNotOptimize(s.control_points().data());
    state.PauseTiming();
    // Exactness: the solid at u_max against samples spread over the lattice.
    for (int c = 0; c < 64; ++c) {
      const int i = (c * 7) % n, j = (c * 13) % n, k = (c * 5) % n;
      const Point y = s.evaluate(fit.parameters(0)[i], fit.parameters(1)[j], fit.parameters(2)[k]);
      err = std::max(err, glm::length(y - x[(static_cast<std::size_t>(k) * n + j) * n + i]));
    }
    state.ResumeTiming();
  }
  const double N = double(n) * n * n;
  state.counters["ctrl_pts"] = N;
  state.counters["per_ctrl_pt"] = benchmark::Counter(
      N, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["max_err"] = err;
  // Peak heap the fit adds to its input samples, over the bytes of the solid's control points
  // (wrapped ones included): 1 means it needs nothing but its output.
  state.counters["peak_mem_over_ctrl"] = extra / (N * (n + 2.0) / n * sizeof(Point));
}
BENCHMARK(BM_FitTensor)
    ->Arg(16)
    ->Arg(32)
    ->Arg(64)
    ->Arg(128)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

static void BM_FitSparseLU(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<Point> x = bench::tube_samples(n);
  const TensorFit fit(bench::tube_spec(n));  // only for the u_max parameters of each sample
  std::vector<MaterialCoords> params;
  params.reserve(x.size());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        params.emplace_back(fit.parameters(0)[i], fit.parameters(1)[j], fit.parameters(2)[k]);
  for (auto _ : state) {
    BSplineSolid s = fit_scattered(bench::tube_spec(n), params, x);
    benchmark::DoNotOptimize(s.control_points().data());
  }
  state.counters["ctrl_pts"] = double(n) * n * n;
}
BENCHMARK(BM_FitSparseLU)->Arg(16)->Arg(24)->Arg(32)->Unit(benchmark::kMillisecond)->UseRealTime();
