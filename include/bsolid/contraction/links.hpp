#pragma once
// The lattice links of a contraction (contraction.hpp): viscoelastic springs between each node and
// its 26 lattice neighbours, their state, force and force Jacobian.
#include <bsolid/contraction/lattice.hpp>
#include <bsolid/types.hpp>

#include <algorithm>
#include <cstddef>
#include <set>
#include <utility>
#include <vector>

namespace bsolid::contraction {

/// A viscoelastic link from node a to node b: rest length `rest` (m), stiffness k (N/m) and
/// damping c (N s/m) along it.
struct Link {
  std::size_t a, b;
  double rest, k, c;
};

/// A link along w, from node (i, j, k) to node (i, j, k + 1): where a fibre actuator sits.
struct WLink {
  std::size_t link;  ///< index into LatticeLinks::links
  int i, j, k;
};

struct LatticeLinks {
  std::vector<Link> links;
  std::vector<WLink> along_w;  ///< the w links, in the order of `links`
};

/// The links of a lattice at rest: each node to its 26 lattice neighbours (a closed direction
/// wraps), each unordered pair once. `x`: the nodes' rest positions (m); `rep`: the nodes' shared
/// degrees of freedom (coincident_representatives), the links between the same two points (the
/// copies of a collapsed axis) counted once; pairs within `tiny` metres (zero length) left out.
/// Stiffness k = E V / (n L0^2) and damping c = eta V / (n L0^2), n the number of links, L0 the
/// rest length, so that a uniform strain e stores about E e^2 V / 2: `volume` V in m^3, `stiffness`
/// E in Pa, `viscosity` eta in Pa s.
inline LatticeLinks lattice_links(const Lattice& lattice, const std::vector<Point>& x,
                                  const std::vector<std::size_t>& rep, double tiny, double volume,
                                  double stiffness, double viscosity) {
  LatticeLinks out;
  const std::array<int, 3>& m = lattice.m;
  std::set<std::pair<std::size_t, std::size_t>> seen;
  for (int k = 0; k < m[2]; ++k)
    for (int j = 0; j < m[1]; ++j)
      for (int i = 0; i < m[0]; ++i)
        for (int dk = -1; dk <= 1; ++dk)
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              // Each unordered pair once: the lexicographically positive offsets.
              if (dk < 0 || (dk == 0 && (dj < 0 || (dj == 0 && di <= 0)))) continue;
              int n[3] = {i + di, j + dj, k + dk};
              bool ok = true;
              for (int d = 0; d < 3; ++d) {
                if (lattice.closed[d])
                  n[d] = (n[d] + m[d]) % m[d];
                else
                  ok = ok && n[d] >= 0 && n[d] < m[d];
              }
              if (!ok) continue;
              const std::size_t A = lattice.node(i, j, k), Bn = lattice.node(n[0], n[1], n[2]);
              if (A == Bn) continue;
              const double L = glm::length(x[Bn] - x[A]);
              if (L <= tiny) continue;
              const auto key = std::minmax(rep[A], rep[Bn]);
              if (!seen.insert({key.first, key.second}).second) continue;
              if (di == 0 && dj == 0 && dk == 1) out.along_w.push_back({out.links.size(), i, j, k});
              out.links.push_back({A, Bn, L, 0, 0});
            }
  const double nl = static_cast<double>(out.links.size());
  for (Link& L : out.links) {
    L.k = stiffness * volume / (nl * L.rest * L.rest);
    L.c = viscosity * volume / (nl * L.rest * L.rest);
  }
  return out;
}

/// A link's current state: its unit direction n from a to b, its length (m) and its lengthening
/// rate (m/s), from the nodes' positions `x` (m) and velocities `v` (m/s).
struct LinkState {
  Vector n;
  double length, rate;
};

inline LinkState link_state(const Link& L, const std::vector<Point>& x,
                            const std::vector<Vector>& v) {
  const Vector d = x[L.b] - x[L.a];
  const double len = glm::length(d);
  const Vector n = d / len;
  return {n, len, glm::dot(n, v[L.b] - v[L.a])};
}

/// A link's tension T (N, positive pulling its ends together: a force T n on a, -T n on b) and the
/// slopes the implicit step uses, stiffness dT/dlength (N/m) and damping dT/drate (N s/m).
struct LinkResponse {
  double tension, stiffness, damping;
};

/// The passive spring and dashpot: T = k (length - rest) + c rate.
inline LinkResponse viscoelastic_response(const Link& L, const LinkState& s) {
  return {L.k * (s.length - L.rest) + L.c * s.rate, L.k, L.c};
}

/// A link's 3 x 3 force Jacobian blocks (on the blocks (a, a) and (b, b) with a plus sign, on
/// (a, b) and (b, a) with a minus): stiffness K = along n n^T + transverse (1 - n n^T) (N/m) and
/// damping C = damping n n^T (N s/m), the non-negative parts of -df/dx and -df/dv.
struct LinkJacobian {
  Vector n;
  double along, transverse, damping;
  double stiffness(int r, int c) const {
    const double nn = n[r] * n[c];
    return along * nn + transverse * ((r == c ? 1.0 : 0.0) - nn);
  }
};

/// The Jacobian of a link's response: the geometric stiffness T / length across it only when in
/// tension (a compressed link's is negative and left out).
inline LinkJacobian link_jacobian(const LinkState& s, const LinkResponse& r) {
  return {s.n, r.stiffness, std::max(0.0, r.tension / s.length), r.damping};
}

}  // namespace bsolid::contraction
