#pragma once
// The volume constraint of a contraction (contraction.hpp): the solid's exact volume and its
// gradient with respect to the nodes, and a stiff penalty on it in the implicit step (its rank-one
// stiffness solved by Sherman-Morrison). A projection of the positions onto V = V0 after each
// step, tried first, held the volume to 1e-13 but made free contractions unstable: the light
// interior control points took the projection's displacements as velocities.
#include <bsolid/contraction/integrator.hpp>
#include <bsolid/contraction/lattice.hpp>
#include <bsolid/detail/sparse_ldlt.hpp>
#include <bsolid/measures.hpp>
#include <bsolid/quadrature.hpp>
#include <bsolid/solid.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace bsolid::contraction {

/// One knot-span cell's volume V (m^3, signed as det J) and its gradient with respect to the nodes
/// it depends on (m^2; by node, ascending).
struct CellVolume {
  double V = 0;
  std::vector<std::pair<std::size_t, Vector>> grad;
};

/// The volume of every knot-span cell of `solid` (model units; `unit` metres each) and its exact
/// gradient with respect to the nodes of `lattice`, cells u fastest. V is a polynomial in the
/// control points, and (3p + 1) / 2 Gauss-Legendre points per span integrate it and its gradient
/// exactly.
inline std::vector<CellVolume> cell_volumes(const BSplineSolid& solid, const Lattice& lattice,
                                            double unit) {
  std::array<std::vector<double>, 3> t, w;
  std::array<int, 3> cells{}, per{};  // cells, and Gauss points per cell, in direction d
  std::array<std::vector<detail::BasisAt>, 3> B;
  for (int d = 0; d < 3; ++d) {
    const KnotVector& kv = solid.knots(d);
    per[d] = (3 * solid.degree(d) + 1) / 2;
    span_rule(kv, per[d], t[d], w[d]);
    cells[d] = static_cast<int>(t[d].size()) / per[d];
    B[d].resize(t[d].size());
    for (std::size_t n = 0; n < t[d].size(); ++n) solid.basis(d, t[d][n], true, B[d][n]);
  }
  const GridSamples g = evaluate_grid(solid, t[0], t[1], t[2], true);
  std::vector<CellVolume> out(static_cast<std::size_t>(cells[0]) * cells[1] * cells[2]);
  // One cell at a time, through one scratch gradient over the lattice: a scratch per cell would
  // hold cells x nodes vectors at once (1.3 GB for a 12 x 24 x 30 lattice). A cell's Gauss points
  // are visited in the same order as before, so the sums are the same to the bit.
  std::vector<Vector> dg(lattice.size(), Vector(0.0));
  std::vector<std::size_t> touched;
  const double s2 = unit * unit, s3 = s2 * unit;
  for (int kc = 0; kc < cells[2]; ++kc)
    for (int kb = 0; kb < cells[1]; ++kb)
      for (int ka = 0; ka < cells[0]; ++ka) {
        CellVolume& cv = out[(static_cast<std::size_t>(kc) * cells[1] + kb) * cells[0] + ka];
        touched.clear();
        for (int c = kc * per[2]; c < (kc + 1) * per[2]; ++c)
          for (int b = kb * per[1]; b < (kb + 1) * per[1]; ++b)
            for (int a = ka * per[0]; a < (ka + 1) * per[0]; ++a) {
              const std::size_t n = g.index(a, b, c);
              const double wt = w[0][a] * w[1][b] * w[2][c];
              cv.V += wt * g.jacobian(n) * s3;
              const Vector vw = glm::cross(g.xv[n], g.xw[n]), wu = glm::cross(g.xw[n], g.xu[n]),
                           uv = glm::cross(g.xu[n], g.xv[n]);
              const auto &bu = B[0][a], &bv = B[1][b], &bw = B[2][c];
              for (int r = 0; r <= solid.degree(2); ++r)
                for (int q = 0; q <= solid.degree(1); ++q)
                  for (int p = 0; p <= solid.degree(0); ++p) {
                    const Vector dV = bu.dN[p] * bv.N[q] * bw.N[r] * vw +
                                      bu.N[p] * bv.dN[q] * bw.N[r] * wu +
                                      bu.N[p] * bv.N[q] * bw.dN[r] * uv;
                    const std::size_t I =
                        lattice.stored_node(bu.first + p, bv.first + q, bw.first + r);
                    if (dg[I] == Vector(0.0)) touched.push_back(I);
                    dg[I] += wt * s2 * dV;
                  }
            }
        std::sort(touched.begin(), touched.end());
        touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
        for (std::size_t I : touched) cv.grad.push_back({I, dg[I]}), dg[I] = Vector(0.0);
      }
  return out;
}

