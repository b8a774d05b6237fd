// fold_certificate.hpp: the certified bounds of det J against closed forms (affine solids, whose
// det J is constant, degrees 1 to 4; a cylinder with its collapsed axis), a fold planted by moving
// one control point, and random solids against dense sampling with an independent evaluation
// (BSplineSolid::jacobian_determinant: basis functions, not Bezier products), and the certificate
// against the two-pass implementation it replaced, bit for bit (fold_certificate_reference.hpp).
//
// Tolerances: an affine solid's coefficients are all det A up to the rounding of the Bezier
// extraction and two convolutions of a few hundred terms, ~1e-14 relative; 1e-10 leaves room
// without hiding a wrong binomial weight (an O(1) error). Sampled values must lie inside the
// certified bounds outright: the bounds already carry their rounding margin.
#include <bsolid/fit.hpp>
#include <bsolid/fold_certificate.hpp>

#include "fold_certificate_reference.hpp"

#include <gtest/gtest.h>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

using namespace bsolid;

namespace {

std::vector<double> greville(const KnotVector& kv) {
  std::vector<double> g(kv.size());
  for (int i = 0; i < kv.size(); ++i) {
    double s = 0;
    for (int r = 1; r <= kv.degree; ++r) s += kv.knots[i + r];
    g[i] = s / kv.degree;
  }
  return g;
}

// Uneven clamped knots on [0, 1].
KnotVector uneven(int count, int p) {
  std::vector<double> t(count + p + 1);
  const int spans = count - p;
  for (int i = 0; i <= p; ++i) t[i] = 0, t[count + i] = 1;
  for (int i = 1; i < spans; ++i) t[p + i] = std::pow(double(i) / spans, 1.4);
  return clamped_knots(t, p);
}

// x = A (u, v, w) + b exactly (Greville abscissae reproduce linear functions).
BSplineSolid affine_solid(const glm::dmat3& A, const Point& b, std::array<int, 3> p,
                          std::array<int, 3> n) {
  std::array<KnotVector, 3> kv{uneven(n[0], p[0]), uneven(n[1], p[1]), uneven(n[2], p[2])};
  const auto g0 = greville(kv[0]), g1 = greville(kv[1]), g2 = greville(kv[2]);
  std::vector<Point> q;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) q.push_back(A * Point(g0[i], g1[j], g2[k]) + b);
  return BSplineSolid(kv, q);
}

// Dense samples of det J: min and max, and the minimum's material coordinates.
struct Sampled {
  double min = INFINITY, max = -INFINITY;
  bsolid::MaterialCoords argmin;
};
Sampled sample(const BSplineSolid& s, int n) {
  Sampled r;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const double u = s.knots(0).lower() + (s.knots(0).upper() - s.knots(0).lower()) * i / n;
        const double v = s.knots(1).lower() + (s.knots(1).upper() - s.knots(1).lower()) * j / n;
        const double w = s.knots(2).lower() + (s.knots(2).upper() - s.knots(2).lower()) * k / n;
        const double J = s.jacobian_determinant(u, v, w);
        if (J < r.min) r.min = J, r.argmin = bsolid::MaterialCoords(u, v, w);
        r.max = std::max(r.max, J);
      }
  return r;
}

}  // namespace

TEST(FoldCertificate, AffineSolidsAreConstantForEveryDegree) {
  const glm::dmat3 A(glm::dvec3(3, 0.5, 0.2), glm::dvec3(-0.4, 2, 0.3), glm::dvec3(0.1, 0.7, 5));
  const double detA = glm::determinant(A);
  for (int p = 1; p <= 4; ++p) {
    const BSplineSolid s = affine_solid(A, Point(1, 2, 3), {p, p, std::min(p + 1, 4)},
                                        {p + 2, p + 3, std::min(p + 1, 4) + 2});
    const FoldCertificate c = certify_jacobian(s);
    EXPECT_EQ(c.sign, JacobianSign::Positive) << "degree " << p;
    EXPECT_NEAR(c.lower, detA, 1e-10 * detA) << "degree " << p;
    EXPECT_NEAR(c.upper, detA, 1e-10 * detA) << "degree " << p;
    EXPECT_NEAR(c.volume, detA, 1e-10 * detA);  // the unit cube's image
    EXPECT_TRUE(c.fold_free());
    EXPECT_TRUE(c.collapsed.empty());
    // A mirror image is left-handed, not folded.
    const glm::dmat3 M =
        glm::dmat3(glm::dvec3(-1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1)) * A;
    const FoldCertificate m =
        certify_jacobian(affine_solid(M, Point(0.0), {p, p, p}, {p + 1, p + 2, p + 1}));
    EXPECT_EQ(m.sign, JacobianSign::Negative);
    EXPECT_TRUE(m.fold_free());
    EXPECT_NEAR(m.upper, -detA, 1e-10 * detA);
  }
}

