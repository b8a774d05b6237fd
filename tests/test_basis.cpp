// B-spline basis (basis.hpp): find_span, A2.2 values, A2.3 derivatives and u_max, against
// independent references: The NURBS Book's worked example, the Cox-de Boor recursion (Eq. 2.5) and
// its derivative formula (Eq. 2.7) written out naively here, central finite differences, and
// bisection on the sign of the naive derivative for the maxima.
#include <bsolid/basis.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace {

using bsolid::KnotVector;

// ---- independent reference: the recursive definition ----

// N_{i,p}(u) by Eq. 2.5 with 0/0 = 0. Right-continuous (t_i <= u < t_{i+1}) unless `from_left`,
// which gives the left limit (t_i < u <= t_{i+1}), e.g. at the end of the domain.
double naive_basis(const std::vector<double>& t, int i, int p, double u, bool from_left = false) {
  if (p == 0)
    return from_left ? (t[i] < u && u <= t[i + 1] ? 1.0 : 0.0)
                     : (t[i] <= u && u < t[i + 1] ? 1.0 : 0.0);
  double v = 0;
  const double d1 = t[i + p] - t[i], d2 = t[i + p + 1] - t[i + 1];
  if (d1 > 0) v += (u - t[i]) / d1 * naive_basis(t, i, p - 1, u, from_left);
  if (d2 > 0) v += (t[i + p + 1] - u) / d2 * naive_basis(t, i + 1, p - 1, u, from_left);
  return v;
}

// N'_{i,p}(u) by Eq. 2.7.
double naive_derivative(const std::vector<double>& t, int i, int p, double u,
                        bool from_left = false) {
  double v = 0;
  const double d1 = t[i + p] - t[i], d2 = t[i + p + 1] - t[i + 1];
  if (d1 > 0) v += p / d1 * naive_basis(t, i, p - 1, u, from_left);
  if (d2 > 0) v -= p / d2 * naive_basis(t, i + 1, p - 1, u, from_left);
  return v;
}

// ---- knot vectors exercised ----

// Clamped on [0, 1] with random interior breaks, each repeated 1..p times (continuity C^0 at
// least).
KnotVector random_clamped(int p, int breaks, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> gap(0.5, 1.5);
  std::uniform_int_distribution<int> mult(1, p);
  std::vector<double> b{0.0};
  for (int i = 0; i <= breaks; ++i) b.push_back(b.back() + gap(rng));
  std::vector<double> t(p + 1, 0.0);
  for (int i = 1; i <= breaks; ++i)
    for (int r = mult(rng); r > 0; --r) t.push_back(b[i] / b.back());
  for (int i = 0; i <= p; ++i) t.push_back(1.0);
  return bsolid::clamped_knots(t, p);
}

KnotVector random_periodic(int p, int m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> gap(0.5, 1.5);
  std::vector<double> b{0.0};
  for (int i = 1; i < m; ++i) b.push_back(b.back() + gap(rng));
  const double T = b.back() + gap(rng);
  return bsolid::periodic_knots(b, T, p);
}

// Every family: clamped uniform, clamped non-uniform with repeated knots, periodic uniform and
// non-uniform periodic; degrees 1-5.
std::vector<KnotVector> knot_family(std::mt19937_64& rng) {
  std::vector<KnotVector> all;
  for (int p = 1; p <= 5; ++p) {
    all.push_back(bsolid::clamped_uniform_knots(p + 1, p));  // Bezier
    all.push_back(bsolid::clamped_uniform_knots(p + 6, p));
    all.push_back(random_clamped(p, 5, rng));
    all.push_back(bsolid::periodic_uniform_knots(p + 1, p));
    all.push_back(bsolid::periodic_uniform_knots(p + 5, p));
    all.push_back(random_periodic(p, p + 4, rng));
  }
  return all;
}

std::string describe(const KnotVector& kv) {
  std::string s = (kv.periodic ? "periodic p=" : "clamped p=") + std::to_string(kv.degree) + " {";
  for (double x : kv.knots) s += std::to_string(x) + " ";
  return s + "}";
}

// ---- The NURBS Book, Ex. 2.3 and 2.4 ----

const std::vector<double> kEx23{0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5};

