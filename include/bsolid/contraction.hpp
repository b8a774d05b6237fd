#pragma once
// Contraction of a B-spline solid muscle (Sect. 5 of the paper and its reference [5]): the distinct
// control points are masses, joined to their lattice neighbours by viscoelastic links; the links
// along w (the fibre direction) also carry a Hill-type actuator (hill.hpp); the end faces w = 0
// (origin) and w = 1 (insertion) are held by the tendons; the solid's exact volume is kept.
// `Contraction` composes these parts, each in include/bsolid/contraction/ (namespace
// bsolid::contraction) on the index space they share (lattice.hpp: the nodes, u fastest):
//
// - Masses (masses.hpp, lumped_masses): m_I = density * integral of N_I det J over the rest solid
//   (the basis functions sum to one, so the masses sum to the exact mass), Gauss-Legendre exact for
//   the polynomial integrand.
// - Links (links.hpp, lattice_links): each distinct control point to its 26 lattice neighbours (a
//   closed direction wraps), rest lengths from the rest solid; zero-length pairs (a collapsed axis)
//   are left out. Stiffness k = E V / (n_links L0^2) and damping c = eta V / (n_links L0^2), so
//   that a uniform strain e stores about E e^2 V / 2.
// - Fibres (fibres.hpp, FibreLinks): link (i, j, k)-(i, j, k+1) adds the tension
//   F (a f_L(l) f_V(v) + f_PE(l)), l the link's length over its optimal length (its rest length
//   times L_opt / L_rest, L the mean length of the control polygons along w), v its lengthening
//   rate in optimal lengths per second; F = the maximum isometric force (default:
//   max_stress * V / L_rest) shared by the columns (i, j) in proportion to their control points'
//   masses. The link's activation a follows the excitation e(t) * pattern(u, v, w) at the link's
//   midpoint through Thelen's activation dynamics.
// - Volume (volume_constraint.hpp, VolumePenalty): a stiff penalty K (V - V0)^2 / (2 V0) on the
//   exact volume, in the same implicit step: its gradient is exact (V is a polynomial in the
//   control points, integrated cell by cell by Gauss-Legendre), its stiffness
//   (K / V0) grad V grad V^T a rank-one update solved by Sherman-Morrison.
// - Integration (integrator.hpp, implicit_euler_system, advance): linearly implicit (backward)
//   Euler, (M + dt C + dt^2 K) dv = dt (f - dt K v), with K and C the links' stiffness and damping
//   matrices (their non-negative parts, so the system is symmetric positive definite at any dt;
//   the step is not unconditionally stable: see integrator.hpp for the steps measured), in the
//   coordinates the tendons leave free (ReducedCoordinates).
// Units: the solid's units times `unit` metres (1e-3 for mm); forces in N, time in s.
#include <bsolid/activation.hpp>
#include <bsolid/contraction/fibres.hpp>
#include <bsolid/contraction/integrator.hpp>
#include <bsolid/contraction/lattice.hpp>
#include <bsolid/contraction/links.hpp>
#include <bsolid/contraction/masses.hpp>
#include <bsolid/contraction/volume_constraint.hpp>
#include <bsolid/hill.hpp>
#include <bsolid/measures.hpp>
#include <bsolid/solid.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <utility>
#include <vector>

