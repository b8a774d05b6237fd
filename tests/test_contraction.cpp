// Contraction (contraction.hpp) of a small block muscle, 10 x 10 x L mm, 3 x 3 x 6 control points:
// isometric forces at several lengths follow Thelen's force-length curve (peak at the optimal
// length); a free end shortens while the volume stays (< 0.5%, here to ~1e-4) and the middle
// bulges; zero activation stays at rest; a regional activation shortens its own region first.
#include <bsolid/contraction.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace bsolid;

BSplineSolid block(double length) {
  std::array<KnotVector, 3> kv = {clamped_uniform_knots(3, 2), clamped_uniform_knots(3, 2),
                                  clamped_uniform_knots(6, 2)};
  std::array<std::vector<double>, 3> g;
  for (int d = 0; d < 3; ++d) {
    for (int i = 0; i < kv[d].size(); ++i)
      g[d].push_back((kv[d].knots[i + 1] + kv[d].knots[i + 2]) / 2);
  }
  std::vector<Point> q;
  for (double w : g[2])
    for (double v : g[1])
      for (double u : g[0]) q.push_back(Point(10 * u - 5, 10 * v - 5, length * w));
  return BSplineSolid(kv, q);
}

// The isometric force after 120 ms of full excitation (activation > 0.99), minus the passive force
// of the same length without excitation: the active force.
double active_isometric_force(double length, double optimal, double* fmax, double* act) {
  ContractionSetup s;
  s.optimal_fibre_length = optimal;
  Contraction c(block(length), s);
  ContractionSetup p = s;
  p.excitation = [](double) { return 0.0; };
  Contraction passive(block(length), p);
  for (int i = 0; i < 120; ++i) c.step(1e-3), passive.step(1e-3);
  *fmax = c.max_isometric_force();
  *act = c.mean_activation();
  return c.tendon_force() - passive.tendon_force();
}

TEST(Contraction, IsometricForceFollowsTheForceLengthCurve) {
  const double opt = 40;
  double best = -1, best_len = 0, fmax = 0, act = 0;
  for (double r : {0.7, 0.85, 1.0, 1.15, 1.3}) {
    const double F = active_isometric_force(r * opt, opt, &fmax, &act);
    // Links keep their rest lengths, so the fibre stretch is the length ratio r and the active
    // force is a f_L(r) F_max; measured to 1e-3 of F_max (2e-3 allowed: the lattice's end links).
    EXPECT_NEAR(F / fmax, act * active_force_length(r), 2e-3) << "length ratio " << r;
    if (F > best) best = F, best_len = r;
  }
  EXPECT_EQ(best_len, 1.0);
}

TEST(Contraction, FreeEndShortensAtConstantVolumeAndBulges) {
  ContractionSetup s;
  s.ends = EndCondition::Free;
  Contraction c(block(40), s);
  const double V0 = c.rest_volume(), L0 = c.length();
  const auto width = [&] {  // x extent of the middle layer of control points
    const auto& x = c.positions();
    const int k = c.lattice()[2] / 2;
    return (x[c.node(2, 1, k)].x - x[c.node(0, 1, k)].x) / 1e-3;
  };
  const double W0 = width();
  double worst = 0;
  for (int i = 0; i < 40; ++i) {
    c.step(1e-3);
    worst = std::max(worst, std::abs(c.volume_now() - V0) / V0);
  }
  EXPECT_LT(c.length(), 0.8 * L0);  // shortens by more than 20% in 40 ms (at about V_max)
  EXPECT_GT(width(), 1.05 * W0);    // and bulges
  // The penalty (K = 1e9 Pa) holds the volume to ~1e-4 here; 0.5% is the requirement.
  EXPECT_LT(worst, 5e-3);
}

