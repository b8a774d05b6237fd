#pragma once
// Seed points in the unit square for fibres (Sect. 5.2, Fig. 7): a 2-D Sobol sequence, seeded
// pseudorandom points and a regular grid, and two measures of how evenly a set covers the square.
//
// The paper found that uniform parameter steps give an unnaturally regular grid of fibres and
// pseudorandom seeds give clumps, while a Sobol sequence spreads them evenly; seed_evenness() puts
// numbers on "evenly" so that the claim can be checked rather than looked at.
//
// Sobol: Gray-code order (Antonov & Saleev), 32-bit, with the direction numbers of Joe & Kuo
// (new-joe-kuo-6.21201) for the first two dimensions: dimension 1 is the van der Corput sequence
// (v_k = 2^-k), dimension 2 has the primitive polynomial x + 1 with m_1 = 1, so
// m_k = m_{k-1} xor 2 m_{k-1}. Index 0 is the point (0, 0) (as in scipy's qmc.Sobol; Boost.Random's
// sobol starts at index 1). The first 2^m points form a (0, m, 2)-net: every dyadic box of area
// 2^-m holds exactly one of them. A digital shift (xor with a constant per dimension) keeps that
// property and moves the set off the square's corner.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace bsolid {

/// A seed point (u, v) in [0, 1]^2.
using Seed2 = std::array<double, 2>;

/// The first two dimensions of Sobol's sequence, in Gray-code order.
class Sobol2 {
 public:
  /// `shift_u`, `shift_v`: a digital shift xor-ed into every point (0, 0 = the plain sequence).
  explicit Sobol2(std::uint32_t shift_u = 0, std::uint32_t shift_v = 0) : shift_{shift_u, shift_v} {
    std::uint32_t m = 1;  // dimension 2's m_k, k = 1..32
    for (int k = 0; k < 32; ++k) {
      dir_[0][k] = std::uint32_t(1) << (31 - k);
      dir_[1][k] = m << (31 - k);
      m ^= m << 1;
    }
  }

  /// Point `index` of the sequence (0-based), directly from the Gray code of the index.
  Seed2 operator()(std::uint32_t index) const {
    const std::uint32_t gray = index ^ (index >> 1);
    std::uint32_t x[2] = {shift_[0], shift_[1]};
    for (int k = 0; k < 32; ++k)
      if (gray >> k & 1u) x[0] ^= dir_[0][k], x[1] ^= dir_[1][k];
    return {to_unit(x[0]), to_unit(x[1])};
  }

  /// Points 0 .. n-1, incrementally (one xor per point and dimension).
  std::vector<Seed2> points(std::size_t n) const {
    std::vector<Seed2> out;
    out.reserve(n);
    std::uint32_t x[2] = {shift_[0], shift_[1]};
    for (std::size_t i = 0; i < n; ++i) {
      out.push_back({to_unit(x[0]), to_unit(x[1])});
      // From point i to i + 1 the Gray code changes in the lowest zero bit of i.
      int c = 0;
      for (std::size_t j = i; j & 1u; j >>= 1) ++c;
      if (c < 32) x[0] ^= dir_[0][c], x[1] ^= dir_[1][c];
    }
    return out;
  }

  /// The 32-bit direction numbers V_k = m_k 2^(32-k) of dimension d (0 or 1), k = 1..32.
  std::uint32_t direction(int d, int k) const { return dir_[d][k - 1]; }

 private:
  static double to_unit(std::uint32_t x) { return static_cast<double>(x) * 0x1p-32; }
  std::uint32_t dir_[2][32];
  std::uint32_t shift_[2];
};

/// How seeds are chosen.
enum class SeedKind { Sobol, Random, Grid };

/// n Sobol seeds; `seed` != 0 applies a digital shift drawn from that seed (0: the plain sequence).
inline std::vector<Seed2> sobol_seeds(std::size_t n, std::uint64_t seed = 0) {
  std::uint32_t s[2] = {0, 0};
  if (seed != 0) {
    std::mt19937_64 rng(seed);
    const std::uint64_t r = rng();
    s[0] = static_cast<std::uint32_t>(r >> 32), s[1] = static_cast<std::uint32_t>(r);
  }
  return Sobol2(s[0], s[1]).points(n);
}

/// n independent uniform seeds from a 64-bit Mersenne twister with `seed`. The doubles are made
/// from the generator's bits directly (53 bits each), not through std::uniform_real_distribution,
/// whose output differs between standard libraries: a seed gives the same fibres everywhere.
inline std::vector<Seed2> random_seeds(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Seed2> out(n);
  for (auto& p : out)
    for (double& x : p) x = static_cast<double>(rng() >> 11) * 0x1p-53;
  return out;
}

/// Rows and columns of the grid that grid_seeds(n) lays out: rows = round(sqrt(n)), columns =
/// ceil(n / rows), so rows * columns >= n (the smallest such near-square grid).
inline std::array<std::size_t, 2> grid_shape(std::size_t n) {
  if (n == 0) return {0, 0};
  const std::size_t rows = std::max<std::size_t>(1, std::llround(std::sqrt(double(n))));
  return {rows, (n + rows - 1) / rows};
}

/// The cell centres ((i + 1/2) / rows, (j + 1/2) / columns) of the grid_shape(n) grid, u fastest:
/// rows * columns seeds, at least n.
inline std::vector<Seed2> grid_seeds(std::size_t n) {
  const auto [a, b] = grid_shape(n);
  std::vector<Seed2> out;
  out.reserve(a * b);
  for (std::size_t j = 0; j < b; ++j)
    for (std::size_t i = 0; i < a; ++i) out.push_back({(i + 0.5) / a, (j + 0.5) / b});
  return out;
}

