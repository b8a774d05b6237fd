#pragma once
// Input files for bsfit: a JSON object whose "type" picks the plug-in that turns it into a solid
// (docs/formats/): "grid" (spatial points for Eq. 2 directly), "contours" (Sect. 4), "fibres"
// (Sect. 5, one solid per region), and the plug-ins that follow.
#include <bsolid/fit.hpp>
#include <bsolid/io/named_solid.hpp>
#include <bsolid/solid.hpp>

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace bsolid::io {

/// What the command line may override; a plug-in falls back to the file's "fit" block, then to its
/// own defaults.
struct FitOptions {
  std::optional<std::array<int, 3>> control;  ///< distinct control points per direction
  std::optional<std::array<int, 3>> degree;
  CvsfSampling sampling = CvsfSampling::Uniform;
  /// Plug-in settings by name (e.g. "smoothing" for contours); documented with each format.
  std::map<std::string, double> settings;
  /// Bone meshes to snap to, besides those the input names (profiles: --bone).
  std::vector<std::string> bones;
};

/// What the fit did and how faithful it is, for the summary.
struct FitReport {
  std::string input;  ///< the file
  std::string type;   ///< its "type"
  std::string name;   ///< its "name", if any
  std::string units = "mm";
  /// Plain sentences about what was done to the data (never repaired silently).
  std::vector<std::string> notes;
  /// Distance from the input's own points to the fitted solid (e.g. contour points to the
  /// boundary), in `units`; absent where the plug-in has no such measure.
  std::optional<double> data_distance_max, data_distance_rms;
  std::string data_distance_what;  ///< what was measured, for the summary line
};

struct FitResult {
  BSplineSolid solid;  ///< the first (for most inputs the only) region's solid
  FitReport report;
  /// Every region in input order, solids included; fit_input_file fills it with one unnamed entry
  /// (`solid`) for the inputs that make one solid. ({} keeps FitResult{solid, report} free of
  /// -Wmissing-field-initializers.)
  Regions regions{};
};

/// Reads `path`, picks the plug-in from "type", fits. Throws DataError (file, JSON path, reason).
FitResult fit_input_file(const std::filesystem::path& path, const FitOptions& options = {});

/// The same for an input held in memory as JSON text (e.g. profiles being sketched), as if read
/// from `path`: messages name it, and relative bone files resolve against its folder.
FitResult fit_input_text(const std::string& text, const std::filesystem::path& path,
                         const FitOptions& options = {});

/// The input types this build understands, for --help.
std::vector<std::string> input_types();

}  // namespace bsolid::io
