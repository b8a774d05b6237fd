#pragma once
// Muscle architecture from a fibre-set solid (Sect. 5.2: "virtual measurements of fibres and their
// angles of insertion"): fibre length, pennation angle, the angle to the attachment surfaces,
// physiological cross-sectional area and maximum isometric force, over fibres traced through seeds.
//
// Definitions (all angles between lines, so in [0, 90] degrees whatever the curves' direction):
// - line of action: a given direction, or by default the muscle's principal axis of inertia with
//   the smallest moment (its longest axis), from mass_properties;
// - pennation angle at an end: between the fibre's unit tangent there and the line of action;
//   a fibre's pennation angle is the mean of its two ends;
// - attachment angle at an end: between the fibre's tangent and the tangent plane (spanned by x_u
//   and x_v) of the face w = 0 (origin) or w = 1 (insertion) where the fibre meets it: for a
//   pennate muscle those faces are the aponeuroses;
// - PCSA = V cos(theta) / L_f, V the volume, theta the mean pennation angle and L_f the mean fibre
//   length (the optimal fibre length when a sarcomere length is given), in model units^2;
// - maximum isometric force = PCSA x specific tension;
// - optimal fibre length = L_f * 2.7 um / L_s for a measured sarcomere length L_s (Lieber's
//   normalisation to the optimal sarcomere length of human muscle, 2.7 um).
// Several regions (a muscle of several solids) pull in parallel: the muscle's volume, PCSA and
// force are the sums over its regions; its length and angle statistics pool every region's fibres,
// and fibres are shared out between regions in proportion to their volumes, so that each fibre
// stands for about the same volume.
#include <bsolid/detail/symmetric_eigen3.hpp>
#include <bsolid/measures.hpp>
#include <bsolid/seeds.hpp>
#include <bsolid/solid.hpp>
#include <bsolid/streamlines.hpp>

#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>
#include <vector>

namespace bsolid {

/// The optimal sarcomere length of human skeletal muscle, micrometres (Lieber et al. 1994), to
/// which measured fibre lengths are normalised.
inline constexpr double kOptimalSarcomereLength = 2.7;

/// Mass properties of several solids taken as one body: volumes (unsigned) and masses add, the
/// centroid is the mass-weighted mean (volume-weighted when the masses are zero), and the inertia
/// tensors move to the common centroid by the parallel-axis theorem.
inline MassProperties combine_mass_properties(const std::vector<MassProperties>& parts) {
  MassProperties out;
  double weight = 0;
  const bool by_mass =
      std::any_of(parts.begin(), parts.end(), [](const auto& m) { return m.mass > 0; });
  for (const auto& m : parts) {
    const double wt = by_mass ? m.mass : std::abs(m.volume);
    out.volume += std::abs(m.volume);
    out.mass += m.mass;
    out.centroid += wt * m.centroid;
    weight += wt;
  }
  if (weight > 0) out.centroid /= weight;
  for (const auto& m : parts) {
    const Vector d = m.centroid - out.centroid;
    const double dd = glm::dot(d, d);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        out.inertia[a][b] += m.inertia[a][b] + m.mass * ((a == b ? dd : 0.0) - d[a] * d[b]);
  }
  return out;
}

/// The principal axis of an inertia tensor with the smallest moment: the body's longest axis
/// (unit; its sign is arbitrary).
inline Vector principal_long_axis(const glm::dmat3& inertia) {
  glm::dmat3 I;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) I[b][a] = 0.5 * (inertia[a][b] + inertia[b][a]);
  glm::dvec3 moments;
  glm::dmat3 axes;
  detail::symmetric_eigen3(I, moments, axes);
  return glm::normalize(axes[0]);  // eigenvalues ascending: the smallest moment
}

/// Angle between two lines (directions up to sign), radians in [0, pi/2]; NaN for a zero vector.
inline double line_angle(const Vector& a, const Vector& b) {
  const double la = glm::length(a), lb = glm::length(b);
  if (!(la > 0) || !(lb > 0)) return std::numeric_limits<double>::quiet_NaN();
  // atan2 of the cross and dot products keeps small angles accurate, where acos loses half the
  // digits.
  return std::atan2(glm::length(glm::cross(a, b)), std::abs(glm::dot(a, b)));
}

