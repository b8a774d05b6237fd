// bsfit: fit a B-spline solid to an input file and write it in one or more formats.
#include "bsfit_labels.hpp"
#include "common.hpp"
#include "fold_report.hpp"
#include "osim_options.hpp"

#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/fit_input.hpp>
#include <bsolid/io/label_table.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/measures.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace bsolid;

// The flags that set each FitOptions field, for the library's messages.
const std::map<std::string, std::string> kFlagOfOption = {{"label", "--label"},
                                                          {"labels", "--labels"},
                                                          {"branches", "--no-branches"},
                                                          {"slice_axis", "--slice-axis"},
                                                          {"axis", "--axis"},
                                                          {"slices", "--slices"},
                                                          {"tolerance", "--tolerance"},
                                                          {"control", "--control"},
                                                          {"degree", "--degree"},
                                                          {"section_map", "--section-map"},
                                                          {"correspondence", "--correspondence"},
                                                          {"bones", "--bone"},
                                                          {"bone_meshes_m", "--osim"},
                                                          {"axial_m", "--path"},
                                                          {"smoothing", "--smoothing"},
                                                          {"end_tolerance", "--end-tolerance"},
                                                          {"untangle", "--no-untangle"},
                                                          {"allow_folds", "--allow-folds"}};

// The command line as CLI11 fills it.
struct Arguments {
  std::string input;
  std::vector<std::string> outputs;
  std::string control, degree, resolution;
  bool at_maxima = false, quiet = false, no_untangle = false, no_branches = false,
       allow_folds = false;
  double smoothing = -1;
  std::vector<std::string> bones;
  double end_tolerance = -1;
  std::optional<long long> label;
  std::string labels, label_names;
  std::vector<std::string> skip_labels;
  std::string slice_axis, axis, save_contours;
  std::optional<int> slices;
  std::optional<double> tolerance;
  std::string section_map = "auto";
  std::string correspondence = "matched";
  tools::OsimBonesOptions osim;
  std::string osim_path;
  bool as_json = false;
};

std::string description() {
  return "bsfit: fit a B-spline solid (Ng-Thow-Hing & Fiume 2002) to muscle data.\n"
         "A JSON input's \"type\" picks the plug-in (" +
         tools::join(io::input_types(), ", ") + "); label volumes (" +
         tools::join(io::volume_extensions(), " ") + ") and surface meshes (" +
         tools::join(io::mesh_extensions(), " ") +
         ") are sliced into contours. Each output's extension picks its format (" +
         tools::join(io::output_extensions(), " ") +
         ").\nExamples: bsfit data/soleus-contours.json -o soleus.vtu -o soleus.json\n"
         "          bsfit leg.nrrd --label 1 -o ta.vtu --save-contours ta-contours.json\n"
         "          bsfit seg.nii.gz --labels all --label-names names.csv -o muscles.json";
}

// The output formats, one line each, from the library's table (after the options in --help).
std::string output_formats_footer() {
  std::string text = "Output formats (-o), by extension:";
  for (const auto& f : io::output_formats()) {
    std::string name = tools::join(f.extensions, " ");
    name.resize(std::max<std::size_t>(name.size(), 12), ' ');
    text += "\n  " + name + " " + f.description;
  }
  return text;
}

// The extensions --resolution applies to, from the table (".vtu/.vtp/.obj").
std::string sampled_extensions() {
  std::vector<std::string> sampled;
  for (const auto& f : io::output_formats())
    if (f.sampled) sampled.insert(sampled.end(), f.extensions.begin(), f.extensions.end());
  return tools::join(sampled, "/");
}

