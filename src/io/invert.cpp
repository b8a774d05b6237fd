// The Ceres adapter of io/invert.hpp.
#include <bsolid/io/invert.hpp>

#include <ceres/ceres.h>

#include <cmath>

namespace bsolid::io {

namespace {

// r = x(u, v, w) - target, dr/d(u, v, w) = [x_u x_v x_w]; the solid wraps closed directions itself.
class InversionCost final : public ceres::SizedCostFunction<3, 3> {
 public:
  InversionCost(const BSplineSolid& solid, const Point& target) : solid_(solid), target_(target) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* u = parameters[0];
    const SolidDerivatives D = solid_.derivatives(u[0], u[1], u[2]);
    for (int k = 0; k < 3; ++k) residuals[k] = D.x[k] - target_[k];
    if (jacobians && jacobians[0])
      for (int k = 0; k < 3; ++k) {  // row-major 3 x 3
        jacobians[0][3 * k + 0] = D.xu[k];
        jacobians[0][3 * k + 1] = D.xv[k];
        jacobians[0][3 * k + 2] = D.xw[k];
      }
    return true;
  }

 private:
  const BSplineSolid& solid_;
  Point target_;
};

MaterialPoint solve_from(const BSplineSolid& solid, const Point& target,
                         const MaterialCoords& start, int max_iterations) {
  double u[3] = {start.u, start.v, start.w};
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddResidualBlock(new InversionCost(solid, target), nullptr, u);
  for (int d = 0; d < 3; ++d)
    if (!solid.closed(d)) {
      problem.SetParameterLowerBound(u, d, solid.knots(d).lower());
      problem.SetParameterUpperBound(u, d, solid.knots(d).upper());
    }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  // Outside points are a non-zero-residual problem, where Gauss-Newton converges only linearly.
  so.max_num_iterations = 4 * max_iterations;
  so.function_tolerance = 1e-16;
  so.gradient_tolerance = 1e-20;
  so.parameter_tolerance = 1e-16;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;  // invert_points_ceres runs points in parallel
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  MaterialPoint m;
  for (int d = 0; d < 3; ++d) m.material[d] = solid.to_domain(d, u[d]);
  m.residual = glm::length(solid.evaluate(m.material.u, m.material.v, m.material.w) - target);
  m.iterations = static_cast<int>(summary.iterations.size());
  return m;
}

}  // namespace

MaterialPoint invert_point_ceres(const BSplineSolid& solid, const InversionGrid& grid,
                                 const Point& x, const InversionOptions& options) {
  // The core solver's starts, round by round while the point is not found inside.
  return invert_point_using(solid, grid, x, options, [&](const MaterialCoords& start) {
    return solve_from(solid, x, start, options.max_iterations);
  });
}

std::vector<MaterialPoint> invert_points_ceres(const BSplineSolid& solid,
                                               std::span<const Point> points,
                                               const InversionOptions& options) {
  const InversionGrid grid(solid, options.samples_per_span);
  std::vector<MaterialPoint> out(points.size());
  bsolid::detail::parallel_for(static_cast<std::ptrdiff_t>(points.size()), 64,
                               [&](std::ptrdiff_t b, std::ptrdiff_t e) {
                                 for (std::ptrdiff_t i = b; i < e; ++i)
                                   out[i] = invert_point_ceres(solid, grid, points[i], options);
                               });
  return out;
}

}  // namespace bsolid::io
