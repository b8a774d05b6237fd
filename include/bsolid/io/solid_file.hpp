#pragma once
// The solid file (docs/formats/solid.md): a B-spline solid as JSON, the contract other tools and
// languages read.
//   { "format": "bsolid", "version": 1, "units": "mm", "degree": [pu, pv, pw],
//     "periodic": [false, true, false], "knots": [[...], [...], [...]],
//     "control_points": [[x, y, z], ...] }     // u index fastest, then v, then w
#include <bsolid/solid.hpp>

#include <filesystem>
#include <string>

namespace bsolid::io {

struct SolidFile {
  BSplineSolid solid;
  std::string units = "mm";
  std::string name;    ///< optional
  std::string source;  ///< optional: what the solid was fitted from
};

/// Reads and validates a solid file; throws DataError naming the file and JSON path.
SolidFile read_solid_file(const std::filesystem::path& path);

/// The solid file's text (pretty-printed JSON, control points one per line).
std::string solid_file_text(const SolidFile& file);

/// Writes the solid file atomically.
void write_solid_file(const std::filesystem::path& path, const SolidFile& file);

}  // namespace bsolid::io
