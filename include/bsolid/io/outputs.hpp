#pragma once
// Implemented in src/io/outputs.cpp (the table) and src/io/outputs/ (one file per library written
// through).
//
// Outputs of a fitted solid, chosen by file extension. The formats are the table in
// src/io/outputs.cpp: output_formats() lists them with what each holds (e.g. .vtu sampled volume
// mesh, .bezier.vtu the exact Bezier cells, .vtp and .obj the boundary surface, .vts the control
// lattice, .json the solid file); docs/formats/outputs.md describes the files. The fold certificate
// a format shows is the regions' own (NamedSolid::certificate), not certified again; see
// OutputFormat::certified. A muscle of several regions (several solids) goes into each output
// whole: the meshes hold every region's cells with a cell array Region (the region's index) and
// field data RegionNames; the solid file takes its multi-region form. A format may hold fewer
// (OutputFormat::max_regions: a .vts is one structured grid, so it takes one region).
#include <bsolid/activation.hpp>
#include <bsolid/io/named_solid.hpp>
#include <bsolid/solid.hpp>

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace bsolid::io {

/// One output format as the table in src/io/outputs.cpp lists it: what --help and the checks before
/// any work know of it.
struct OutputFormat {
  /// In lower case, the first naming the format (".bezier.vtu"); a file name ending in one of them
  /// (any case) picks it.
  std::vector<std::string> extensions;
  std::string description;      ///< what the file holds, one line for --help
  std::size_t max_regions = 0;  ///< the most regions one file holds; 0: any number
  bool sampled = false;         ///< sampled at OutputOptions::resolution (the others are exact)
  /// Shows the fold certificate (the .vtu's FoldSign and its exact zeros on a collapsed face): the
  /// writer takes each region's NamedSolid::certificate (a fit's, computed when it was fitted);
  /// a region without one is certified once for all the outputs of a write.
  bool certified = false;
};

/// The formats write_outputs writes, in the table's order.
std::vector<OutputFormat> output_formats();

/// Extra point data of the .vtu volume mesh: a named scalar at (region index, material point).
struct PointField {
  std::string name;
  std::function<double(std::size_t region, const MaterialCoords& material)> value;
};

/// An activation field per region (activation.hpp) as the point data "Activation".
inline PointField activation_point_field(std::vector<ScalarField> per_region) {
  return {"Activation",
          [f = std::move(per_region)](std::size_t r, const MaterialCoords& m) { return f[r](m); }};
}

struct OutputOptions {
  /// Samples per direction for the sampled formats (OutputFormat::sampled); by default 4 per knot
  /// span (+1 on open directions).
  std::optional<std::array<int, 3>> resolution;
  std::string units = "mm";
  std::string name;
  std::string source;
  /// Extra point data of the .vtu (e.g. activation_point_field); none by default. The other
  /// formats have no use for it.
  std::vector<PointField> point_fields{};
  /// The solid file: the regions are muscles of their own (SolidsFile::separate_muscles).
  bool separate_muscles = false;
  /// The solid file: the coordinates' anatomical frame (SolidFile::frame), e.g. "LPS".
  std::string frame{};
};

/// The format written for this path's extension, by its name (its first extension: ".vtu",
/// ".bezier.vtu", ...); throws Error naming the path for an unknown one.
std::string output_kind(const std::filesystem::path& path);

/// Checks before any work that every output has a known extension and a writable folder, and,
/// when the region count is known, that it fits every output (OutputFormat::max_regions).
void check_output_paths(const std::vector<std::filesystem::path>& paths);
void check_output_paths(const std::vector<std::filesystem::path>& paths, std::size_t regions);

/// The mesh resolution used for `solid` under `options`.
std::array<int, 3> output_resolution(const BSplineSolid& solid, const OutputOptions& options);

/// Writes the format that `path`'s name picks into the file `to`, directly (not atomically), with
/// the checks of write_outputs but for the folder: for a caller that stages files of its own with
/// the outputs through write_all_atomically (bsfit's --save-contours), whose temporaries keep only
/// the last extension ("a.bezier.tmp123.vtu" would be taken for a sampled .vtu).
void write_output_to(const std::filesystem::path& to, const std::filesystem::path& path,
                     const Regions& regions, const OutputOptions& options = {});

/// Writes one output atomically (temporary file, then rename).
void write_output(const std::filesystem::path& path, const BSplineSolid& solid,
                  const OutputOptions& options = {});

/// Writes several outputs as one: all to temporaries first, then all renamed, so a failure in any
/// leaves none of them (and no temporary) behind.
void write_outputs(const std::vector<std::filesystem::path>& paths, const BSplineSolid& solid,
                   const OutputOptions& options = {});

/// The same for a muscle of several regions (at least one), all of them in every output (see the
/// file comment); a single unnamed region writes exactly what the single-solid overload writes,
/// plus a Region cell array of zeros in the meshes.
void write_outputs(const std::vector<std::filesystem::path>& paths, const Regions& regions,
                   const OutputOptions& options = {});

/// The extensions write_output understands (every format's), for --help.
std::vector<std::string> output_extensions();

}  // namespace bsolid::io