TEST(Basis, NurbsBookExample23) {
  const std::span<const double> t(kEx23);
  ASSERT_EQ(bsolid::find_span(t, 2, 2.5), 4);
  double N[3];
  bsolid::basis_functions(4, 2.5, 2, t, N);
  // Book values; every intermediate is a dyadic fraction, but allow a few ulps.
  EXPECT_NEAR(N[0], 1.0 / 8, 1e-15);  // N_{2,2}
  EXPECT_NEAR(N[1], 6.0 / 8, 1e-15);  // N_{3,2}
  EXPECT_NEAR(N[2], 1.0 / 8, 1e-15);  // N_{4,2}
}

TEST(Basis, NurbsBookExample24Derivatives) {
  // The reference is derived by hand, not quoted: the pieces on [2, 3] from Eq. 2.5 and their
  // derivatives (the first derivatives are the values of the book's Ex. 2.4 as we recall them):
  //   N_{2,2} = (3 - u)^2 / 2        N' = -(3 - u) = -1/2      N'' = 1
  //   N_{3,2} = (-2x^2 + 6x - 3) / 2 with x = u - 1:  N' = (-4x + 6) / 2 = 0,  N'' = -2
  //   N_{4,2} = (u - 2)^2 / 2        N' = u - 2 = 1/2          N'' = 1
  // Order 3 exceeds the degree, so it is zero.
  const std::span<const double> t(kEx23);
  double d[4 * 3];
  bsolid::basis_derivatives(4, 2.5, 2, 3, t, d);
  const double expect[4][3] = {
      {1.0 / 8, 6.0 / 8, 1.0 / 8}, {-0.5, 0.0, 0.5}, {1, -2, 1}, {0, 0, 0}};
  for (int k = 0; k <= 3; ++k)
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(d[k * 3 + r], expect[k][r], 1e-14) << k << "," << r;
    }
}

TEST(Basis, FindSpanEdges) {
  const std::span<const double> t(kEx23);
  // Knots 0,0,0 | 1 2 3 4 4 | 5,5,5: spans 2..7, span 6 ([4, 4]) is empty.
  EXPECT_EQ(bsolid::find_span(t, 2, 0.0), 2);
  EXPECT_EQ(bsolid::find_span(t, 2, 0.5), 2);
  EXPECT_EQ(bsolid::find_span(t, 2, 1.0), 3);  // a knot starts the next span
  EXPECT_EQ(bsolid::find_span(t, 2, 3.999), 5);
  EXPECT_EQ(bsolid::find_span(t, 2, 4.0), 7);   // double knot: skips the empty span
  EXPECT_EQ(bsolid::find_span(t, 2, 5.0), 7);   // u = t_n: last non-empty span
  EXPECT_EQ(bsolid::find_span(t, 2, -3.0), 2);  // clamped to the domain
  EXPECT_EQ(bsolid::find_span(t, 2, 9.0), 7);
  // A clamped end followed by a double knot: the first span must be non-empty.
  const std::vector<double> t2{0, 0, 0, 0.5, 0.5, 1, 1, 1};
  EXPECT_EQ(bsolid::find_span(std::span<const double>(t2), 2, 0.5), 4);
  EXPECT_EQ(bsolid::find_span(std::span<const double>(t2), 2, 1.0), 4);
  EXPECT_EQ(bsolid::find_span(std::span<const double>(t2), 2, 0.0), 2);
}

// ---- values: partition of unity, non-negativity, agreement with Eq. 2.5 ----