/// The exact volume V (m^3, signed) and its gradient dV/dx_I (m^2, one per node).
struct VolumeGradient {
  double V = 0;
  std::vector<Vector> grad;
};

/// The cells' volumes and gradients (cell_volumes) summed, cell by cell.
inline VolumeGradient volume_gradient(const BSplineSolid& solid, const Lattice& lattice,
                                      double unit) {
  VolumeGradient out{0, std::vector<Vector>(lattice.size(), Vector(0.0))};
  for (const CellVolume& c : cell_volumes(solid, lattice, unit)) {
    out.V += c.V;
    for (const auto& [I, d] : c.grad) out.grad[I] += d;
  }
  return out;
}

/// The penalty K (V - V0)^2 / (2 |V0|) on the volume (J): K the bulk modulus (Pa), V0 the rest
/// volume (m^3, signed as det J). Its force -K (V - V0) / |V0| grad V; its stiffness
/// (K / |V0|) grad V grad V^T (the Hessian term, proportional to V - V0, left out) enters the
/// implicit step as a rank-one update u u^T of its matrix.
class VolumePenalty {
 public:
  VolumePenalty() = default;
  VolumePenalty(double bulk_modulus, double rest_volume) : K_(bulk_modulus), V0_(rest_volume) {}
  double rest_volume() const { return V0_; }

  /// Adds the penalty to the step's system (implicit_euler_system, the same step dt (s) and
  /// coordinates `rc`) at the volume and gradient `vg` and velocities `v` (m/s): to b its force
  /// dt f - dt^2 K v, and u = dt sqrt(K / |V0|) grad V.
  void add_to(ImplicitSystem& s, const ReducedCoordinates& rc, const VolumeGradient& vg,
              const std::vector<Vector>& v, double dt) const {
    const std::vector<Vector>& g = vg.grad;
    const double K = K_, p = K * (vg.V - V0_) / std::abs(V0_);
    double gv = 0;
    for (std::size_t I = 0; I < g.size(); ++I) gv += glm::dot(g[I], v[I]);
    const double su = dt * std::sqrt(K / std::abs(V0_));
    for (std::size_t I = 0; I < g.size(); ++I)
      for (int c = 0; c < 3; ++c) {
        const auto [r, cr] = rc(I, c);
        if (r < 0) continue;
        s.b[r] -= cr * dt * (p * g[I][c] + dt * K / std::abs(V0_) * gv * g[I][c]);
        s.u[r] += cr * su * g[I][c];
      }
  }

 private:
  double K_ = 0, V0_ = 0;
};

/// The solution of (A + u u^T) dv = b by Sherman-Morrison with one factorisation of A (sparse
/// LDL^T): dv = y - z (u.y) / (1 + u.z), A y = b, A z = u.
inline std::vector<double> sherman_morrison_solve(const ImplicitSystem& s) {
  std::vector<double> dv;
  if (!detail::sparse_ldlt_solve_rank_one(s.n, s.A, s.b, s.u, dv))
    throw SingularSystem("contraction: the implicit step's matrix is singular");
  return dv;
}

}  // namespace bsolid::contraction
