#pragma once
// Contraction of a B-spline solid muscle (Sect. 5 of the paper and its reference [5]): the distinct
// control points are masses, joined to their lattice neighbours by viscoelastic links; the links
// along w (the fibre direction) also carry a Hill-type actuator (hill.hpp); the end faces w = 0
// (origin) and w = 1 (insertion) are held by the tendons; the solid's exact volume is kept.
//
// - Mass: m_I = density * integral of N_I det J over the rest solid (the basis functions sum to
//   one, so the masses sum to the exact mass), Gauss-Legendre exact for the polynomial integrand.
// - Links: each distinct control point to its 26 lattice neighbours (a closed direction wraps),
//   rest lengths from the rest solid; zero-length pairs (a collapsed axis) are left out. Stiffness
//   k = E V / (n_links L0^2) and damping c = eta V / (n_links L0^2), so that a uniform strain e
//   stores about E e^2 V / 2.
// - Fibres: link (i, j, k)-(i, j, k+1) adds the tension F (a f_L(l) f_V(v) + f_PE(l)), l the link's
//   length over its optimal length (its rest length times L_opt / L_rest, L the mean length of the
//   control polygons along w), v its lengthening rate in optimal lengths per second; F = the
//   maximum isometric force (default: max_stress * V / L_rest) shared by the columns (i, j) in
//   proportion to their control points' masses. The
//   link's activation a follows the excitation e(t) * pattern(u, v, w) at the link's midpoint
//   through Thelen's activation dynamics.
// - Integration: linearly implicit (backward) Euler, (M + dt C + dt^2 K) dv = dt (f + dt K v), with
//   K and C the links' stiffness and damping matrices (their non-negative parts, so the system is
//   symmetric positive definite and the step stable at any dt).
// - Volume: a stiff penalty K (V - V0)^2 / (2 V0) on the exact volume, in the same implicit step:
//   its gradient is exact (V is a polynomial in the control points, integrated cell by cell by
//   Gauss-Legendre), its stiffness (K / V0) grad V grad V^T a rank-one update solved by
//   Sherman-Morrison. (A projection of the positions onto V = V0 after each step, tried first, held
//   the volume to 1e-13 but made free contractions unstable: the light interior control points took
//   the projection's displacements as velocities.)
// Units: the solid's units times `unit` metres (1e-3 for mm); forces in N, time in s.
#include <bsolid/activation.hpp>
#include <bsolid/hill.hpp>
#include <bsolid/measures.hpp>
#include <bsolid/quadrature.hpp>
#include <bsolid/solid.hpp>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <set>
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

class Contraction {
 public:
  Contraction(const BSplineSolid& rest, ContractionSetup setup)
      : rest_(rest), current_(rest), setup_(std::move(setup)) {
    if (rest.closed(2)) throw Error("contraction: w must be open (the tendons hold its ends)");
    for (int d = 0; d < 3; ++d) m_[d] = rest.distinct(d);
    const std::size_t N = static_cast<std::size_t>(m_[0]) * m_[1] * m_[2];
    x_.resize(N);
    v_.assign(N, Vector(0.0));
    for (int k = 0; k < m_[2]; ++k)
      for (int j = 0; j < m_[1]; ++j)
        for (int i = 0; i < m_[0]; ++i)
          x_[node(i, j, k)] = rest.control_point(i, j, k) * setup_.unit;
    x0_ = x_;
    fixed_.assign(N, 0);
    for (int j = 0; j < m_[1]; ++j)
      for (int i = 0; i < m_[0]; ++i) {
        fixed_[node(i, j, 0)] = 1;
        fixed_[node(i, j, m_[2] - 1)] = setup_.ends == EndCondition::Isometric ? 2 : 3;
      }
    // Control points that coincide at rest (a collapsed axis u = 0 has one per v) move as one
    // point: they share the degrees of freedom of the first of them.
    rep_.resize(N);
    const double tiny = 1e-9 * rest.model_size() * setup_.unit;
    for (int k = 0; k < m_[2]; ++k)
      for (int j = 0; j < m_[1]; ++j)
        for (int i = 0; i < m_[0]; ++i) {
          const std::size_t I = node(i, j, k);
          rep_[I] = I;
          for (std::size_t J = node(0, 0, k); J < I && rep_[I] == I; ++J)
            if (rep_[J] == J && glm::length(x_[J] - x_[I]) <= tiny) rep_[I] = J;
        }
    V0_ = volume(rest) * std::pow(setup_.unit, 3);
    if (!(std::abs(V0_) > 0)) throw Error("contraction: the solid has no volume");
    lump_masses();
    axis_ = face_centroid(m_[2] - 1) - face_centroid(0);
    L0_ = glm::length(axis_);
    axis_ /= L0_;
    build_links();
  }

