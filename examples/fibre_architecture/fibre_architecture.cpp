// bsolid::core alone, as a biomechanist would use it: the fibres of a unipennate muscle written in
// code as if digitised layer by layer (straight fibres of length L at pennation theta to the
// tendon, between two parallel aponeuroses), fitted through the fibre CVSF (Sect. 5.2 of the
// paper), fibres traced and measured (length, pennation, PCSA, maximum isometric force) against
// the closed forms, then a short isometric contraction: the tendon force and the volume change.
// It includes only the headers it uses, not the umbrella <bsolid/bsolid.hpp>. Exits non-zero if
// the measured architecture disagrees with the closed form, or the contraction diverges.
//
//   fibre_architecture [noise_mm [seed]]   digitiser noise (default 0.15 mm), its generator's seed
#include <bsolid/architecture.hpp>
#include <bsolid/contraction.hpp>
#include <bsolid/fibre_cvsf.hpp>
#include <bsolid/fit.hpp>
#include <bsolid/measures.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <vector>

namespace {

constexpr double kDeg = std::numbers::pi / 180;

// The muscle, in mm: layers superficial to deep along the tendon z (A), fibres side to side along
// y (B), each fibre the segment E from the origin aponeurosis (the plane x = 0) to the insertion
// aponeurosis (x = L sin theta). The ideal solid is the parallelepiped of A, B and E.
struct Unipennate {
  double theta = 20 * kDeg, L = 60, depth = 70, width = 40;
  int layers = 10;
  bsolid::Vector E() const { return L * bsolid::Vector(std::sin(theta), 0, std::cos(theta)); }
  double volume() const { return L * width * depth * std::sin(theta); }  // |A . (B x E)|
  double pcsa() const { return volume() * std::cos(theta) / L; }
};

// Gaussian digitiser noise from std::mt19937's raw output (specified by the standard, so the same
// on every platform) by Box-Muller.
struct Noise {
  std::mt19937 rng;
  double sd;
  double unit() { return (rng() + 0.5) / 4294967296.0; }  // in (0, 1)
  double operator()() {
    const double r = std::sqrt(-2 * std::log(unit()));
    return sd * r * std::cos(2 * std::numbers::pi * unit());
  }
};

// Layers of 7 to 9 fibres, each digitised at 4 to 8 points (ends included, inner points jittered
// within their share of the fibre), one fibre digitised insertion to origin, as at the bench.
std::vector<bsolid::FibreCvsf::LayerPoints> digitise(const Unipennate& m, Noise& noise) {
  std::vector<bsolid::FibreCvsf::LayerPoints> layers(m.layers);
  for (int i = 0; i < m.layers; ++i) {
    const int fibres = 7 + i % 3;
    for (int j = 0; j < fibres; ++j) {
      const bsolid::Point base(0, m.width * j / (fibres - 1), m.depth * i / (m.layers - 1));
      const int points = 4 + (i + j) % 5;
      bsolid::FibreCvsf::FibrePoints f;
      for (int k = 0; k < points; ++k) {
        double s = static_cast<double>(k) / (points - 1);
        if (0 < k && k < points - 1) s += 0.6 * (noise.unit() - 0.5) / (points - 1);
        const double dx = noise(), dy = noise(), dz = noise();  // in this order on every compiler
        f.push_back(base + s * m.E() + bsolid::Vector(dx, dy, dz));
      }
      if (i == 3 && j == 2) std::reverse(f.begin(), f.end());
      layers[i].push_back(f);
    }
  }
  return layers;
}

}  // namespace

