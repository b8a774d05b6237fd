#pragma once
// Private: the input plug-ins and output writers that fit_input.cpp and outputs.cpp dispatch to.
#include <bsolid/io/fibre_output.hpp>
#include <bsolid/io/fit_input.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/io/solid_file.hpp>

#include "json_util.hpp"

namespace bsolid::io::detail {

// Input plug-ins: `root` is the parsed file (an object with its "type" checked).
FitResult fit_grid_input(const Node& root, const FitOptions& options);
FitResult fit_contours_input(const Node& root, const FitOptions& options);
FitResult fit_fibres_input(const Node& root, const FitOptions& options);
FitResult fit_profiles_input(const Node& root, const FitOptions& options);

// A solid file's object of either form (the file's root, or one embedded in another file, such as
// a nested file's "inner"); `regions_path`, when given, receives the JSON path of "regions".
SolidsFile read_solids_node(const Node& root, std::string* regions_path = nullptr);

// Output writers: each writes `path` directly (the caller makes it atomic). The meshes take every
// region, each sampled at output_resolution(its solid, options).
void write_vtu(const std::filesystem::path& path, const Regions& regions,
               const OutputOptions& options);
void write_vtp(const std::filesystem::path& path, const Regions& regions,
               const OutputOptions& options);
void write_obj(const std::filesystem::path& path, const Regions& regions,
               const OutputOptions& options);
void write_vts(const std::filesystem::path& path, const BSplineSolid& solid,
               const OutputOptions& options);
void write_fibres_vtp(const std::filesystem::path& path, const MuscleFibres& fibres,
                      const FibreOutputOptions& options);

}  // namespace bsolid::io::detail