TEST(FoldCertificate, FarFromTheOriginGivesTheSameVerdictAndBounds) {
  const glm::dmat3 A(glm::dvec3(30, 0, 0), glm::dvec3(0, 20, 0), glm::dvec3(0, 0, 80));
  const FoldCertificate near = certify_jacobian(affine_solid(A, Point(0.0), {1, 2, 2}, {3, 6, 7}));
  const FoldCertificate far =
      certify_jacobian(affine_solid(A, Point(2000, -1500, 1600), {1, 2, 2}, {3, 6, 7}));
  EXPECT_EQ(far.sign, JacobianSign::Positive);
  // Differences of coordinates near 2000 lose ~1e-13 relative; the margin says so.
  EXPECT_NEAR(far.lower, near.lower, 1e-9 * near.lower);
  EXPECT_NEAR(far.upper, near.upper, 1e-9 * near.upper);
}

TEST(FoldCertificate, PlantedFoldIsFoundWhereItIs) {
  const glm::dmat3 A(glm::dvec3(10, 0, 0), glm::dvec3(0, 10, 0), glm::dvec3(0, 0, 10));
  for (int p = 1; p <= 3; ++p) {
    const BSplineSolid s0 = affine_solid(A, Point(0.0), {p, p, p}, {p + 4, p + 4, p + 4});
    BSplineSolid s = s0;
    // Push interior control point (2, 2, 2) past its +u neighbour: x_u changes sign there.
    const Point q = s.control_point(2, 2, 2), r = s.control_point(4, 2, 2);
    s.set_control_point(2, 2, 2, q + 2.0 * (r - q));
    const FoldCertificate c = certify_jacobian(s);
    ASSERT_EQ(c.sign, JacobianSign::Folded) << "degree " << p;
    ASSERT_FALSE(c.folds.empty());
    EXPECT_GT(c.folded_volume_fraction, 0);
    EXPECT_LT(c.folded_volume_fraction, 0.5);
    // The reported worst point really folds, and its value is det J there.
    const FoldBox& w = c.folds.front();
    const double J = s.jacobian_determinant(w.point.u, w.point.v, w.point.w);
    EXPECT_LT(J, 0);
    EXPECT_NEAR(J, w.det_j, 1e-9 * std::abs(c.max_value));
    EXPECT_DOUBLE_EQ(c.min_value, w.det_j);
    // Only boxes within the moved point's support fold.
    for (const FoldBox& f : c.folds)
      for (int d = 0; d < 3; ++d) {
        const auto& kv = s.knots(d);
        EXPECT_GE(f.range[d][0], kv.knots[2] - 1e-12);
        EXPECT_LE(f.range[d][1], kv.knots[2 + p + 1] + 1e-12);
      }
    // The certified bounds enclose dense samples.
    const Sampled sm = sample(s, 24);
    EXPECT_LE(c.lower, sm.min);
    EXPECT_GE(c.upper, sm.max);
    EXPECT_LE(c.min_value, sm.min + 1e-9 * std::abs(sm.min));  // the search went at least as deep
    // Per knot-span box signs: the unchanged boxes stay proven positive.
    int positive = 0, folded = 0;
    for (signed char x : c.span_sign) positive += x == 1, folded += x == 0 || x == -1;
    EXPECT_EQ(folded, static_cast<int>(c.folds.size()));
    EXPECT_GT(positive, 0);
  }
}