  /// One step of dt seconds.
  void step(double dt) {
    // Activation dynamics per fibre link.
    const double e = std::clamp(setup_.excitation(t_ + dt), 0.0, 1.0);
    for (std::size_t f = 0; f < fibre_.size(); ++f)
      activation_[f] = activation_step(activation_[f], e * pattern_[f], dt, setup_.material.hill);
    const std::size_t N = x_.size();
    std::vector<Vector> force(N, Vector(0.0));
    std::vector<Eigen::Triplet<double>> T, Kv;
    assemble(force, &T, &Kv, dt);
    // Reduced coordinates: three per free control point, plus one for the free insertion face,
    // which slides along the axis as one plate (the tendon's end); held faces have none.
    std::vector<int> dof(N, -1);
    int n = 0;
    for (std::size_t I = 0; I < N; ++I)
      if (fixed_[I] == 0 && rep_[I] == I) dof[I] = n, n += 3;
    for (std::size_t I = 0; I < N; ++I) dof[I] = dof[rep_[I]];
    const int plate = n;
    if (setup_.ends == EndCondition::Free) ++n;
    // Entry (node I, component c) of the full system as (reduced index, coefficient).
    const auto reduced = [&](int I, int c) -> std::pair<int, double> {
      if (fixed_[I] == 0) return {dof[I] + c, 1.0};
      if (fixed_[I] == 3) return {plate, axis_[c]};
      return {-1, 0.0};
    };
    std::vector<Eigen::Triplet<double>> TA;
    TA.reserve(T.size() + N * 3);
    for (const auto& t : T) {
      const auto [r, cr] = reduced(t.row() / 3, t.row() % 3);
      const auto [c, cc] = reduced(t.col() / 3, t.col() % 3);
      if (r >= 0 && c >= 0) TA.emplace_back(r, c, cr * cc * t.value());
    }
    // T holds dt^2 K + dt C; A = M + that.
    for (std::size_t I = 0; I < N; ++I)
      for (int c = 0; c < 3; ++c) {
        const auto [r, cr] = reduced(static_cast<int>(I), c);
        if (r >= 0) TA.emplace_back(r, r, cr * cr * mass_[I]);
      }
    Eigen::SparseMatrix<double> A(n, n);
    A.setFromTriplets(TA.begin(), TA.end());
    // Right-hand side dt (f - dt K v), K = -df/dx.
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
    for (std::size_t I = 0; I < N; ++I)
      for (int c = 0; c < 3; ++c) {
        const auto [r, cr] = reduced(static_cast<int>(I), c);
        if (r >= 0) b[r] += cr * dt * force[I][c];
      }
    for (const auto& t : Kv) {
      const auto [r, cr] = reduced(t.row() / 3, t.row() % 3);
      if (r >= 0) b[r] -= cr * t.value() * v_[t.col() / 3][t.col() % 3];
    }
    // The volume penalty: force -K (V - V0) / V0 grad V, stiffness (K / V0) grad V grad V^T (its
    // Hessian term, proportional to V - V0, is left out): a rank-one update u u^T of A, solved
    // by Sherman-Morrison with A's factorisation.
    Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
    {
      double V = 0;
      std::vector<Vector> g(N, Vector(0.0));
      for (const CellVolume& c : cell_volumes()) {
        V += c.V;
        for (const auto& [I, d] : c.grad) g[I] += d;
      }
      const double K = setup_.material.bulk_modulus, p = K * (V - V0_) / std::abs(V0_);
      double gv = 0;
      for (std::size_t I = 0; I < N; ++I) gv += glm::dot(g[I], v_[I]);
      const double su = dt * std::sqrt(K / std::abs(V0_));
      for (std::size_t I = 0; I < N; ++I)
        for (int c = 0; c < 3; ++c) {
          const auto [r, cr] = reduced(static_cast<int>(I), c);
          if (r < 0) continue;
          b[r] -= cr * dt * (p * g[I][c] + dt * K / std::abs(V0_) * gv * g[I][c]);
          u[r] += cr * su * g[I][c];
        }
    }
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    const Eigen::VectorXd y = solver.solve(b), z = solver.solve(u);
    const Eigen::VectorXd dv = y - z * (u.dot(y) / (1 + u.dot(z)));
    for (std::size_t I = 0; I < N; ++I) {
      if (fixed_[I] == 2) {
        v_[I] = setup_.insertion_velocity * setup_.unit * axis_;
      } else if (fixed_[I] == 3) {
        v_[I] += dv[plate] * axis_;
      } else if (fixed_[I] == 0) {
        for (int c = 0; c < 3; ++c) v_[I][c] += dv[dof[I] + c];
        if (rep_[I] != I) v_[I] = v_[rep_[I]], x_[I] = x_[rep_[I]] - dt * v_[I];  // one point
      }
      if (fixed_[I] != 1) x_[I] += dt * v_[I];
    }
    t_ += dt;
    update_current();
  }

