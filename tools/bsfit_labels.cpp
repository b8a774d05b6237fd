#include "bsfit_labels.hpp"

#include "common.hpp"
#include "fold_report.hpp"

#include <bsolid/fold_certificate.hpp>
#include <bsolid/measures.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace bsolid::tools {

namespace {

const char* status_name(io::LabelStatus s) {
  switch (s) {
    case io::LabelStatus::Fitted:
      return "fitted";
    case io::LabelStatus::Refused:
      return "refused";
    case io::LabelStatus::Skipped:
      return "skipped";
  }
  return "?";
}

// A fitted label's measures, over its branches when it has several.
struct Measured {
  double volume = 0;
  FoldCertificate fold;
  std::size_t branches = 1;
};

long long parse_label(const std::string& text) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size())
    throw std::invalid_argument("--labels: \"" + text +
                                "\" is not a label (expected all, or labels and ranges such as "
                                "86,87,100-103)");
  return v;
}

nlohmann::json outcome_json(const io::LabelOutcome& o, const Measured* m) {
  nlohmann::json j;
  j["label"] = o.label;
  j["name"] = o.name;
  if (o.color) j["color"] = *o.color;
  j["status"] = status_name(o.status);
  if (!o.why.empty()) j["why"] = o.why;
  j["voxels"] = o.voxels;
  if (!o.fit) return j;
  const io::FitReport& r = o.fit->report;
  const BSplineSolid& s = o.fit->solid;
  j.update(fold_json(m->fold));
  j["cut_by_field_of_view"] = o.cut_by_field_of_view;
  j["cut_faces"] = o.cut_faces;
  j["notes"] = r.notes;
  j["control_points"] = {s.distinct(0), s.distinct(1), s.distinct(2)};
  j["degree"] = {s.degree(0), s.degree(1), s.degree(2)};
  j["branches"] = m->branches;
  j["volume"] = m->volume;
  if (r.source_volume) {
    j["source_volume"] = *r.source_volume;
    j["volume_error"] = (m->volume - *r.source_volume) / *r.source_volume;
  }
  if (r.data_distance_max) {
    j["data_distance_max"] = *r.data_distance_max;
    j["data_distance_rms"] = *r.data_distance_rms;
  }
  if (r.surface_hausdorff) {
    j["surface_hausdorff"] = *r.surface_hausdorff;
    j["surface_rms"] = *r.surface_rms;
  }
  return j;
}

void print_outcome(const io::LabelOutcome& o, const Measured* m, const std::string& units) {
  const char* u = units.c_str();
  std::printf("label %-6lld%s: %s", o.label, o.name.c_str(), status_name(o.status));
  if (!o.fit) {
    std::printf("%s%s\n", o.why.empty() ? "" : ": ", o.why.c_str());
    return;
  }
  const io::FitReport& r = o.fit->report;
  const BSplineSolid& s = o.fit->solid;
  std::printf(", %zu voxels%s\n", o.voxels,
              o.cut_by_field_of_view ? ", cut by the field of view" : "");
  if (m->branches > 1)
    std::printf("            %zu branches (notes below), volume %.6g %s^3", m->branches, m->volume,
                u);
  else
    std::printf("            control %d x %d x %d, degree %d, %d, %d, volume %.6g %s^3",
                s.distinct(0), s.distinct(1), s.distinct(2), s.degree(0), s.degree(1), s.degree(2),
                m->volume, u);
  if (r.source_volume)
    std::printf(" (the voxels' %+.2f%%)", 100 * (m->volume - *r.source_volume) / *r.source_volume);
  std::printf("\n            %s\n", fold_line(m->fold, units).c_str());
  if (r.surface_hausdorff)
    std::printf("            boundary to %s: Hausdorff %.4g %s, RMS %.4g %s\n",
                r.surface_what.c_str(), *r.surface_hausdorff, u, *r.surface_rms, u);
  for (const auto& note : r.notes) std::printf("            note: %s\n", note.c_str());
}

}  // namespace

std::vector<long long> parse_label_list(const std::string& text) {
  if (text == "all") return {};
  std::vector<long long> out;
  for (const std::string& part : split_names(text)) {
    // A range a-b; a leading '-' is a negative label, not a range.
    const auto dash = part.find('-', 1);
    if (dash == std::string::npos) {
      out.push_back(parse_label(part));
      continue;
    }
    const long long a = parse_label(part.substr(0, dash)), b = parse_label(part.substr(dash + 1));
    if (b < a || b - a > 100000)
      throw std::invalid_argument("--labels: the range " + part + " runs backwards or is too long");
    for (long long l = a; l <= b; ++l) out.push_back(l);
  }
  if (out.empty()) throw std::invalid_argument("--labels: no label given (all, or 86,87,...)");
  return out;
}