int main(int argc, char** argv) {
  const double noise_mm = argc > 1 ? std::atof(argv[1]) : 0.15;
  const unsigned seed = argc > 2 ? static_cast<unsigned>(std::atol(argv[2])) : 20020527u;
  const Unipennate muscle;
  Noise noise{std::mt19937(seed), noise_mm};

  // The fibre CVSF, and the solid fitted to it with a control layer per fibre layer, a control
  // column per fibre of the widest layer and, along w, as many as the most points on a fibre.
  const bsolid::FibreCvsf cvsf(digitise(muscle, noise));
  const bsolid::BSplineSolid solid =
      bsolid::fit_solid(cvsf, bsolid::SolidShape{cvsf.default_counts(), {2, 2, 2}});
  const bsolid::JacobianRange j = bsolid::jacobian_range(solid, 8);

  // 200 fibres traced from Sobol seeds over the (u, v) square and measured against the tendon.
  bsolid::FibreSampling sampling;
  sampling.count = 200;
  sampling.line_of_action = bsolid::Vector(0, 0, 1);
  bsolid::ContractionSetup setup;  // skeletal muscle: specific tension 60 N/cm^2
  bsolid::ArchitectureParameters parameters;
  parameters.specific_tension = setup.material.max_stress * 1e-6;  // Pa to N/mm^2
  const bsolid::Architecture a =
      bsolid::architectures(bsolid::sample_muscle_fibres({&solid}, sampling), parameters).front();

  const double length_err = a.length.mean / muscle.L - 1;
  const double pennation_err = (a.pennation.mean - muscle.theta) / kDeg;
  const double volume_err = a.volume / muscle.volume() - 1, pcsa_err = a.pcsa / muscle.pcsa() - 1;
  std::printf("fibre set   %d layers of 7 to 9 fibres, noise %.3g mm; %d fibre reversed\n",
              cvsf.layer_count(), noise_mm, cvsf.reversed_fibres());
  std::printf("solid       %d x %d x %d control points, degrees 2, 2, 2; det J %.4g .. %.4g\n",
              solid.distinct(0), solid.distinct(1), solid.distinct(2), j.min, j.max);
  std::printf("traced      %zu fibres, measured against the tendon (z)\n", a.fibres);
  std::printf("length      %.3f mm (sd %.3f; closed form %.3f, %+.2f%%)\n", a.length.mean,
              a.length.sd, muscle.L, 100 * length_err);
  std::printf("pennation   %.3f deg (sd %.3f; closed form %.3f, %+.3f deg)\n",
              a.pennation.mean / kDeg, a.pennation.sd / kDeg, muscle.theta / kDeg, pennation_err);
  std::printf("volume      %.1f mm^3 (closed form %.1f, %+.2f%%)\n", a.volume, muscle.volume(),
              100 * volume_err);
  std::printf("PCSA        %.2f mm^2 = V cos(theta) / L (closed form %.2f, %+.2f%%)\n", a.pcsa,
              muscle.pcsa(), 100 * pcsa_err);
  std::printf("max force   %.1f N at %.2f N/mm^2 (closed form %.1f N)\n", a.max_isometric_force,
              parameters.specific_tension, muscle.pcsa() * parameters.specific_tension);

  // Isometric contraction: both aponeuroses held, full excitation from t = 0, 100 steps of 1 ms.
  // It runs on a coarser fit of the same CVSF, 4 control points along the fibres: on the solid
  // above (8 along w, whose control polygons carry the digitiser noise) Contraction's linearly
  // implicit step diverged at 1 ms for the default seed and 6 of the seeds 1 to 8 (at 0.5 ms for
  // 3; 0.25 ms held, at 30 times the cost); with 4 it held for seeds 1 to 40, and with noise 0
  // both do.
  std::array<int, 3> counts = cvsf.default_counts();
  counts[2] = 4;
  bsolid::Contraction c(bsolid::fit_solid(cvsf, bsolid::SolidShape{counts, {2, 2, 2}}), setup);
  // The model's axis joins the centroids of its end faces, which lie along the fibres here, so its
  // tendon force is the fibres' pull, F_max = sigma V / L; a pennate muscle's tendon takes
  // cos(theta) of that, sigma PCSA: the architecture's maximum isometric force.
  std::printf("contract    %d x %d x %d lattice, isometric, full excitation, 1 ms steps\n",
              c.lattice()[0], c.lattice()[1], c.lattice()[2]);
  std::printf("            F_max %.1f N along the fibres; x cos(theta) = %.1f N\n",
              c.max_isometric_force(), c.max_isometric_force() * std::cos(a.pennation.mean));
  std::printf("  t (ms)  activation  tendon force (N)  x cos(theta) (N)  volume change\n");
  double worst_volume = 0;
  for (int step = 1; step <= 100; ++step) {
    c.step(1e-3);
    const double dv = c.volume_now() / c.rest_volume() - 1;
    worst_volume = std::max(worst_volume, std::abs(dv));
    if (step % 20 == 0)
      std::printf("  %6d  %10.4f  %16.2f  %16.2f  %+13.2e\n", step, c.mean_activation(),
                  c.tendon_force(), c.tendon_force() * std::cos(a.pennation.mean), dv);
  }
  // At rest length the isometric tendon force is a f_L(1) F_max = a F_max (no passive force).
  const double force_ratio = c.tendon_force() / (c.mean_activation() * c.max_isometric_force());
  std::printf("            tendon force %.4f of a F_max; largest volume change %.2e\n", force_ratio,
              worst_volume);

  // Tolerances, for digitiser noise up to the default 0.15 mm (a digitising arm's accuracy at the
  // bench). Over seeds 1 to 40 the worst errors were 0.16% in fibre length, 0.51 deg in pennation
  // and 0.57% in PCSA (sd 0.05%, 0.19 deg, 0.25%); 0.5%, 1.5 deg and 1.5% are about three times
  // the worst (six sd or more), yet a real mistake is far outside them: a PCSA without cos(theta)
  // is 6% off, the pennation to the principal long axis instead of the tendon is 11.6 deg (8.4
  // off). With noise 0 the CVSF is affine and the fit reproduces it, so the errors are rounding
  // (1e-14). The contraction must keep its volume to 0.5% (the model's requirement,
  // tests/test_contraction.cpp) and its tendon force to 1% of a F_max (within 3e-4 for seeds 1 to
  // 40; a diverging step is orders of magnitude off, and can keep its volume).
  const bool architecture_ok = std::abs(length_err) < 5e-3 && std::abs(pennation_err) < 1.5 &&
                               std::abs(pcsa_err) < 1.5e-2 && j.min * j.max > 0;
  const bool contraction_ok = std::abs(force_ratio - 1) < 1e-2 && worst_volume < 5e-3;
  if (!architecture_ok) std::printf("FAILED: the architecture disagrees with the closed form\n");
  if (!contraction_ok) std::printf("FAILED: the contraction diverged or lost volume\n");
  return architecture_ok && contraction_ok ? 0 : 1;
}