TEST(Contraction, MassesSumToTheExactMass) {
  // m_I = density * integral of N_I det J: partition of unity makes the sum density * V (exact
  // Gauss-Legendre); on a bent solid too. 1e-12 relative: rounding of a few hundred terms.
  BSplineSolid b = block(40);
  b.set_control_point(1, 1, 3, b.control_point(1, 1, 3) + Point(2, 1, 0));
  ContractionSetup s;
  const Contraction c(b, s);
  double m = 0;
  for (double x : c.masses()) {
    EXPECT_GT(x, 0);
    m += x;
  }
  const double expected = s.material.density * volume(b) * 1e-9;  // mm^3 -> m^3
  EXPECT_NEAR(m, expected, 1e-12 * expected);
}

TEST(Contraction, StableAtLargerSteps) {
  // The implicit step: 5 ms steps on the free contraction stay finite, hold the volume (0.2%
  // measured) and shorten within 20% as far as 1 ms steps do (measured 14%: first order in dt;
  // 0.25 ms and 1 ms differ by 0.8%).
  const auto run = [](double dt) {
    ContractionSetup s;
    s.ends = EndCondition::Free;
    Contraction c(block(40), s);
    for (int i = 0; i < static_cast<int>(std::lround(0.03 / dt)); ++i) c.step(dt);
    EXPECT_LT(std::abs(c.volume_now() / c.rest_volume() - 1), 5e-3);
    return 40 - c.length();
  };
  const double fine = run(1e-3), coarse = run(5e-3);
  ASSERT_TRUE(std::isfinite(coarse));
  EXPECT_GT(fine, 5);  // mm in 30 ms
  EXPECT_NEAR(coarse, fine, 0.2 * fine);
}

TEST(Contraction, PrescribedInsertionMotion) {
  // Isometric ends with the insertion moving at 100 mm/s: after 50 ms the muscle is 5 mm longer
  // (exactly: the held face is moved, not simulated), and being stretched past its optimal length
  // while active, its tendon force exceeds the isometric force at rest length.
  ContractionSetup s;
  s.insertion_velocity = 100;
  Contraction c(block(40), s);
  ContractionSetup h;
  Contraction held(block(40), h);
  for (int i = 0; i < 50; ++i) c.step(1e-3), held.step(1e-3);
  EXPECT_NEAR(c.length(), 45.0, 1e-9);
  EXPECT_GT(c.tendon_force(), held.tendon_force());
}

TEST(Contraction, ZeroActivationStaysAtRest) {
  for (EndCondition e : {EndCondition::Isometric, EndCondition::Free}) {
    ContractionSetup s;
    s.ends = e;
    s.excitation = [](double) { return 0.0; };
    Contraction c(block(40), s);
    for (int i = 0; i < 50; ++i) c.step(1e-3);
    double moved = 0;
    for (std::size_t n = 0; n < c.positions().size(); ++n)
      moved = std::max(moved, glm::length(c.positions()[n] - c.rest_positions()[n]));
    EXPECT_LT(moved, 1e-12);  // metres: no force anywhere, nothing but rounding moves
  }
}

TEST(Contraction, RegionalActivationMovesItsRegionFirst) {
  // Only the origin half (w < 0.45) is excited: after 10 ms its fibres have shortened, the other
  // half's have hardly changed length (it is carried along by the sliding insertion).
  ContractionSetup s;
  s.ends = EndCondition::Free;
  const BSplineSolid b = block(40);
  s.pattern = box_field(b, {0, 0, 0}, {1, 1, 0.45});
  Contraction c(b, s);
  for (int i = 0; i < 10; ++i) c.step(1e-3);
  const double on = 1 - c.stretch_at(bsolid::MaterialCoords(0.5, 0.5, 0.2)),
               off = 1 - c.stretch_at(bsolid::MaterialCoords(0.5, 0.5, 0.8));
  EXPECT_GT(on, 0.01);
  EXPECT_GT(on, 5 * std::abs(off));
  EXPECT_GT(c.activation_at(bsolid::MaterialCoords(0.5, 0.5, 0.2)), 0.5);
  EXPECT_EQ(c.activation_at(bsolid::MaterialCoords(0.5, 0.5, 0.8)), 0.0);
}

}  // namespace