// A cylinder as the contour plug-in builds it: u radial from the axis, v around (closed), w along.
struct Cylinder {
  Axes3 closed() const { return {false, true, false}; }
  Point operator()(double u, double v, double w) const {
    const double t = 2 * std::numbers::pi * v, r = 5 + 2 * w;
    return Point(1000 + u * r * std::cos(t), -700 + u * 0.6 * r * std::sin(t), 1400 + 40 * w);
  }
};

TEST(FoldCertificate, CollapsedAxisIsExactlyZeroAndNeverAFold) {
  for (int pu = 1; pu <= 2; ++pu) {
    const BSplineSolid s = fit_solid(Cylinder{}, SolidShape{{3, 16, 6}, {pu, 2, 2}});
    const FoldCertificate c = certify_jacobian(s);
    EXPECT_EQ(c.sign, JacobianSign::Positive) << "pu " << pu;
    ASSERT_EQ(c.collapsed.size(), 1u);
    EXPECT_EQ(c.collapsed[0].direction, 0);
    EXPECT_EQ(c.collapsed[0].end, 0);
    EXPECT_TRUE(c.collapsed[0].along[1]);
    EXPECT_FALSE(c.collapsed[0].along[2]);
    EXPECT_EQ(c.lower, 0.0);
    EXPECT_EQ(c.min_value, 0.0);  // attained on the axis, exactly
    EXPECT_EQ(c.argmin.u, 0.0);
    const Sampled sm = sample(s, 20);
    EXPECT_GE(c.upper, sm.max);
    EXPECT_GT(c.upper, 0);
  }
}

TEST(FoldCertificate, RandomSolidsAgreeWithDenseSampling) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-1, 1);
  int folded = 0, clean = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int p = 1 + trial % 3;
    const glm::dmat3 A(glm::dvec3(8, 0, 0), glm::dvec3(0, 8, 0), glm::dvec3(0, 0, 8));
    BSplineSolid s = affine_solid(A, Point(0.0), {p, p, p}, {p + 2, p + 2, p + 2});
    const double amp = 0.3 + 0.1 * (trial % 10);  // from gentle to folding
    for (int k = 0; k < s.stored_count(2); ++k)
      for (int j = 0; j < s.stored_count(1); ++j)
        for (int i = 0; i < s.stored_count(0); ++i)
          s.set_control_point(
              i, j, k,
              s.control_point(i, j, k) +
                  amp * 8.0 / (p + 1) * Point(jitter(rng), jitter(rng), jitter(rng)));
    const FoldCertificate c = certify_jacobian(s);
    const Sampled sm = sample(s, 16);
    EXPECT_LE(c.lower, sm.min) << trial;
    EXPECT_GE(c.upper, sm.max) << trial;
    if (sm.min < 0 && sm.max > 0) {
      EXPECT_EQ(c.sign, JacobianSign::Folded) << trial;
    }
    if (c.sign == JacobianSign::Folded) {
      ++folded;
      // det J jumps across a knot of a degree-1 direction: evaluate the box's own side, a hair
      // inside it from the reported corner.
      const FoldBox& w = c.folds.front();
      bsolid::MaterialCoords inside = w.point;
      for (int d = 0; d < 3; ++d)
        inside[d] += 1e-9 * (0.5 * (w.range[d][0] + w.range[d][1]) - w.point[d]);
      EXPECT_LT(s.jacobian_determinant(inside.u, inside.v, inside.w) * c.volume, 0) << trial;
    } else {
      ++clean;
      EXPECT_TRUE(c.fold_free()) << trial << " " << describe(c);
    }
  }
  // The amplitudes cover both outcomes, so both branches above were exercised.
  EXPECT_GT(folded, 3);
  EXPECT_GT(clean, 3);
}

