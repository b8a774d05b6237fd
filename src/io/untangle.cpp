// Untangling by Ceres (see include/bsolid/io/untangle.hpp).
#include <bsolid/io/untangle.hpp>

#include <ceres/ceres.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <vector>

namespace bsolid::io {

namespace {

// Distinct knots of direction d's domain: the ends of its knot spans.
std::vector<double> breaks_of(const KnotVector& kv) {
  std::vector<double> b;
  for (int s = kv.degree; s <= kv.size(); ++s)
    if (b.empty() || kv.knots[s] > b.back()) b.push_back(kv.knots[s]);
  return b;
}

// Control points that must move as one: a closed direction's wrapped copies, and the points of a
// collapsed face along the direction(s) it collapses.
struct Groups {
  std::vector<int> of;  // stored index -> group
  std::vector<std::vector<std::size_t>> members;
};

Groups make_groups(const BSplineSolid& s) {
  const int n[3] = {s.stored_count(0), s.stored_count(1), s.stored_count(2)};
  const auto& q = s.control_points();
  Point lo(INFINITY), hi(-INFINITY);
  for (const Point& p : q) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const double tol = 1e-9 * glm::length(hi - lo);
  // collapse[d][end][f]: the face i_d = end collapses along f.
  bool collapse[3][2][3] = {};
  for (int d = 0; d < 3; ++d) {
    if (s.closed(d)) continue;
    for (int end = 0; end < 2; ++end)
      for (int f = 0; f < 3; ++f) {
        if (f == d) continue;
        const int g = 3 - d - f;
        bool same = true;
        for (int ig = 0; ig < n[g] && same; ++ig)
          for (int i = 1; i < n[f] && same; ++i) {
            int a[3], b[3];
            a[d] = b[d] = end ? n[d] - 1 : 0;
            a[g] = b[g] = ig;
            a[f] = 0, b[f] = i;
            same = glm::length(q[s.index(a[0], a[1], a[2])] - q[s.index(b[0], b[1], b[2])]) <= tol;
          }
        collapse[d][end][f] = same;
      }
  }
  Groups G;
  G.of.assign(q.size(), -1);
  std::map<std::array<int, 3>, int> id;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        std::array<int, 3> c{i, j, k};
        for (int d = 0; d < 3; ++d)
          if (s.closed(d)) c[d] %= s.distinct(d);
        for (int d = 0; d < 3; ++d)
          for (int end = 0; end < 2; ++end)
            if (!s.closed(d) && c[d] == (end ? n[d] - 1 : 0))
              for (int f = 0; f < 3; ++f)
                if (collapse[d][end][f]) c[f] = 0;
        auto [it, fresh] = id.try_emplace(c, static_cast<int>(G.members.size()));
        if (fresh) G.members.emplace_back();
        const std::size_t stored = s.index(i, j, k);
        G.of[stored] = it->second;
        G.members[it->second].push_back(stored);
      }
  return G;
}

// det J at one material point as a function of the control points in its support.
struct Sample {
  std::array<int, 3> box{};               // the knot-span box it lies in
  std::vector<int> blocks;                // group of each parameter block
  std::vector<int> slot;                  // local support point -> parameter block
  std::vector<std::array<double, 3>> dw;  // d/du, d/dv, d/dw basis products per support point
  double target = 0;
};

// The penalty of the samples of one knot-span box, one residual each: they share the box's
// support, so that Ceres builds J^T J from one block per box rather than one per sample (its
// products and their sort were 41% of a failing untangling's time).
class DetPenalty : public ceres::CostFunction {
 public:
  // Each sample's weight: kWeight over its own target (see untangle()).
  DetPenalty(std::vector<const Sample*> samples, std::vector<double> scales, double sign)
      : s_(std::move(samples)), scale_(std::move(scales)), sign_(sign) {
    assert(!s_.empty() && s_.size() == scale_.size());
    set_num_residuals(static_cast<int>(s_.size()));
    for (std::size_t b = 0; b < s_[0]->blocks.size(); ++b)
      mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const std::size_t blocks = s_[0]->blocks.size();
    if (jacobians)
      for (std::size_t b = 0; b < blocks; ++b)
        if (jacobians[b]) std::fill(jacobians[b], jacobians[b] + 3 * s_.size(), 0.0);
    for (std::size_t i = 0; i < s_.size(); ++i) {
      const Sample& smp = *s_[i];
      Vector xu(0.0), xv(0.0), xw(0.0);
      for (std::size_t l = 0; l < smp.slot.size(); ++l) {
        const double* q = params[smp.slot[l]];
        const Vector p(q[0], q[1], q[2]);
        xu += smp.dw[l][0] * p, xv += smp.dw[l][1] * p, xw += smp.dw[l][2] * p;
      }
      const double gap = smp.target - sign_ * glm::dot(xu, glm::cross(xv, xw));
      residuals[i] = gap > 0 ? scale_[i] * gap : 0.0;
      if (!jacobians || !(gap > 0)) continue;
      const Vector cu = glm::cross(xv, xw), cv = glm::cross(xw, xu), cw = glm::cross(xu, xv);
      for (std::size_t l = 0; l < smp.slot.size(); ++l) {
        double* J = jacobians[smp.slot[l]];
        if (!J) continue;
        const Vector g = smp.dw[l][0] * cu + smp.dw[l][1] * cv + smp.dw[l][2] * cw;
        for (int c = 0; c < 3; ++c) J[3 * i + c] -= scale_[i] * sign_ * g[c];
      }
    }
    return true;
  }

