// seeds.hpp: the 2-D Sobol sequence against independent references (Boost.Random's sobol, scipy's
// first points, the (0, m, 2)-net property), the evenness measures against closed forms and scipy,
// and the paper's claim (Fig. 7) that Sobol seeds cover the square more evenly than random ones.
#include <bsolid/seeds.hpp>

#include <gtest/gtest.h>

#if __has_include(<boost/random/sobol.hpp>)
#include <boost/random/sobol.hpp>
#define BSOLID_HAVE_BOOST_SOBOL 1
#endif

#include <cmath>
#include <numbers>
#include <set>
#include <vector>

using namespace bsolid;

TEST(Sobol, FirstPointsAreScipys) {
  // scipy.stats.qmc.Sobol(2, scramble=False).random(8): exact dyadic values.
  const std::vector<Seed2> want = {{0, 0},         {0.5, 0.5},     {0.75, 0.25},   {0.25, 0.75},
                                   {0.375, 0.375}, {0.875, 0.875}, {0.625, 0.125}, {0.125, 0.625}};
  const auto got = sobol_seeds(8);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(got[i][0], want[i][0]) << i;
    EXPECT_EQ(got[i][1], want[i][1]) << i;
  }
}

TEST(Sobol, MatchesBoostRandom) {
#ifndef BSOLID_HAVE_BOOST_SOBOL
  GTEST_SKIP() << "Boost.Random is not installed";
#else
  // Boost's sobol uses the same Joe-Kuo direction numbers and Gray-code order but starts at index
  // 1, in 64-bit fractions whose low 32 bits are zero for the first 2^32 points: they agree
  // exactly.
  boost::random::sobol ref(2);
  const auto mine = sobol_seeds(4097);
  for (std::size_t i = 1; i < mine.size(); ++i)
    for (int d = 0; d < 2; ++d) {
      const double b = static_cast<double>(ref()) * 0x1p-64;
      ASSERT_EQ(mine[i][d], b) << "point " << i << " dimension " << d;
    }
#endif
}

TEST(Sobol, DirectAndIncrementalAgree) {
  const Sobol2 s(0x12345678u, 0x9abcdef0u);
  const auto pts = s.points(3000);
  for (std::uint32_t i = 0; i < pts.size(); i += 7) {
    const Seed2 p = s(i);
    EXPECT_EQ(p[0], pts[i][0]) << i;
    EXPECT_EQ(p[1], pts[i][1]) << i;
  }
}

// Every dyadic box [a / 2^j, (a + 1) / 2^j) x [b / 2^(m-j), (b + 1) / 2^(m-j)) holds one point.
void expect_net(const std::vector<Seed2>& p, int m) {
  for (int j = 0; j <= m; ++j) {
    std::set<std::pair<long, long>> boxes;
    for (const auto& x : p)
      boxes.insert(
          {static_cast<long>(std::ldexp(x[0], j)), static_cast<long>(std::ldexp(x[1], m - j))});
    EXPECT_EQ(boxes.size(), p.size()) << "m = " << m << ", j = " << j;
  }
}

TEST(Sobol, FirstPowerOfTwoPointsAreANet) {
  for (int m = 1; m <= 12; ++m) expect_net(sobol_seeds(std::size_t(1) << m), m);
  // A digital shift keeps the property (xor permutes the dyadic boxes).
  for (int m = 1; m <= 10; ++m) expect_net(sobol_seeds(std::size_t(1) << m, 42), m);
}

TEST(Sobol, DigitalShiftMovesOffTheCorner) {
  const auto plain = sobol_seeds(4), shifted = sobol_seeds(4, 7);
  EXPECT_EQ(plain[0], (Seed2{0, 0}));
  EXPECT_NE(shifted[0], plain[0]);
  EXPECT_EQ(sobol_seeds(4, 7), shifted);  // the shift is a function of the seed alone
}