  double time() const { return t_; }
  /// The current solid, in model units.
  const BSplineSolid& solid() const { return current_; }
  const BSplineSolid& rest() const { return rest_; }
  /// Mean activation of the fibre links.
  double mean_activation() const {
    double s = 0;
    for (double a : activation_) s += a;
    return activation_.empty() ? 0 : s / activation_.size();
  }
  /// Distance between the centroids of the end faces' control points, model units.
  double length() const {
    return glm::length(face_centroid(m_[2] - 1) - face_centroid(0)) / setup_.unit;
  }
  /// Volume now and at rest, model units^3.
  double volume_now() const { return volume(current_); }
  double rest_volume() const { return V0_ / std::pow(setup_.unit, 3); }
  /// The tendon force at the insertion along the axis, N: the reaction of the held face
  /// (isometric) or the load (free).
  double tendon_force() const {
    if (setup_.ends == EndCondition::Free) return setup_.load;
    std::vector<Vector> f(x_.size(), Vector(0.0));
    assemble(f, nullptr, nullptr, 0);
    double s = 0;
    for (int j = 0; j < m_[1]; ++j)
      for (int i = 0; i < m_[0]; ++i) s -= glm::dot(f[node(i, j, m_[2] - 1)], axis_);
    return s;
  }
  /// The fibre links' tensions across the middle of w, summed along the axis, N.
  double fibre_force() const {
    const int k = (m_[2] - 1) / 2;
    double s = 0;
    for (std::size_t f = 0; f < fibre_.size(); ++f)
      if (fibre_k_[f] == k) s += fibre_tension(f) * glm::dot(direction(links_[fibre_[f]]), axis_);
    return s;
  }
  double max_isometric_force() const { return fmax_total_; }
  /// The fibre links' optimal length over rest length (1 unless optimal_fibre_length is given).
  double optimal_ratio() const { return lopt_ratio_; }
  /// Activation, stretch (length / rest length) and normalised fibre force (a f_L f_V + f_PE) of
  /// the fibre link nearest a material point.
  double activation_at(const Point& m) const { return activation_[nearest_fibre(m)]; }
  double stretch_at(const Point& m) const {
    const std::size_t f = nearest_fibre(m);
    const Link& L = links_[fibre_[f]];
    return glm::length(x_[L.b] - x_[L.a]) / L.rest;
  }
  double fibre_force_at(const Point& m) const {
    const std::size_t f = nearest_fibre(m);
    return fibre_tension(f) / fmax_[f];
  }
  /// Distinct control point positions now and at rest (metres), and their masses (kg).
  const std::vector<Point>& positions() const { return x_; }
  const std::vector<Point>& rest_positions() const { return x0_; }
  const std::vector<double>& masses() const { return mass_; }
  std::size_t node(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * m_[1] + j) * m_[0] + i;
  }
  std::array<int, 3> lattice() const { return m_; }

 private:
  struct Link {
    std::size_t a, b;
    double rest, k, c;
  };

  Vector direction(const Link& L) const {
    const Vector d = x_[L.b] - x_[L.a];
    return d / glm::length(d);
  }

  Point face_centroid(int k) const {
    Point c(0.0);
    for (int j = 0; j < m_[1]; ++j)
      for (int i = 0; i < m_[0]; ++i) c += x_[node(i, j, k)];
    return c / double(m_[0] * m_[1]);
  }

  // Distinct index of a stored index in direction d.
  int distinct_index(int d, int i) const { return rest_.closed(d) ? i % m_[d] : i; }

  void lump_masses() {
    std::array<std::vector<double>, 3> t, w;
    std::array<std::vector<detail::BasisAt>, 3> B;
    for (int d = 0; d < 3; ++d) {
      // N_I det J has degree 4p - 1 per direction: 2p Gauss points per span integrate it exactly.
      detail::span_rule(rest_.knots(d), 2 * rest_.degree(d), t[d], w[d]);
      B[d].resize(t[d].size());
      for (std::size_t n = 0; n < t[d].size(); ++n) rest_.basis(d, t[d][n], false, B[d][n]);
    }
    const GridSamples g = evaluate_grid(rest_, t[0], t[1], t[2], true);
    mass_.assign(x_.size(), 0.0);
    const double rho = setup_.material.density * std::pow(setup_.unit, 3);
    for (std::size_t c = 0; c < t[2].size(); ++c)
      for (std::size_t b = 0; b < t[1].size(); ++b)
        for (std::size_t a = 0; a < t[0].size(); ++a) {
          const double dv = std::abs(g.jacobian(g.index(a, b, c))) * w[0][a] * w[1][b] * w[2][c];
          const auto &bu = B[0][a], &bv = B[1][b], &bw = B[2][c];
          for (int r = 0; r <= rest_.degree(2); ++r)
            for (int q = 0; q <= rest_.degree(1); ++q)
              for (int p = 0; p <= rest_.degree(0); ++p)
                mass_[node(distinct_index(0, bu.first + p), distinct_index(1, bv.first + q),
                           distinct_index(2, bw.first + r))] +=
                    rho * dv * bu.N[p] * bv.N[q] * bw.N[r];
        }
  }

  void build_links() {
    const double tiny = 1e-9 * rest_.model_size() * setup_.unit;
    // Links between the same two points (the copies of a collapsed axis) count once.
    std::set<std::pair<std::size_t, std::size_t>> seen;
    for (int k = 0; k < m_[2]; ++k)
      for (int j = 0; j < m_[1]; ++j)
        for (int i = 0; i < m_[0]; ++i)
          for (int dk = -1; dk <= 1; ++dk)
            for (int dj = -1; dj <= 1; ++dj)
              for (int di = -1; di <= 1; ++di) {
                // Each unordered pair once: the lexicographically positive offsets.
                if (dk < 0 || (dk == 0 && (dj < 0 || (dj == 0 && di <= 0)))) continue;
                int n[3] = {i + di, j + dj, k + dk};
                bool ok = true;
                for (int d = 0; d < 3; ++d) {
                  if (rest_.closed(d))
                    n[d] = (n[d] + m_[d]) % m_[d];
                  else
                    ok = ok && n[d] >= 0 && n[d] < m_[d];
                }
                if (!ok) continue;
                const std::size_t A = node(i, j, k), Bn = node(n[0], n[1], n[2]);
                if (A == Bn) continue;
                const double L = glm::length(x_[Bn] - x_[A]);
                if (L <= tiny) continue;
                const auto key = std::minmax(rep_[A], rep_[Bn]);
                if (!seen.insert({key.first, key.second}).second) continue;
                if (di == 0 && dj == 0 && dk == 1) {
                  fibre_.push_back(links_.size());
                  fibre_k_.push_back(k);
                  fibre_uvw_.push_back(Point(i, j, k + 0.5));
                }
                links_.push_back({A, Bn, L, 0, 0});
              }
    const double V = std::abs(V0_);
    const double nl = static_cast<double>(links_.size());
    for (Link& L : links_) {
      L.k = setup_.material.stiffness * V / (nl * L.rest * L.rest);
      L.c = setup_.material.viscosity * V / (nl * L.rest * L.rest);
    }
    // Each column (i, j) of fibre links carries the share of F_max of its control points' masses
    // (basis-function integrals: its share of the cross-section, summed along w); the copies of a
    // collapsed axis give theirs to the one column that has links.
    std::vector<double> column(static_cast<std::size_t>(m_[0]) * m_[1], 0.0);
    for (int k = 0; k < m_[2]; ++k)
      for (int j = 0; j < m_[1]; ++j)
        for (int i = 0; i < m_[0]; ++i) {
          const std::size_t r = rep_[node(i, j, k)];
          column[r % column.size()] += mass_[node(i, j, k)];
        }
    double total_mass = 0;
    for (std::size_t f : fibre_) total_mass += column[links_[f].a % column.size()];
    total_mass /= std::max(1, m_[2] - 1);
    // The rest fibre length: the columns' control polygon lengths along w, weighted by share.
    double Lrest = 0;
    share_.clear();
    for (std::size_t f : fibre_) {
      share_.push_back(column[links_[f].a % column.size()] / total_mass);
      Lrest += share_.back() * links_[f].rest;
    }
    lopt_ratio_ =
        setup_.optimal_fibre_length > 0 ? setup_.optimal_fibre_length * setup_.unit / Lrest : 1.0;
    fmax_total_ = setup_.max_isometric_force > 0 ? setup_.max_isometric_force
                                                 : setup_.material.max_stress * V / Lrest;
    fmax_.clear();
    for (double sh : share_) fmax_.push_back(fmax_total_ * sh);
    // Each fibre link's excitation pattern at its midpoint (Greville abscissae).
    std::array<std::vector<double>, 3> g;
    for (int d = 0; d < 3; ++d) g[d] = greville_abscissae(rest_, d);
    for (const Point& p : fibre_uvw_) {
      const int k = static_cast<int>(p.z);
      const Point m(g[0][static_cast<int>(p.x)], g[1][static_cast<int>(p.y)],
                    0.5 * (g[2][k] + g[2][k + 1]));
      fibre_material_.push_back(m);
      pattern_.push_back(setup_.pattern.empty() ? 1.0 : std::clamp(setup_.pattern(m), 0.0, 1.0));
    }
    activation_.assign(fibre_.size(), 0.0);
    is_fibre_.assign(links_.size(), -1);
    for (std::size_t f = 0; f < fibre_.size(); ++f) is_fibre_[fibre_[f]] = static_cast<int>(f);
  }

  // Hill tension of fibre link f (N) at the current state.
  double fibre_tension(std::size_t f) const {
    const Link& L = links_[fibre_[f]];
    const Vector d = x_[L.b] - x_[L.a];
    const double len = glm::length(d);
    const double lopt = L.rest * lopt_ratio_;
    const double vel = glm::dot(d / len, v_[L.b] - v_[L.a]) / lopt;
    const HillParameters& h = setup_.material.hill;
    const double a = activation_[f];
    return fmax_[f] * (a * active_force_length(len / lopt, h) * force_velocity(vel, a, h) +
                       passive_force_length(len / lopt, h));
  }

  // Internal forces into `force`; with T, also dt^2 K + dt C (K = -df/dx, C = -df/dv, their
  // non-negative parts) as triplets, and dt^2 K alone into Kv.
  void assemble(std::vector<Vector>& force, std::vector<Eigen::Triplet<double>>* T,
                std::vector<Eigen::Triplet<double>>* Kv, double dt) const {
    const HillParameters& h = setup_.material.hill;
    for (std::size_t l = 0; l < links_.size(); ++l) {
      const Link& L = links_[l];
      const Vector d = x_[L.b] - x_[L.a];
      const double len = glm::length(d);
      const Vector n = d / len;
      const double vr = glm::dot(n, v_[L.b] - v_[L.a]);
      double tension = L.k * (len - L.rest) + L.c * vr;
      double kk = L.k, cc = L.c;
      if (const int f = is_fibre_[l]; f >= 0) {
        const double lopt = L.rest * lopt_ratio_, ln = len / lopt, vn = vr / lopt;
        const double a = activation_[f];
        const double fl = active_force_length(ln, h), fv = force_velocity(vn, a, h);
        const double F = fmax_[f];
        tension += F * (a * fl * fv + passive_force_length(ln, h));
        kk += std::max(
            0.0,
            F * (a * active_force_length_slope(ln, h) * fv + passive_force_length_slope(ln, h)) /
                lopt);
        cc += F * a * fl * force_velocity_slope(vn, a, h) / lopt;
      }
      force[L.a] += tension * n;
      force[L.b] -= tension * n;
      if (!T) continue;
      // Stiffness kk n n^T + (tension / len) (1 - n n^T) when in tension; damping cc n n^T.
      const double geo = std::max(0.0, tension / len);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          const double nn = n[r] * n[c];
          const double K = kk * nn + geo * ((r == c ? 1.0 : 0.0) - nn);
          const double s = dt * dt * K + dt * cc * nn;
          const int ar = 3 * static_cast<int>(L.a) + r, ac = 3 * static_cast<int>(L.a) + c;
          const int br = 3 * static_cast<int>(L.b) + r, bc = 3 * static_cast<int>(L.b) + c;
          T->emplace_back(ar, ac, s), T->emplace_back(br, bc, s);
          T->emplace_back(ar, bc, -s), T->emplace_back(br, ac, -s);
          const double k2 = dt * dt * K;  // the right-hand side's dt^2 K v
          Kv->emplace_back(ar, ac, k2), Kv->emplace_back(br, bc, k2);
          Kv->emplace_back(ar, bc, -k2), Kv->emplace_back(br, ac, -k2);
        }
    }
    if (setup_.ends == EndCondition::Free && setup_.load != 0) {
      const double share = setup_.load / (m_[0] * m_[1]);
      for (int j = 0; j < m_[1]; ++j)
        for (int i = 0; i < m_[0]; ++i) force[node(i, j, m_[2] - 1)] += share * axis_;
    }
  }

  void update_current() {
    for (int k = 0; k < m_[2]; ++k)
      for (int j = 0; j < m_[1]; ++j)
        for (int i = 0; i < m_[0]; ++i)
          current_.set_control_point(i, j, k, x_[node(i, j, k)] / setup_.unit);
  }

  // The volume of every knot-span cell and its exact gradient with respect to the distinct
  // control points (metres^3 and metres^2), at the current positions. V is a polynomial in the
  // control points, and (3p + 1) / 2 Gauss points per span integrate it and its gradient exactly.
  struct CellVolume {
    double V = 0;
    std::vector<std::pair<std::size_t, Vector>> grad;
  };
  std::vector<CellVolume> cell_volumes() {
    update_current();
    std::array<std::vector<double>, 3> t, w;
    std::array<std::vector<int>, 3> span;  // each node's cell index in direction d
    std::array<int, 3> cells{};
    std::array<std::vector<detail::BasisAt>, 3> B;
    for (int d = 0; d < 3; ++d) {
      const KnotVector& kv = current_.knots(d);
      const int q = (3 * current_.degree(d) + 1) / 2;
      detail::span_rule(kv, q, t[d], w[d]);
      cells[d] = static_cast<int>(t[d].size()) / q;
      for (std::size_t n = 0; n < t[d].size(); ++n) span[d].push_back(static_cast<int>(n) / q);
      B[d].resize(t[d].size());
      for (std::size_t n = 0; n < t[d].size(); ++n) current_.basis(d, t[d][n], true, B[d][n]);
    }
    const GridSamples g = evaluate_grid(current_, t[0], t[1], t[2], true);
    std::vector<CellVolume> out(static_cast<std::size_t>(cells[0]) * cells[1] * cells[2]);
    std::vector<std::vector<Vector>> dense(out.size());
    std::vector<std::vector<std::size_t>> touched(out.size());
    const double s2 = setup_.unit * setup_.unit, s3 = s2 * setup_.unit;
    for (std::size_t c = 0; c < t[2].size(); ++c)
      for (std::size_t b = 0; b < t[1].size(); ++b)
        for (std::size_t a = 0; a < t[0].size(); ++a) {
          const std::size_t cell =
              (static_cast<std::size_t>(span[2][c]) * cells[1] + span[1][b]) * cells[0] +
              span[0][a];
          CellVolume& cv = out[cell];
          std::vector<Vector>& dg = dense[cell];
          if (dg.empty()) dg.assign(x_.size(), Vector(0.0));
          const std::size_t n = g.index(a, b, c);
          const double wt = w[0][a] * w[1][b] * w[2][c];
          cv.V += wt * g.jacobian(n) * s3;
          const Vector vw = glm::cross(g.xv[n], g.xw[n]), wu = glm::cross(g.xw[n], g.xu[n]),
                       uv = glm::cross(g.xu[n], g.xv[n]);
          const auto &bu = B[0][a], &bv = B[1][b], &bw = B[2][c];
          for (int r = 0; r <= current_.degree(2); ++r)
            for (int q = 0; q <= current_.degree(1); ++q)
              for (int p = 0; p <= current_.degree(0); ++p) {
                const Vector dV = bu.dN[p] * bv.N[q] * bw.N[r] * vw +
                                  bu.N[p] * bv.dN[q] * bw.N[r] * wu +
                                  bu.N[p] * bv.N[q] * bw.dN[r] * uv;
                const std::size_t I =
                    node(distinct_index(0, bu.first + p), distinct_index(1, bv.first + q),
                         distinct_index(2, bw.first + r));
                if (dg[I] == Vector(0.0)) touched[cell].push_back(I);
                dg[I] += wt * s2 * dV;
              }
        }
    for (std::size_t k = 0; k < out.size(); ++k) {
      std::sort(touched[k].begin(), touched[k].end());
      touched[k].erase(std::unique(touched[k].begin(), touched[k].end()), touched[k].end());
      for (std::size_t I : touched[k]) out[k].grad.push_back({I, dense[k][I]});
    }
    return out;
  }

  std::size_t nearest_fibre(const Point& m) const {
    std::size_t best = 0;
    double bd = INFINITY;
    for (std::size_t f = 0; f < fibre_material_.size(); ++f) {
      const Vector d = fibre_material_[f] - m;
      const double dd = glm::dot(d, d);
      if (dd < bd) bd = dd, best = f;
    }
    return best;
  }

  BSplineSolid rest_, current_;
  ContractionSetup setup_;
  std::array<int, 3> m_{};
  std::vector<Point> x_, x0_;
  std::vector<Vector> v_;
  // 0 free, 1 held (origin), 2 held and moving (isometric insertion), 3 on the sliding plate
  // (free insertion)
  std::vector<char> fixed_;
  std::vector<std::size_t> rep_;  // the control point whose degrees of freedom each one shares
  std::vector<double> mass_;
  std::vector<Link> links_;
  std::vector<std::size_t> fibre_;  // link index of each fibre link
  std::vector<int> fibre_k_, is_fibre_;
  std::vector<Point> fibre_uvw_, fibre_material_;
  std::vector<double> pattern_, activation_;
  Vector axis_{0.0};
  double V0_ = 0, L0_ = 0, t_ = 0, lopt_ratio_ = 1, fmax_total_ = 0;
  std::vector<double> share_, fmax_;  // per fibre link: its column's share of F_max, and its F_max
};

}  // namespace bsolid
