#pragma once
// Implemented in src/io/fit_input.cpp (the input table, the last stage of every fit) and
// src/io/inputs/ (one file per input kind; a label volume's parts beside volume.cpp).
//
// Input files for bsfit: a JSON object whose "type" picks the plug-in that turns it into a solid
// (docs/formats/): "grid" (spatial points for Eq. 2 directly), "contours" (Sect. 4), "fibres"
// (Sect. 5, one solid per region), and the plug-ins that follow.
#include <bsolid/contour_correspondence.hpp>
#include <bsolid/fit.hpp>
#include <bsolid/io/bone_mesh.hpp>
#include <bsolid/io/named_solid.hpp>
#include <bsolid/section_map.hpp>
#include <bsolid/solid.hpp>

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace bsolid::io {

/// The fewest slicing planes a surface mesh is cut by (FitOptions::slices): fewer make no stack
/// of contours to fit. bsfit's --slices refuses fewer as a usage error, the mesh fit as bad data.
inline constexpr int kMinSlicingPlanes = 3;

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
  /// Bone meshes given in memory, in metres (profiles: the bones of an OpenSim model posed in
  /// ground, --osim MODEL --bodies A,B; see io/osim.hpp); the reader converts them to the file's
  /// units (mm, cm or m).
  std::vector<BoneMesh> bone_meshes_m;
  /// An axial curve in place of the file's, in metres (profiles: a muscle's path in an OpenSim
  /// model, --path MUSCLE), with what it is for the notes. The file's "axial" is then optional.
  std::optional<std::vector<Point>> axial_m;
  std::string axial_what;
  /// Label volumes: the label to fit (--label; default the only nonzero one; several at once:
  /// io/fit_labels.hpp) and the image axis
  /// 0, 1, 2 (i, j, k) to slice along (--slice-axis; default the one the field of view cuts the
  /// label across, else the one nearest its principal axis: docs/formats/volumes.md).
  std::optional<long long> label;
  std::optional<int> slice_axis;
  /// Label volumes: a label whose slices hold several pieces that run on for several slices (the
  /// two heads of a gastrocnemius) is split into branches tracked from slice to slice by overlap,
  /// each a solid, one region per branch, meeting where they merge (--no-branches: off, keeping
  /// only the largest piece of each slice, with a WARNING).
  bool branches = true;
  /// Surface meshes: the long axis to slice along (--axis; default the principal axis of the
  /// enclosed volume) and the number of slicing planes (--slices, at least kMinSlicingPlanes).
  std::optional<Vector> axis;
  std::optional<int> slices;
  /// Contour stacks (contours, label volumes, meshes): the geometric tolerance the control counts
  /// are chosen for, in the input's units (--tolerance; default: half the in-plane pixel for a
  /// label volume, a fifth of the mean edge for a mesh, half the median edge for contours).
  std::optional<double> tolerance;
  /// When the fold certificate finds a fold in a fit of contours (a contours file, a label volume,
  /// a mesh), move control points as little as possible until it proves none (io/untangle.hpp); the
  /// notes say how far the boundary moved (--no-untangle: off). Fibre-set and profile fits are
  /// reported, not changed: their parameterisation is their fibres and curves.
  bool untangle = true;
  /// A fit whose final solid (after untangling) the fold certificate does not prove fold-free
  /// (folded, or undetermined) is refused: fit_input_file throws DataError naming the fold, and
  /// fit_labels refuses that label with the same reason. With allow_folds it is kept and returned
  /// with its certificate, for the caller to warn about (bsfit --allow-folds).
  bool allow_folds = false;
  /// Contour stacks (contours, label volumes, meshes): how u runs across each slice (--section-map;
  /// see ContourCvsfOptions::section_map). Auto keeps the paper's radial map on slices that are
  /// star-shaped about their centroid and maps the others one-to-one.
  /// Auto by default: on the shared real cases it proved fold-free (directly or after
  /// untangling) where the radial map folded slices that wrap (TotalSegmentator's label 87).
  SectionMapKind section_map = SectionMapKind::Auto;
  /// Contour stacks: how each contour's v corresponds to the one below's (--correspondence; see
  /// ContourCvsfOptions::correspondence): Matched by default; Shift is the paper's re-indexing
  /// alone.
  ContourCorrespondence correspondence = ContourCorrespondence::Matched;
  /// What the caller calls each option, for messages, by the name of its field here (or of its
  /// `settings` key): "label", "slice_axis", "axis", "slices", "tolerance", "control", "degree",
  /// "section_map", "bones", "bone_meshes_m", "axial_m", "smoothing", "end_tolerance", "untangle",
  /// "allow_folds". A name not
  /// in the map is the field's own (as the Python keywords are); bsfit maps them to its flags
  /// (--label ...), so the library's messages name the data and the tools add their flag names.
  std::map<std::string, std::string> option_names{};
  std::string option_name(const std::string& field) const {
    const auto it = option_names.find(field);
    return it == option_names.end() ? field : it->second;
  }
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
  /// Label volumes and surface meshes: the two-sided distance between the solid's boundary surface
  /// (u = 1 and the end caps, tessellated) and the source surface (`surface_what`): Hausdorff
  /// (largest over both surfaces' vertices and triangle centroids) and RMS (each surface's
  /// area-weighted mean square at its triangle centroids, the two averaged), in `units`.
  std::optional<double> surface_hausdorff, surface_rms;
  std::string surface_what;
  /// The volume the source encloses (mesh volume; voxel count x voxel volume), in units^3.
  std::optional<double> source_volume;
  std::string source_volume_what;
  /// Label volumes: the label's voxels kept touch a face of the image (any of the six), so the
  /// field of view cuts the muscle there (the notes say where and how many voxels).
  bool cut_by_field_of_view = false;
  /// Those faces, in the order i = 0, i = max, j = 0, ..., k = max: "i=0", "k=25" (index values).
  std::vector<std::string> cut_faces{};
  /// The coordinates' anatomical frame when the input declares one: "LPS" or "RAS" (label
  /// volumes: a NRRD's space, NIfTI's RAS, MetaImage's LPS); empty otherwise.
  std::string frame{};
};

