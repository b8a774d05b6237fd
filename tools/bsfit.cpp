// bsfit: fit a B-spline solid to an input file and write it in one or more formats.
#include "common.hpp"
#include "fold_report.hpp"
#include "osim_options.hpp"

#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/fit_input.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/measures.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

namespace {

using bsolid::tools::join;

// The output formats, one line each, from the library's table (after the options in --help).
std::string output_formats_footer() {
  std::string text = "Output formats (-o), by extension:";
  for (const auto& f : bsolid::io::output_formats()) {
    std::string name = join(f.extensions, " ");
    name.resize(std::max<std::size_t>(name.size(), 12), ' ');
    text += "\n  " + name + " " + f.description;
  }
  return text;
}

// The extensions --resolution applies to, from the table (".vtu/.vtp/.obj").
std::string sampled_extensions() {
  std::vector<std::string> sampled;
  for (const auto& f : bsolid::io::output_formats())
    if (f.sampled) sampled.insert(sampled.end(), f.extensions.begin(), f.extensions.end());
  return join(sampled, "/");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace bsolid;
  CLI::App app{
      "bsfit: fit a B-spline solid (Ng-Thow-Hing & Fiume 2002) to muscle data.\n"
      "A JSON input's \"type\" picks the plug-in (" +
      join(io::input_types(), ", ") + "); label volumes (" + join(io::volume_extensions(), " ") +
      ") and surface meshes (" + join(io::mesh_extensions(), " ") +
      ") are sliced into contours. Each output's extension picks its format (" +
      join(io::output_extensions(), " ") +
      ").\nExamples: bsfit data/soleus-contours.json -o soleus.vtu -o soleus.json\n"
      "          bsfit leg.nrrd --label 1 -o ta.vtu --save-contours ta-contours.json"};
  std::string input;
  std::vector<std::string> outputs;
  std::string control, degree, resolution;
  bool at_maxima = false, quiet = false, no_untangle = false;
  double smoothing = -1;
  std::vector<std::string> bones;
  double end_tolerance = -1;
  std::optional<long long> label;
  std::string slice_axis, axis, save_contours;
  std::optional<int> slices;
  std::optional<double> tolerance;
  std::string section_map = "auto";
  tools::OsimBonesOptions osim;
  std::string osim_path;
  bool as_json = false;
  app.add_option("input", input, "input file: JSON with a \"type\", a label volume or a mesh")
      ->required()
      ->check(CLI::ExistingFile);
  // -o takes one file, so `-o a.vtu input.json` still finds the input.
  app.add_option("-o,--output", outputs, "output file; repeat -o for several")
      ->required()
      ->allow_extra_args(false);
  app.add_option("--control", control, "distinct control points per direction nu,nv,nw");
  app.add_option("--degree", degree, "degree per direction pu,pv,pw");
  app.add_option(
      "--resolution", resolution,
      "mesh samples per direction for " + sampled_extensions() + " (default: 4 per knot span)");
  app.add_option("--smoothing", smoothing,
                 "contours: smoothing of the profile curves along w, 0 = interpolate (see docs)")
      ->check(bsolid::tools::check_non_negative);
  app.add_option("--bone", bones,
                 "profiles: a bone mesh (.obj .off .ply .stl .vtp) to snap origin and insertion "
                 "points to; repeat --bone for several")
      ->check(CLI::ExistingFile)
      ->allow_extra_args(false);
  osim.add(app,
           "profiles: an OpenSim model (.osim) whose bones (--bodies) are snapped to, posed in "
           "ground at its default coordinates or --coordinate");
  app.add_option("--path", osim_path,
                 "with --osim: the axial curve is this muscle's path (its active points at the "
                 "pose), in place of the file's")
      ->needs(osim.option);
  app.add_option("--end-tolerance", end_tolerance,
                 "profiles: how far the axial curve may start/end from the loops' centroids, in "
                 "loop radii (default 0.5)")
      ->check(bsolid::tools::check_non_negative);
  app.add_option("--label", label,
                 "label volumes: the label to fit (default: the only nonzero one)");
  app.add_option("--slice-axis", slice_axis,
                 "label volumes: image axis i, j or k to slice along (default: the one the label "
                 "spans longest in mm)")
      ->check(CLI::IsMember({"i", "j", "k"}));
  app.add_option("--axis", axis,
                 "surface meshes: long axis X,Y,Z to slice across (default: principal axis)");
  app.add_option("--slices", slices, "surface meshes: number of slicing planes (default 40)")
      ->check(CLI::Range(3, 100000));
  app.add_option("--tolerance", tolerance,
                 "contours, label volumes, meshes: RMS distance (input units, e.g. mm) allowed "
                 "between the contour points and the solid's boundary; the fewest control points "
                 "that meet it are chosen, or those where more stop improving the RMS (default: "
                 "half the in-plane pixel, a fifth of a mesh's mean edge, half the contours' "
                 "median edge)")
      ->check(bsolid::tools::check_positive);
  app.add_option("--section-map", section_map,
                 "contour stacks: how u runs across each slice: radial (the paper), mean-value "
                 "(one-to-one on any section) or auto (radial where a slice is star-shaped about "
                 "its centroid); default auto")
      ->check(CLI::IsMember({"radial", "mean-value", "auto"}));
  app.add_option("--save-contours", save_contours,
                 "write the contours fitted (e.g. those extracted from a volume or mesh) as a "
                 "contours JSON file");
  app.add_flag("--json", as_json, "print the summary as one JSON object instead of text");
  app.add_flag("--sample-at-maxima", at_maxima,
               "sample the CVSF at the basis maxima u_max instead of a uniform grid");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.add_flag("--no-untangle", no_untangle,
               "keep a fit whose fold certificate finds a fold as it is (by default control points "
               "move as little as possible until no fold is proven; the notes say how far)");
  app.footer(output_formats_footer());
  app.set_version_flag("--version", std::string("bsfit ") + BSOLID_VERSION);
  if (const auto code = tools::parse_command_line(app, argc, argv, "bsfit")) return *code;

  return tools::run_tool("bsfit", [&] {
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::filesystem::path> paths(outputs.begin(), outputs.end());
    io::check_output_paths(paths);  // before any work: a bad output path costs nothing
    if (!save_contours.empty()) io::check_writable(save_contours);
    io::FitOptions options;
    if (!control.empty()) options.control = tools::parse_triple(control, "--control");
    if (!degree.empty()) options.degree = tools::parse_triple(degree, "--degree");
    if (smoothing >= 0) options.settings["smoothing"] = smoothing;
    if (end_tolerance >= 0) options.settings["end_tolerance"] = end_tolerance;
    options.bones = bones;
    io::OsimCoordinates pose;
    if (const auto model = osim.read(pose)) {
      if (osim.bodies.empty() && osim_path.empty())
        throw Error("--osim needs --bodies A,B (bones to snap to) or --path MUSCLE, or both");
      options.bone_meshes_m =
          io::posed_bone_meshes(*model, tools::split_names(osim.bodies), pose, 1.0);
      if (!osim_path.empty()) {
        options.axial_m = io::path_points_in_ground(*model, osim_path, pose, 1.0);
        options.axial_what = "the path of " + osim_path + " in " +
                             std::filesystem::path(osim.model).filename().string() +
                             (pose.empty() ? " at its default pose" : " at the pose given");
      }
    }
    options.label = label;
    if (!slice_axis.empty()) options.slice_axis = slice_axis[0] - 'i';
    if (!axis.empty()) options.axis = tools::parse_direction(axis, "--axis");
    options.slices = slices;
    options.tolerance = tolerance;
    options.section_map = section_map == "radial"       ? SectionMapKind::Radial
                          : section_map == "mean-value" ? SectionMapKind::MeanValue
                                                        : SectionMapKind::Auto;
    options.sampling = at_maxima ? CvsfSampling::AtMaxima : CvsfSampling::Uniform;
    options.untangle = !no_untangle;
    io::OutputOptions out_options;
    if (!resolution.empty())
      out_options.resolution = tools::parse_triple(resolution, "--resolution");

    tools::progress("bsfit: fitting " + input);
    const io::FitResult fit = io::fit_input_file(input, options);
    const BSplineSolid& s = fit.solid;
    out_options.units = fit.report.units;
    out_options.name = fit.report.name;
    out_options.source = std::filesystem::path(input).filename().string();
    tools::progress("bsfit: measuring");
    std::vector<double> V;
    std::vector<FoldCertificate> J;
    for (const auto& r : fit.regions)
      V.push_back(std::abs(volume(r.solid))), J.push_back(certify_jacobian(r.solid));
    if (!save_contours.empty() && fit.contours.empty())
      throw Error("--save-contours: a \"" + fit.report.type +
                  "\" input has no contours (contours, label volumes and meshes do)");
    tools::progress("bsfit: writing " + std::to_string(paths.size()) + " output(s)");
    if (save_contours.empty()) {
      io::write_outputs(paths, fit.regions, out_options);
    } else {
      // The contours file joins the outputs' staged write: all of them or none.
      std::vector<std::filesystem::path> targets = paths;
      targets.push_back(save_contours);
      io::write_all_atomically(targets, [&](std::size_t i, const std::filesystem::path& tmp) {
        if (i < paths.size())
          io::write_output_to(tmp, paths[i], fit.regions, out_options);
        else
          io::write_contours_file(tmp, fit.contours, fit.report.units, fit.report.name,
                                  "bsfit " + std::filesystem::path(input).filename().string());
      });
      paths = targets;
    }
    tools::progress_done();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto& r = fit.report;
    if (as_json) {
      nlohmann::json j;
      j["input"] = r.input;
      j["type"] = r.type;
      j["name"] = r.name;
      j["units"] = r.units;
      j["notes"] = r.notes;
      double total = 0;
      j["regions"] = nlohmann::json::array();
      for (std::size_t k = 0; k < fit.regions.size(); ++k) {
        const BSplineSolid& rs = fit.regions[k].solid;
        nlohmann::json rj = tools::fold_json(J[k]);
        rj["name"] = fit.regions[k].name;
        rj["control_points"] = {rs.distinct(0), rs.distinct(1), rs.distinct(2)};
        rj["degree"] = {rs.degree(0), rs.degree(1), rs.degree(2)};
        rj["volume"] = V[k];
        j["regions"].push_back(rj);
        total += V[k];
      }
      j["volume"] = total;
      if (fit.regions.size() == 1) {
        j.update(tools::fold_json(J[0]));
      } else {
        double lo = INFINITY, hi = -INFINITY;
        bool folded = false;
        for (const auto& c : J)
          lo = std::min(lo, c.lower), hi = std::max(hi, c.upper), folded |= !c.fold_free();
        j["detJ_certified_min"] = lo;
        j["detJ_certified_max"] = hi;
        j["folded"] = folded;
        j["fold_free"] = !folded;
      }
      if (r.data_distance_max) {
        j["data_distance_what"] = r.data_distance_what;
        j["data_distance_max"] = *r.data_distance_max;
        j["data_distance_rms"] = *r.data_distance_rms;
      }
      if (r.surface_hausdorff) {
        j["surface_what"] = r.surface_what;
        j["surface_hausdorff"] = *r.surface_hausdorff;
        j["surface_rms"] = *r.surface_rms;
      }
      if (r.source_volume) {
        j["source_volume"] = *r.source_volume;
        j["source_volume_what"] = r.source_volume_what;
        j["volume_error"] = (total - *r.source_volume) / *r.source_volume;
      }
      if (!fit.contours.empty()) j["contours"] = fit.contours.size();
      j["outputs"] = nlohmann::json::array();
      for (const auto& p : paths) j["outputs"].push_back(p.string());
      j["time"] = seconds;
      std::printf("%s\n", j.dump(2).c_str());
      return 0;
    }
    if (quiet) return 0;
    const char* u = r.units.c_str();
    std::printf("input       %s (%s%s%s)\n", r.input.c_str(), r.type.c_str(),
                r.name.empty() ? "" : ", ", r.name.c_str());
    for (const auto& note : r.notes) std::printf("note        %s\n", note.c_str());
    if (fit.regions.size() == 1) {
      std::printf("control     %d x %d x %d distinct (u, v, w)%s\n", s.distinct(0), s.distinct(1),
                  s.distinct(2), s.closed(1) ? ", v closed" : "");
      std::printf("degree      %d, %d, %d\n", s.degree(0), s.degree(1), s.degree(2));
      std::printf("volume      %.6g %s^3\n", V[0], u);
      std::printf("det J       %s\n", tools::fold_line(J[0], r.units).c_str());
    } else {
      std::string names;
      for (const auto& reg : fit.regions) names += (names.empty() ? "" : ", ") + reg.name;
      std::printf("regions     %zu: %s\n", fit.regions.size(), names.c_str());
      double total = 0;
      int folded = 0;
      for (std::size_t k = 0; k < fit.regions.size(); ++k) {
        const BSplineSolid& rs = fit.regions[k].solid;
        std::printf(
            "region      %s: control %d x %d x %d, degree %d, %d, %d, volume %.6g %s^3\n"
            "              %s\n",
            fit.regions[k].name.c_str(), rs.distinct(0), rs.distinct(1), rs.distinct(2),
            rs.degree(0), rs.degree(1), rs.degree(2), V[k], u,
            tools::fold_line(J[k], r.units).c_str());
        total += V[k];
        folded += !J[k].fold_free();
      }
      std::printf("volume      %.6g %s^3 (all regions)\n", total, u);
      if (folded)
        std::printf("det J       WARNING: %d of %zu regions not proven fold-free\n", folded,
                    fit.regions.size());
      else
        std::printf("det J       every region fold-free (proven)\n");
    }
    if (r.data_distance_max)
      std::printf("fidelity    %s: max %.4g %s, RMS %.4g %s\n", r.data_distance_what.c_str(),
                  *r.data_distance_max, u, *r.data_distance_rms, u);
    if (r.surface_hausdorff)
      std::printf("fidelity    boundary to %s: Hausdorff %.4g %s, RMS %.4g %s\n",
                  r.surface_what.c_str(), *r.surface_hausdorff, u, *r.surface_rms, u);
    if (r.source_volume) {
      double total = 0;
      for (double v : V) total += v;
      std::printf("source      volume %.6g %s^3 (%s); the solid's %+.2f%%\n", *r.source_volume, u,
                  r.source_volume_what.c_str(),
                  100 * (total - *r.source_volume) / *r.source_volume);
    }
    for (const auto& p : paths) std::printf("wrote       %s\n", p.string().c_str());
    std::printf("time        %.3f s\n", seconds);
    return 0;
  });
}
