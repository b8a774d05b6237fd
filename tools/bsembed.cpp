// bsembed: embeds a model (a solid's control points, a mesh, fibres) in an enveloping solid by the
// material coordinates of its points (Sect. 7, nesting as free-form deformation); bsdeform
// re-evaluates them when the envelope changes.
#include "common.hpp"

#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/nested.hpp>
#include <bsolid/io/solid_file.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace {

using namespace bsolid;

// The nested file but for the embedding: the model's points and the envelope's shape.
io::NestedFile nested_file(const std::string& inner, const std::string& outer,
                           const io::SolidFile& env) {
  io::NestedFile f;
  f.inner = io::read_embeddable(inner);
  f.units = env.units;
  f.outer_source = std::filesystem::path(outer).filename().string();
  for (int d = 0; d < 3; ++d) {
    f.outer_degree[d] = env.solid.degree(d);
    f.outer_control[d] = env.solid.distinct(d);
    f.outer_periodic[d] = env.solid.closed(d);
  }
  return f;
}

// A file written in single precision (bsfit's .obj) is ~1e-6 off the solid it came from: the
// default tolerance (1e-9 of the size) would call its boundary points outside.
InversionOptions inversion_options(double tolerance, const io::NestedFile& f,
                                   const BSplineSolid& envelope) {
  InversionOptions opt;
  opt.tolerance = tolerance;
  if (tolerance == 0 && f.inner.precision > 1e-9 * envelope.model_size())
    opt.tolerance = f.inner.precision;
  return opt;
}

// Every point's distance and material coordinates are finite numbers, or nothing is written:
// the nested file holds no NaN or infinity (as for the envelope's size, in main).
void check_measured(const io::NestedFile& f, const std::string& inner, const std::string& outer) {
  for (std::size_t i = 0; i < f.embedding.residual.size(); ++i) {
    const MaterialCoords& m = f.embedding.material[i];
    if (std::isfinite(f.embedding.residual[i]) && std::isfinite(m.u) && std::isfinite(m.v) &&
        std::isfinite(m.w))
      continue;
    const Point& p = f.inner.points[i];
    char at[96];
    std::snprintf(at, sizeof at, "%g %g %g", p.x, p.y, p.z);
    throw DataError(inner, "",
                    "point " + std::to_string(i) + " (" + at +
                        ") cannot be measured against the envelope " + outer +
                        ": its distance is not a finite number (the coordinates are too large "
                        "for a double); nothing written");
  }
}

void check_inside(const io::NestedFile& f, const std::string& inner, const std::string& outer,
                  bool allow_outside) {
  const std::size_t out = f.embedding.outside.size();
  if (out > 0 && !allow_outside)
    throw DataError(inner, "",
                    std::to_string(out) + " of " + std::to_string(f.inner.points.size()) +
                        " points lie outside the envelope " + outer + " (the farthest " +
                        std::to_string(f.embedding.max_residual) + " " + f.units + " away, point " +
                        std::to_string(f.embedding.outside[0]) +
                        " first); --allow-outside embeds them at their nearest boundary point");
}

void print_summary(const io::NestedFile& f, const std::string& inner, const std::string& outer,
                   const std::string& output, std::chrono::steady_clock::time_point start) {
  const char* kinds[] = {"solid", "mesh", "fibres"};
  std::printf("model       %s (%s, %zu points)\n", inner.c_str(),
              kinds[static_cast<int>(f.inner.kind)], f.inner.points.size());
  std::printf("envelope    %s, control %d x %d x %d\n", outer.c_str(), f.outer_control[0],
              f.outer_control[1], f.outer_control[2]);
  std::printf("residual    max %.3g %s (tolerance %.3g)\n", f.embedding.max_residual,
              f.units.c_str(), f.embedding.tolerance);
  if (const std::size_t out = f.embedding.outside.size(); out > 0)
    std::printf(
        "note        %zu points outside the envelope, embedded at their nearest boundary "
        "point (they will not follow it exactly)\n",
        out);
  std::printf("wrote       %s\n", output.c_str());
  std::printf("time        %.3f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bsembed: embeds a solid (its control points), a mesh or fibres in an enveloping solid,\n"
      "storing the material coordinates (u, v, w) of each point in it (a nested file).\n"
      "Example: bsembed inner.json --in outer.json -o nested.json"};
  std::string inner, outer, output;
  double tolerance = 0;
  bool allow_outside = false, quiet = false;
  app.add_option("model", inner,
                 "the model: a solid file (.json), a mesh (.obj .off .ply .stl .vtp) or fibres "
                 "(.vtp or .obj polylines, as bsfibres writes)")
      ->required()
      ->check(CLI::ExistingPath);
  app.add_option("--in,--outer", outer,
                 "the enveloping solid file (.json, one region); --outer as in bsdeform")
      ->required()
      ->check(CLI::ExistingPath);
  app.add_option("-o,--output", output, "the nested file (.json)")->required();
  app.add_option("--tolerance", tolerance,
                 "a point is inside when it is this close to the envelope, in its units "
                 "(default 1e-9 of the envelope's size, or two float ulps for a single-precision "
                 "input such as bsfit's .obj)")
      ->check(tools::check_positive);
  app.add_flag("--allow-outside", allow_outside,
               "embed points outside the envelope at their nearest boundary point (a note), "
               "instead of refusing");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.set_version_flag("--version", std::string("bsembed ") + BSOLID_VERSION);
  if (const auto code = tools::parse_command_line(app, argc, argv, "bsembed")) return *code;

  return tools::run_tool("bsembed", [&] {
    const auto start = std::chrono::steady_clock::now();
    if (std::filesystem::path(output).extension() != ".json")
      throw std::invalid_argument(output + ": the nested file is JSON: name it .json");
    io::check_writable(output);
    const io::SolidFile env = io::read_solid_file(outer);
    io::NestedFile f = nested_file(inner, outer, env);
    // The nested file holds no NaN or infinity (JSON has none: the writer would put null), so a
    // distance that overflows a double is refused, not written.
    if (!std::isfinite(env.solid.model_size()))
      throw DataError(outer, "",
                      "the envelope's size is not a finite number (its control points lie too far "
                      "apart for a double to measure): nothing can be embedded in it");
    tools::progress("bsembed: inverting " + std::to_string(f.inner.points.size()) + " points");
    f.embedding =
        embed_points(env.solid, f.inner.points, inversion_options(tolerance, f, env.solid));
    tools::progress_done();
    check_measured(f, inner, outer);
    check_inside(f, inner, outer, allow_outside);
    io::write_nested(output, f);
    if (quiet) return 0;
    print_summary(f, inner, outer, output, start);
    return 0;
  });
}
