// The Cvsf and GridCvsf concepts (cvsf.hpp), CGAL style: minimal archetypes that model exactly the
// documented requirements are accepted by sample_cvsf and fit_solid; types that miss a requirement
// are rejected at compile time.
#include <bsolid/cvsf.hpp>
#include <bsolid/fit.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace {

using bsolid::Axes3;
using bsolid::Point;

// ---- archetypes: nothing but the concept's requirements ----

// Cvsf: a const call operator (u, v, w) -> Point and a const closed() -> Axes3. Closed in v, as the
// CVSF of a contour muscle is.
struct CvsfArchetype {
  Point operator()(double u, double v, double w) const {
    const double a = 2 * std::numbers::pi * v;
    return Point((1 + u) * std::cos(a), (1 + u) * std::sin(a), 3 * w);
  }
  Axes3 closed() const { return {false, true, false}; }
};

// GridCvsf: the above plus sample_grid(us, vs, ws) -> std::vector<Point>, u fastest. It counts its
// calls so the test can see that fit_solid used the grid path.
struct GridCvsfArchetype {
  int* grid_calls;
  int* point_calls;
  Point operator()(double u, double v, double w) const {
    ++*point_calls;
    return CvsfArchetype{}(u, v, w);
  }
  Axes3 closed() const { return {false, true, false}; }
  std::vector<Point> sample_grid(const std::vector<double>& us, const std::vector<double>& vs,
                                 const std::vector<double>& ws) const {
    ++*grid_calls;
    std::vector<Point> out;
    for (double w : ws)
      for (double v : vs)
        for (double u : us) out.push_back(CvsfArchetype{}(u, v, w));
    return out;
  }
};

// ---- types that miss one requirement each ----

struct NoClosed {
  Point operator()(double, double, double) const { return Point(0.0); }
};
struct NoCallOperator {
  Axes3 closed() const { return {}; }
};
struct NonConstCall {
  Point operator()(double, double, double) { return Point(0.0); }
  Axes3 closed() const { return {}; }
};
struct NonConstClosed {
  Point operator()(double, double, double) const { return Point(0.0); }
  Axes3 closed() { return {}; }
};
struct WrongValue {
  std::string operator()(double, double, double) const { return {}; }
  Axes3 closed() const { return {}; }
};
struct WrongClosed {
  Point operator()(double, double, double) const { return Point(0.0); }
  int closed() const { return 0; }
};
struct TwoArguments {
  Point operator()(double, double) const { return Point(0.0); }
  Axes3 closed() const { return {}; }
};
struct GridWithoutClosed {
  Point operator()(double, double, double) const { return Point(0.0); }
  std::vector<Point> sample_grid(const std::vector<double>&, const std::vector<double>&,
                                 const std::vector<double>&) const {
    return {};
  }
};
struct GridWrongValue {
  Point operator()(double, double, double) const { return Point(0.0); }
  Axes3 closed() const { return {}; }
  double sample_grid(const std::vector<double>&, const std::vector<double>&,
                     const std::vector<double>&) const {
    return 0;
  }
};

static_assert(bsolid::Cvsf<CvsfArchetype>);
static_assert(!bsolid::GridCvsf<CvsfArchetype>);
static_assert(bsolid::Cvsf<GridCvsfArchetype>);
static_assert(bsolid::GridCvsf<GridCvsfArchetype>);

static_assert(!bsolid::Cvsf<NoClosed>);
static_assert(!bsolid::Cvsf<NoCallOperator>);
static_assert(!bsolid::Cvsf<NonConstCall>);
static_assert(!bsolid::Cvsf<NonConstClosed>);
static_assert(!bsolid::Cvsf<WrongValue>);
static_assert(!bsolid::Cvsf<WrongClosed>);
static_assert(!bsolid::Cvsf<TwoArguments>);
static_assert(!bsolid::Cvsf<int>);
static_assert(!bsolid::GridCvsf<GridWithoutClosed>);
static_assert(!bsolid::GridCvsf<GridWrongValue>);
static_assert(bsolid::Cvsf<GridWrongValue>);

