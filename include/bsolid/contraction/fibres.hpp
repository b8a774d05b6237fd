#pragma once
// The fibre forces of a contraction (contraction.hpp): a Hill-type actuator (hill.hpp) on each
// link along w, its share of the maximum isometric force, and its activation dynamics.
#include <bsolid/activation.hpp>
#include <bsolid/contraction/lattice.hpp>
#include <bsolid/contraction/links.hpp>
#include <bsolid/detail/nearest_point.hpp>
#include <bsolid/hill.hpp>
#include <bsolid/solid.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace bsolid::contraction {

/// The fibres' parameters (from ContractionSetup and ContractionMaterial).
struct FibreParameters {
  double unit = 1e-3;               ///< metres per model unit
  double max_stress = 6e5;          ///< Pa: specific tension
  double optimal_fibre_length = 0;  ///< model units; 0: the rest fibre length
  double max_isometric_force = 0;   ///< N; 0: max_stress * V / L_rest
  HillParameters hill;              ///< the force-length-velocity curves and activation times
  ScalarField pattern;              ///< excitation pattern over the material domain; empty: 1
};

/// The fibres: link (i, j, k)-(i, j, k + 1) carries the tension F (a f_L(l) f_V(v) + f_PE(l)), l
/// its length over its optimal length (its rest length times L_opt / L_rest, L the mean length
/// of the control polygons along w), v its lengthening rate in optimal lengths per second. F is
/// the maximum isometric force F_max (default max_stress V / L_rest) shared by the columns (i, j)
/// in proportion to their nodes' masses (each column's share of the cross-section). Its activation
/// a follows the excitation e(t) times the pattern at the link's midpoint through Thelen's
/// activation dynamics. Fibre f is w link f of the LatticeLinks it was built on.
class FibreLinks {
 public:
  FibreLinks() = default;
  /// `rest`: the rest solid; `links` built on its `lattice`; `mass`: the nodes' masses (kg);
  /// `rep`: their shared degrees of freedom; `volume`: the rest volume (m^3, positive).
  FibreLinks(const BSplineSolid& rest, const Lattice& lattice, const LatticeLinks& links,
             const std::vector<double>& mass, const std::vector<std::size_t>& rep, double volume,
             const FibreParameters& p)
      : hill_(p.hill) {
    for (const WLink& w : links.along_w) link_.push_back(w.link), layer_.push_back(w.k);
    // Each column (i, j) of fibre links carries the share of F_max of its control points' masses
    // (basis-function integrals: its share of the cross-section, summed along w); the copies of a
    // collapsed axis give theirs to the one column that has links.
    const std::array<int, 3>& m = lattice.m;
    std::vector<double> column(static_cast<std::size_t>(m[0]) * m[1], 0.0);
    for (int k = 0; k < m[2]; ++k)
      for (int j = 0; j < m[1]; ++j)
        for (int i = 0; i < m[0]; ++i) {
          const std::size_t r = rep[lattice.node(i, j, k)];
          column[r % column.size()] += mass[lattice.node(i, j, k)];
        }
    double total_mass = 0;
    for (std::size_t f : link_) total_mass += column[links.links[f].a % column.size()];
    total_mass /= std::max(1, m[2] - 1);
    // The rest fibre length: the columns' control polygon lengths along w, weighted by share.
    double Lrest = 0;
    for (std::size_t f : link_) {
      share_.push_back(column[links.links[f].a % column.size()] / total_mass);
      Lrest += share_.back() * links.links[f].rest;
    }
    lopt_ratio_ = p.optimal_fibre_length > 0 ? p.optimal_fibre_length * p.unit / Lrest : 1.0;
    fmax_total_ = p.max_isometric_force > 0 ? p.max_isometric_force : p.max_stress * volume / Lrest;
    for (double sh : share_) fmax_.push_back(fmax_total_ * sh);
    // Each fibre link's excitation pattern at its midpoint (Greville abscissae).
    std::array<std::vector<double>, 3> g;
    for (int d = 0; d < 3; ++d) g[d] = greville_abscissae(rest, d);
    std::vector<Point> midpoints;
    for (const WLink& w : links.along_w) {
      const Point mid(g[0][w.i], g[1][w.j], 0.5 * (g[2][w.k] + g[2][w.k + 1]));
      midpoints.push_back(mid);
      pattern_.push_back(p.pattern.empty() ? 1.0 : std::clamp(p.pattern(mid), 0.0, 1.0));
    }
    nearest_ = detail::NearestPoint(midpoints);
    activation_.assign(link_.size(), 0.0);
    of_link_.assign(links.links.size(), -1);
    for (std::size_t f = 0; f < link_.size(); ++f) of_link_[link_[f]] = static_cast<int>(f);
  }