int run_labels(const LabelsRun& run) {
  const auto start = std::chrono::steady_clock::now();
  progress("bsfit: reading " + run.input);
  const io::LabelsFit fit =
      io::fit_labels(run.input, run.selection, run.options,
                     [](std::size_t done, std::size_t total, const io::LabelOutcome& o) {
                       progress("bsfit: " + std::to_string(done) + " of " + std::to_string(total) +
                                " labels fitted or refused (last: " + std::to_string(o.label) +
                                " " + o.name + ", " + status_name(o.status) + ")");
                     });
  std::vector<Measured> measured(fit.outcomes.size());
  for (std::size_t i = 0; i < fit.outcomes.size(); ++i)
    if (const auto& f = fit.outcomes[i].fit) {
      std::vector<FoldCertificate> folds;
      for (const auto& r : f->regions) {  // the branches of a branched label
        measured[i].volume += std::abs(volume(r.solid));
        if (!r.certificate)
          throw Error(run.input + ": label " + std::to_string(fit.outcomes[i].label) +
                      " came without its fold certificate (an internal error)");
        folds.push_back(*r.certificate);  // the fit's own
      }
      measured[i].fold = folds.size() == 1 ? folds[0] : combine_certificates(folds);
      measured[i].branches = f->regions.size();
    }
  const io::Regions regions = fit.regions();
  if (regions.empty()) {
    progress_done();
    std::string why;
    for (const auto& o : fit.outcomes) {
      const std::string label = "label " + std::to_string(o.label);
      why += "\n  " + label + (o.name == label ? "" : " " + o.name) + ": " + status_name(o.status) +
             (o.why.empty() ? "" : ": " + o.why);
    }
    throw Error(run.input + ": no label was fitted, nothing written:" + why);
  }
  io::OutputOptions out_options = run.out_options;
  out_options.units = fit.units;
  out_options.frame = fit.frame;
  out_options.name = std::filesystem::path(run.input).filename().string();
  out_options.source =
      "bsfit " + std::filesystem::path(run.input).filename().string() + " --labels";
  out_options.separate_muscles = true;
  progress("bsfit: writing " + std::to_string(run.outputs.size()) + " output(s)");
  io::write_outputs(run.outputs, regions, out_options);
  progress_done();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::size_t fitted = fit.count(io::LabelStatus::Fitted),
                    refused = fit.count(io::LabelStatus::Refused),
                    skipped = fit.count(io::LabelStatus::Skipped);
  std::size_t fold_free = 0;
  double total = 0;
  for (std::size_t i = 0; i < fit.outcomes.size(); ++i)
    if (fit.outcomes[i].fit) fold_free += measured[i].fold.fold_free(), total += measured[i].volume;
  if (run.as_json) {
    nlohmann::json j;
    j["input"] = fit.input;
    j["type"] = "label volume";
    j["units"] = fit.units;
    j["notes"] = fit.notes;
    j["labels_present"] = fit.labels_present;
    j["labels"] = nlohmann::json::array();
    for (std::size_t i = 0; i < fit.outcomes.size(); ++i)
      j["labels"].push_back(outcome_json(fit.outcomes[i], &measured[i]));
    j["fitted"] = fitted;
    j["refused"] = refused;
    j["skipped"] = skipped;
    j["all_fitted"] = refused == 0;
    j["fold_free"] = fold_free == fitted;
    j["volume"] = total;
    j["outputs"] = nlohmann::json::array();
    for (const auto& p : run.outputs) j["outputs"].push_back(p.string());
    j["time"] = seconds;
    std::printf("%s\n", j.dump(2).c_str());
  } else if (!run.quiet) {
    std::printf("input       %s (label volume, %zu of %zu labels chosen)\n", fit.input.c_str(),
                fit.outcomes.size(), fit.labels_present);
    for (const auto& note : fit.notes) std::printf("note        %s\n", note.c_str());
    for (std::size_t i = 0; i < fit.outcomes.size(); ++i)
      print_outcome(fit.outcomes[i], &measured[i], fit.units);
    std::printf("labels      %zu fitted (%zu proven fold-free), %zu refused, %zu skipped\n", fitted,
                fold_free, refused, skipped);
    if (fold_free < fitted)
      std::printf("det J       WARNING: %zu of %zu fitted labels not proven fold-free\n",
                  fitted - fold_free, fitted);
    std::printf("volume      %.6g %s^3 (all fitted labels)\n", total, fit.units.c_str());
    for (const auto& p : run.outputs) std::printf("wrote       %s\n", p.string().c_str());
    if (refused)
      std::printf("status      %zu label(s) refused (above); the others were written (exit %d)\n",
                  refused, kExitPartial);
    std::printf("time        %.3f s\n", seconds);
  }
  return refused ? kExitPartial : 0;
}

}  // namespace bsolid::tools
