#pragma once
// Implemented in src/io/fit_input.cpp and src/io/inputs/volume.cpp (the labels of one volume, read
// in inputs/label_image.cpp).
//
// Every muscle of a segmentation at once (bsfit --labels): each chosen label of a label volume is
// fitted as fit_input_file fits one (--label), and becomes one named region of a multi-region
// solid. A label that cannot be fitted is refused on its own, with why; the others are kept.
#include <bsolid/io/fit_input.hpp>
#include <bsolid/io/label_table.hpp>
#include <bsolid/io/named_solid.hpp>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace bsolid::io {

/// Which labels to fit and what they are called.
struct LabelSelection {
  /// The labels to fit, in this order; empty: every nonzero label in the volume, ascending.
  std::vector<long long> labels;
  /// Names and colours (read_label_table); a label not in it is called "label N".
  LabelTable table;
  /// Labels whose name matches one of these (name_matches: '*', '?', any case) are skipped.
  std::vector<std::string> skip;
};

enum class LabelStatus {
  Fitted,   ///< `fit` holds the solid, its report and its regions' certificates (proven
            ///< fold-free, unless FitOptions::allow_folds)
  Refused,  ///< `why` says why (the DataError's reason, e.g. a fold, or "not in the volume")
  Skipped,  ///< its name matched `why` (a --skip-labels pattern)
};

/// One label's outcome.
struct LabelOutcome {
  long long label = 0;
  std::string name;                            ///< the region's name (unique in the result)
  std::optional<std::array<double, 3>> color;  ///< the table's
  std::size_t voxels = 0;                      ///< the label's voxels in the whole volume
  LabelStatus status = LabelStatus::Refused;
  std::string why;
  /// The label touches a face of the image, so the field of view cuts the muscle (only for a
  /// fitted label); `cut_faces` names those faces (FitReport::cut_faces).
  bool cut_by_field_of_view = false;
  std::vector<std::string> cut_faces{};
  std::optional<FitResult> fit;  ///< for a fitted label
};

struct LabelsFit {
  std::string input;  ///< the file
  std::string units = "mm";
  std::string frame;                   ///< FitReport::frame
  std::vector<std::string> notes;      ///< about the volume as a whole (reader notes)
  std::size_t labels_present = 0;      ///< nonzero labels in the volume
  std::vector<LabelOutcome> outcomes;  ///< one per label chosen, in selection order
  /// The fitted labels as regions (name, solid, colour), in outcome order; a branched label gives
  /// one region per branch, "NAME branch K".
  Regions regions() const;
  std::size_t count(LabelStatus s) const;
};

/// Called once per label as it finishes (from the fitting threads, one call at a time): how many
/// are done of how many, and the one that just finished.
using LabelProgress = std::function<void(std::size_t done, std::size_t total, const LabelOutcome&)>;

/// Reads the label volume `path` once and fits every selected label, several at a time (TBB when
/// the build has it). `options` apply to each label as to one (`label` must be unset; a label
/// whose fit is not proven fold-free is refused unless `allow_folds`, as fit_input_file). Throws
/// DataError only for what concerns the whole file (unreadable, no labelled voxel, a --labels
/// entry of 0); everything about one label is its outcome. The result is the same, bit for bit,
/// as fitting each label alone with fit_input_file.
LabelsFit fit_labels(const std::filesystem::path& path, const LabelSelection& selection,
                     const FitOptions& options = {}, const LabelProgress& progress = {});

}  // namespace bsolid::io
