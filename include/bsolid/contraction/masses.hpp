#pragma once
// The lumped masses of a contraction (contraction.hpp): one point mass per distinct control point.
#include <bsolid/contraction/lattice.hpp>
#include <bsolid/measures.hpp>
#include <bsolid/quadrature.hpp>
#include <bsolid/solid.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace bsolid::contraction {

/// The nodes' masses (kg, one per node of `lattice`): m_I = density * integral of N_I |det J| over
/// the rest solid, N_I the basis function of node I (a closed direction's wrapped copies add to
/// their distinct node). The basis functions sum to one, so the masses sum to density times the
/// exact volume. `density` in kg/m^3, `unit` metres per model unit (the solid's coordinates).
/// N_I det J has degree 4p - 1 per direction: 2p Gauss-Legendre points per span integrate it
/// exactly.
inline std::vector<double> lumped_masses(const BSplineSolid& rest, const Lattice& lattice,
                                         double density, double unit) {
  std::array<std::vector<double>, 3> t, w;
  std::array<std::vector<detail::BasisAt>, 3> B;
  for (int d = 0; d < 3; ++d) {
    span_rule(rest.knots(d), 2 * rest.degree(d), t[d], w[d]);
    B[d].resize(t[d].size());
    for (std::size_t n = 0; n < t[d].size(); ++n) rest.basis(d, t[d][n], false, B[d][n]);
  }
  const GridSamples g = evaluate_grid(rest, t[0], t[1], t[2], true);
  std::vector<double> mass(lattice.size(), 0.0);
  const double rho = density * std::pow(unit, 3);
  for (std::size_t c = 0; c < t[2].size(); ++c)
    for (std::size_t b = 0; b < t[1].size(); ++b)
      for (std::size_t a = 0; a < t[0].size(); ++a) {
        const double dv = std::abs(g.jacobian(g.index(a, b, c))) * w[0][a] * w[1][b] * w[2][c];
        const auto &bu = B[0][a], &bv = B[1][b], &bw = B[2][c];
        for (int r = 0; r <= rest.degree(2); ++r)
          for (int q = 0; q <= rest.degree(1); ++q)
            for (int p = 0; p <= rest.degree(0); ++p)
              mass[lattice.stored_node(bu.first + p, bv.first + q, bw.first + r)] +=
                  rho * dv * bu.N[p] * bv.N[q] * bw.N[r];
      }
  return mass;
}

}  // namespace bsolid::contraction