// The single-pass, buffer-reusing certificate against the old two-pass one it replaced
// (fold_certificate_reference.hpp), field by field with no tolerance: it sums the same products in
// the same order and re-certifies exactly the boxes whose bounds tightening would change, so any
// difference, even in the last bit or the sign of a zero, is a mistake.
namespace {
void expect_identical(const FoldCertificate& a, const FoldCertificate& b, const std::string& what) {
  const auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  EXPECT_EQ(a.sign, b.sign) << what;
  EXPECT_TRUE(same(a.lower, b.lower)) << what << ": " << a.lower << " vs " << b.lower;
  EXPECT_TRUE(same(a.upper, b.upper)) << what << ": " << a.upper << " vs " << b.upper;
  EXPECT_TRUE(same(a.min_value, b.min_value)) << what;
  EXPECT_TRUE(same(a.max_value, b.max_value)) << what;
  EXPECT_TRUE(same(a.volume, b.volume)) << what;
  EXPECT_TRUE(same(a.folded_volume_fraction, b.folded_volume_fraction)) << what;
  for (int d = 0; d < 3; ++d) {
    EXPECT_TRUE(same(a.argmin[d], b.argmin[d])) << what;
    EXPECT_TRUE(same(a.argmax[d], b.argmax[d])) << what;
  }
  EXPECT_EQ(a.span_sign, b.span_sign) << what;
  EXPECT_EQ(a.boxes_examined, b.boxes_examined) << what;
  EXPECT_EQ(a.unresolved_boxes, b.unresolved_boxes) << what;
  EXPECT_EQ(a.collapsed.size(), b.collapsed.size()) << what;
  ASSERT_EQ(a.folds.size(), b.folds.size()) << what;
  for (std::size_t i = 0; i < a.folds.size(); ++i) {
    EXPECT_EQ(a.folds[i].span, b.folds[i].span) << what;
    EXPECT_TRUE(same(a.folds[i].det_j, b.folds[i].det_j)) << what;
    EXPECT_TRUE(same(a.folds[i].volume, b.folds[i].volume)) << what;
    for (int d = 0; d < 3; ++d) EXPECT_TRUE(same(a.folds[i].point[d], b.folds[i].point[d])) << what;
  }
}
}  // namespace

TEST(FoldCertificate, BitIdenticalToTheTwoPassCertificate) {
  // Affine (every box at the targets), bent and tapered, folded, near-zero random and collapsed
  // solids, degrees 1 to 4: each path of the certificate (no tightening, tightening, splitting to
  // a fold, the face factor).
  std::vector<std::pair<std::string, BSplineSolid>> cases;
  const glm::dmat3 A(glm::dvec3(3, 0.5, 0.2), glm::dvec3(-0.4, 2, 0.3), glm::dvec3(0.1, 0.7, 5));
  for (int p = 1; p <= 4; ++p)
    cases.emplace_back("affine degree " + std::to_string(p),
                       affine_solid(A, Point(20, -3, 7), {p, p, p}, {p + 3, p + 4, p + 2}));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-1, 1);
  for (int trial = 0; trial < 8; ++trial) {
    const int p = 1 + trial % 3;
    BSplineSolid s =
        affine_solid(glm::dmat3(8.0), Point(0.0), {p, p + 1 - trial % 2, p}, {p + 2, p + 3, p + 3});
    const double amp = 0.1 + 0.15 * trial;  // from gentle to folding
    for (int k = 0; k < s.stored_count(2); ++k)
      for (int j = 0; j < s.stored_count(1); ++j)
        for (int i = 0; i < s.stored_count(0); ++i)
          s.set_control_point(
              i, j, k,
              s.control_point(i, j, k) +
                  amp * 8.0 / (p + 1) * Point(jitter(rng), jitter(rng), jitter(rng)));
    cases.emplace_back("random " + std::to_string(trial), s);
  }
  for (int pu = 1; pu <= 2; ++pu)
    cases.emplace_back("cylinder pu " + std::to_string(pu),
                       fit_solid(Cylinder{}, SolidShape{{3, 16, 6}, {pu, 2, 2}}));
  int folded = 0, tightened = 0;
  for (const auto& [what, s] : cases) {
    const FoldCertificate now = certify_jacobian(s), before = reference::certify_jacobian(s);
    expect_identical(now, before, what);
    folded += now.folded();
    tightened += now.boxes_examined > now.span_sign.size();
  }
  // Both kinds of case were there: folds, and boxes split (for a sign or to tighten).
  EXPECT_GT(folded, 2);
  EXPECT_GT(tightened, 4);
}