namespace bsolid {

struct ContractionMaterial {
  double density = 1056;    ///< kg/m^3 (skeletal muscle)
  double max_stress = 6e5;  ///< Pa: specific tension, 60 N/cm^2
  double stiffness = 1e5;   ///< Pa: the links' passive modulus E
  double viscosity = 50;    ///< Pa s: the links' damping eta
  /// Pa: the volume penalty's bulk modulus K, energy K (V - V0)^2 / (2 V0); a volume change
  /// takes a pressure K dV / V0, so 1e9 keeps it near 1e-3 of the active stress over K.
  double bulk_modulus = 1e9;
  HillParameters hill;
};

enum class EndCondition {
  Isometric,  ///< both end faces held (the insertion may move at `insertion_velocity`)
  Free,       ///< the origin face held, the insertion face free (pulled by `load`)
};

struct ContractionSetup {
  double unit = 1e-3;  ///< metres per model unit
  ContractionMaterial material;
  EndCondition ends = EndCondition::Isometric;
  /// Excitation in [0, 1] over time (s); times the spatial pattern.
  std::function<double(double)> excitation = [](double) { return 1.0; };
  /// Spatial excitation pattern over the material domain; empty means 1 everywhere.
  ScalarField pattern;
  double optimal_fibre_length = 0;  ///< model units; 0: the rest fibre length (l = 1 at rest)
  double max_isometric_force = 0;   ///< N; 0: max_stress * V / L_rest
  double load = 0;                  ///< N along the axis, pulling the free insertion outwards
  double insertion_velocity = 0;    ///< model units / s along the axis, isometric ends only
};

/// The contraction: the composition of its parts (include/bsolid/contraction/, namespace
/// bsolid::contraction) in the order of the header comment. Nodes are the rest solid's distinct
/// control points (Lattice); positions in metres, velocities in m/s.
class Contraction {
 public:
  Contraction(const BSplineSolid& rest, ContractionSetup setup)
      : rest_(rest), current_(rest), setup_(std::move(setup)) {
    using namespace contraction;
    if (rest.closed(2)) throw Error("contraction: w must be open (the tendons hold its ends)");
    lattice_ = Lattice(rest);
    x_ = node_positions(rest, lattice_, setup_.unit);
    x0_ = x_;
    v_.assign(x_.size(), Vector(0.0));
    const double tiny = 1e-9 * rest.model_size() * setup_.unit;
    rep_ = coincident_representatives(lattice_, x_, tiny);
    const double V0 = volume(rest) * std::pow(setup_.unit, 3);
    if (!(std::abs(V0) > 0)) throw Error("contraction: the solid has no volume");
    const ContractionMaterial& mat = setup_.material;
    // Masses.
    mass_ = lumped_masses(rest, lattice_, mat.density, setup_.unit);
    axis_ = layer_centroid(lattice_, x_, lattice_.m[2] - 1) - layer_centroid(lattice_, x_, 0);
    axis_ /= glm::length(axis_);
    // Links, and the fibres on those along w.
    links_ = lattice_links(lattice_, x_, rep_, tiny, std::abs(V0), mat.stiffness, mat.viscosity);
    fibres_ = FibreLinks(rest, lattice_, links_, mass_, rep_, std::abs(V0),
                         {setup_.unit, mat.max_stress, setup_.optimal_fibre_length,
                          setup_.max_isometric_force, mat.hill, setup_.pattern});
    // The volume penalty.
    penalty_ = VolumePenalty(mat.bulk_modulus, V0);
    // The integrator's unknowns: the tendons hold the end faces.
    reduced_ = ReducedCoordinates(
        tendon_roles(lattice_,
                     setup_.ends == EndCondition::Isometric ? NodeRole::Moving : NodeRole::Plate),
        rep_, axis_);
  }

  /// One step of dt seconds.
  void step(double dt) {
    using namespace contraction;
    // The fibres' activation dynamics, then the links' forces and Jacobians at the current state.
    fibres_.activate(std::clamp(setup_.excitation(t_ + dt), 0.0, 1.0), dt);
    std::vector<Vector> force(x_.size(), Vector(0.0));
    StepMatrices K{dt, {}, {}};
    internal_forces(force, &K);
    // The implicit Euler system, the volume penalty's terms in it (its gradient at the current
    // solid), solved with the penalty's rank-one term; the nodes advance.
    ImplicitSystem s = implicit_euler_system(reduced_, mass_, force, K, v_);
    update_current();
    penalty_.add_to(s, reduced_, volume_gradient(current_, lattice_, setup_.unit), v_, dt);
    advance(x_, v_, sherman_morrison_solve(s), reduced_, rep_,
            setup_.insertion_velocity * setup_.unit * axis_, dt);
    t_ += dt;
    update_current();
  }

