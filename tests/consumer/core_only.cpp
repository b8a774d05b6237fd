// Uses bsolid::core alone: fit a solid to an analytic CVSF (an elliptic cylinder) and check its
// volume against the closed form pi a b h.
#include <bsolid/bsolid.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>

struct EllipticCylinder {
  double a = 3, b = 2, h = 10;
  bsolid::Axes3 closed() const { return {false, true, false}; }
  bsolid::Point operator()(double u, double v, double w) const {
    const double t = 2 * std::numbers::pi * v;
    return {u * a * std::cos(t), u * b * std::sin(t), h * w};
  }
};

int main() {
  const EllipticCylinder c;
  const auto solid = bsolid::fit_solid(c, bsolid::SolidShape{{2, 32, 4}, {1, 2, 2}});
  const double V = bsolid::volume(solid), exact = std::numbers::pi * c.a * c.b * c.h;
  std::printf("volume %.6f, closed form %.6f\n", V, exact);
  // 32 quadratic control points around approximate the ellipse to well under 0.1% in area.
  return std::abs(V - exact) < 1e-3 * exact ? 0 : 1;
}
