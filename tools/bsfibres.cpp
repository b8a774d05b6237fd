// bsfibres: fibres of a solid as streamlines (Sect. 5.2, Fig. 7): w-isoparametric curves through
// Sobol, random or grid seeds, written as polylines with their length, pennation and region.
#include "common.hpp"

#include <bsolid/architecture.hpp>
#include <bsolid/io/fibre_output.hpp>
#include <bsolid/io/solid_file.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

namespace {

using namespace bsolid;

// The mean evenness of `sets` seed sets of uniform random points, the reference the chosen seeds
// are compared with (seeds 1..sets, so the reference is the same on every run).
SeedEvenness random_reference(std::size_t n, int sets) {
  SeedEvenness mean;
  mean.count = n;
  mean.centred_discrepancy = 0;
  for (int s = 1; s <= sets; ++s) {
    const SeedEvenness e = seed_evenness(random_seeds(n, static_cast<std::uint64_t>(s)));
    mean.nearest_neighbour_ratio += e.nearest_neighbour_ratio / sets;
    mean.min_distance_ratio += e.min_distance_ratio / sets;
    mean.centred_discrepancy += e.centred_discrepancy / sets;
  }
  return mean;
}

// Evenness of each region's seeds in its (u, v) square, against the mean of 16 sets of random
// seeds of the same size (the paper's comparison, Fig. 7).
void print_evenness(const MuscleFibres& m, const io::SolidsFile& f) {
  for (std::size_t r = 0; r < m.regions.size(); ++r) {
    const SeedEvenness& e = m.regions[r].evenness;
    std::string label = f.regions[r].name.empty() ? "" : f.regions[r].name + ": ";
    if (e.count == 0) {  // -n shared out by volume left this region none: nothing to measure
      std::printf("evenness    %sno seeds\n", label.c_str());
      continue;
    }
    std::printf(
        "evenness    %s%zu seeds: mean nearest-neighbour distance %.3f of the hexagonal "
        "ideal (smallest %.3f)",
        label.c_str(), e.count, e.nearest_neighbour_ratio, e.min_distance_ratio);
    if (e.centred_discrepancy >= 0)
      std::printf(", centred L2 discrepancy %.4g", e.centred_discrepancy);
    if (e.count >= 2 && e.count <= 5000) {
      const SeedEvenness ref = random_reference(e.count, 16);
      std::printf("; random seeds: %.3f (smallest %.3f), %.4g", ref.nearest_neighbour_ratio,
                  ref.min_distance_ratio, ref.centred_discrepancy);
    }
    std::printf("\n");
  }
}

// The summary: the solid, the fibres and their seeds' evenness, the line of action, and each
// region's lengths and pennation.
void print_summary(const std::string& input, const io::SolidsFile& f, const MuscleFibres& m,
                   const std::vector<Architecture>& a, const std::string& seeds, std::size_t n,
                   int samples) {
  const double deg = 180 / std::numbers::pi;
  const char* u = f.units.c_str();
  std::printf("solid       %s%s%s\n", input.c_str(), f.name.empty() ? "" : " ", f.name.c_str());
  std::printf("fibres      %zu, %s seeds%s, %d points each\n", a.back().fibres, seeds.c_str(),
              seeds == "grid" && a.back().fibres != n ? " (whole grids: at least -n)" : "",
              samples);
  print_evenness(m, f);
  const Vector& l = m.line_of_action;
  const char* from = m.principal_axis ? "principal long axis" : "given";
  if (f.separate_muscles)
    for (std::size_t r = 0; r < f.regions.size(); ++r) {
      const Vector& lr = m.region_line_of_action[r];
      std::printf("axis        %s: line of action %.4g %.4g %.4g (%s; a muscle of its own)\n",
                  f.regions[r].name.c_str(), lr.x, lr.y, lr.z, from);
    }
  else
    std::printf("axis        line of action %.4g %.4g %.4g (%s)\n", l.x, l.y, l.z, from);
  const auto show = [&](const Architecture& x, const std::string& label) {
    // A region -n shared out by volume gave no fibre has no statistics (they would be NaN).
    if (x.fibres == 0) {
      std::printf("length      %sno fibres (its share of -n %zu by volume rounds to none)\n",
                  label.c_str(), n);
      return;
    }
    std::printf("length      %smean %.5g %s, sd %.3g, %.5g .. %.5g\n", label.c_str(), x.length.mean,
                u, x.length.sd, x.length.min, x.length.max);
    std::printf("pennation   %smean %.4g deg (origin %.4g, insertion %.4g), sd %.3g\n",
                label.c_str(), x.pennation.mean * deg, x.pennation_start.mean * deg,
                x.pennation_end.mean * deg, x.pennation.sd * deg);
  };
  if (!f.separate_muscles) show(a.back(), f.regions.size() > 1 ? "all: " : "");
  if (f.regions.size() > 1)
    for (std::size_t r = 0; r < f.regions.size(); ++r) show(a[r], f.regions[r].name + ": ");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bsfibres: fibres of a B-spline solid as streamlines of its fibre direction dx/dw\n"
      "(w-isoparametric curves) through seeds in (u, v), written as polylines with\n"
      "Length, PennationAngle, AttachmentAngle, Region and Seed per fibre.\n"
      "Example: bsfibres soleus.json -n 500 --seeds sobol -o fibres.vtp"};
  std::string input, seeds = "sobol", line;
  std::vector<std::string> outputs;
  std::size_t n = 500;
  std::uint64_t seed = 0;
  int samples = 64;
  bool quiet = false;
  app.add_option("solid", input, "solid file (.json, format \"bsolid\", one region or several)")
      ->required()
      ->check(CLI::ExistingPath);
  app.add_option("-o,--output", outputs,
                 "output .vtp, .obj (polylines) or .bezier.vtu (exact Bezier curves); repeat -o "
                 "for several")
      ->required()
      ->allow_extra_args(false);
  app.add_option("-n,--fibres", n, "fibres in the whole muscle, shared out by volume (default 500)")
      ->check(CLI::Range(std::size_t(1), std::size_t(10000000)));
  app.add_option("--seeds", seeds, "sobol (default), random or grid")
      ->check(CLI::IsMember({"sobol", "random", "grid"}));
  app.add_option("--seed", seed,
                 "random: the generator's seed (default 0); sobol: a digital shift from it (0: "
                 "the plain sequence); grid: unused")
      ->check(tools::check_whole_non_negative);
  app.add_option("--samples", samples, "points per fibre, evenly along its length (default 64)")
      ->check(CLI::Range(2, 100000));
  app.add_option("--line-of-action", line,
                 "direction X,Y,Z for the pennation angle (default: the principal long axis)");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.set_version_flag("--version", std::string("bsfibres ") + BSOLID_VERSION);
  if (const auto code = tools::parse_command_line(app, argc, argv, "bsfibres")) return *code;

