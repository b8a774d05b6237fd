#pragma once
// The Hill-type muscle curves of Thelen (2003), "Adjustment of muscle mechanics model parameters to
// simulate dynamic contractions in older adults", J. Biomech. Eng. 125(1):70-77, as OpenSim's
// Thelen2003Muscle implements them:
//   active force-length   f_L(l) = exp(-(l - 1)^2 / gamma),                     gamma = 0.45
//   passive force-length  f_PE(l) = (exp(k_PE (l - 1) / e0) - 1) / (exp(k_PE) - 1), k_PE = 5,
//                                                                                 e0 = 0.6
//   force-velocity        the inverse of Thelen's Eq. 6 (velocity from force), A_f = 0.25,
//                         F_len = 1.4, V_max = 10 optimal lengths per second, scaled by
//                         (0.25 + 0.75 a) as in Eq. 6
//   activation dynamics   da/dt = (e - a) / tau, tau = tau_act (0.5 + 1.5 a) when e > a,
//                         tau_deact / (0.5 + 1.5 a) otherwise (Thelen's Eq. 1)
// l is the fibre length over the optimal fibre length, forces are in units of the maximum
// isometric force. Every default is what OpenSim 4.6's default-constructed Thelen2003Muscle reports
// (KshapeActive 0.45, KshapePassive 5, FmaxMuscleStrain 0.6, Af 0.25, Flen 1.4,
// max_contraction_velocity 10, activation/deactivation time constants 0.015/0.050 s), and the
// curves equal the ones it prints (tests/osim/osim_hill.py checks both against OpenSim from PyPI)
// but for one difference: above 0.95 F_len OpenSim continues the lengthening branch as a straight
// line (its fv_linear_extrap_threshold), where this one keeps the hyperbola towards F_len. The
// tendons here are rigid, so OpenSim's FmaxTendonStrain (0.04) has no counterpart.
#include <algorithm>
#include <cmath>

namespace bsolid {

struct HillParameters {
  double gamma = 0.45;       ///< width of the active force-length Gaussian
  double k_pe = 5;           ///< exponential shape of the passive force
  double e0 = 0.6;           ///< passive strain at one maximum isometric force
  double a_f = 0.25;         ///< force-velocity shape (Hill's a / F_max)
  double f_len = 1.4;        ///< force-velocity: the asymptote of lengthening, in F_max
  double v_max = 10;         ///< maximum shortening velocity, optimal lengths per second
  double tau_act = 0.015;    ///< s
  double tau_deact = 0.050;  ///< s
};

/// Active force-length f_L(l) and its derivative, l = length / optimal length.
inline double active_force_length(double l, const HillParameters& p = {}) {
  return std::exp(-(l - 1) * (l - 1) / p.gamma);
}
inline double active_force_length_slope(double l, const HillParameters& p = {}) {
  return -2 * (l - 1) / p.gamma * active_force_length(l, p);
}

/// Passive force-length f_PE(l) (zero below the optimal length) and its derivative.
inline double passive_force_length(double l, const HillParameters& p = {}) {
  if (l <= 1) return 0;
  return (std::exp(p.k_pe * (l - 1) / p.e0) - 1) / (std::exp(p.k_pe) - 1);
}
inline double passive_force_length_slope(double l, const HillParameters& p = {}) {
  if (l <= 1) return 0;
  return p.k_pe / p.e0 * std::exp(p.k_pe * (l - 1) / p.e0) / (std::exp(p.k_pe) - 1);
}

/// Force-velocity f_V: the force (in units of a f_L F_max) at lengthening velocity v (optimal
/// lengths per second, negative when shortening) and activation a. Thelen's Eq. 6 gives the
/// velocity at a force; solved for the force, with s = v / ((0.25 + 0.75 a) V_max):
///   shortening  f_V = (1 + s) / (1 - s / A_f), 0 at s <= -1;
///   lengthening f_V = (1 + s c F_len) / (1 + s c), c = (2 + 2 / A_f) / (F_len - 1), -> F_len.
inline double force_velocity(double v, double a, const HillParameters& p = {}) {
  const double s = v / ((0.25 + 0.75 * std::clamp(a, 0.0, 1.0)) * p.v_max);
  if (s <= -1) return 0;
  if (s <= 0) return (1 + s) / (1 - s / p.a_f);
  const double c = (2 + 2 / p.a_f) / (p.f_len - 1);
  return (1 + s * c * p.f_len) / (1 + s * c);
}
/// d f_V / d v (per optimal length per second), >= 0.
inline double force_velocity_slope(double v, double a, const HillParameters& p = {}) {
  const double vs = (0.25 + 0.75 * std::clamp(a, 0.0, 1.0)) * p.v_max, s = v / vs;
  if (s <= -1) return 0;
  if (s <= 0) {
    const double d = 1 - s / p.a_f;
    return (1 + 1 / p.a_f) / (d * d) / vs;
  }
  const double c = (2 + 2 / p.a_f) / (p.f_len - 1), d = 1 + s * c;
  return c * (p.f_len - 1) / (d * d) / vs;
}

/// One step of the activation dynamics from a to excitation e over dt seconds: exact for the
/// time constant at the step's start (always between a and e, so stable at any dt).
inline double activation_step(double a, double e, double dt, const HillParameters& p = {}) {
  const double s = 0.5 + 1.5 * std::clamp(a, 0.0, 1.0);
  const double tau = e > a ? p.tau_act * s : p.tau_deact / s;
  return e + (a - e) * std::exp(-dt / tau);
}

}  // namespace bsolid
