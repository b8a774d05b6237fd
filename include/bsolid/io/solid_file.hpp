#pragma once
// Implemented in src/io/solid_file.cpp.
//
// The solid file (docs/formats/solid.md): a B-spline solid as JSON, the contract other tools and
// languages read.
//   { "format": "bsolid", "version": 1, "units": "mm", "degree": [pu, pv, pw],
//     "periodic": [false, true, false], "knots": [[...], [...], [...]],
//     "control_points": [[x, y, z], ...] }     // u index fastest, then v, then w
// A muscle of several regions (e.g. a fibre-set soleus) is the multi-region form, one object with
// the single form's solid keys per region:
//   { "format": "bsolid", "version": 1, "units": "mm", "name": "soleus",
//     "regions": [ { "name": "posterior", "degree": ..., "periodic": ..., "knots": ...,
//                    "control_points": ... }, ... ] }
#include <bsolid/io/named_solid.hpp>
#include <bsolid/solid.hpp>

#include <filesystem>
#include <string>

namespace bsolid::io {

struct SolidFile {
  BSplineSolid solid;
  std::string units = "mm";
  std::string name;    ///< optional
  std::string source;  ///< optional: what the solid was fitted from
  /// The anatomical frame of the coordinates, when known: "LPS" or "RAS" (fitted from a label
  /// volume: +z superior), for pictures' named views; empty: OpenSim's (+y superior).
  std::string frame{};
};

/// A solid file of either form: a single-solid file reads as one region with an empty name.
struct SolidsFile {
  std::string units = "mm";
  std::string name;    ///< the muscle's, optional
  std::string source;  ///< optional
  Regions regions;     ///< at least one; in the multi-region form named, names unique
  /// The regions are muscles of their own (bsfit --labels: one per label), not the parts of one
  /// muscle: fibres and architecture are measured per region, each against its own line of action
  /// (file key "separate_muscles": true).
  bool separate_muscles = false;
  std::string frame{};  ///< as SolidFile::frame
};

/// Reads and validates a solid file; throws DataError naming the file and JSON path. A
/// multi-region file of one region reads as that solid; of several, it is refused at "/regions"
/// (read_solids reads them all: this reader would have to drop some).
SolidFile read_solid_file(const std::filesystem::path& path);

/// Reads and validates a solid file of either form.
SolidsFile read_solids(const std::filesystem::path& path);

/// Throws DataError naming `file` (and the region) when a region encloses no volume: |V| at most
/// 1e-9 of its control points' bounding-box diagonal cubed (all control points in one plane, on a
/// line, or at one point). Fibres, architecture and contraction of such a solid are undefined
/// (their lengths are 0 and their angles NaN); `purpose` says what needed the volume.
void require_volume(const SolidsFile& solids, const std::filesystem::path& file,
                    const std::string& purpose);
void require_volume(const SolidFile& solid, const std::filesystem::path& file,
                    const std::string& purpose);

/// The solid file's text (pretty-printed JSON, control points one per line).
std::string solid_file_text(const SolidFile& file);

/// The text of `file`: the single-solid form when it holds one region without a name (exactly what
/// solid_file_text writes), the multi-region form otherwise. Throws Error for no regions, an empty
/// or repeated region name in the multi-region form.
std::string solids_file_text(const SolidsFile& file);

/// Writes the solid file atomically.
void write_solid_file(const std::filesystem::path& path, const SolidFile& file);
void write_solids(const std::filesystem::path& path, const SolidsFile& file);

}  // namespace bsolid::io
