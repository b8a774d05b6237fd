// Stage 3 of the pipeline (Sect. 3.1): pair u_max with a uniform grid of CVSF parameters (the
// paper) or with the CVSF sampled at u_max itself? Fits a torus segment (circular section of
// radius a around an arc of radius R) both ways and measures the boundary's distance to the exact
// torus and the volume against Pappus' pi a^2 R Phi. Prints a table; not a timing benchmark.
#include <bsolid/fit.hpp>
#include <bsolid/measures.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>

using namespace bsolid;

namespace {
constexpr double kA = 4, kR = 20, kPhi = std::numbers::pi / 2;

struct TorusSegment {
  Axes3 closed() const { return {false, true, false}; }
  Point operator()(double u, double v, double w) const {
    const double phi = kPhi * w, th = 2 * std::numbers::pi * v;
    const double rho = kR + u * kA * std::cos(th);
    return {rho * std::cos(phi), rho * std::sin(phi), u * kA * std::sin(th)};
  }
};

// Largest distance from the solid's u = 1 face to the torus, on a dense (v, w) grid.
double boundary_error(const BSplineSolid& s) {
  double worst = 0;
  for (int j = 0; j < 200; ++j)
    for (int k = 0; k <= 100; ++k) {
      const Point p = s.evaluate(1.0, j / 200.0, k / 100.0);
      const double rho = std::hypot(p.x, p.y);
      worst = std::max(worst, std::abs(std::hypot(rho - kR, p.z) - kA));
    }
  return worst;
}
}  // namespace

int main() {
  const double exact = std::numbers::pi * kA * kA * kR * kPhi;
  std::printf("torus segment a = %g, R = %g, 90 degrees; degrees (1, 2, 2)\n", kA, kR);
  std::printf("%-14s %-10s %-16s %-16s\n", "control", "sampling", "boundary error", "volume error");
  for (int n : {8, 16, 32, 64}) {
    for (CvsfSampling mode : {CvsfSampling::Uniform, CvsfSampling::AtMaxima}) {
      const BSplineSolid s = fit_solid(TorusSegment{}, SolidShape{{3, n, n / 2}, {1, 2, 2}}, mode);
      const double V = volume(s);  // negative: this parameterisation is left-handed
      std::printf("3 x %2d x %2d    %-10s %-16.3e %-16.3e\n", n, n / 2,
                  mode == CvsfSampling::Uniform ? "uniform" : "at u_max", boundary_error(s) / kA,
                  std::abs(std::abs(V) - exact) / exact);
    }
  }
  std::printf("(errors relative to a and to the exact volume)\n");
}
