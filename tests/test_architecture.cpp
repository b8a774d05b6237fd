// architecture.hpp: every measure on solids whose fibre length, pennation, attachment angle,
// volume and PCSA are known in closed form (parallelepipeds of straight fibres), and the pieces
// (angles, principal axis, combined mass properties, statistics, the share-out by volume).
#include <bsolid/architecture.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

using namespace bsolid;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180;

// The parallelepiped x = O + u A + v B + w E as a trilinear solid: u across layers, v across the
// width, w along the (straight) fibres E.
BSplineSolid parallelepiped(const Vector& A, const Vector& B, const Vector& E,
                            const Point& O = Point(0.0)) {
  std::array<KnotVector, 3> kv{clamped_uniform_knots(2, 1), clamped_uniform_knots(2, 1),
                               clamped_uniform_knots(2, 1)};
  std::vector<Point> q;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) q.push_back(O + double(i) * A + double(j) * B + double(k) * E);
  return BSplineSolid(kv, q);
}

// A unipennate block: fibres of length L at theta to z (in the x-z plane), layers along A tilted
// by gamma from z, width W along y.
struct Pennate {
  double L = 60, theta = 20 * deg, gamma = 0, Lz = 70, W = 40;
  Vector E() const { return L * Vector(std::sin(theta), 0, std::cos(theta)); }
  Vector A() const { return Lz * Vector(std::sin(gamma), 0, std::cos(gamma)); }
  Vector B() const { return Vector(0, W, 0); }
  BSplineSolid solid() const { return parallelepiped(A(), B(), E()); }
  double volume() const { return std::abs(glm::dot(A(), glm::cross(B(), E()))); }
};

MuscleFibres sample(const std::vector<const BSplineSolid*>& s, std::optional<Vector> line,
                    std::size_t n = 64) {
  FibreSampling fs;
  fs.count = n;
  fs.samples = 8;
  fs.line_of_action = line;
  return sample_muscle_fibres(s, fs);
}

}  // namespace

TEST(Architecture, AnglesBetweenLinesAndPlanes) {
  EXPECT_NEAR(line_angle({1, 0, 0}, {1, 1, 0}), pi / 4, 1e-15);
  EXPECT_NEAR(line_angle({1, 0, 0}, {-1, 1, 0}), pi / 4, 1e-15);  // lines: the sign is no matter
  EXPECT_EQ(line_angle({0, 0, 2}, {0, 0, -5}), 0.0);
  // atan2 keeps a tiny angle to full relative precision (acos would give ~1e-8 here).
  EXPECT_NEAR(line_angle({1, 0, 0}, {1, 1e-12, 0}), 1e-12, 1e-27);
  EXPECT_TRUE(std::isnan(line_angle({0, 0, 0}, {1, 0, 0})));
  EXPECT_NEAR(plane_angle({1, 0, 1}, {0, 0, 1}), pi / 4, 1e-15);
  EXPECT_NEAR(plane_angle({0, 0, 1}, {0, 0, -1}), pi / 2, 1e-15);
  EXPECT_NEAR(plane_angle({1, 0, 0}, {0, 0, 1}), 0.0, 1e-15);
}

TEST(Architecture, PrincipalLongAxisOfABox) {
  const BSplineSolid box = parallelepiped({2, 0, 0}, {0, 3, 0}, {0, 0, 10});
  const Vector a = principal_long_axis(mass_properties(box).inertia);
  // Exact inertia of a box (to rounding); the eigenvector to the solver's precision.
  EXPECT_NEAR(std::abs(a.z), 1.0, 1e-12);
  // The same box turned: the axis turns with it.
  const Vector e = glm::normalize(Vector(1, 2, 2));
  const Vector b1 = glm::normalize(glm::cross(e, Vector(0, 0, 1))), b2 = glm::cross(e, b1);
  const BSplineSolid turned = parallelepiped(2.0 * b1, 3.0 * b2, 10.0 * e);
  EXPECT_NEAR(std::abs(glm::dot(principal_long_axis(mass_properties(turned).inertia), e)), 1.0,
              1e-12);
}

