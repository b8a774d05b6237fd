// bsdeform: re-evaluates a model embedded by bsembed in a changed enveloping solid (Sect. 7).
#include "common.hpp"
#include "fold_report.hpp"

#include <bsolid/io/nested.hpp>
#include <bsolid/io/solid_file.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  CLI::App app{
      "bsdeform: re-evaluates a nested model (bsembed) in a changed enveloping solid:\n"
      "each embedded point goes to x'(u, v, w) of the new envelope.\n"
      "Example: bsdeform nested.json --outer bent.json -o inner-bent.json -o inner-bent.vtu"};
  std::string nested, outer;
  std::vector<std::string> outputs;
  bool quiet = false;
  app.add_option("nested", nested, "the nested file bsembed wrote")
      ->required()
      ->check(CLI::ExistingPath);
  app.add_option("--outer", outer,
                 "the changed envelope (.json): the same lattice shape, moved control points")
      ->required()
      ->check(CLI::ExistingPath);
  app.add_option("-o,--output", outputs,
                 "outputs: a solid to " +
                     bsolid::tools::join(
                         bsolid::io::deformed_extensions(bsolid::io::EmbeddedKind::Solid), " ") +
                     "; a mesh or fibres to " +
                     bsolid::tools::join(
                         bsolid::io::deformed_extensions(bsolid::io::EmbeddedKind::Mesh), " "))
      ->required()
      ->allow_extra_args(false);
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.set_version_flag("--version", std::string("bsdeform ") + BSOLID_VERSION);
  if (const auto code = bsolid::tools::parse_command_line(app, argc, argv, "bsdeform"))
    return *code;

  return bsolid::tools::run_tool("bsdeform", [&] {
    using namespace bsolid;
    const auto start = std::chrono::steady_clock::now();
    const io::NestedFile f = io::read_nested(nested);
    const io::SolidFile env = io::read_solid_file(outer);
    io::check_outer(f, env.solid, outer);
    const std::vector<std::filesystem::path> paths(outputs.begin(), outputs.end());
    io::write_deformed(paths, f, env.solid);
    if (quiet) return 0;
    std::printf("model       %s (%zu points, from %s)\n", nested.c_str(), f.inner.points.size(),
                f.inner.source.c_str());
    // A folded envelope maps its nested models non-injectively: the certificate says whether it
    // can.
    std::printf("envelope    %s\n            %s\n", outer.c_str(),
                tools::fold_line(certify_jacobian(env.solid), env.units).c_str());
    if (!f.embedding.outside.empty())
      std::printf(
          "note        %zu points were outside the original envelope (embedded at their "
          "nearest boundary point)\n",
          f.embedding.outside.size());
    for (const auto& p : paths) std::printf("wrote       %s\n", p.string().c_str());
    std::printf("time        %.3f s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return 0;
  });
}