TEST(Basis, PartitionOfUnityAndNonNegative) {
  std::mt19937_64 rng(11);
  for (const KnotVector& kv : knot_family(rng)) {
    SCOPED_TRACE(describe(kv));
    const std::span<const double> t(kv.knots);
    const int p = kv.degree, n = kv.size();
    std::uniform_real_distribution<double> U(kv.lower(), kv.upper());
    for (int trial = 0; trial < 400; ++trial) {
      // Random u, plus the domain ends and the knots themselves.
      double u = U(rng);
      if (trial < static_cast<int>(kv.knots.size()))
        u = std::clamp(kv.knots[trial], kv.lower(), kv.upper());
      const int s = bsolid::find_span(t, p, u);
      ASSERT_GE(s, p);
      ASSERT_LE(s, n - 1);
      ASSERT_LE(t[s], u);
      ASSERT_LT(t[s], t[s + 1]);
      ASSERT_TRUE(u < t[s + 1] || u == kv.upper());
      double N[bsolid::kMaxDegree + 1];
      bsolid::basis_functions(s, u, p, t, N);
      double sum = 0;
      for (int r = 0; r <= p; ++r) {
        // Inside the span every factor of A2.2 is >= 0, so the values are non-negative exactly.
        EXPECT_GE(N[r], 0.0);
        sum += N[r];
        // Against the recursion (left limit at the end of the domain). Both are O(p^2) operations
        // on numbers in [0, 1] with ratios of knot gaps at most ~3: 1e-14 absolute.
        const bool end = u == kv.upper();
        EXPECT_NEAR(N[r], naive_basis(kv.knots, s - p + r, p, u, end), 1e-14) << "u=" << u;
      }
      // Sum of p + 1 values each within a few ulps of exact.
      EXPECT_NEAR(sum, 1.0, 1e-14) << "u=" << u;
      // And the functions off the span are zero by the recursion as well.
      for (int i = 0; i < n; ++i)
        if (i < s - p || i > s) {
          EXPECT_EQ(naive_basis(kv.knots, i, p, u, u == kv.upper()), 0.0);
        }
      // basis_function picks the same single value and zero off the span.
      EXPECT_EQ(bsolid::basis_function(t, p, s - p, u), N[0]);
      if (s + 1 < n) {
        EXPECT_EQ(bsolid::basis_function(t, p, s + 1, u), 0.0);
      }
    }
  }
}

// ---- derivatives ----

// Smallest non-zero knot gap among the knots the functions of span s use.
double min_gap(const KnotVector& kv, int s) {
  const int p = kv.degree;
  double g = INFINITY;
  for (int i = s - p + 1; i < s + p; ++i)
    if (kv.knots[i + 1] > kv.knots[i]) g = std::min(g, kv.knots[i + 1] - kv.knots[i]);
  return g;
}

TEST(Basis, DerivativesAgainstFiniteDifferences) {
  // A2.3 with a fixed span s evaluates that span's polynomial pieces at any u, so central
  // differences D_{k-1}(u +- h) / 2h on the same s test D_k without crossing a knot.
  // Scale: |N^(j)| <= (2p / g)^j = S_j with g the smallest knot gap. With h = eta g / (2p), the
  // truncation error is h^2 S_{k+2} / 6 = S_k eta^2 / 6 and the rounding error about
  // 10 eps S_{k-1} / h = S_k 10 eps / eta. eta = 1e-5 gives ~2e-10 S_k; the tolerance is 1e-8 S_k.
  std::mt19937_64 rng(12);
  for (const KnotVector& kv : knot_family(rng)) {
    SCOPED_TRACE(describe(kv));
    const std::span<const double> t(kv.knots);
    const int p = kv.degree, w = p + 1;
    for (int s = p; s < kv.size(); ++s) {
      if (!(t[s + 1] > t[s])) continue;
      const double g = min_gap(kv, s), h = 1e-5 * g / (2 * p);
      std::uniform_real_distribution<double> U(t[s], t[s + 1]);
      for (int trial = 0; trial < 10; ++trial) {
        const double u = U(rng);
        double d0[(bsolid::kMaxDegree + 1) * 8], dp[(bsolid::kMaxDegree + 1) * 8],
            dm[(bsolid::kMaxDegree + 1) * 8];
        bsolid::basis_derivatives(s, u, p, p, t, d0);
        bsolid::basis_derivatives(s, u + h, p, p, t, dp);
        bsolid::basis_derivatives(s, u - h, p, p, t, dm);
        for (int k = 1; k <= p; ++k) {
          const double S = std::pow(2.0 * p / g, k);
          for (int r = 0; r <= p; ++r) {
            const double fd = (dp[(k - 1) * w + r] - dm[(k - 1) * w + r]) / (2 * h);
            EXPECT_NEAR(d0[k * w + r], fd, 1e-8 * S) << "order " << k << " r " << r << " u " << u;
          }
        }
        // Order 0 is A2.2 and each derivative order sums to zero (the sum is the constant 1);
        // rounding of p + 1 terms of size S_k: 1e-13 S_k.
        double N[bsolid::kMaxDegree + 1];
        bsolid::basis_functions(s, u, p, t, N);
        for (int r = 0; r <= p; ++r) {
          EXPECT_NEAR(d0[r], N[r], 1e-15);
        }
        for (int k = 1; k <= p; ++k) {
          double sum = 0;
          for (int r = 0; r <= p; ++r) sum += d0[k * w + r];
          EXPECT_NEAR(sum, 0.0, 1e-13 * std::pow(2.0 * p / g, k)) << "order " << k;
        }
        // First derivative against Eq. 2.7 (an independent formula): same rounding as the values,
        // times the 2p / g scale.
        for (int r = 0; r <= p; ++r)
          EXPECT_NEAR(d0[w + r], naive_derivative(kv.knots, s - p + r, p, u), 1e-13 * 2 * p / g);
      }
    }
  }
}