TEST(Architecture, CombinedMassPropertiesAreTheWholes) {
  // A box split in two along z: the parts combined are the box (parallel-axis theorem).
  const BSplineSolid whole = parallelepiped({2, 0, 0}, {0, 3, 0}, {0, 0, 10}, {1, -2, 5});
  const BSplineSolid lower = parallelepiped({2, 0, 0}, {0, 3, 0}, {0, 0, 4}, {1, -2, 5});
  const BSplineSolid upper = parallelepiped({2, 0, 0}, {0, 3, 0}, {0, 0, 6}, {1, -2, 9});
  const MassProperties w = mass_properties(whole, 1.5);
  const MassProperties c =
      combine_mass_properties({mass_properties(lower, 1.5), mass_properties(upper, 1.5)});
  EXPECT_NEAR(c.volume, std::abs(w.volume), 1e-12 * 60);
  EXPECT_NEAR(c.mass, w.mass, 1e-12 * 90);
  EXPECT_LT(glm::length(c.centroid - w.centroid), 1e-12 * 10);
  // Inertia ~ mass * 10^2 = 9000: rounding of sums of that size.
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      EXPECT_NEAR(c.inertia[a][b], w.inertia[a][b], 1e-9 * 9000) << a << b;
}

TEST(Architecture, Statistics) {
  const Statistics s = statistics({1, 2, 3, 4, std::numeric_limits<double>::quiet_NaN()});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(5.0 / 3));  // sample sd, n - 1
  EXPECT_EQ(s.min, 1);
  EXPECT_EQ(s.max, 4);
  EXPECT_EQ(statistics({7}).sd, 0.0);
  EXPECT_EQ(statistics({}).count, 0u);
}

TEST(Architecture, FibresAreSharedOutByVolume) {
  EXPECT_EQ(allocate_by_volume({1, 2, 7}, 100), (std::vector<std::size_t>{10, 20, 70}));
  EXPECT_EQ(allocate_by_volume({1, 2, 7}, 3), (std::vector<std::size_t>{1, 1, 1}));
  EXPECT_EQ(allocate_by_volume({1, 1000}, 10), (std::vector<std::size_t>{1, 9}));  // none left out
  for (std::size_t n : {0, 1, 2, 5, 11, 997}) {
    const auto a = allocate_by_volume({3, 1, 5, 0.5}, n);
    std::size_t sum = 0;
    for (auto x : a) sum += x;
    EXPECT_EQ(sum, n);
  }
}

TEST(Architecture, UnipennateBlockInClosedForm) {
  const Pennate p;
  const BSplineSolid s = p.solid();
  const MuscleFibres m = sample({&s}, Vector(0, 0, 1));
  ASSERT_EQ(m.regions.size(), 1u);
  ASSERT_EQ(m.regions[0].measures.size(), 64u);
  for (const auto& f : m.regions[0].measures) {
    // Straight fibres of a trilinear solid: exact to rounding.
    EXPECT_NEAR(f.length, p.L, 1e-12 * p.L);
    EXPECT_NEAR(f.pennation_start, p.theta, 1e-12);
    EXPECT_NEAR(f.pennation_end, p.theta, 1e-12);
    // The faces w = 0, 1 are the planes of A and B (x = const): the fibre meets them at theta.
    EXPECT_NEAR(f.attachment_start, p.theta, 1e-12);
    EXPECT_NEAR(f.attachment_end, p.theta, 1e-12);
  }
  ArchitectureParameters ap;
  ap.specific_tension = 0.6;  // N/mm^2
  const auto a = architectures(m, ap);
  ASSERT_EQ(a.size(), 2u);  // the region and the whole muscle
  const double V = p.volume();
  EXPECT_NEAR(a[0].volume, V, 1e-12 * V);
  EXPECT_NEAR(a[0].pcsa, V * std::cos(p.theta) / p.L, 1e-12 * V / p.L);
  EXPECT_NEAR(a[0].max_isometric_force, 0.6 * V * std::cos(p.theta) / p.L, 1e-12 * V / p.L);
  EXPECT_NEAR(a[0].length.sd, 0.0, 1e-12 * p.L);
  EXPECT_FALSE(a[0].optimal_fibre_length.has_value());
  EXPECT_NEAR(a[0].pennation_at_optimal, p.theta, 1e-12);
  EXPECT_NEAR(a[1].pcsa, a[0].pcsa, 1e-12 * a[0].pcsa);
}