 private:
  std::vector<const Sample*> s_;
  std::vector<double> scale_;
  double sign_;
};

struct Displacement {
  Point origin;
  double scale;
  template <class T>
  bool operator()(const T* q, T* r) const {
    for (int c = 0; c < 3; ++c) r[c] = (q[c] - origin[c]) * scale;
    return true;
  }
};

// Boundary movement: every open face off a collapsed one, 33 x 33 samples.
void boundary_movement(const BSplineSolid& a, const BSplineSolid& b,
                       const std::vector<CollapsedFace>& collapsed, double& max, double& rms) {
  double sum2 = 0;
  std::size_t count = 0;
  max = 0;
  for (int d = 0; d < 3; ++d) {
    if (a.closed(d)) continue;
    for (int end = 0; end < 2; ++end) {
      bool skip = false;
      for (const auto& f : collapsed) skip |= f.direction == d && f.end == end;
      if (skip) continue;
      const int e = (d + 1) % 3, g = (d + 2) % 3;
      for (int i = 0; i <= 32; ++i)
        for (int j = 0; j <= 32; ++j) {
          double t[3];
          t[d] = end ? a.knots(d).upper() : a.knots(d).lower();
          t[e] = a.knots(e).lower() + a.knots(e).period() * i / 32;
          t[g] = a.knots(g).lower() + a.knots(g).period() * j / 32;
          const double dist =
              glm::length(a.evaluate(t[0], t[1], t[2]) - b.evaluate(t[0], t[1], t[2]));
          max = std::max(max, dist);
          sum2 += dist * dist;
          ++count;
        }
    }
  }
  rms = count ? std::sqrt(sum2 / double(count)) : 0;
}

// A sample's share of one Levenberg-Marquardt iteration: the 3 x 3 block products it adds to
// J^T J, one per pair of the control point groups its det J depends on (UntangleOptions::work).
double products(const Sample& s) {
  const double b = double(s.blocks.size());
  return b * b;
}

using Box = std::array<int, 3>;

// One untangling (see the header): the groups of control points that move together, the samples
// of det J with their targets, the free and the pinned groups. The control points free to move are
// those of the folded knot-span boxes and their neighbours, growing round by round. Every box whose
// det J depends on a free point is sampled (densely in the folded boxes and their neighbours,
// sparsely elsewhere), so that moving a point cannot open a fold where nothing looks; the
// certificate's worst point of every fold found is a sample too. Samples depend on the knots only,
// so they are kept from round to round.
class Untangler {
 public:
  Untangler(const BSplineSolid& solid, const UntangleOptions& options, UntangleResult& r)
      : solid_(solid),
        options_(options),
        r_(r),
        groups_(make_groups(solid)),
        q0_(solid.control_points()) {
    Point lo(INFINITY), hi(-INFINITY);
    for (const Point& p : q0_) lo = glm::min(lo, p), hi = glm::max(hi, p);
    size_ = std::max(glm::length(hi - lo), 1e-300);
    sign_ = r.before.volume < 0 ? -1.0 : 1.0;
    double domain = 1;
    for (int d = 0; d < 3; ++d) domain *= solid.knots(d).period();
    tau_ = options.target_fraction * std::abs(r.before.volume) / domain;
    for (int d = 0; d < 3; ++d) {
      br_[d] = breaks_of(solid.knots(d));
      spans_[d] = int(br_[d].size()) - 1;
    }
  }
  bool applicable() const { return tau_ > 0; }
  void run();