void add_options(CLI::App& app, Arguments& a) {
  app.add_option("input", a.input, "input file: JSON with a \"type\", a label volume or a mesh")
      ->required()
      ->check(CLI::ExistingPath);
  // -o takes one file, so `-o a.vtu input.json` still finds the input.
  app.add_option("-o,--output", a.outputs, "output file; repeat -o for several")
      ->required()
      ->allow_extra_args(false);
  app.add_option("--control", a.control, "distinct control points per direction nu,nv,nw");
  app.add_option("--degree", a.degree, "degree per direction pu,pv,pw");
  app.add_option(
      "--resolution", a.resolution,
      "mesh samples per direction for " + sampled_extensions() + " (default: 4 per knot span)");
  app.add_option("--smoothing", a.smoothing,
                 "contours: smoothing of the profile curves along w, 0 = interpolate (see docs)")
      ->check(tools::check_non_negative);
  app.add_option("--bone", a.bones,
                 "profiles: a bone mesh (.obj .off .ply .stl .vtp) to snap origin and insertion "
                 "points to; repeat --bone for several")
      ->check(CLI::ExistingPath)
      ->allow_extra_args(false);
  a.osim.add(app,
             "profiles: an OpenSim model (.osim) whose bones (--bodies) are snapped to, posed in "
             "ground at its default coordinates or --coordinate");
  app.add_option("--path", a.osim_path,
                 "with --osim: the axial curve is this muscle's path (its active points at the "
                 "pose), in place of the file's")
      ->needs(a.osim.option);
  app.add_option("--end-tolerance", a.end_tolerance,
                 "profiles: how far the axial curve may start/end from the loops' centroids, in "
                 "loop radii (default 0.5)")
      ->check(tools::check_non_negative);
  app.add_option("--label", a.label,
                 "label volumes: the label to fit (default: the only nonzero one)");
  auto* labels =
      app.add_option("--labels", a.labels,
                     "label volumes: fit several labels into one multi-region solid, one region "
                     "per label: all, or a list such as 86,87,100-103; a label that cannot be "
                     "fitted is reported and the others written (exit 3)")
          ->excludes("--label");
  app.add_option("--label-names", a.label_names,
                 "with --labels (or --label): a label table naming the labels and giving their "
                 "colours: 3D Slicer colour table, ITK-SNAP label description, CSV index,name or "
                 "JSON (docs/formats/volumes.md)")
      ->check(CLI::ExistingPath);
  app.add_option("--skip-labels", a.skip_labels,
                 "with --labels: skip the labels whose name matches PATTERN ('*' any run, '?' one "
                 "character, any case), e.g. '*vertebra*'; repeat or separate with commas")
      ->needs(labels)
      ->allow_extra_args(false);
  app.add_flag("--no-branches", a.no_branches,
               "label volumes, meshes: keep only the largest piece of each slice (by default a "
               "label or mesh whose slices hold several lasting pieces is split into branches, one "
               "solid each)");
  app.add_option("--slice-axis", a.slice_axis,
                 "label volumes: image axis i, j or k to slice along (default: the one the field "
                 "of view cuts the label across, else the one nearest its principal axis)")
      ->check(CLI::IsMember({"i", "j", "k"}));
  app.add_option("--axis", a.axis,
                 "surface meshes: long axis X,Y,Z to slice across (default: principal axis)");
  app.add_option("--slices", a.slices, "surface meshes: number of slicing planes (default 40)")
      ->check(CLI::Range(io::kMinSlicingPlanes, 100000));
  app.add_option("--tolerance", a.tolerance,
                 "contours, label volumes, meshes: RMS distance (input units, e.g. mm) allowed "
                 "between the contour points and the solid's boundary; the fewest control points "
                 "that meet it are chosen, or those where more stop improving the RMS (default: "
                 "half the in-plane pixel, a fifth of a mesh's mean edge, half the contours' "
                 "median edge)")
      ->check(tools::check_positive);
  app.add_option("--section-map", a.section_map,
                 "contour stacks: how u runs across each slice: radial (the paper), mean-value "
                 "(one-to-one on any section) or auto (radial where a slice is star-shaped about "
                 "its centroid); default auto")
      ->check(CLI::IsMember({"radial", "mean-value", "auto"}));
  app.add_option("--correspondence", a.correspondence,
                 "contour stacks: how each contour's points correspond to the one below's: "
                 "matched (least-cost monotone matching: tips to tips, fronts to fronts; the "
                 "default) or shift (the paper's re-indexing alone: equal arclength from a "
                 "shifted start)")
      ->check(CLI::IsMember({"matched", "shift"}));
  app.add_option("--save-contours", a.save_contours,
                 "write the contours fitted (e.g. those extracted from a volume or mesh) as a "
                 "contours JSON file")
      ->check(bsolid::tools::check_path);
  app.add_flag("--json", a.as_json, "print the summary as one JSON object instead of text");
  app.add_flag("--sample-at-maxima", a.at_maxima,
               "sample the CVSF at the basis maxima u_max instead of a uniform grid");
  app.add_flag("-q,--quiet", a.quiet, "print nothing but errors");
  app.add_flag("--no-untangle", a.no_untangle,
               "keep a fit whose fold certificate finds a fold as it is (by default control points "
               "move as little as possible until no fold is proven; the notes say how far)");
  app.add_flag("--allow-folds", a.allow_folds,
               "write a fit the fold certificate does not prove fold-free (folded or undetermined, "
               "after untangling), with a WARNING; by default it is refused (exit 1, nothing "
               "written; with --labels that label is refused, exit 3)");
  app.footer(output_formats_footer());
  app.set_version_flag("--version", std::string("bsfit ") + BSOLID_VERSION);
}

