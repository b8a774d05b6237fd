// bsolid::core alone: a CVSF written in code (a torus segment, the shape of a curved muscle belly),
// fitted with fit_solid (Stages 3-4 of the paper's pipeline), evaluated, measured, and converted to
// Bezier form. Prints the volume against the closed form and exits non-zero if they disagree.
//
//   core_fit [nv nw]     control points around and along (default 16 8)
#include <bsolid/bsolid.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

// The CVSF concept (bsolid/cvsf.hpp): a point for each (u, v, w) in [0, 1]^3 and which directions
// are closed. u runs from the tube's axis to its surface, v around it (closed), w along the arc.
struct TorusSegment {
  double a = 4, R = 20, angle = std::numbers::pi / 2;  // tube radius, arc radius, arc angle
  bsolid::Axes3 closed() const { return {false, true, false}; }
  bsolid::Point operator()(double u, double v, double w) const {
    const double t = 2 * std::numbers::pi * v, phi = angle * w;
    const double r = R + a * u * std::cos(t);
    return {r * std::cos(phi), r * std::sin(phi), a * u * std::sin(t)};
  }
  double volume() const { return std::numbers::pi * a * a * R * angle; }  // Pappus
};

int main(int argc, char** argv) {
  const int nv = argc > 1 ? std::atoi(argv[1]) : 16, nw = argc > 2 ? std::atoi(argv[2]) : 8;
  const TorusSegment torus;
  // Linear across (the axis to the surface), quadratic around and along.
  const bsolid::BSplineSolid solid = bsolid::fit_solid(
      torus, bsolid::SolidShape{{2, nv, nw}, {1, 2, 2}}, bsolid::CvsfSampling::AtMaxima);

  // Evaluate: the solid against the CVSF on the surface u = 1 (fit error).
  double worst = 0;
  for (int i = 0; i <= 20; ++i)
    for (int k = 0; k <= 20; ++k) {
      const double v = i / 20.0, w = k / 20.0;
      worst = std::max(worst, glm::length(solid.evaluate(1, v, w) - torus(1, v, w)));
    }
  const bsolid::MassProperties m = bsolid::mass_properties(solid, 1.0);
  const bsolid::JacobianRange j = bsolid::jacobian_range(solid, 8);
  const bsolid::BezierSolid bezier = bsolid::bezier_solid(solid);
  // The volume is signed by the parameterisation's handedness; the torus' is positive.
  const double V = std::abs(m.volume), rel = (V - torus.volume()) / torus.volume();

  std::printf("control     %d x %d x %d distinct, degrees 1, 2, 2\n", solid.distinct(0),
              solid.distinct(1), solid.distinct(2));
  std::printf("volume      %.4f (closed form %.4f, %+.2e relative)\n", V, torus.volume(), rel);
  std::printf("centroid    %.4f %.4f %.4f\n", m.centroid.x, m.centroid.y, m.centroid.z);
  std::printf("det J       %.4g .. %.4g (one sign: no fold)\n", j.min, j.max);
  std::printf("surface     max distance to the torus %.3g (tube radius %.3g)\n", worst, torus.a);
  std::printf("bezier      %d x %d x %d boxes, x(0.5, 0.3, 0.7) = %.6f (B-spline %.6f)\n",
              bezier.spans(0), bezier.spans(1), bezier.spans(2), bezier.evaluate(0.5, 0.3, 0.7).x,
              solid.evaluate(0.5, 0.3, 0.7).x);
  // 16 x 8 quadratic control points approximate the torus to 2e-4 in volume; 1e-3 catches a broken
  // fit without depending on the last digits.
  return std::abs(rel) < 1e-3 && j.min * j.max > 0 ? 0 : 1;
}