TEST(RandomSeeds, DeterministicAndInTheSquare) {
  const auto a = random_seeds(1000, 5), b = random_seeds(1000, 5), c = random_seeds(1000, 6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double mean[2] = {0, 0};
  for (const auto& p : a)
    for (int d = 0; d < 2; ++d) {
      EXPECT_GE(p[d], 0.0);
      EXPECT_LT(p[d], 1.0);
      mean[d] += p[d] / 1000;
    }
  // A uniform mean of 1000 has sd 0.29 / sqrt(1000) = 0.009: 0.05 is over five of them.
  EXPECT_NEAR(mean[0], 0.5, 0.05);
  EXPECT_NEAR(mean[1], 0.5, 0.05);
}

TEST(GridSeeds, ShapeAndCentres) {
  EXPECT_EQ(grid_shape(500), (std::array<std::size_t, 2>{22, 23}));
  EXPECT_EQ(grid_shape(100), (std::array<std::size_t, 2>{10, 10}));
  EXPECT_EQ(grid_shape(1), (std::array<std::size_t, 2>{1, 1}));
  const auto g = grid_seeds(6);  // 2 x 3
  ASSERT_EQ(g.size(), 6u);
  EXPECT_EQ(g[0], (Seed2{0.25, 1.0 / 6}));
  EXPECT_EQ(g[5], (Seed2{0.75, 5.0 / 6}));
}

TEST(Evenness, SquareGridHasTheClosedFormRatio) {
  // A 10 x 10 grid of cell centres: every nearest neighbour is 0.1 away, and the ideal spacing of
  // 100 points is sqrt(2 / (sqrt(3) 100)), so the ratio is sqrt(sqrt(3) / 2) (to rounding).
  const auto e = seed_evenness(grid_seeds(100));
  EXPECT_NEAR(e.nearest_neighbour_ratio, std::sqrt(std::numbers::sqrt3 / 2), 1e-12);
  EXPECT_NEAR(e.min_distance_ratio, std::sqrt(std::numbers::sqrt3 / 2), 1e-12);
}

TEST(Evenness, NearestNeighboursAgreeWithBruteForce) {
  const auto p = random_seeds(700, 3);
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double best = INFINITY;
    for (std::size_t j = 0; j < p.size(); ++j)
      if (j != i) best = std::min(best, std::hypot(p[i][0] - p[j][0], p[i][1] - p[j][1]));
    sum += best;
  }
  const double ideal = std::sqrt(2.0 / (std::numbers::sqrt3 * 700));
  // Same distances, summed in another order.
  EXPECT_NEAR(seed_evenness(p).nearest_neighbour_ratio, sum / 700 / ideal, 1e-12);
}

TEST(Evenness, CentredDiscrepancyMatchesScipy) {
  // sqrt(scipy.stats.qmc.discrepancy(Sobol(2, scramble=False).random(100), method="CD")).
  EXPECT_NEAR(centred_l2_discrepancy(sobol_seeds(100)), 0.011832075996373505, 1e-13);
  // One point at the centre, in closed form: (13/12)^2 - 2 + 1 = 25 / 144.
  EXPECT_NEAR(centred_l2_discrepancy({{0.5, 0.5}}), std::sqrt(25.0 / 144), 1e-15);
}

TEST(Evenness, LargeSetsSkipTheQuadraticDiscrepancy) {
  EXPECT_LT(seed_evenness(sobol_seeds(300), 200).centred_discrepancy, 0);
  EXPECT_GE(seed_evenness(sobol_seeds(300), 300).centred_discrepancy, 0);
}

// Fig. 7 of the paper, measured: for n = 50, 100, 500 the Sobol seeds' centred discrepancy is
// below that of every one of 50 random sets, and their mean nearest-neighbour ratio is more than
// two standard deviations above the random sets' mean. (Over 1000 random sets, none had a smaller
// discrepancy, and 0.1%, 0.6% and 0% had a larger ratio, so the nearest-neighbour bound is the
// one that can come close; the margin at n = 100 is 2.5 sd.)
TEST(Evenness, SobolIsMoreEvenThanRandom) {
  for (std::size_t n : {50, 100, 500}) {
    const SeedEvenness s = seed_evenness(sobol_seeds(n));
    double mean = 0, sq = 0, least_cd = INFINITY;
    const int sets = 50;
    for (int k = 1; k <= sets; ++k) {
      const SeedEvenness r = seed_evenness(random_seeds(n, static_cast<std::uint64_t>(k)));
      mean += r.nearest_neighbour_ratio;
      sq += r.nearest_neighbour_ratio * r.nearest_neighbour_ratio;
      least_cd = std::min(least_cd, r.centred_discrepancy);
    }
    mean /= sets;
    const double sd = std::sqrt((sq - sets * mean * mean) / (sets - 1));
    EXPECT_LT(s.centred_discrepancy, least_cd) << "n = " << n;
    EXPECT_GT(s.nearest_neighbour_ratio, mean + 2 * sd)
        << "n = " << n << ": random " << mean << " +- " << sd;
    // The grid is the most even by nearest neighbours (its points are all one spacing apart), as
    // the paper says: regular, not clumped.
    EXPECT_GT(seed_evenness(grid_seeds(n)).nearest_neighbour_ratio, s.nearest_neighbour_ratio);
  }
}