  return tools::run_tool("bsfibres", [&] {
    const auto start = std::chrono::steady_clock::now();
    const std::vector<std::filesystem::path> paths(outputs.begin(), outputs.end());
    io::check_fibre_output_paths(paths);
    const io::SolidsFile f = io::read_solids(input);
    io::require_volume(f, input, "tracing fibres");
    FibreSampling fs;
    fs.count = n;
    fs.seeds = seeds == "sobol"    ? SeedKind::Sobol
               : seeds == "random" ? SeedKind::Random
                                   : SeedKind::Grid;
    fs.seed = seed;
    fs.samples = samples;
    if (!line.empty()) fs.line_of_action = tools::parse_direction(line);
    fs.separate_muscles = f.separate_muscles;
    std::vector<const BSplineSolid*> solids;
    for (const auto& r : f.regions) solids.push_back(&r.solid);
    tools::progress("bsfibres: tracing");
    const MuscleFibres m = sample_muscle_fibres(solids, fs);
    const std::vector<Architecture> a = architectures(m);
    const double traced =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    io::FibreOutputOptions oo;
    oo.units = f.units;
    oo.name = f.name;
    oo.source = std::filesystem::path(input).filename().string();
    oo.seeds = seeds;
    for (const auto& r : f.regions) oo.region_names.push_back(r.name);
    tools::progress("bsfibres: writing");
    io::write_fibre_outputs(paths, m, oo);
    tools::progress_done();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (quiet) return 0;

    print_summary(input, f, m, a, seeds, n, samples);
    for (const auto& p : paths) std::printf("wrote       %s\n", p.string().c_str());
    std::printf("time        %.3f s (tracing and measuring %.3f s)\n", seconds, traced);
    return 0;
  });
}
