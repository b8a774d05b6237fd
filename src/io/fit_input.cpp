#include <bsolid/fold_certificate.hpp>
#include <bsolid/io/fit_input.hpp>
#include <bsolid/io/fit_labels.hpp>
#include <bsolid/io/limits.hpp>
#include <bsolid/io/untangle.hpp>

#include "io/path_util.hpp"
#include "io/plugins.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <memory>
#include <utility>

namespace bsolid::io {

namespace {
using Plugin = std::function<FitResult(const detail::Node&, const FitOptions&)>;
const std::vector<std::pair<std::string, Plugin>>& plugins() {
  static const std::vector<std::pair<std::string, Plugin>> table = {
      {"grid", detail::fit_grid_input},
      {"contours", detail::fit_contours_input},
      {"fibres", detail::fit_fibres_input},
      {"profiles", detail::fit_profiles_input},
  };
  return table;
}
}  // namespace

std::vector<std::string> input_types() {
  std::vector<std::string> names;
  for (const auto& [name, plugin] : plugins()) names.push_back(name);
  return names;
}

std::vector<std::string> volume_extensions() {
  return {".nrrd", ".nii", ".nii.gz", ".mha", ".mhd", ".vti"};
}
std::vector<std::string> mesh_extensions() {
  return {".stl", ".obj", ".ply", ".off", ".vtp"};
}

InputFileKind input_file_kind(const std::filesystem::path& path) {
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  const auto ends = [&](const std::string& e) {
    return name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".json")) return InputFileKind::Json;
  for (const auto& e : volume_extensions())
    if (ends(e)) return InputFileKind::LabelVolume;
  for (const auto& e : mesh_extensions())
    if (ends(e)) return InputFileKind::SurfaceMesh;
  return InputFileKind::Unknown;
}

namespace {

// The input's kind as check_applicable and the messages name it: "json", "volume" or "mesh"; ""
// when unknown.
std::string input_kind(const std::filesystem::path& path) {
  switch (input_file_kind(path)) {
    case InputFileKind::Json:
      return "json";
    case InputFileKind::LabelVolume:
      return "volume";
    case InputFileKind::SurfaceMesh:
      return "mesh";
    case InputFileKind::Unknown:
      break;
  }
  return "";
}

// Options that only some inputs take are errors on the others, not silently ignored; an
// OptionError, so that the tools exit on them as on any other usage error.
void check_applicable(const std::string& file, const std::string& what, const FitOptions& o,
                      const std::string& kind) {
  const auto refuse = [&](const std::string& option, const char* applies) {
    throw OptionError(file, kind == "json" ? "/type" : "",
                      option + " applies to " + applies + ", not to " + what);
  };
  const auto name = [&](const char* field) { return o.option_name(field); };
  // The plug-ins' settings, each for the inputs that take it (a grid would ignore them all).
  const bool contour_stack = what == "\"contours\"" || kind == "volume" || kind == "mesh";
  for (const auto& [key, value] : o.settings) {
    if (key == "smoothing") {
      if (!contour_stack)
        refuse(name("smoothing"), "a contours input, a label volume or a surface mesh");
    } else if (key == "end_tolerance") {
      if (what != "\"profiles\"") refuse(name("end_tolerance"), "a profiles input");
    } else {
      throw OptionError(file, "",
                        "unknown setting \"" + key + "\" (known: smoothing, end_tolerance)");
    }
  }
  if (!o.bones.empty() && what != "\"profiles\"") refuse(name("bones"), "a profiles input");
  if (!o.bone_meshes_m.empty() && what != "\"profiles\"")
    refuse("bones from a model (" + name("bone_meshes_m") + ")", "a profiles input");
  if (o.axial_m && what != "\"profiles\"")
    refuse("a muscle path (" + name("axial_m") + ")", "a profiles input");
  if (kind != "volume") {
    if (o.label) refuse(name("label"), "a label volume");
    if (o.slice_axis) refuse(name("slice_axis"), "a label volume");
  }
  if (kind != "volume" && kind != "mesh" && !o.branches)
    refuse(name("branches"), "a label volume or a surface mesh");
  if (kind != "mesh") {
    if (o.axis) refuse(name("axis"), "a surface mesh");
    if (o.slices) refuse(name("slices"), "a surface mesh");
  }
}

}  // namespace