TEST(Basis, DerivativesAboveDegreeAreZero) {
  std::mt19937_64 rng(13);
  for (const KnotVector& kv : knot_family(rng)) {
    const std::span<const double> t(kv.knots);
    const int p = kv.degree, w = p + 1, nd = p + 2;
    const int s = bsolid::find_span(t, p, 0.5 * (kv.lower() + kv.upper()));
    std::vector<double> d((nd + 1) * w, 12345.0);  // poisoned: every entry must be written
    bsolid::basis_derivatives(s, 0.5 * (kv.lower() + kv.upper()), p, nd, t, d.data());
    for (int k = p + 1; k <= nd; ++k)
      for (int r = 0; r <= p; ++r) {
        EXPECT_EQ(d[k * w + r], 0.0);
      }
  }
}

// ---- u_max ----

// Reference maximiser of N_i: scan its support (within the domain) on 2001 points, bracket the
// best point by its neighbours and bisect on the sign of the naive derivative (Eq. 2.7), which
// locates the root to rounding; the maximum sits at a bracket end when N is monotone there.
double reference_maximum(const KnotVector& kv, int i) {
  const auto& t = kv.knots;
  const int p = kv.degree;
  const double a = std::max(t[i], kv.lower()), b = std::min(t[i + p + 1], kv.upper());
  const auto value = [&](double u) { return naive_basis(t, i, p, u, u == kv.upper()); };
  const auto slope = [&](double u) { return naive_derivative(t, i, p, u, u == kv.upper()); };
  const int M = 2001;
  int g = 0;
  double best = -1;
  for (int k = 0; k < M; ++k) {
    const double u = a + (b - a) * k / (M - 1), v = value(u);
    if (v > best) best = v, g = k;
  }
  double lo = a + (b - a) * std::max(g - 1, 0) / (M - 1);
  double hi = a + (b - a) * std::min(g + 1, M - 1) / (M - 1);
  if (lo == a && slope(a) <= 0) return a;  // decreasing from the start: maximum at a
  if (hi == b && slope(b) >= 0) return b;  // increasing to the end (left derivative at b)
  for (int it = 0; it < 200 && hi - lo > 0; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    if (slope(mid) > 0)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Basis, MaximaAreMaxima) {
  std::mt19937_64 rng(14);
  std::vector<KnotVector> family = knot_family(rng);
  // Higher degrees too (the naive recursion costs 2^p per value, so up to 8 here; test
  // ClampedMaximaEndsAndSymmetry covers every degree up to kMaxDegree by closed forms).
  for (int p = 6; p <= 8; ++p) {
    family.push_back(bsolid::clamped_uniform_knots(p + 1, p));
    family.push_back(bsolid::clamped_uniform_knots(p + 3, p));
    family.push_back(random_clamped(p, 2, rng));
    family.push_back(bsolid::periodic_uniform_knots(p + 2, p));
  }
  for (const KnotVector& kv : family) {
    SCOPED_TRACE(describe(kv));
    const std::span<const double> t(kv.knots);
    const int p = kv.degree, n = kv.size();
    const std::vector<double> um = bsolid::basis_maxima(kv);
    ASSERT_EQ(static_cast<int>(um.size()), n);
    const double width = kv.upper() - kv.lower();
    for (int i = 0; i < n; ++i) {
      EXPECT_DOUBLE_EQ(um[i], bsolid::basis_maximum(kv, i));
      if (i > 0) {
        EXPECT_LE(um[i - 1], um[i] + 1e-15 * width) << "maxima not in index order";
      }
      ASSERT_GE(um[i], t[i]);
      ASSERT_LE(um[i], t[i + p + 1]);
      // For a periodic vector the extreme functions peak outside the domain; compare there only
      // when the support's peak lies inside (the wrapped copy covers the rest).
      const bool inside = um[i] >= kv.lower() && um[i] <= kv.upper();
      if (!inside) continue;
      const auto N = [&](double u) { return bsolid::basis_function(t, p, i, u); };
      const double top = N(um[i]);
      // Rounding of a basis value: a few ulps of 1.
      const double eps = 1e-15;
      for (double step : {1e-2, 1e-4, 1e-6, 1e-9}) {
        const double d = step * width;
        if (um[i] - d >= kv.lower()) {
          EXPECT_GE(top, N(um[i] - d) - eps) << "i " << i;
        }
        if (um[i] + d <= kv.upper()) {
          EXPECT_GE(top, N(um[i] + d) - eps) << "i " << i;
        }
      }
      const double a = std::max(t[i], kv.lower()), b = std::min(t[i + p + 1], kv.upper());
      for (int k = 0; k <= 1000; ++k) {
        EXPECT_GE(top, N(a + (b - a) * k / 1000) - eps);
      }
      // Location: bisection on the sign of N' finds the root to rounding, so 1e-12 of the domain.
      const double ref = reference_maximum(kv, i);
      EXPECT_NEAR(um[i], ref, 1e-12 * width) << "i " << i;
    }
  }
}

TEST(Basis, ClampedMaximaEndsAndSymmetry) {
  for (int p = 1; p <= bsolid::kMaxDegree; ++p)
    for (int n = p + 1; n <= p + 8; ++n) {
      const KnotVector kv = bsolid::clamped_uniform_knots(n, p);
      const std::vector<double> um = bsolid::basis_maxima(kv);
      // The end functions are 1 at the clamped ends: exactly there.
      EXPECT_EQ(um.front(), 0.0);
      EXPECT_EQ(um.back(), 1.0);
      // Uniform knots are symmetric under u -> 1 - u, which maps N_i to N_{n-1-i}: the maxima
      // mirror to rounding of the Newton iteration (1e-14).
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(um[i] + um[n - 1 - i], 1.0, 1e-14) << p << " " << n;
      }
    }
  // Bernstein polynomials of degree p (one span) peak at i / p; every degree the buffers allow.
  // (Degree 6, i = 2 once returned 0: Newton from the midpoint lands exactly on the span end,
  // where N' = 0 at the minimum N = 0.)
  for (int p = 1; p <= bsolid::kMaxDegree; ++p) {
    const std::vector<double> um = bsolid::basis_maxima(bsolid::clamped_uniform_knots(p + 1, p));
    for (int i = 0; i <= p; ++i) {
      EXPECT_NEAR(um[i], static_cast<double>(i) / p, 1e-14);
    }
  }
}