 private:
  // Calls f(group) for each of the (p + 1)^3 control points whose basis functions cover box b,
  // until f returns true.
  template <class F>
  void for_support(const Box& b, F&& f) const;
  void add_folds(const FoldCertificate& c);
  void add_sample(const Box& b, double t[3], double target);
  double scaled_target(const Box& b, int d, double& f) const;
  double original_det(const Sample& smp) const;
  double det_now(const Sample& smp) const;  // sign * det J at the current parameters
  void sample_box(const Box& b, int m);
  void sample_new_places();
  void pin_axis_ends();
  // One round's solve over the active set; returns its iterations, the active set's size and
  // Ceres' summary of the last pass.
  int solve(int round, std::size_t& set_size, ceres::Solver::Summary& summary);
  BSplineSolid solid_at(const std::vector<std::array<double, 3>>& params) const;

  const BSplineSolid& solid_;
  const UntangleOptions& options_;
  UntangleResult& r_;
  const Groups groups_;
  const std::vector<Point>& q0_;
  double size_ = 1, sign_ = 1, tau_ = 0;
  std::array<std::vector<double>, 3> br_;
  std::array<int, 3> spans_{};

  std::set<Box> dense_;  // folded boxes and their neighbours
  std::set<int> free_groups_, pinned_;
  std::vector<std::pair<Box, MaterialCoords>> worst_;  // (box, (u, v, w)) of each fold found
  std::size_t worst_sampled_ = 0;
  std::vector<Sample> samples_;
  // The target is local: a fraction of the box's own mean |det J| (never above tau). A global
  // target made the tips of a voxelised ellipsoid, where det J is naturally small, swell by 68 mm
  // to reach it.
  std::map<Box, double> box_tau_;
  std::map<Box, int> sampled_;  // samples per direction each box has had
  std::vector<std::array<double, 3>> params_;
  // Bounded by work, not by the clock, so that a fit is the same on every machine and every run
  // (UntangleOptions::work).
  double work_left_ = 0;
};

// The penalty's weight, one for every round: violating a sample's target by the whole target costs
// as much as moving a point by a hundredth of the model's size. Raising it tenfold each round
// (penalty continuation) made the second round of a thin sheet run away: each solve pushed points
// far enough to break samples outside the active set, and the folds grew from -1.5e3 to -4e4 (the
// lumbar left latissimus dorsi, the side-cut sheet of tests/hard_shapes.py).
constexpr double kWeight = 0.01;
// Active set: the problem holds the samples near or past their target (det J below kActive times
// it where the round starts); the others are checked after each solve and join it if they fell
// below their target. Far from a fold most samples are inactive, and a sample that costs nothing
// still cost its share of J^T J (81 x 81 products) in every iteration: on the lumbar latissimus
// dorsi 33,000 samples took the whole budget in one round.
constexpr double kActive = 3.0;

template <class F>
void Untangler::for_support(const Box& b, F&& f) const {
  int first[3];
  for (int d = 0; d < 3; ++d) {
    detail::BasisAt B;
    solid_.basis(d, 0.5 * (br_[d][b[d]] + br_[d][b[d] + 1]), false, B);
    first[d] = B.first;
  }
  for (int z = 0; z <= solid_.degree(2); ++z)
    for (int y = 0; y <= solid_.degree(1); ++y)
      for (int x = 0; x <= solid_.degree(0); ++x)
        if (f(groups_.of[solid_.index(first[0] + x, first[1] + y, first[2] + z)])) return;
}

void Untangler::add_folds(const FoldCertificate& c) {
  for (const FoldBox& f : c.folds) {
    worst_.emplace_back(f.span, f.point);
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          Box b{f.span[0] + di, f.span[1] + dj, f.span[2] + dk};
          bool inside = true;
          for (int d = 0; d < 3; ++d) {
            if (solid_.closed(d)) b[d] = (b[d] + spans_[d]) % spans_[d];
            inside = inside && b[d] >= 0 && b[d] < spans_[d];
          }
          if (inside && dense_.insert(b).second)
            for_support(b, [&](int g) { return free_groups_.insert(g), false; });
        }
  }
}

