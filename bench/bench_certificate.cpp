// The fold certificate's cost on a contour-like solid of 3 x 32 x 19 control points (degrees 1, 2,
// 2, v closed, a collapsed axis), against the sampled preview jacobian_range (4^3 cell centres per
// knot-span box) on the same solid, the baseline run alongside; and on a 40^3 lattice (38^3 boxes,
// degree 2), against the two-pass certificate it replaced (tests/fold_certificate_reference.hpp):
// BM_CertifyJacobianBig over BM_CertifyJacobianBigReference is the speed-up, measured in one run.
#include "fold_certificate_reference.hpp"

#include <bsolid/fit.hpp>
#include <bsolid/fold_certificate.hpp>
#include <bsolid/measures.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

using namespace bsolid;

namespace {
// A bent, tapered, lobed tube as the contour plug-in maps one: u radial from the axis.
struct LobedTube {
  Axes3 closed() const { return {false, true, false}; }
  Point operator()(double u, double v, double w) const {
    const double t = 2 * std::numbers::pi * v;
    const double r = (12 + 4 * std::sin(std::numbers::pi * w)) * (1 + 0.15 * std::cos(3 * t));
    const Point axis(30 * std::sin(1.2 * w), 0, 250 * w);
    return axis + u * r * Point(std::cos(t), 0.7 * std::sin(t), 0.0);
  }
};
// A bent, tapered box, not affine (its boxes' bounds differ), fold-free.
struct BentBox {
  Axes3 closed() const { return {false, false, false}; }
  Point operator()(double u, double v, double w) const {
    const double s = 1 - 0.3 * w;
    return Point(s * (20 * u - 10) + 4 * std::sin(3 * w), s * (16 * v - 8), 60 * w + 2 * u * v);
  }
};
const BSplineSolid& big_solid() {
  static const BSplineSolid s = fit_solid(BentBox{}, SolidShape{{40, 40, 40}, {2, 2, 2}});
  return s;
}
const BSplineSolid& solid() {
  static const BSplineSolid s = fit_solid(LobedTube{}, SolidShape{{3, 32, 19}, {1, 2, 2}});
  return s;
}
}  // namespace

static void BM_CertifyJacobian(benchmark::State& state) {
  const BSplineSolid& s = solid();
  FoldCertificate c;
  for (auto _ : state) {
    c = certify_jacobian(s);
    benchmark::DoNotOptimize(c.lower);
  }
  state.counters["fold_free"] = c.fold_free();
  state.counters["boxes"] = static_cast<double>(c.boxes_examined);
  state.counters["lower"] = c.lower;
}
BENCHMARK(BM_CertifyJacobian)->Unit(benchmark::kMillisecond);

static void BM_SampledJacobianRange(benchmark::State& state) {
  const BSplineSolid& s = solid();
  for (auto _ : state) {
    const JacobianRange r = jacobian_range(s);
    benchmark::DoNotOptimize(r.min);
  }
}
BENCHMARK(BM_SampledJacobianRange)->Unit(benchmark::kMillisecond);

// The same lattice, the new certificate and the old one: their ratio is the speed-up.
template <FoldCertificate (*Certify)(const BSplineSolid&, const FoldCertificateOptions&)>
static void certify_big(benchmark::State& state) {
  const BSplineSolid& s = big_solid();
  FoldCertificate c;
  for (auto _ : state) {
    c = Certify(s, {});
    benchmark::DoNotOptimize(c.lower);
  }
  state.counters["boxes"] = static_cast<double>(c.boxes_examined);
  state.counters["lower"] = c.lower;
}
static void BM_CertifyJacobianBig(benchmark::State& state) {
  certify_big<certify_jacobian>(state);
}
BENCHMARK(BM_CertifyJacobianBig)->Unit(benchmark::kMillisecond);
static void BM_CertifyJacobianBigReference(benchmark::State& state) {
  certify_big<reference::certify_jacobian>(state);
}
BENCHMARK(BM_CertifyJacobianBigReference)->Unit(benchmark::kMillisecond);