/// Seeds of the given kind: sobol_seeds(n, seed), random_seeds(n, seed) or grid_seeds(n) (which
/// may hold more than n).
inline std::vector<Seed2> make_seeds(SeedKind kind, std::size_t n, std::uint64_t seed) {
  switch (kind) {
    case SeedKind::Sobol:
      return sobol_seeds(n, seed);
    case SeedKind::Random:
      return random_seeds(n, seed);
    case SeedKind::Grid:
      return grid_seeds(n);
  }
  return {};
}

inline const char* seed_kind_name(SeedKind k) {
  return k == SeedKind::Sobol ? "sobol" : k == SeedKind::Random ? "random" : "grid";
}

/// How evenly a point set covers the unit square.
struct SeedEvenness {
  std::size_t count = 0;
  /// Mean distance from each point to its nearest neighbour, divided by the spacing of n points in
  /// a hexagonal packing of unit area, sqrt(2 / (sqrt(3) n)): 1 is perfectly even; a square grid
  /// gives 0.93, uniform random points about 0.47 (Clark & Evans' 0.5 / sqrt(n), more at the
  /// edges). Larger is more even. 0 for fewer than two points.
  double nearest_neighbour_ratio = 0;
  /// The smallest nearest-neighbour distance over the same ideal spacing (the worst clump).
  double min_distance_ratio = 0;
  /// Hickernell's centred L2 discrepancy (squared form's square root, as scipy's qmc.discrepancy
  /// with method "CD" returns its square): smaller is more even; it falls as about 1 / n for
  /// Sobol points and 1 / sqrt(n) for random ones. Absent (negative) above `discrepancy_limit`
  /// points, since it costs n^2.
  double centred_discrepancy = -1;
};

namespace detail {
// Nearest-neighbour distance of every point, by buckets of about one point each.
inline std::vector<double> nearest_neighbour_distances(const std::vector<Seed2>& p) {
  const std::size_t n = p.size();
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  if (n < 2) return best;
  const int g = std::max(1, static_cast<int>(std::sqrt(double(n))));
  const auto cell = [&](double x) { return std::clamp(static_cast<int>(x * g), 0, g - 1); };
  std::vector<std::vector<std::size_t>> bucket(static_cast<std::size_t>(g) * g);
  for (std::size_t i = 0; i < n; ++i) bucket[cell(p[i][1]) * g + cell(p[i][0])].push_back(i);
  for (std::size_t i = 0; i < n; ++i) {
    const int ci = cell(p[i][0]), cj = cell(p[i][1]);
    // Ring r of buckets holds every point closer than r cell widths; stop once the best found is
    // within that.
    for (int r = 0; r <= g; ++r) {
      for (int dj = -r; dj <= r; ++dj)
        for (int di = -r; di <= r; ++di) {
          if (std::max(std::abs(di), std::abs(dj)) != r) continue;
          const int a = ci + di, b = cj + dj;
          if (a < 0 || b < 0 || a >= g || b >= g) continue;
          for (std::size_t k : bucket[b * g + a]) {
            if (k == i) continue;
            const double dx = p[k][0] - p[i][0], dy = p[k][1] - p[i][1];
            best[i] = std::min(best[i], std::sqrt(dx * dx + dy * dy));
          }
        }
      if (best[i] <= static_cast<double>(r) / g) break;
    }
  }
  return best;
}
}  // namespace detail

/// Hickernell's centred L2 discrepancy of points in [0, 1]^2 (its square root).
inline double centred_l2_discrepancy(const std::vector<Seed2>& p) {
  const std::size_t n = p.size();
  if (n == 0) return 0;
  double a = 0, b = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double prod = 1;
    for (int k = 0; k < 2; ++k) {
      const double z = std::abs(p[i][k] - 0.5);
      prod *= 1 + 0.5 * z - 0.5 * z * z;
    }
    a += prod;
    for (std::size_t j = 0; j < n; ++j) {
      double q = 1;
      for (int k = 0; k < 2; ++k) {
        const double zi = std::abs(p[i][k] - 0.5), zj = std::abs(p[j][k] - 0.5);
        q *= 1 + 0.5 * zi + 0.5 * zj - 0.5 * std::abs(p[i][k] - p[j][k]);
      }
      b += q;
    }
  }
  const double d2 = std::pow(13.0 / 12.0, 2) - 2.0 / n * a + b / (double(n) * n);
  return std::sqrt(std::max(d2, 0.0));
}

/// Both measures of `p`; the discrepancy only up to `discrepancy_limit` points.
inline SeedEvenness seed_evenness(const std::vector<Seed2>& p,
                                  std::size_t discrepancy_limit = 20000) {
  SeedEvenness e;
  e.count = p.size();
  if (p.size() >= 2) {
    const std::vector<double> nn = detail::nearest_neighbour_distances(p);
    const double ideal = std::sqrt(2.0 / (std::numbers::sqrt3 * static_cast<double>(p.size())));
    double sum = 0, least = nn[0];
    for (double d : nn) sum += d, least = std::min(least, d);
    e.nearest_neighbour_ratio = sum / static_cast<double>(p.size()) / ideal;
    e.min_distance_ratio = least / ideal;
  }
  if (p.size() <= discrepancy_limit) e.centred_discrepancy = centred_l2_discrepancy(p);
  return e;
}

}  // namespace bsolid