void Untangler::add_sample(const Box& b, double t[3], double target) {
  // The side of a knot that belongs to this box: a hair inside it.
  for (int d = 0; d < 3; ++d) {
    const double mid = 0.5 * (br_[d][b[d]] + br_[d][b[d] + 1]);
    t[d] += 1e-9 * (mid - t[d]);
  }
  Sample s;
  s.box = b;
  s.target = target;
  detail::BasisAt B[3];
  for (int d = 0; d < 3; ++d) solid_.basis(d, t[d], true, B[d]);
  std::map<int, int> slot_of;
  for (int z = 0; z <= solid_.degree(2); ++z)
    for (int y = 0; y <= solid_.degree(1); ++y)
      for (int x = 0; x <= solid_.degree(0); ++x) {
        const int g = groups_.of[solid_.index(B[0].first + x, B[1].first + y, B[2].first + z)];
        auto [it, fresh] = slot_of.try_emplace(g, static_cast<int>(s.blocks.size()));
        if (fresh) s.blocks.push_back(g);
        s.slot.push_back(it->second);
        s.dw.push_back({B[0].dN[x] * B[1].N[y] * B[2].N[z], B[0].N[x] * B[1].dN[y] * B[2].N[z],
                        B[0].N[x] * B[1].N[y] * B[2].dN[z]});
      }
  samples_.push_back(std::move(s));
}

// Off a collapsed face, where det J = 0 by construction, the target shrinks with the distance to
// it (f: the fraction of the box's span in direction d).
double Untangler::scaled_target(const Box& b, int d, double& f) const {
  double factor = 1;
  for (const auto& face : r_.before.collapsed) {
    if (face.direction != d || b[d] != (face.end ? spans_[d] - 1 : 0)) continue;
    // Not on the face itself, where det J is 0 whatever the points do, but close: near the axis
    // of a thin sheet det J turned negative within 1.5% of the first span (u ~ 0.005), where
    // samples kept 5% off it never looked.
    constexpr double kOff = 0.001;
    if ((face.end ? 1 - f : f) < kOff) f = face.end ? 1 - kOff : kOff;
    factor *= face.end ? 1 - f : f;
  }
  return factor;
}

double Untangler::original_det(const Sample& smp) const {
  Vector xu(0.0), xv(0.0), xw(0.0);
  for (std::size_t l = 0; l < smp.slot.size(); ++l) {
    const Point& p = q0_[groups_.members[smp.blocks[smp.slot[l]]][0]];
    xu += smp.dw[l][0] * p, xv += smp.dw[l][1] * p, xw += smp.dw[l][2] * p;
  }
  return glm::dot(xu, glm::cross(xv, xw));
}

double Untangler::det_now(const Sample& smp) const {
  Vector xu(0.0), xv(0.0), xw(0.0);
  for (std::size_t l = 0; l < smp.slot.size(); ++l) {
    const auto& q = params_[smp.blocks[smp.slot[l]]];
    const Vector p(q[0], q[1], q[2]);
    xu += smp.dw[l][0] * p, xv += smp.dw[l][1] * p, xw += smp.dw[l][2] * p;
  }
  return sign_ * glm::dot(xu, glm::cross(xv, xw));
}

void Untangler::sample_box(const Box& b, int m) {
  const std::size_t first = samples_.size();
  for (int c = 0; c < m; ++c)
    for (int bb = 0; bb < m; ++bb)
      for (int a = 0; a < m; ++a) {
        const int abc[3] = {a, bb, c};
        double t[3], factor = 1;
        for (int d = 0; d < 3; ++d) {
          // Graded towards the box's faces, where folds hide in thin layers (a voxelised
          // ellipsoid's end layer folds within 4% of its first span).
          const double g = double(abc[d]) / (m - 1);
          double f = m > 3 ? g - std::sin(2 * std::numbers::pi * g) / (2 * std::numbers::pi) : g;
          factor *= scaled_target(b, d, f);
          t[d] = br_[d][b[d]] + f * (br_[d][b[d] + 1] - br_[d][b[d]]);
        }
        add_sample(b, t, factor);
      }
  double mean = 0;
  for (std::size_t i = first; i < samples_.size(); ++i) mean += std::abs(original_det(samples_[i]));
  mean /= double(samples_.size() - first);
  const double local = std::min(tau_, options_.target_fraction * mean);
  box_tau_[b] = local;
  for (std::size_t i = first; i < samples_.size(); ++i) samples_[i].target *= local;
  sampled_[b] = m;
}