namespace {

// A JSON input, parsed: its "type" picks the plug-in.
FitResult fit_json(const detail::json& doc, const std::filesystem::path& path,
                   const FitOptions& options) {
  const std::string file = path.string();
  const detail::Node root{doc, file, ""};
  if (!doc.is_object()) root.fail("expected a JSON object with a \"type\"");
  if (!root.has("type")) {
    std::string known;
    for (const auto& n : input_types()) known += (known.empty() ? "" : ", ") + n;
    root.fail("missing key \"type\" (one of: " + known + ")");
  }
  const std::string type = root["type"].string();
  for (const auto& [name, plugin] : plugins()) {
    if (name != type) continue;
    // Say so rather than ignore it: only profiles snap to bones, and so on.
    check_applicable(file, "\"" + type + "\"", options, "json");
    FitResult r = plugin(root, options);
    if (r.regions.empty()) r.regions.push_back({"", r.solid});
    r.report.input = file;
    r.report.type = type;
    if (root.has("name") && doc["name"].is_string()) r.report.name = doc["name"].get<std::string>();
    if (root.has("units")) r.report.units = root["units"].string();
    return r;
  }
  std::string known;
  for (const auto& n : input_types()) known += (known.empty() ? "" : ", ") + n;
  root["type"].fail("unknown input type \"" + type + "\" (this build knows: " + known + ")");
}

}  // namespace

namespace {

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

// The refusal's words for a region whose final certificate is not fold-free: where it folds (or
// where det J nears 0) and what untangling did.
std::string not_fold_free(const std::string& what, const FoldCertificate& c, const Untangling& did,
                          const std::string& why_not, const std::string& units,
                          const FitOptions& options) {
  const auto num = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", x);
    return std::string(buf);
  };
  const auto at = [&](const MaterialCoords& m) {
    return "(u, v, w) = (" + num(m.u) + ", " + num(m.v) + ", " + num(m.w) + ")";
  };
  std::string s;
  if (c.folded()) {
    const FoldBox& worst = c.folds.front();
    s = what + " folds (proven) in " + std::to_string(c.folds.size()) + " knot-span box" +
        (c.folds.size() == 1 ? "" : "es") + ": worst det J " + num(worst.det_j) + " " + units +
        "^3 at " + at(worst.point) + ", folded volume " + num(100 * c.folded_volume_fraction) +
        "% of the solid";
  } else {
    s = what + " is not proven fold-free: det J is within rounding of 0 in " +
        std::to_string(c.unresolved_boxes) + " sub-boxes (least det J found " + num(c.min_value) +
        " " + units + "^3 at " + at(c.argmin) + ")";
  }
  switch (did.status) {
    case Untangling::Status::Failed:
      s += "; untangling was tried (" + std::to_string(did.rounds) +
           (did.rounds == 1 ? " round" : " rounds") + ") and could not prove it fold-free";
      break;
    case Untangling::Status::Off:
      s += "; untangling was off (" + options.option_name("untangle") + ")";
      break;
    case Untangling::Status::NotApplicable:
      s += "; untangling does not apply (" + why_not + ")";
      break;
    case Untangling::Status::NotNeeded:
    case Untangling::Status::Untangled:
      break;  // a fold-free fit is never refused
  }
  return s;
}

// " (at best N folded knot-span boxes, worst det J X)": the least folded state a failed untangling
// reached, which is not the fit kept (the fit as it was), when it is less folded than that fit.
std::string nearest_untangled(const UntangleResult& u, const FoldCertificate& fitted) {
  if (!u.after.folded() || !(u.after.folded_volume_fraction < fitted.folded_volume_fraction))
    return "";
  const std::size_t n = u.after.folds.size();
  return " (at best " + std::to_string(n) + " folded knot-span box" + (n == 1 ? "" : "es") +
         ", worst det J " + number(u.after.folds.front().det_j) + ")";
}

}  // namespace