TEST(Architecture, TiltedAponeurosisAndDefaultLineOfAction) {
  Pennate p;
  p.gamma = 5 * deg;
  const BSplineSolid s = p.solid();
  const MuscleFibres given = sample({&s}, Vector(0, 0, 3));
  for (const auto& f : given.regions[0].measures) {
    EXPECT_NEAR(f.pennation_start, p.theta, 1e-12);
    EXPECT_NEAR(f.attachment_start, p.theta - p.gamma, 1e-12);
    EXPECT_NEAR(f.attachment_end, p.theta - p.gamma, 1e-12);
  }
  EXPECT_FALSE(given.principal_axis);
  EXPECT_LT(glm::length(given.line_of_action - Vector(0, 0, 1)), 1e-15);
  // By default the line of action is the principal long axis, signed to run with the fibres.
  const MuscleFibres m = sample({&s}, std::nullopt);
  EXPECT_TRUE(m.principal_axis);
  const Vector axis = principal_long_axis(mass_properties(s).inertia);
  EXPECT_NEAR(std::abs(glm::dot(m.line_of_action, axis)), 1.0, 1e-12);
  EXPECT_GT(glm::dot(m.line_of_action, p.E()), 0);
  for (const auto& f : m.regions[0].measures)
    EXPECT_NEAR(f.pennation_start, line_angle(p.E(), axis), 1e-12);
}

TEST(Architecture, SarcomereLengthNormalisesTheFibres) {
  const Pennate p;
  const BSplineSolid s = p.solid();
  ArchitectureParameters ap;
  ap.sarcomere_length = 3.0;  // stretched fibres: optimal length 0.9 of the measured
  const auto a = architectures(sample({&s}, Vector(0, 0, 1)), ap);
  ASSERT_TRUE(a[0].optimal_fibre_length.has_value());
  EXPECT_NEAR(*a[0].optimal_fibre_length, p.L * 2.7 / 3.0, 1e-12 * p.L);
  // Constant thickness: L sin(theta) = L_opt sin(theta_opt).
  EXPECT_NEAR(a[0].pennation_at_optimal, std::asin(std::sin(p.theta) / 0.9), 1e-12);
  // PCSA with the optimal length.
  EXPECT_NEAR(a[0].pcsa, p.volume() * std::cos(p.theta) / (0.9 * p.L), 1e-9);
}

TEST(Architecture, RegionsPullInParallel) {
  Pennate a, b;
  b.L = 30, b.theta = 10 * deg, b.W = 10;
  const BSplineSolid sa = a.solid(), sb = b.solid();
  const MuscleFibres m = sample({&sa, &sb}, Vector(0, 0, 1), 100);
  // Shared out by volume (largest remainders).
  const auto share = allocate_by_volume({a.volume(), b.volume()}, 100);
  EXPECT_EQ(m.regions[0].fibres.size(), share[0]);
  EXPECT_EQ(m.regions[1].fibres.size(), share[1]);
  const auto arch = architectures(m);
  ASSERT_EQ(arch.size(), 3u);
  EXPECT_NEAR(arch[2].pcsa, arch[0].pcsa + arch[1].pcsa, 1e-12 * arch[2].pcsa);
  EXPECT_NEAR(arch[2].volume, a.volume() + b.volume(), 1e-12 * arch[2].volume);
  EXPECT_EQ(arch[2].fibres, 100u);
  EXPECT_NEAR(arch[2].length.min, b.L, 1e-12 * b.L);
  EXPECT_NEAR(arch[2].length.max, a.L, 1e-12 * a.L);
  EXPECT_THROW(sample({&sa}, Vector(0, 0, 0)), Error);
}