// New samples at a round's start: boxes that became dense or came to depend on a free point, and
// the worst points of the folds found since the last round.
void Untangler::sample_new_places() {
  const int m_dense = std::max(options_.samples, 2);
  for (int k = 0; k < spans_[2]; ++k)
    for (int j = 0; j < spans_[1]; ++j)
      for (int i = 0; i < spans_[0]; ++i) {
        const Box b{i, j, k};
        const int had = sampled_.count(b) ? sampled_[b] : 0;
        if (dense_.count(b)) {
          if (had < m_dense) sample_box(b, m_dense);
          continue;
        }
        if (had) continue;
        bool touches = false;
        for_support(b, [&](int g) { return touches = free_groups_.count(g) > 0; });
        if (touches) sample_box(b, 3);
      }
  for (; worst_sampled_ < worst_.size(); ++worst_sampled_) {
    const auto& [b, at] = worst_[worst_sampled_];
    double t[3] = {at.u, at.v, at.w}, target = box_tau_.count(b) ? box_tau_[b] : tau_;
    for (int d = 0; d < 3; ++d) {
      double f = (t[d] - br_[d][b[d]]) / (br_[d][b[d] + 1] - br_[d][b[d]]);
      target *= scaled_target(b, d, f);
    }
    add_sample(b, t, target);
  }
}

// Groups that never move: the axis's ends, when asked to keep them.
void Untangler::pin_axis_ends() {
  if (!options_.keep_axis_ends) return;
  for (const CollapsedFace& f : r_.before.collapsed)
    if (f.direction == 0 && f.end == 0 && f.along[1] && !solid_.closed(2)) {
      pinned_.insert(groups_.of[solid_.index(0, 0, 0)]);
      pinned_.insert(groups_.of[solid_.index(0, 0, solid_.stored_count(2) - 1)]);
    }
}

int Untangler::solve(int round, std::size_t& set_size, ceres::Solver::Summary& summary) {
  std::vector<char> active(samples_.size(), 0);
  std::size_t n_active = 0;
  double per_iteration = 0;  // J^T J block products of the problem (see UntangleOptions::work)
  for (std::size_t i = 0; i < samples_.size(); ++i)
    if (det_now(samples_[i]) < kActive * samples_[i].target)
      active[i] = 1, ++n_active, per_iteration += products(samples_[i]);
  // Iterations this round: the work left shared over the rounds left.
  const int rounds_left = options_.rounds - round + 1;
  int iterations = 0;
  for (int pass = 0; pass < 4 && n_active > 0; ++pass) {
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    std::set<int> used;
    std::map<Box, std::pair<std::vector<const Sample*>, std::vector<double>>> by_box;
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      if (!active[i]) continue;
      auto& [in_box, penalties] = by_box[samples_[i].box];
      assert(in_box.empty() || in_box[0]->blocks == samples_[i].blocks);
      in_box.push_back(&samples_[i]);
      // Each violation relative to its own target: one of tau (the global target) made a
      // sample near the axis, whose target is a hundredth of tau, cost nothing to violate.
      penalties.push_back(kWeight / std::max(samples_[i].target, 1e-12 * tau_));
    }
    for (auto& [box, in_box] : by_box) {
      std::vector<double*> blocks;
      for (int g : in_box.first[0]->blocks) blocks.push_back(params_[g].data()), used.insert(g);
      problem.AddResidualBlock(
          new DetPenalty(std::move(in_box.first), std::move(in_box.second), sign_), nullptr,
          blocks);
    }
    for (int g : used) {
      if (!free_groups_.count(g) || pinned_.count(g)) {
        problem.SetParameterBlockConstant(params_[g].data());
        continue;
      }
      const Point& p = q0_[groups_.members[g][0]];
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<Displacement, 3, 3>(new Displacement{p, 1.0 / size_}),
          nullptr, params_[g].data());
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.max_num_iterations = static_cast<int>(
        std::clamp(work_left_ / (std::max(1.0, per_iteration) * rounds_left), 5.0, 100.0));
    so.logging_type = ceres::SILENT;
    so.num_threads = 2;
    ceres::Solve(so, &problem, &summary);
    iterations += static_cast<int>(summary.iterations.size());
    work_left_ -= per_iteration * double(summary.iterations.size());
    set_size = n_active;
    // Samples left out that the moves pushed below their target join, and the solve goes on.
    std::size_t joined = 0;
    for (std::size_t i = 0; i < samples_.size(); ++i)
      if (!active[i] && det_now(samples_[i]) < samples_[i].target)
        active[i] = 1, ++joined, per_iteration += products(samples_[i]);
    n_active += joined;
    if (!joined) break;
  }
  return iterations;
}