// fit_solid is constrained on Cvsf: it cannot be called with a type that misses a requirement.
template <class F>
concept Fittable = requires(const F& f, const bsolid::SolidShape& s) {
  bsolid::fit_solid(f, s);
};
static_assert(Fittable<CvsfArchetype>);
static_assert(Fittable<GridCvsfArchetype>);
static_assert(!Fittable<NoClosed>);
static_assert(!Fittable<NoCallOperator>);
static_assert(!Fittable<WrongValue>);

TEST(Cvsf, SampleOrderIsUFastest) {
  struct Identity {
    Point operator()(double u, double v, double w) const { return Point(u, v, w); }
    Axes3 closed() const { return {}; }
  };
  const std::vector<double> us{0.0, 0.5, 1.0}, vs{0.1, 0.2}, ws{0.3, 0.6, 0.7, 0.9};
  const std::vector<Point> x = bsolid::sample_cvsf(Identity{}, us, vs, ws);
  ASSERT_EQ(x.size(), 24u);
  for (std::size_t k = 0; k < ws.size(); ++k)
    for (std::size_t j = 0; j < vs.size(); ++j)
      for (std::size_t i = 0; i < us.size(); ++i)
        EXPECT_EQ(x[(k * vs.size() + j) * us.size() + i], Point(us[i], vs[j], ws[k]));
}

// The fitted solid must interpolate the CVSF's uniform samples (Stage 3 of Sect. 3.1) at u_max:
// 1e-10 of the size, as in test_fit.
void expect_interpolates_uniform_samples(const bsolid::BSplineSolid& s,
                                         const bsolid::SolidShape& shape) {
  const bsolid::TensorFit fit(bsolid::fit_spec(shape, CvsfArchetype{}.closed()));
  const double tol = 1e-10 * s.model_size();
  for (int k = 0; k < shape.counts[2]; ++k)
    for (int j = 0; j < shape.counts[1]; ++j)
      for (int i = 0; i < shape.counts[0]; ++i) {
        const Point want = CvsfArchetype{}(static_cast<double>(i) / (shape.counts[0] - 1),
                                           static_cast<double>(j) / shape.counts[1],
                                           static_cast<double>(k) / (shape.counts[2] - 1));
        const Point got =
            s.evaluate(fit.parameters(0)[i], fit.parameters(1)[j], fit.parameters(2)[k]);
        EXPECT_NEAR(glm::length(got - want), 0.0, tol) << i << " " << j << " " << k;
      }
}

TEST(Cvsf, ArchetypeAcceptedByFitSolid) {
  const bsolid::SolidShape shape{{3, 8, 4}, {1, 3, 2}};
  const bsolid::BSplineSolid s = bsolid::fit_solid(CvsfArchetype{}, shape);
  // closed() decides the closed directions of the solid.
  EXPECT_FALSE(s.closed(0));
  EXPECT_TRUE(s.closed(1));
  EXPECT_FALSE(s.closed(2));
  expect_interpolates_uniform_samples(s, shape);
}

TEST(Cvsf, GridArchetypeUsesSampleGrid) {
  int grid_calls = 0, point_calls = 0;
  const GridCvsfArchetype f{&grid_calls, &point_calls};
  const bsolid::SolidShape shape{{3, 8, 4}, {1, 3, 2}};
  const bsolid::BSplineSolid s = bsolid::fit_solid(f, shape);
  // Once for the samples, once more per closed direction (the seam check samples its two faces).
  int closed = 0;
  for (bool c : f.closed()) closed += c;
  EXPECT_EQ(grid_calls, 1 + closed);
  EXPECT_EQ(point_calls, 0);
  expect_interpolates_uniform_samples(s, shape);
  // And the grid path gives the same solid as the pointwise one (same samples, same solve).
  const bsolid::BSplineSolid r = bsolid::fit_solid(CvsfArchetype{}, shape);
  ASSERT_EQ(r.control_points().size(), s.control_points().size());
  for (std::size_t i = 0; i < r.control_points().size(); ++i)
    EXPECT_EQ(r.control_points()[i], s.control_points()[i]);
}

}  // namespace