  std::size_t size() const { return link_.size(); }
  /// The link of fibre f, and the fibre of link l (-1 when l is not along w).
  std::size_t link(std::size_t f) const { return link_[f]; }
  int of_link(std::size_t l) const { return of_link_[l]; }
  /// The lattice layer k of fibre f (its link runs from layer k to k + 1).
  int layer(std::size_t f) const { return layer_[f]; }

  /// Advances every fibre's activation by dt seconds under the excitation e in [0, 1] (times each
  /// fibre's pattern value).
  void activate(double e, double dt) {
    for (std::size_t f = 0; f < activation_.size(); ++f)
      activation_[f] = activation_step(activation_[f], e * pattern_[f], dt, hill_);
  }

  /// Fibre f's Hill tension (N) on its link `L` in state `s`.
  double tension(std::size_t f, const Link& L, const LinkState& s) const {
    const double lopt = L.rest * lopt_ratio_;
    const double vel = s.rate / lopt;
    const double a = activation_[f];
    return fmax_[f] *
           (a * active_force_length(s.length / lopt, hill_) * force_velocity(vel, a, hill_) +
            passive_force_length(s.length / lopt, hill_));
  }

  /// Adds fibre f's Hill tension and its slopes (the stiffness's non-negative part) to its link's
  /// response `r`.
  void add_to(std::size_t f, const Link& L, const LinkState& s, LinkResponse& r) const {
    const double lopt = L.rest * lopt_ratio_, ln = s.length / lopt, vn = s.rate / lopt;
    const double a = activation_[f];
    const double fl = active_force_length(ln, hill_), fv = force_velocity(vn, a, hill_);
    const double F = fmax_[f];
    r.tension += F * (a * fl * fv + passive_force_length(ln, hill_));
    r.stiffness += std::max(0.0, F *
                                     (a * active_force_length_slope(ln, hill_) * fv +
                                      passive_force_length_slope(ln, hill_)) /
                                     lopt);
    r.damping += F * a * fl * force_velocity_slope(vn, a, hill_) / lopt;
  }

  double activation(std::size_t f) const { return activation_[f]; }
  double mean_activation() const {
    double s = 0;
    for (double a : activation_) s += a;
    return activation_.empty() ? 0 : s / activation_.size();
  }
  /// Fibre f's share of F_max (N), and F_max (N).
  double max_force(std::size_t f) const { return fmax_[f]; }
  double max_isometric_force() const { return fmax_total_; }
  /// The optimal length over the rest length (1 unless optimal_fibre_length is given).
  double optimal_ratio() const { return lopt_ratio_; }

  /// The fibre whose link's midpoint (material coordinates) is nearest the material point m.
  /// The lowest-numbered of equally near ones.
  std::size_t nearest(const MaterialCoords& m) const { return nearest_.nearest(m.as_vec()); }

 private:
  HillParameters hill_;
  std::vector<std::size_t> link_;  // link index of each fibre
  std::vector<int> layer_, of_link_;
  detail::NearestPoint nearest_;  // over each fibre link's midpoint, material coordinates
  std::vector<double> pattern_, activation_;
  std::vector<double> share_, fmax_;  // each fibre's column's share of F_max, and its F_max
  double lopt_ratio_ = 1, fmax_total_ = 0;
};

}  // namespace bsolid::contraction
