#pragma once
// The integrator of a contraction (contraction.hpp): one linearly implicit (backward) Euler step,
// (M + dt C + dt^2 K) dv = dt (f - dt K v), in the reduced coordinates the tendons leave free.
// With K and C the links' stiffness and damping (their non-negative parts) the matrix is symmetric
// positive definite at any dt. The step itself is not unconditionally stable: the negative
// stiffness dropped from K acts explicitly. Measured: the bundled simulations hold at 1-10 ms; a
// finely fitted noisy fibre solid (10 x 9 x 8 control points, examples/fibre_architecture)
// diverged at 1 ms on 6 of 8 noise seeds, at 0.5 ms on 3, at 0.25 ms on none.
#include <bsolid/contraction/lattice.hpp>
#include <bsolid/contraction/links.hpp>
#include <bsolid/detail/linear_algebra.hpp>
#include <bsolid/types.hpp>

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

namespace bsolid::contraction {

/// What holds a node: nothing; the origin tendon (held at rest); the isometric insertion's tendon
/// (held and moved at a given velocity); the free insertion's plate (the face slides along the
/// axis as one, the tendon's end).
enum class NodeRole : char { Free, Held, Moving, Plate };

/// The tendons' roles: layer k = 0 (the origin face) held, the last layer (the insertion face)
/// `insertion`, the rest free.
inline std::vector<NodeRole> tendon_roles(const Lattice& lattice, NodeRole insertion) {
  std::vector<NodeRole> role(lattice.size(), NodeRole::Free);
  for (int j = 0; j < lattice.m[1]; ++j)
    for (int i = 0; i < lattice.m[0]; ++i) {
      role[lattice.node(i, j, 0)] = NodeRole::Held;
      role[lattice.node(i, j, lattice.m[2] - 1)] = insertion;
    }
  return role;
}

/// The step's unknowns: three per free node that is its own representative (the coincident copies
/// share them), one for the plate if any (its velocity along `axis`, a unit vector), none for held
/// nodes. Entry (node I, component c) of the full 3N system is (reduced index, coefficient) in
/// them, index -1 when held.
class ReducedCoordinates {
 public:
  ReducedCoordinates() = default;
  ReducedCoordinates(std::vector<NodeRole> role, const std::vector<std::size_t>& rep, Vector axis)
      : role_(std::move(role)), dof_(role_.size(), -1), axis_(axis) {
    const std::size_t N = role_.size();
    for (std::size_t I = 0; I < N; ++I)
      if (role_[I] == NodeRole::Free && rep[I] == I) dof_[I] = n_, n_ += 3;
    for (std::size_t I = 0; I < N; ++I) dof_[I] = dof_[rep[I]];
    plate_ = n_;
    for (NodeRole r : role_)
      if (r == NodeRole::Plate) {
        ++n_;
        break;
      }
  }
  int size() const { return n_; }
  std::size_t nodes() const { return role_.size(); }
  NodeRole role(std::size_t I) const { return role_[I]; }
  /// The first of node I's three unknowns (free nodes), and the plate's unknown.
  int dof(std::size_t I) const { return dof_[I]; }
  int plate() const { return plate_; }
  const Vector& axis() const { return axis_; }
  std::pair<int, double> operator()(std::size_t I, int c) const {
    if (role_[I] == NodeRole::Free) return {dof_[I] + c, 1.0};
    if (role_[I] == NodeRole::Plate) return {plate_, axis_[c]};
    return {-1, 0.0};
  }

 private:
  std::vector<NodeRole> role_;
  std::vector<int> dof_;
  Vector axis_{0.0};
  int n_ = 0, plate_ = 0;
};

/// The links' Jacobians in full coordinates (row and column 3 I + c for node I, component c) as
/// the step needs them, triplets to be summed: dt^2 K + dt C (`system`, N s/m) and dt^2 K alone
/// (`stiffness`, for the right-hand side's dt^2 K v).
struct StepMatrices {
  double dt = 0;  ///< s
  std::vector<detail::SparseEntry> system, stiffness;