/// What the last stage of a fit (untangling, io/untangle.hpp) did to one region.
struct Untangling {
  enum class Status {
    NotNeeded,      ///< the fit was proven fold-free as it came
    Off,            ///< not proven fold-free, and untangling was off (FitOptions::untangle)
    NotApplicable,  ///< not proven fold-free, and its plug-in forbids moving it (UntanglePolicy)
    Untangled,      ///< moved until the certificate proved it fold-free; the moved solid is kept
    Failed,         ///< tried and could not prove it fold-free; the fit is kept as it was
  };
  Status status = Status::NotNeeded;
  int rounds = 0;  ///< rounds of (solve, certify) run (Untangled, Failed)
  /// Untangled: the largest control point displacement and the boundary's movement (max, RMS),
  /// in the report's units; 0 otherwise (nothing kept moved).
  double control_max = 0, boundary_max = 0, boundary_rms = 0;
  bool moved() const { return status == Status::Untangled; }
  bool tried() const { return status == Status::Untangled || status == Status::Failed; }
};

/// Whether the last stage of a fit may move control points to remove a fold (io/untangle.hpp),
/// decided by the plug-in that made the fit, the one place that knows what its parameterisation
/// means. The default is no: a fit is moved only where its plug-in says so.
struct UntanglePolicy {
  bool allowed = false;         ///< contour stacks (contours, label volumes, meshes), profiles
  bool keep_axis_ends = false;  ///< profiles: the attachment points (the axis's ends) stay
  /// Why not, when not allowed, for the notes and the refusal.
  std::string why_not = "this input's parameterisation is its data";
};

struct FitResult {
  BSplineSolid solid;  ///< the first (for most inputs the only) region's solid
  FitReport report;
  /// Every region in input order, solids included; fit_input_file fills it with one unnamed entry
  /// (`solid`) for the inputs that make one solid. ({} keeps FitResult{solid, report} free of
  /// -Wmissing-field-initializers.) Each region of a finished fit (fit_input_file, fit_labels)
  /// carries the fold certificate of its final solid (NamedSolid::certificate), computed once in
  /// the fit's last stage; reports and writers use it.
  Regions regions{};
  /// What untangling did, one entry per region in the same order (finished fits only).
  std::vector<Untangling> untangling{};
  /// The contours fitted, bottom to top, for the inputs that are contour stacks or are sliced into
  /// one (contours, label volumes, surface meshes); empty otherwise.
  std::vector<std::vector<Point>> contours{};
  /// Set by the plug-in; read by the fit's last stage.
  UntanglePolicy untangle_policy{};
};

/// Reads `path` and fits. The extension picks the input kind: .json files go to the plug-in their
/// "type" names; label volumes (.nrrd .nii .nii.gz .mha .mhd .vti, docs/formats/volumes.md) and
/// surface meshes (.stl .obj .ply .off .vtp, docs/formats/meshes.md) are sliced into contours for
/// the contour pipeline. Throws DataError (file, JSON path or "", reason), also when the final
/// solid is not proven fold-free and FitOptions::allow_folds is off (the reason names the fold:
/// worst det J, its (u, v, w), the folded volume fraction, and what untangling did).
FitResult fit_input_file(const std::filesystem::path& path, const FitOptions& options = {});

/// The same for an input held in memory as JSON text (e.g. profiles being sketched), as if read
/// from `path`: messages name it, and relative bone files resolve against its folder.
FitResult fit_input_text(const std::string& text, const std::filesystem::path& path,
                         const FitOptions& options = {});

/// The input types this build understands, for --help.
std::vector<std::string> input_types();
/// The file extensions of label volumes and of surface meshes fit_input_file reads.
std::vector<std::string> volume_extensions();
std::vector<std::string> mesh_extensions();

/// What an input file is, by its name: the one table of input kinds (the extensions above), which
/// fit_input_file, fit_labels and bsrender's mesh inputs ask.
enum class InputFileKind {
  Json,         ///< .json: the plug-in its "type" names
  LabelVolume,  ///< volume_extensions()
  SurfaceMesh,  ///< mesh_extensions()
  Unknown,
};
/// The kind of `path` by its extension, in any case (".nii.gz" taken whole).
InputFileKind input_file_kind(const std::filesystem::path& path);

/// Writes `contours` (e.g. FitResult::contours) as a "contours" input file (docs/formats/
/// contours.md), atomically; `name` and `source` are recorded when not empty.
void write_contours_file(const std::filesystem::path& path,
                         const std::vector<std::vector<Point>>& contours, const std::string& units,
                         const std::string& name, const std::string& source);

}  // namespace bsolid::io
