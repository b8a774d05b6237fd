// Thelen 2003 curves (hill.hpp) against their defining values and their derivatives against
// central differences; activation dynamics against the exponential rise it integrates.
#include <bsolid/hill.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace bsolid;

TEST(Hill, CurvesTakeTheirPublishedValues) {
  const HillParameters p;
  EXPECT_DOUBLE_EQ(active_force_length(1.0), 1.0);
  // exp(-(l - 1)^2 / gamma) = 1/e at l = 1 +- sqrt(gamma).
  EXPECT_NEAR(active_force_length(1 + std::sqrt(p.gamma)), std::exp(-1.0), 1e-15);
  EXPECT_NEAR(active_force_length(1 - std::sqrt(p.gamma)), std::exp(-1.0), 1e-15);
  EXPECT_EQ(passive_force_length(0.9), 0.0);
  EXPECT_NEAR(passive_force_length(1 + p.e0), 1.0, 1e-14);  // one F_max at the strain e0
  EXPECT_DOUBLE_EQ(force_velocity(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(force_velocity(-p.v_max, 1), 0.0);  // no force at the maximum velocity
  EXPECT_NEAR(force_velocity(1e9, 1), p.f_len, 1e-6);  // lengthening tends to F_len
  // At half the maximum shortening velocity: (1 - 0.5) / (1 + 0.5 / A_f) = 1/6.
  EXPECT_NEAR(force_velocity(-0.5 * p.v_max, 1), 1.0 / 6, 1e-15);
  // Thelen's activation scaling: at a = 0.2 the maximum velocity is (0.25 + 0.15) V_max.
  EXPECT_DOUBLE_EQ(force_velocity(-0.4 * p.v_max, 0.2), 0.0);
}

TEST(Hill, SlopesMatchCentralDifferences) {
  const double h = 1e-6;
  // 1e-7: central differences of smooth functions of size ~1 with h = 1e-6 err by ~h^2 + eps / h.
  for (double l : {0.6, 0.9, 1.1, 1.4}) {
    EXPECT_NEAR(active_force_length_slope(l),
                (active_force_length(l + h) - active_force_length(l - h)) / (2 * h), 1e-7);
    EXPECT_NEAR(passive_force_length_slope(l),
                (passive_force_length(l + h) - passive_force_length(l - h)) / (2 * h), 1e-7);
  }
  for (double v : {-7.0, -2.0, -0.3, 0.4, 3.0})
    for (double a : {0.3, 1.0})
      EXPECT_NEAR(force_velocity_slope(v, a),
                  (force_velocity(v + h, a) - force_velocity(v - h, a)) / (2 * h), 1e-7)
          << v << " " << a;
}

TEST(Hill, ActivationRisesAndFalls) {
  const HillParameters p;
  // Many small steps integrate da/dt = (e - a) / tau(a); rising is faster than falling.
  double a = 0;
  int rise = 0;
  while (a < 0.9 && rise < 10000) a = activation_step(a, 1, 1e-4, p), ++rise;
  double b = 1;
  int fall = 0;
  while (b > 0.1 && fall < 10000) b = activation_step(b, 0, 1e-4, p), ++fall;
  EXPECT_LT(rise, fall);
  // Bounds on the rise: tau between 0.5 tau_act and 2 tau_act, so ln(10) tau in between.
  EXPECT_GT(rise * 1e-4, std::log(10.0) * 0.5 * p.tau_act);
  EXPECT_LT(rise * 1e-4, std::log(10.0) * 2 * p.tau_act);
  // One huge step lands on the excitation, never beyond it.
  EXPECT_NEAR(activation_step(0.2, 0.7, 10.0, p), 0.7, 1e-12);
}

}  // namespace