  double time() const { return t_; }
  /// The current solid, in model units.
  const BSplineSolid& solid() const { return current_; }
  const BSplineSolid& rest() const { return rest_; }
  /// Mean activation of the fibre links.
  double mean_activation() const { return fibres_.mean_activation(); }
  /// Distance between the centroids of the end faces' control points, model units.
  double length() const {
    return glm::length(contraction::layer_centroid(lattice_, x_, lattice_.m[2] - 1) -
                       contraction::layer_centroid(lattice_, x_, 0)) /
           setup_.unit;
  }
  /// Volume now and at rest, model units^3.
  double volume_now() const { return volume(current_); }
  double rest_volume() const { return penalty_.rest_volume() / std::pow(setup_.unit, 3); }
  /// The tendon force at the insertion along the axis, N: the reaction of the held face
  /// (isometric) or the load (free).
  double tendon_force() const {
    if (setup_.ends == EndCondition::Free) return setup_.load;
    std::vector<Vector> f(x_.size(), Vector(0.0));
    internal_forces(f, nullptr);
    double s = 0;
    for (int j = 0; j < lattice_.m[1]; ++j)
      for (int i = 0; i < lattice_.m[0]; ++i)
        s -= glm::dot(f[lattice_.node(i, j, lattice_.m[2] - 1)], axis_);
    return s;
  }
  /// The fibre links' tensions across the middle of w, summed along the axis, N.
  double fibre_force() const {
    const int k = (lattice_.m[2] - 1) / 2;
    double s = 0;
    for (std::size_t f = 0; f < fibres_.size(); ++f)
      if (fibres_.layer(f) == k) {
        const contraction::Link& L = links_.links[fibres_.link(f)];
        const contraction::LinkState st = contraction::link_state(L, x_, v_);
        s += fibres_.tension(f, L, st) * glm::dot(st.n, axis_);
      }
    return s;
  }
  double max_isometric_force() const { return fibres_.max_isometric_force(); }
  /// The fibre links' optimal length over rest length (1 unless optimal_fibre_length is given).
  double optimal_ratio() const { return fibres_.optimal_ratio(); }
  /// Activation, stretch (length / rest length) and normalised fibre force (a f_L f_V + f_PE) of
  /// the fibre link nearest a material point.
  double activation_at(const MaterialCoords& m) const {
    return fibres_.activation(fibres_.nearest(m));
  }
  double stretch_at(const MaterialCoords& m) const {
    const contraction::Link& L = links_.links[fibres_.link(fibres_.nearest(m))];
    return glm::length(x_[L.b] - x_[L.a]) / L.rest;
  }
  double fibre_force_at(const MaterialCoords& m) const {
    const std::size_t f = fibres_.nearest(m);
    const contraction::Link& L = links_.links[fibres_.link(f)];
    return fibres_.tension(f, L, contraction::link_state(L, x_, v_)) / fibres_.max_force(f);
  }
  /// Distinct control point positions now and at rest (metres), and their masses (kg).
  const std::vector<Point>& positions() const { return x_; }
  const std::vector<Point>& rest_positions() const { return x0_; }
  const std::vector<double>& masses() const { return mass_; }
  std::size_t node(int i, int j, int k) const { return lattice_.node(i, j, k); }
  std::array<int, 3> lattice() const { return lattice_.m; }

 private:
  // The forces on the nodes (N) into `force`: the links' (with the fibres' Hill tensions on the w
  // links) and the free insertion's load; with K, also the links' Jacobians for K's step.
  void internal_forces(std::vector<Vector>& force, contraction::StepMatrices* K) const {
    using namespace contraction;
    for (std::size_t l = 0; l < links_.links.size(); ++l) {
      const Link& L = links_.links[l];
      const LinkState s = link_state(L, x_, v_);
      LinkResponse r = viscoelastic_response(L, s);
      if (const int f = fibres_.of_link(l); f >= 0) fibres_.add_to(f, L, s, r);
      force[L.a] += r.tension * s.n;
      force[L.b] -= r.tension * s.n;
      if (K) K->add_link(L.a, L.b, link_jacobian(s, r));
    }
    if (setup_.ends == EndCondition::Free && setup_.load != 0) {
      const double share = setup_.load / (lattice_.m[0] * lattice_.m[1]);
      for (int j = 0; j < lattice_.m[1]; ++j)
        for (int i = 0; i < lattice_.m[0]; ++i)
          force[lattice_.node(i, j, lattice_.m[2] - 1)] += share * axis_;
    }
  }

  void update_current() { contraction::set_control_points(current_, lattice_, x_, setup_.unit); }

  BSplineSolid rest_, current_;
  ContractionSetup setup_;
  contraction::Lattice lattice_;
  std::vector<Point> x_, x0_;
  std::vector<Vector> v_;
  std::vector<std::size_t> rep_;  // the node whose degrees of freedom each one shares
  std::vector<double> mass_;
  contraction::LatticeLinks links_;
  contraction::FibreLinks fibres_;
  contraction::VolumePenalty penalty_;
  contraction::ReducedCoordinates reduced_;
  Vector axis_{0.0};  // unit vector from the origin face's centroid to the insertion face's
  double t_ = 0;
};

}  // namespace bsolid