TEST(Basis, PeriodicUniformMaxima) {
  // t_i = (i - p) / m: N_i is the cardinal B-spline on [t_i, t_{i+p+1}], symmetric about its
  // centre (i - p + (p + 1) / 2) / m; odd degrees peak on a knot, even ones by Newton (1e-14).
  for (int p = 1; p <= bsolid::kMaxDegree; ++p)
    for (int m = p + 1; m <= p + 8; ++m) {
      const KnotVector kv = bsolid::periodic_uniform_knots(m, p);
      const std::vector<double> um = bsolid::basis_maxima(kv);
      for (int i = 0; i < kv.size(); ++i)
        EXPECT_NEAR(um[i], (i - p + (p + 1) / 2.0) / m, 1e-14) << "p " << p << " m " << m;
    }
}

TEST(Basis, PeriodicColumnShift) {
  // The sample at the maximum of N_i peaks on N_i (mod m): the shift names it.
  for (int p = 1; p <= 5; ++p)
    for (int m = p + 1; m <= p + 6; ++m) {
      const KnotVector kv = bsolid::periodic_uniform_knots(m, p);
      for (int i = 0; i < kv.size(); ++i) {
        const double u = (i - p + (p + 1) / 2.0) / m;
        if (u < 0 || u >= 1) continue;
        EXPECT_EQ(bsolid::periodic_column_shift(kv, u), i % m) << "p " << p << " m " << m;
      }
    }
}

}  // namespace
