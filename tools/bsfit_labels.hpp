#pragma once
// bsfit --labels: every chosen label of a label volume into one multi-region solid file, with each
// label's outcome in the summary (text or --json) and the exit status.
#include <bsolid/io/fit_labels.hpp>
#include <bsolid/io/outputs.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace bsolid::tools {

/// "all" (every label in the volume: an empty list) or "86,87,100-103"; throws
/// std::invalid_argument naming --labels.
std::vector<long long> parse_label_list(const std::string& text);

struct LabelsRun {
  std::string input;
  std::vector<std::filesystem::path> outputs;
  io::LabelSelection selection;
  io::FitOptions options;
  io::OutputOptions out_options;
  bool as_json = false, quiet = false;
};

/// Fits, writes every output (all or none) and prints the summary; returns 0 when every label
/// chosen was fitted or skipped, kExitPartial (common.hpp) when some were refused. Throws Error
/// when none was fitted (nothing is written then).
int run_labels(const LabelsRun& run);

}  // namespace bsolid::tools
