// Evaluation: 1e6 random material points (span search + basis per point) with the kernels this CPU
// gets and with the SSE2 ones (the baseline run alongside), and a 100^3 grid by sum factorisation
// against the same grid evaluated point by point.
#include "bench_common.hpp"

#include <benchmark/benchmark.h>

#include <random>

using namespace bsolid;

namespace {
const BSplineSolid& solid64() {
  static const BSplineSolid s = TensorFit(bench::tube_spec(64)).solve(bench::tube_samples(64));
  return s;
}
}  // namespace

static void evaluate_random_points(benchmark::State& state, PointsKernel kernel) {
  const BSplineSolid& s = solid64();
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<MaterialCoords> params(1000000);
  for (auto& p : params) p = MaterialCoords(U(rng), U(rng), U(rng));
  for (auto _ : state) {
    std::vector<Point> x = evaluate_points(s, params, kernel);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["points"] = double(params.size());
}

// The kernel this CPU gets (AVX2 when it has it).
static void BM_EvaluatePoints(benchmark::State& state) {
  if (!points_avx2_available()) state.SetLabel("no AVX2: baseline kernel");
  evaluate_random_points(state, PointsKernel::automatic);
}
BENCHMARK(BM_EvaluatePoints)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same with the baseline kernel (two points per SSE2 register), the baseline of the above.
static void BM_EvaluatePointsSSE2(benchmark::State& state) {
  evaluate_random_points(state, PointsKernel::baseline);
}
BENCHMARK(BM_EvaluatePointsSSE2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The part of BM_EvaluatePoints no kernel can speed up: the result vector of 1e6 points (24 MB),
// allocated and zeroed by std::vector.
static void BM_EvaluatePointsOutputOnly(benchmark::State& state) {
  for (auto _ : state) {
    std::vector<Point> x(1000000);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_EvaluatePointsOutputOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_EvaluatePointsSerial(benchmark::State& state) {
  const BSplineSolid& s = solid64();
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<MaterialCoords> params(1000000);
  for (auto& p : params) p = MaterialCoords(U(rng), U(rng), U(rng));
  std::vector<Point> x(params.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < params.size(); ++i)
      x[i] = s.evaluate(params[i].u, params[i].v, params[i].w);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_EvaluatePointsSerial)->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_EvaluateGrid(benchmark::State& state) {
  const BSplineSolid& s = solid64();
  for (auto _ : state) {
    GridSamples g =
        evaluate_grid(s, uniform_parameters(s.knots(0), 100), uniform_parameters(s.knots(1), 100),
                      uniform_parameters(s.knots(2), 100));
    benchmark::DoNotOptimize(g.x.data());
  }
  state.counters["points"] = 1e6;
}
BENCHMARK(BM_EvaluateGrid)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same 100^3 grid through evaluate_points: what sum factorisation saves.
static void BM_EvaluateGridPointwise(benchmark::State& state) {
  const BSplineSolid& s = solid64();
  const auto u = uniform_parameters(s.knots(0), 100);
  std::vector<MaterialCoords> params;
  for (double w : u)
    for (double v : u)
      for (double x : u) params.emplace_back(x, v, w);
  for (auto _ : state) {
    std::vector<Point> x = evaluate_points(s, params);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_EvaluateGridPointwise)->Unit(benchmark::kMillisecond)->UseRealTime();