BSplineSolid Untangler::solid_at(const std::vector<std::array<double, 3>>& params) const {
  std::vector<Point> q = q0_;
  for (std::size_t g = 0; g < params.size(); ++g)
    for (std::size_t stored : groups_.members[g])
      q[stored] = Point(params[g][0], params[g][1], params[g][2]);
  return BSplineSolid(solid_.knot_vectors(), q);
}

void Untangler::run() {
  add_folds(r_.before);
  pin_axis_ends();
  params_.resize(groups_.members.size());
  for (std::size_t g = 0; g < params_.size(); ++g) {
    const Point& p = q0_[groups_.members[g][0]];
    params_[g] = {p.x, p.y, p.z};
  }
  work_left_ = options_.work;
  double least_folded = r_.before.folded() ? r_.before.folded_volume_fraction : INFINITY;
  // The least folded state so far (the fit as it was to begin with): a round that makes the folds
  // worse is undone, and the next starts from here.
  std::vector<std::array<double, 3>> best_params = params_;
  std::optional<BSplineSolid> best_solid;
  FoldCertificate best_after = r_.before;
  int setbacks = 0;
  for (int round = 1; round <= options_.rounds; ++round) {
    r_.rounds = round;
    sample_new_places();
    std::size_t set_size = 0;
    ceres::Solver::Summary summary;
    const int iterations = solve(round, set_size, summary);
    BSplineSolid current = solid_at(params_);
    r_.after = certify_jacobian(current);
    if (std::getenv("BSOLID_DEBUG_UNTANGLE"))
      std::fprintf(
          stderr,
          "untangle round %d: %zu dense boxes, %zu samples (%zu active), "
          "%zu free blocks: %d iterations, last: %s; certified min %.4g, %zu folds, folded "
          "fraction %.3g\n",
          round, dense_.size(), samples_.size(), set_size, free_groups_.size(), iterations,
          summary.BriefReport().c_str(), r_.after.lower, r_.after.folds.size(),
          r_.after.folded_volume_fraction);
    if (r_.after.fold_free()) {
      best_solid = std::move(current), best_after = r_.after;
      break;
    }
    const bool progress = r_.after.folded_volume_fraction < 0.9 * least_folded;
    if (progress) {
      least_folded = r_.after.folded_volume_fraction;
      best_params = params_, best_solid = std::move(current), best_after = r_.after;
      setbacks = 0;
    }
    if (work_left_ <= 0) break;
    // The folds this round found join the dense boxes either way. Where it made them worse, they
    // opened between the samples (thin layers at a face), so the round is undone and tried again
    // with those places watched. Two setbacks in a row end the untangling.
    add_folds(r_.after);
    if (!progress) {
      params_ = best_params;
      if (++setbacks >= 2) break;
    }
  }
  r_.solid = best_solid ? std::move(*best_solid) : solid_;
  r_.after = best_after;
  r_.changed = true;
  for (std::size_t i = 0; i < q0_.size(); ++i)
    r_.control_max = std::max(r_.control_max, glm::length(r_.solid.control_points()[i] - q0_[i]));
  boundary_movement(solid_, r_.solid, r_.before.collapsed, r_.boundary_max, r_.boundary_rms);
}

}  // namespace

UntangleResult untangle(const BSplineSolid& solid, const UntangleOptions& options,
                        const FoldCertificate* before) {
  UntangleResult r;
  r.solid = solid;
  r.before = before ? *before : certify_jacobian(solid);
  r.after = r.before;
  if (!r.before.folded() && r.before.sign != JacobianSign::Undetermined) return r;
  Untangler u(solid, options, r);
  if (u.applicable()) u.run();
  return r;
}

}  // namespace bsolid::io