/// Angle between a line and a plane with normal n, radians in [0, pi/2]; NaN for a zero vector.
inline double plane_angle(const Vector& t, const Vector& n) {
  const double a = line_angle(t, n);
  return std::isnan(a) ? a : std::numbers::pi / 2 - a;
}

/// What is measured on one fibre (lengths in model units, angles in radians).
struct FibreMeasures {
  double length = 0;
  double pennation_start = 0, pennation_end = 0;    ///< to the line of action at w = 0 and w = 1
  double attachment_start = 0, attachment_end = 0;  ///< to the faces w = 0 and w = 1
  double pennation() const { return 0.5 * (pennation_start + pennation_end); }
};

/// The measures of fibre f of `solid` against `line_of_action`. An angle that is undefined (a
/// tangent or face normal of zero length) is NaN and left out of the statistics.
inline FibreMeasures measure_fibre(const BSplineSolid& solid, const TracedFibre& f,
                                   const Vector& line_of_action) {
  FibreMeasures m;
  m.length = f.length;
  m.pennation_start = line_angle(f.start_tangent, line_of_action);
  m.pennation_end = line_angle(f.end_tangent, line_of_action);
  const SolidDerivatives d0 = solid.derivatives(f.u, f.v, solid.knots(2).lower());
  const SolidDerivatives d1 = solid.derivatives(f.u, f.v, solid.knots(2).upper());
  m.attachment_start = plane_angle(f.start_tangent, glm::cross(d0.xu, d0.xv));
  m.attachment_end = plane_angle(f.end_tangent, glm::cross(d1.xu, d1.xv));
  return m;
}

/// Mean, sample standard deviation (n - 1), minimum and maximum of the finite values.
struct Statistics {
  std::size_t count = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
};

inline Statistics statistics(const std::vector<double>& x) {
  Statistics s;
  double sum = 0;
  for (double v : x)
    if (std::isfinite(v)) {
      sum += v, ++s.count;
      s.min = s.count == 1 ? v : std::min(s.min, v);
      s.max = s.count == 1 ? v : std::max(s.max, v);
    }
  if (s.count == 0) return s;
  s.mean = sum / static_cast<double>(s.count);
  double ss = 0;
  for (double v : x)
    if (std::isfinite(v)) ss += (v - s.mean) * (v - s.mean);
  s.sd = s.count > 1 ? std::sqrt(ss / static_cast<double>(s.count - 1)) : 0.0;
  return s;
}

struct ArchitectureParameters {
  /// Force per model unit^2 (e.g. 0.6 N/mm^2 = 60 N/cm^2).
  double specific_tension = 0.6;
  /// A measured sarcomere length (micrometres) normalises the fibre length to the optimal one.
  std::optional<double> sarcomere_length;
};

/// Architecture of one region or of the whole muscle (model units; angles in radians).
struct Architecture {
  std::size_t fibres = 0;
  double volume = 0;  ///< unsigned, model units^3
  Statistics length;
  Statistics pennation;  ///< per fibre, the mean of its two ends
  Statistics pennation_start, pennation_end, attachment_start, attachment_end;
  /// L_f 2.7 / L_s when a sarcomere length is given.
  std::optional<double> optimal_fibre_length;
  double pcsa = 0;                 ///< model units^2
  double max_isometric_force = 0;  ///< the specific tension's force unit
  /// OpenSim's pennation_angle_at_optimal: the pennation at the optimal fibre length under
  /// OpenSim's constant-thickness assumption, L sin(theta) = L_opt sin(theta_opt); the measured
  /// mean when no sarcomere length is given.
  double pennation_at_optimal = 0;
};

