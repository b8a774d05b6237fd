// bsfit: fit a B-spline solid to an input file and write it in one or more formats.
#include "common.hpp"

#include <bsolid/io/fit_input.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/measures.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>

namespace {

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace bsolid;
  CLI::App app{"bsfit: fit a B-spline solid (Ng-Thow-Hing & Fiume 2002) to muscle data.\n"
               "The input's \"type\" picks the plug-in (" + join(io::input_types(), ", ") +
               "); each output's extension picks its format (" + join(io::output_extensions(), " ") +
               ").\nExample: bsfit data/soleus-contours.json -o soleus.vtu -o soleus.json"};
  std::string input;
  std::vector<std::string> outputs;
  std::string control, degree, resolution;
  bool at_maxima = false, quiet = false;
  double smoothing = -1;
  app.add_option("input", input, "input file (JSON with a \"type\")")->required()->check(CLI::ExistingFile);
  app.add_option("-o,--output", outputs, "output file; repeat for several")->required();
  app.add_option("--control", control, "distinct control points per direction nu,nv,nw");
  app.add_option("--degree", degree, "degree per direction pu,pv,pw");
  app.add_option("--resolution", resolution,
                 "mesh samples per direction for .vtu/.vtp/.obj (default: 4 per knot span)");
  app.add_option("--smoothing", smoothing,
                 "contours: smoothing of the profile curves along w, 0 = interpolate (see docs)");
  app.add_flag("--sample-at-maxima", at_maxima,
               "sample the CVSF at the basis maxima u_max instead of a uniform grid");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.set_version_flag("--version", std::string("bsfit ") + BSOLID_VERSION);
  CLI11_PARSE(app, argc, argv);

  return tools::run_tool("bsfit", [&] {
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::filesystem::path> paths(outputs.begin(), outputs.end());
    io::check_output_paths(paths);  // before any work: a bad output path costs nothing
    io::FitOptions options;
    if (!control.empty()) options.control = tools::parse_triple(control, "--control");
    if (!degree.empty()) options.degree = tools::parse_triple(degree, "--degree");
    if (smoothing >= 0) options.settings["smoothing"] = smoothing;
    options.sampling = at_maxima ? CvsfSampling::AtMaxima : CvsfSampling::Uniform;
    io::OutputOptions out_options;
    if (!resolution.empty()) out_options.resolution = tools::parse_triple(resolution, "--resolution");

    tools::progress("bsfit: fitting " + input);
    const io::FitResult fit = io::fit_input_file(input, options);
    const BSplineSolid& s = fit.solid;
    out_options.units = fit.report.units;
    out_options.name = fit.report.name;
    out_options.source = std::filesystem::path(input).filename().string();
    tools::progress("bsfit: measuring");
    const double V = volume(s);
    const JacobianRange J = jacobian_range(s);
    tools::progress("bsfit: writing " + std::to_string(paths.size()) + " output(s)");
    io::write_outputs(paths, s, out_options);
    tools::progress_done();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (quiet) return 0;
    const auto& r = fit.report;
    const char* u = r.units.c_str();
    std::printf("input       %s (%s%s%s)\n", r.input.c_str(), r.type.c_str(),
                r.name.empty() ? "" : ", ", r.name.c_str());
    for (const auto& note : r.notes) std::printf("note        %s\n", note.c_str());
    std::printf("control     %d x %d x %d distinct (u, v, w)%s\n", s.distinct(0), s.distinct(1),
                s.distinct(2), s.closed(1) ? ", v closed" : "");
    std::printf("degree      %d, %d, %d\n", s.degree(0), s.degree(1), s.degree(2));
    std::printf("volume      %.6g %s^3\n", std::abs(V), u);
    std::printf("det J       %.4g .. %.4g %s^3%s\n", J.min, J.max, u,
                J.min > 0 ? " (no fold)" : "  WARNING: folded (det J <= 0 inside)");
    if (r.data_distance_max)
      std::printf("fidelity    %s: max %.4g %s, RMS %.4g %s\n", r.data_distance_what.c_str(),
                  *r.data_distance_max, u, *r.data_distance_rms, u);
    for (const auto& p : paths) std::printf("wrote       %s\n", p.string().c_str());
    std::printf("time        %.3f s\n", seconds);
    return 0;
  });
}
