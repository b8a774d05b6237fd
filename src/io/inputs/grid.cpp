// The "grid" input (docs/formats/grid.md): spatial points for Eq. 2 directly, one per distinct
// control point, u fastest; the solid interpolates point (i, j, k) at u_max.
#include "io/plugins.hpp"

#include <bsolid/io/limits.hpp>

namespace bsolid::io::detail {

FitResult fit_grid_input(const Node& root, const FitOptions& options) {
  FitSpec spec;
  spec.degrees = root["degree"].fixed<3>([](Node n) {
    const int p = n.integer();
    if (p < 1 || p > kMaxDegree)
      n.fail("degree must be between 1 and " + std::to_string(kMaxDegree));
    return p;
  });
  spec.closed = root.has("periodic") ? root["periodic"].fixed<3>([](Node n) { return n.boolean(); })
                                     : Axes3{false, false, false};
  spec.counts = root["counts"].fixed<3>([](Node n) {
    const int c = n.integer();
    if (c < 2) n.fail("a count must be at least 2");
    return c;
  });
  if (options.control && *options.control != spec.counts)  // usage, not data: an OptionError
    throw OptionError(root.file, "/counts",
                      "a grid input fixes its control counts; " + options.option_name("control") +
                          " does not apply");
  if (options.degree) spec.degrees = *options.degree;
  for (int d = 0; d < 3; ++d)
    if (spec.counts[d] < spec.degrees[d] + 1)
      root["counts"][d].fail(std::string("direction ") + direction_name(d) + ": " +
                             std::to_string(spec.counts[d]) + " points cannot carry degree " +
                             std::to_string(spec.degrees[d]) + " (need at least degree + 1)");
  const Node pts = root["points"];
  // Saturating: 3 counts near 2^31 wrap a 64-bit product round to a small number otherwise.
  const std::uint64_t expected =
      saturating_product({spec.counts[0], spec.counts[1], spec.counts[2]});
  check_limit(kControlPointLimit, expected, root.file, root["counts"].path);
  pts.array();
  if (pts.size() != expected)
    pts.fail("expected " + std::to_string(spec.counts[0]) + " x " + std::to_string(spec.counts[1]) +
             " x " + std::to_string(spec.counts[2]) + " = " + std::to_string(expected) +
             " points, got " + std::to_string(pts.size()));
  std::vector<Point> x = pts.points();
  const TensorFit fit(spec);
  FitResult r{fit.solve(x), {}};
  r.untangle_policy.why_not = "a grid's points are interpolated at u_max: they are the data";
  r.report.data_distance_what = "grid points to the solid at u_max";
  // The fit interpolates: say how exactly, measured, not assumed.
  double worst = 0, sum2 = 0;
  std::size_t n = 0;
  for (int k = 0; k < spec.counts[2]; ++k)
    for (int j = 0; j < spec.counts[1]; ++j)
      for (int i = 0; i < spec.counts[0]; ++i, ++n) {
        const double e = glm::length(
            r.solid.evaluate(fit.parameters(0)[i], fit.parameters(1)[j], fit.parameters(2)[k]) -
            x[n]);
        worst = std::max(worst, e);
        sum2 += e * e;
      }
  r.report.data_distance_max = worst;
  r.report.data_distance_rms = std::sqrt(sum2 / static_cast<double>(n));
  return r;
}

}  // namespace bsolid::io::detail