// The fit's options from the command line; reads the OpenSim model of --osim. Throws
// std::invalid_argument (a usage error) for a malformed value.
io::FitOptions fit_options(const Arguments& a) {
  io::FitOptions options;
  options.option_names = kFlagOfOption;
  if (!a.control.empty()) options.control = tools::parse_triple(a.control, "--control");
  if (!a.degree.empty()) options.degree = tools::parse_triple(a.degree, "--degree");
  if (a.smoothing >= 0) options.settings["smoothing"] = a.smoothing;
  if (a.end_tolerance >= 0) options.settings["end_tolerance"] = a.end_tolerance;
  options.bones = a.bones;
  io::OsimCoordinates pose;
  if (const auto model = a.osim.read(pose)) {
    if (a.osim.bodies.empty() && a.osim_path.empty())
      throw std::invalid_argument(
          "--osim needs --bodies A,B (bones to snap to) or --path MUSCLE, or both");
    options.bone_meshes_m =
        io::posed_bone_meshes(*model, tools::split_names(a.osim.bodies), pose, 1.0);
    if (!a.osim_path.empty()) {
      options.axial_m = io::path_points_in_ground(*model, a.osim_path, pose, 1.0);
      options.axial_what = "the path of " + a.osim_path + " in " +
                           std::filesystem::path(a.osim.model).filename().string() +
                           (pose.empty() ? " at its default pose" : " at the pose given");
    }
  }
  options.label = a.label;
  if (!a.slice_axis.empty()) options.slice_axis = a.slice_axis[0] - 'i';
  if (!a.axis.empty()) options.axis = tools::parse_direction(a.axis, "--axis");
  options.slices = a.slices;
  options.tolerance = a.tolerance;
  options.section_map = a.section_map == "radial"       ? SectionMapKind::Radial
                        : a.section_map == "mean-value" ? SectionMapKind::MeanValue
                                                        : SectionMapKind::Auto;
  options.correspondence =
      a.correspondence == "shift" ? ContourCorrespondence::Shift : ContourCorrespondence::Matched;
  options.sampling = a.at_maxima ? CvsfSampling::AtMaxima : CvsfSampling::Uniform;
  options.untangle = !a.no_untangle;
  options.allow_folds = a.allow_folds;
  options.branches = !a.no_branches;
  return options;
}

// Each region's |volume| and fold certificate (the fit's own, NamedSolid::certificate).
struct Measured {
  std::vector<double> volume;
  std::vector<FoldCertificate> folds;
};

Measured measure(const io::FitResult& fit) {
  Measured m;
  for (const auto& r : fit.regions) {
    if (!r.certificate)
      throw Error(fit.report.input + ": region \"" + r.name +
                  "\" came without its fold certificate (an internal error)");
    m.volume.push_back(std::abs(volume(r.solid))), m.folds.push_back(*r.certificate);
  }
  return m;
}

// Writes the outputs and, with --save-contours, the contours file, all of them or none; returns
// every file written.
std::vector<std::filesystem::path> write_results(const Arguments& a, const io::FitResult& fit,
                                                 const std::vector<std::filesystem::path>& paths,
                                                 io::OutputOptions out_options) {
  if (!a.save_contours.empty() && fit.contours.empty() && fit.regions.size() > 1 &&
      (fit.report.type == "label volume" || fit.report.type == "surface mesh"))
    throw std::invalid_argument(
        "--save-contours: this " + fit.report.type + " was fitted as " +
        std::to_string(fit.regions.size()) +
        " branches, and a contours file holds one stack (--no-branches fits one)");
  if (!a.save_contours.empty() && fit.contours.empty())
    throw std::invalid_argument("--save-contours: a \"" + fit.report.type +
                                "\" input has no contours (contours, label volumes and meshes do)");
  const std::string source = std::filesystem::path(a.input).filename().string();
  out_options.units = fit.report.units;
  out_options.frame = fit.report.frame;
  out_options.name = fit.report.name;
  out_options.source = source;
  tools::progress("bsfit: writing " + std::to_string(paths.size()) + " output(s)");
  if (a.save_contours.empty()) {
    io::write_outputs(paths, fit.regions, out_options);
    return paths;
  }
  // The contours file joins the outputs' staged write: all of them or none.
  std::vector<std::filesystem::path> targets = paths;
  targets.push_back(a.save_contours);
  io::write_all_atomically(targets, [&](std::size_t i, const std::filesystem::path& tmp) {
    if (i < paths.size())
      io::write_output_to(tmp, paths[i], fit.regions, out_options);
    else
      io::write_contours_file(tmp, fit.contours, fit.report.units, fit.report.name,
                              "bsfit " + source);
  });
  return targets;
}