namespace detail {
inline void fill_statistics(Architecture& a, const std::vector<FibreMeasures>& m) {
  std::vector<double> len, pen, p0, p1, a0, a1;
  for (const auto& f : m) {
    len.push_back(f.length);
    pen.push_back(f.pennation());
    p0.push_back(f.pennation_start), p1.push_back(f.pennation_end);
    a0.push_back(f.attachment_start), a1.push_back(f.attachment_end);
  }
  a.fibres = m.size();
  a.length = statistics(len);
  a.pennation = statistics(pen);
  a.pennation_start = statistics(p0), a.pennation_end = statistics(p1);
  a.attachment_start = statistics(a0), a.attachment_end = statistics(a1);
}
inline void fill_optimal(Architecture& a, const ArchitectureParameters& p) {
  a.pennation_at_optimal = a.pennation.mean;
  if (!p.sarcomere_length) return;
  a.optimal_fibre_length = a.length.mean * kOptimalSarcomereLength / *p.sarcomere_length;
  const double s = a.length.mean * std::sin(a.pennation.mean) / *a.optimal_fibre_length;
  a.pennation_at_optimal = std::asin(std::clamp(s, 0.0, 1.0));
}
}  // namespace detail

/// The architecture of one solid of unsigned volume `volume` from its measured fibres.
inline Architecture region_architecture(double volume, const std::vector<FibreMeasures>& m,
                                        const ArchitectureParameters& p = {}) {
  Architecture a;
  a.volume = std::abs(volume);
  detail::fill_statistics(a, m);
  detail::fill_optimal(a, p);
  const double L = a.optimal_fibre_length.value_or(a.length.mean);
  a.pcsa = L > 0 ? a.volume * std::cos(a.pennation.mean) / L : 0.0;
  a.max_isometric_force = a.pcsa * p.specific_tension;
  return a;
}

/// The whole muscle from its regions (see the file comment): sums of volume, PCSA and force;
/// statistics over every region's fibres together.
inline Architecture muscle_architecture(const std::vector<Architecture>& regions,
                                        const std::vector<std::vector<FibreMeasures>>& measures,
                                        const ArchitectureParameters& p = {}) {
  Architecture a;
  std::vector<FibreMeasures> all;
  for (const auto& m : measures) all.insert(all.end(), m.begin(), m.end());
  detail::fill_statistics(a, all);
  detail::fill_optimal(a, p);
  for (const auto& r : regions) {
    a.volume += r.volume;
    a.pcsa += r.pcsa;
    a.max_isometric_force += r.max_isometric_force;
  }
  return a;
}

/// n shared out in proportion to `volumes` (largest remainders), then, when n >= the number of
/// regions, a region left with none takes one from the region with the most.
inline std::vector<std::size_t> allocate_by_volume(const std::vector<double>& volumes,
                                                   std::size_t n) {
  const std::size_t k = volumes.size();
  std::vector<std::size_t> out(k, 0);
  if (k == 0) return out;
  double total = 0;
  for (double v : volumes) total += std::abs(v);
  std::vector<double> rest(k);
  std::size_t given = 0;
  for (std::size_t r = 0; r < k; ++r) {
    const double share = total > 0 ? n * std::abs(volumes[r]) / total : double(n) / k;
    out[r] = std::min(n, static_cast<std::size_t>(std::floor(share)));
    rest[r] = share - out[r];
    given += out[r];
  }
  std::vector<std::size_t> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return rest[a] > rest[b]; });
  for (std::size_t i = 0; given < n; ++i, ++given) ++out[order[i % k]];
  while (given > n) {  // rounding of the shares above n
    auto most = std::max_element(out.begin(), out.end());
    --*most, --given;
  }
  if (n >= k)
    for (auto& c : out)
      if (c == 0) {
        auto most = std::max_element(out.begin(), out.end());
        --*most, ++c;
      }
  return out;
}

/// How to seed and trace fibres in a muscle.
struct FibreSampling {
  std::size_t count = 200;  ///< fibres in the whole muscle, shared out by volume
  SeedKind seeds = SeedKind::Sobol;
  std::uint64_t seed = 0;  ///< random: generator seed (region r uses seed + r); sobol: shift
  int samples = 64;        ///< points per traced fibre
  std::optional<Vector> line_of_action;  ///< default: the principal long axis
  /// The solids are muscles of their own (the labels of a segmentation, bsfit --labels), not the
  /// regions of one: each is measured against its own line of action (its principal long axis,
  /// or `line_of_action` when given), and the whole is no muscle's architecture.
  bool separate_muscles = false;
};