  void add_link(std::size_t a, std::size_t b, const LinkJacobian& J) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const double nn = J.n[r] * J.n[c];
        const double K = J.stiffness(r, c);
        const double s = dt * dt * K + dt * J.damping * nn;
        const int ar = 3 * static_cast<int>(a) + r, ac = 3 * static_cast<int>(a) + c;
        const int br = 3 * static_cast<int>(b) + r, bc = 3 * static_cast<int>(b) + c;
        system.emplace_back(ar, ac, s), system.emplace_back(br, bc, s);
        system.emplace_back(ar, bc, -s), system.emplace_back(br, ac, -s);
        const double k2 = dt * dt * K;
        stiffness.emplace_back(ar, ac, k2), stiffness.emplace_back(br, bc, k2);
        stiffness.emplace_back(ar, bc, -k2), stiffness.emplace_back(br, ac, -k2);
      }
  }
};

/// The reduced linear system of one step, A dv = b with A + u u^T in place of A when u is not zero
/// (a rank-one term: the volume penalty's, volume_constraint.hpp). A in kg, b in kg m/s (N s),
/// u in kg^(1/2); dv, the velocity change, in m/s.
struct ImplicitSystem {
  int n = 0;                           ///< reduced coordinates
  std::vector<detail::SparseEntry> A;  ///< n x n, entries summed
  std::vector<double> b, u;            ///< n each
};

/// A = M + dt C + dt^2 K and b = dt f - dt^2 K v in the reduced coordinates `rc`, u = 0: `mass`
/// (kg), `force` (N) and `v` (m/s) one per node, `M` the links' matrices for the step dt (s).
inline ImplicitSystem implicit_euler_system(const ReducedCoordinates& rc,
                                            const std::vector<double>& mass,
                                            const std::vector<Vector>& force, const StepMatrices& M,
                                            const std::vector<Vector>& v) {
  const std::size_t N = rc.nodes();
  const int n = rc.size();
  const double dt = M.dt;
  std::vector<detail::SparseEntry> TA;
  TA.reserve(M.system.size() + N * 3);
  for (const auto& t : M.system) {
    const auto [r, cr] = rc(t.row() / 3, t.row() % 3);
    const auto [c, cc] = rc(t.col() / 3, t.col() % 3);
    if (r >= 0 && c >= 0) TA.emplace_back(r, c, cr * cc * t.value());
  }
  for (std::size_t I = 0; I < N; ++I)
    for (int c = 0; c < 3; ++c) {
      const auto [r, cr] = rc(I, c);
      if (r >= 0) TA.emplace_back(r, r, cr * cr * mass[I]);
    }
  ImplicitSystem s{n, std::move(TA), std::vector<double>(static_cast<std::size_t>(n), 0.0),
                   std::vector<double>(static_cast<std::size_t>(n), 0.0)};
  for (std::size_t I = 0; I < N; ++I)
    for (int c = 0; c < 3; ++c) {
      const auto [r, cr] = rc(I, c);
      if (r >= 0) s.b[r] += cr * dt * force[I][c];
    }
  for (const auto& t : M.stiffness) {
    const auto [r, cr] = rc(t.row() / 3, t.row() % 3);
    if (r >= 0) s.b[r] -= cr * t.value() * v[t.col() / 3][t.col() % 3];
  }
  return s;
}

/// Applies the velocity change `dv` (reduced, m/s) and moves the nodes by dt v (x in m, v in m/s):
/// held nodes stay; moving ones take `moving` (m/s); the plate's take dv[plate] along the axis;
/// the coincident copies take their representative's position and velocity.
inline void advance(std::vector<Point>& x, std::vector<Vector>& v, std::span<const double> dv,
                    const ReducedCoordinates& rc, const std::vector<std::size_t>& rep,
                    const Vector& moving, double dt) {
  for (std::size_t I = 0; I < x.size(); ++I) {
    const NodeRole role = rc.role(I);
    if (role == NodeRole::Moving) {
      v[I] = moving;
    } else if (role == NodeRole::Plate) {
      v[I] += dv[rc.plate()] * rc.axis();
    } else if (role == NodeRole::Free) {
      for (int c = 0; c < 3; ++c) v[I][c] += dv[rc.dof(I) + c];
      if (rep[I] != I) v[I] = v[rep[I]], x[I] = x[rep[I]] - dt * v[I];  // one point
    }
    if (role != NodeRole::Held) x[I] += dt * v[I];
  }
}

}  // namespace bsolid::contraction