// The summary as one JSON object (--json).
nlohmann::json summary_json(const io::FitResult& fit, const Measured& m,
                            const std::vector<std::filesystem::path>& written, double seconds) {
  const auto& r = fit.report;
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
    nlohmann::json rj = tools::fold_json(m.folds[k]);
    rj["name"] = fit.regions[k].name;
    rj["control_points"] = {rs.distinct(0), rs.distinct(1), rs.distinct(2)};
    rj["degree"] = {rs.degree(0), rs.degree(1), rs.degree(2)};
    rj["volume"] = m.volume[k];
    j["regions"].push_back(rj);
    total += m.volume[k];
  }
  j["volume"] = total;
  if (fit.regions.size() == 1) {
    j.update(tools::fold_json(m.folds[0]));
  } else {
    double lo = INFINITY, hi = -INFINITY;
    bool folded = false;
    for (const auto& c : m.folds)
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
  if (r.type == "label volume") {  // the only input with a field of view
    j["cut_by_field_of_view"] = r.cut_by_field_of_view;
    j["cut_faces"] = r.cut_faces;
  }
  if (!fit.contours.empty()) j["contours"] = fit.contours.size();
  j["outputs"] = nlohmann::json::array();
  for (const auto& p : written) j["outputs"].push_back(p.string());
  j["time"] = seconds;
  return j;
}

// The summary as text.
void print_summary(const io::FitResult& fit, const Measured& m,
                   const std::vector<std::filesystem::path>& written, double seconds) {
  const auto& r = fit.report;
  const BSplineSolid& s = fit.solid;
  const char* u = r.units.c_str();
  std::printf("input       %s (%s%s%s)\n", r.input.c_str(), r.type.c_str(),
              r.name.empty() ? "" : ", ", r.name.c_str());
  for (const auto& note : r.notes) std::printf("note        %s\n", note.c_str());
  if (fit.regions.size() == 1) {
    std::printf("control     %d x %d x %d distinct (u, v, w)%s\n", s.distinct(0), s.distinct(1),
                s.distinct(2), s.closed(1) ? ", v closed" : "");
    std::printf("degree      %d, %d, %d\n", s.degree(0), s.degree(1), s.degree(2));
    std::printf("volume      %.6g %s^3\n", m.volume[0], u);
    std::printf("det J       %s\n", tools::fold_line(m.folds[0], r.units).c_str());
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
          fit.regions[k].name.c_str(), rs.distinct(0), rs.distinct(1), rs.distinct(2), rs.degree(0),
          rs.degree(1), rs.degree(2), m.volume[k], u,
          tools::fold_line(m.folds[k], r.units).c_str());
      total += m.volume[k];
      folded += !m.folds[k].fold_free();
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
    for (double v : m.volume) total += v;
    std::printf("source      volume %.6g %s^3 (%s); the solid's %+.2f%%\n", *r.source_volume, u,
                r.source_volume_what.c_str(), 100 * (total - *r.source_volume) / *r.source_volume);
  }
  for (const auto& p : written) std::printf("wrote       %s\n", p.string().c_str());
  std::printf("time        %.3f s\n", seconds);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{description()};
  Arguments a;
  add_options(app, a);
  if (const auto code = tools::parse_command_line(app, argc, argv, "bsfit")) return *code;

  return tools::run_tool("bsfit", [&] {
    const auto start = std::chrono::steady_clock::now();
    const std::vector<std::filesystem::path> paths(a.outputs.begin(), a.outputs.end());
    io::check_output_paths(paths);  // before any work: a bad output path costs nothing
    if (!a.save_contours.empty()) io::check_writable(a.save_contours);
    const io::FitOptions options = fit_options(a);
    io::OutputOptions out_options;
    if (!a.resolution.empty())
      out_options.resolution = tools::parse_triple(a.resolution, "--resolution");

    io::LabelTable table;
    if (!a.label_names.empty()) {
      if (a.labels.empty() && !a.label)
        throw std::invalid_argument("--label-names names the labels of --labels or --label");
      table = io::read_label_table(a.label_names);
    }
    if (!a.labels.empty()) {
      if (!a.save_contours.empty())
        throw std::invalid_argument("--save-contours takes one label (--label), not --labels");
      tools::LabelsRun run{a.input, paths, {}, options, out_options, a.as_json, a.quiet};
      run.selection.labels = tools::parse_label_list(a.labels);
      run.selection.table = std::move(table);
      for (const auto& pattern : a.skip_labels)
        for (const auto& p : tools::split_names(pattern)) run.selection.skip.push_back(p);
      return tools::run_labels(run);
    }
    tools::progress("bsfit: fitting " + a.input);
    io::FitResult fit = io::fit_input_file(a.input, options);
    if (const auto it = a.label ? table.find(*a.label) : table.end(); it != table.end())
      fit.report.name = it->second.name;
    tools::progress("bsfit: measuring");
    const Measured measured = measure(fit);
    const auto written = write_results(a, fit, paths, out_options);
    tools::progress_done();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (a.as_json)
      std::printf("%s\n", summary_json(fit, measured, written, seconds).dump(2).c_str());
    else if (!a.quiet)
      print_summary(fit, measured, written, seconds);
    return 0;
  });
}