/// One region's seeds, their evenness, the traced fibres and what was measured on them.
struct RegionFibres {
  std::vector<Seed2> seeds;
  SeedEvenness evenness;
  std::vector<TracedFibre> fibres;
  std::vector<FibreMeasures> measures;
};

struct MuscleFibres {
  /// Unit; signed to run with the fibres, from origin (w = 0) to insertion (w = 1), on average.
  Vector line_of_action{0.0};
  bool principal_axis = true;  ///< the line of action is the principal long axis (not given)
  /// Each region's line of action, signed like `line_of_action`: that one for the regions of one
  /// muscle, each region's own with FibreSampling::separate_muscles.
  std::vector<Vector> region_line_of_action;
  MassProperties whole;              ///< at density 1
  std::vector<MassProperties> mass;  ///< per region, density 1
  std::vector<RegionFibres> regions;
};

/// Seeds, traces and measures fibres in every solid of a muscle. Throws Error for a given line of
/// action of zero length.
inline MuscleFibres sample_muscle_fibres(const std::vector<const BSplineSolid*>& solids,
                                         const FibreSampling& s) {
  MuscleFibres out;
  std::vector<double> volumes;
  for (const BSplineSolid* solid : solids) {
    out.mass.push_back(mass_properties(*solid, 1.0));
    volumes.push_back(std::abs(out.mass.back().volume));
  }
  out.whole = combine_mass_properties(out.mass);
  if (s.line_of_action) {
    if (!(glm::length(*s.line_of_action) > 0) || !std::isfinite(glm::length(*s.line_of_action)))
      throw Error("the line of action must be a non-zero finite direction");
    out.line_of_action = glm::normalize(*s.line_of_action);
    out.principal_axis = false;
  } else {
    out.line_of_action = principal_long_axis(out.whole.inertia);
  }
  const std::vector<std::size_t> share = allocate_by_volume(volumes, s.count);
  out.regions.resize(solids.size());
  Vector along(0.0);
  for (std::size_t r = 0; r < solids.size(); ++r) {
    RegionFibres& rf = out.regions[r];
    rf.seeds =
        make_seeds(s.seeds, share[r], s.seed == 0 && s.seeds == SeedKind::Sobol ? 0 : s.seed + r);
    rf.evenness = seed_evenness(rf.seeds);
    rf.fibres = trace_fibres(*solids[r], rf.seeds, s.samples);
    for (const auto& f : rf.fibres) along += f.points.back() - f.points.front();
  }
  if (glm::dot(along, out.line_of_action) < 0) out.line_of_action = -out.line_of_action;
  for (std::size_t r = 0; r < solids.size(); ++r) {
    RegionFibres& rf = out.regions[r];
    Vector axis = out.line_of_action;
    if (s.separate_muscles && out.principal_axis) {
      axis = principal_long_axis(out.mass[r].inertia);
      Vector own(0.0);
      for (const auto& f : rf.fibres) own += f.points.back() - f.points.front();
      if (glm::dot(own, axis) < 0) axis = -axis;
    }
    out.region_line_of_action.push_back(axis);
    rf.measures.reserve(rf.fibres.size());
    for (const auto& f : rf.fibres) rf.measures.push_back(measure_fibre(*solids[r], f, axis));
  }
  return out;
}

/// Architecture of every region and of the whole muscle (the last entry) from sampled fibres.
inline std::vector<Architecture> architectures(const MuscleFibres& m,
                                               const ArchitectureParameters& p = {}) {
  std::vector<Architecture> out;
  std::vector<std::vector<FibreMeasures>> all;
  for (std::size_t r = 0; r < m.regions.size(); ++r) {
    out.push_back(region_architecture(m.mass[r].volume, m.regions[r].measures, p));
    all.push_back(m.regions[r].measures);
  }
  std::vector<Architecture> regions = out;
  out.push_back(muscle_architecture(regions, all, p));
  return out;
}

}  // namespace bsolid