FitResult detail::finished(FitResult r, const FitOptions& options) {
  r.untangling.assign(r.regions.size(), Untangling{});
  // Whether (and how) a fold may be untangled is the plug-in's word (UntanglePolicy).
  const UntanglePolicy& policy = r.untangle_policy;
  std::vector<std::string> refused;
  for (std::size_t k = 0; k < r.regions.size(); ++k) {
    NamedSolid& region = r.regions[k];
    Untangling& did = r.untangling[k];
    auto cert = std::make_shared<const FoldCertificate>(certify_jacobian(region.solid));
    const std::string what =
        region.name.empty() ? std::string("the solid") : "region " + region.name;
    std::string nearest;  // how near a failed untangling came
    if (!cert->fold_free()) {
      const std::string was = cert->folded()
                                  ? "folded (worst det J " + number(cert->folds.front().det_j) + ")"
                                  : "not proven fold-free";
      if (!options.untangle) {
        did.status = Untangling::Status::Off;
      } else if (!policy.allowed) {
        did.status = Untangling::Status::NotApplicable;
        r.report.notes.push_back(what + " " + was + ": left as fitted (" + policy.why_not + ")");
      } else {
        UntangleOptions how;
        how.keep_axis_ends = policy.keep_axis_ends;
        UntangleResult u = untangle(region.solid, how, cert.get());
        did.rounds = u.rounds;
        if (u.after.fold_free()) {
          did.status = Untangling::Status::Untangled;
          did.control_max = u.control_max, did.boundary_max = u.boundary_max;
          did.boundary_rms = u.boundary_rms;
          region.solid = std::move(u.solid);
          cert = std::make_shared<const FoldCertificate>(std::move(u.after));
          r.report.notes.push_back(
              what + " " + was + ": untangled by moving control points (at most " +
              number(u.control_max) + " " + r.report.units + "); the boundary moved at most " +
              number(u.boundary_max) + " " + r.report.units + ", RMS " + number(u.boundary_rms) +
              " (fidelity figures are of the fit before untangling)");
        } else {
          did.status = Untangling::Status::Failed;
          nearest = nearest_untangled(u, *cert);
          r.report.notes.push_back(
              what + " " + was + ": untangling failed after " + std::to_string(u.rounds) +
              (u.rounds == 1 ? " round" : " rounds") + nearest + "; kept the fit as it was");
        }
      }
    }
    if (!cert->fold_free() && !options.allow_folds)
      refused.push_back(not_fold_free(what, *cert, did, policy.why_not, r.report.units, options) +
                        nearest);
    region.certificate = std::move(cert);
  }
  // The one place a fit not proven fold-free is refused (issue 27): every solid a tool writes is
  // proven fold-free unless the caller asks for folds.
  if (!refused.empty()) {
    std::string reason;
    for (const auto& s : refused) reason += s + "; ";
    throw DataError(r.report.input, "",
                    reason + "refused: a fit not proven fold-free is kept only with " +
                        options.option_name("allow_folds"));
  }
  r.solid = r.regions[0].solid;
  return r;
}

FitResult fit_input_file(const std::filesystem::path& path, const FitOptions& options) {
  const std::string file = path.string();
  const std::string kind = input_kind(path);
  check_input_file(path);
  if (kind == "volume" || kind == "mesh") {
    check_applicable(file, kind == "volume" ? "a label volume" : "a surface mesh", options, kind);
    FitResult r = kind == "volume" ? detail::fit_volume_input(path, options)
                                   : detail::fit_mesh_input(path, options);
    if (r.regions.empty()) r.regions.push_back({"", r.solid});
    r.report.input = file;
    return detail::finished(std::move(r), options);
  }
  if (kind.empty()) {
    std::string known = ".json";
    for (const auto& e : volume_extensions()) known += " " + e;
    for (const auto& e : mesh_extensions()) known += " " + e;
    throw DataError(
        file, "",
        "unknown input format \"" + detail::lower_extension(path) + "\" (known: " + known + ")");
  }
  return detail::finished(fit_json(detail::parse_json_file(path), path, options), options);
}

LabelsFit fit_labels(const std::filesystem::path& path, const LabelSelection& selection,
                     const FitOptions& options, const LabelProgress& progress) {
  const std::string file = path.string();
  if (input_kind(path) != "volume") {
    std::string known;
    for (const auto& e : volume_extensions()) known += (known.empty() ? "" : " ") + e;
    throw OptionError(
        file, "",
        "several labels are fitted from a label volume (" + known + "), not from this file");
  }
  check_applicable(file, "a label volume", options, "volume");
  if (options.label)
    throw OptionError(file, "",
                      options.option_name("label") + " and " + options.option_name("labels") +
                          " do not go together: the labels are chosen by the selection");
  return detail::fit_volume_labels(path, selection, options, progress);
}

Regions LabelsFit::regions() const {
  Regions out;
  for (const auto& o : outcomes)
    if (o.status == LabelStatus::Fitted)
      for (const auto& r : o.fit->regions)  // a branched label: "NAME branch 2"
        out.push_back(
            {r.name.empty() ? o.name : o.name + " " + r.name, r.solid, o.color, r.certificate});
  return out;
}

std::size_t LabelsFit::count(LabelStatus s) const {
  return static_cast<std::size_t>(std::count_if(outcomes.begin(), outcomes.end(),
                                                [&](const auto& o) { return o.status == s; }));
}

FitResult fit_input_text(const std::string& text, const std::filesystem::path& path,
                         const FitOptions& options) {
  return detail::finished(fit_json(detail::parse_json_text(text, path), path, options), options);
}

}  // namespace bsolid::io
