// bssim: contraction of a B-spline solid muscle (Sect. 5 and its reference [5]): Hill-type fibres
// along w on a viscoelastic control lattice, tendon-held ends, the exact volume kept by a penalty.
#include "common.hpp"
#include "fold_report.hpp"

#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/simulation.hpp>
#include <bsolid/io/solid_file.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

namespace {

using namespace bsolid;

// The contraction run frame by frame as write_simulation asks for the frames, so that only the
// current state is held: every step sampled for the CSV, every frame's lattice certified.
struct Run {
  Run(const io::SolidFile& f, const io::SimulationInput& in)
      : in(in),
        units(f.units),
        c(f.solid, in.setup),
        steps(in.steps()),
        every(in.steps_per_frame()) {
    sample();
    L0 = c.length();
    Lmin = L0;
  }

  void sample() {
    samples.push_back({c.time(), c.mean_activation(), c.length(), c.tendon_force(), c.fibre_force(),
                       c.volume_now()});
  }

  const Contraction& advance_to(std::size_t k) {
    for (const long target = std::min(steps, static_cast<long>(k) * every); done < target;) {
      c.step(in.dt);
      ++done;
      sample();
      worst = std::max(worst, std::abs(samples.back().volume / c.rest_volume() - 1));
      Lmin = std::min(Lmin, samples.back().length);
      if (!std::isfinite(samples.back().length))
        throw Error("the simulation diverged at t = " + std::to_string(c.time()) +
                    " s (try a smaller dt or a stiffer material)");
      if (done % 10 == 0)
        tools::progress("bssim: t = " + std::to_string(c.time()) + " s of " +
                        std::to_string(in.duration));
    }
    // Certified once: the frame's .vtu takes this certificate (write_simulation's last argument).
    frame_certificate = std::make_shared<const FoldCertificate>(certify_jacobian(c.solid()));
    const FoldCertificate& fc = *frame_certificate;
    if (fc.folded() && first_fold.empty())
      first_fold = "frame " + std::to_string(k) + " (t = " + std::to_string(c.time()) +
                   " s): " + tools::fold_line(fc, units);
    folded_frames += fc.folded();
    unproven_frames += !fc.fold_free() && !fc.folded();
    return c;
  }

  const io::SimulationInput& in;
  const std::string& units;
  Contraction c;
  std::vector<io::SimulationSample> samples;
  const long steps, every;
  long done = 0;
  double worst = 0, L0 = 0, Lmin = 0;
  // Every frame's fold certificate: a contraction that folds the lattice is reported, not hidden.
  std::size_t folded_frames = 0, unproven_frames = 0;
  std::string first_fold;
  std::shared_ptr<const FoldCertificate> frame_certificate;  // the current frame's
};

void print_summary(const Run& r, const std::string& solid, const std::string& sim,
                   const std::string& pvd, const std::filesystem::path& table, std::size_t frames,
                   std::chrono::steady_clock::time_point start) {
  const Contraction& c = r.c;
  const io::SimulationSample& end = r.samples.back();
  const char* u = r.units.c_str();
  std::printf("solid       %s, control %d x %d x %d\n", solid.c_str(), c.lattice()[0],
              c.lattice()[1], c.lattice()[2]);
  std::printf("simulation  %s: %ld steps of %g s, %s\n", sim.c_str(), r.steps, r.in.dt,
              r.in.setup.ends == EndCondition::Free ? "free insertion" : "isometric");
  std::printf("force       maximum isometric %.4g N; at the end tendon %.4g N, fibres %.4g N\n",
              c.max_isometric_force(), end.tendon_force, end.fibre_force);
  std::printf("length      %.5g -> %.5g %s (shortest %.5g)\n", r.L0, end.length, u, r.Lmin);
  std::printf("volume      %.6g %s^3, largest change %.3g%%\n", std::abs(c.rest_volume()), u,
              100 * r.worst);
  if (r.folded_frames)
    std::printf("det J       WARNING: %zu of %zu frames fold (proven); the first, %s\n",
                r.folded_frames, frames, r.first_fold.c_str());
  else if (r.unproven_frames)
    std::printf("det J       WARNING: no frame folds, but %zu of %zu are not proven fold-free\n",
                r.unproven_frames, frames);
  else
    std::printf("det J       every frame fold-free (proven)\n");
  std::printf("wrote       %s (%zu frames), %s\n", pvd.c_str(), frames, table.string().c_str());
  std::printf("time        %.3f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bssim: contraction of a solid muscle: Hill-type fibres (Thelen 2003) along w on its\n"
      "control lattice, tendons at w = 0 and w = 1, the exact volume kept. Writes a .pvd time\n"
      "series of .vtu frames (Activation, FibreStretch, FibreForce) and a CSV.\n"
      "Example: bssim muscle.json --sim twitch.json -o run.pvd"};
  std::string solid, sim, pvd, csv;
  bool quiet = false;
  app.add_option("solid", solid, "the solid file (.json, one region)")
      ->required()
      ->check(CLI::ExistingPath);
  app.add_option("--sim", sim, "the simulation file (docs/formats/simulation.md)")
      ->required()
      ->check(CLI::ExistingPath);
  app.add_option("-o,--output", pvd, "the .pvd; frames go beside it as STEM_NNNN.vtu")->required();
  app.add_option("--csv", csv, "the CSV (default: the .pvd's name with .csv)")
      ->check(tools::check_path);
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.set_version_flag("--version", std::string("bssim ") + BSOLID_VERSION);
  if (const auto code = tools::parse_command_line(app, argc, argv, "bssim")) return *code;

  return tools::run_tool("bssim", [&] {
    const auto start = std::chrono::steady_clock::now();
    const std::filesystem::path out(pvd);
    const std::filesystem::path table = csv.empty()
                                            ? std::filesystem::path(out).replace_extension(".csv")
                                            : std::filesystem::path(csv);
    io::check_writable(out);
    io::check_writable(table);
    const io::SolidFile f = io::read_solid_file(solid);
    io::require_volume(f, solid, "a contraction");
    io::SimulationInput in = io::read_simulation(sim, f.units);
    io::apply_region(in, f.solid);
    io::check_simulation_cost(in, f.solid);
    Run r(f, in);
    const std::size_t frames = in.frames();
    io::write_simulation(
        out, table, frames, [&](std::size_t k) -> const Contraction& { return r.advance_to(k); },
        r.samples, f.units, f.name, [&](std::size_t) { return r.frame_certificate; });
    tools::progress_done();
    if (quiet) return 0;
    print_summary(r, solid, sim, pvd, table, frames, start);
    return 0;
  });
}
