#pragma once
// Private: the input plug-ins and output writers that fit_input.cpp and outputs.cpp dispatch to
// (their tables).
#include <bsolid/io/fibre_output.hpp>
#include <bsolid/io/fit_input.hpp>
#include <bsolid/io/fit_labels.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/io/solid_file.hpp>

#include "io/json_util.hpp"

namespace bsolid::io::detail {

// Input plug-ins: `root` is the parsed file (an object with its "type" checked).
FitResult fit_grid_input(const Node& root, const FitOptions& options);
FitResult fit_contours_input(const Node& root, const FitOptions& options);
FitResult fit_fibres_input(const Node& root, const FitOptions& options);
FitResult fit_profiles_input(const Node& root, const FitOptions& options);
// Inputs that are not JSON: label volumes (inputs/volume.cpp) and surface meshes (inputs/mesh.cpp).
FitResult fit_volume_input(const std::filesystem::path& path, const FitOptions& options);
FitResult fit_mesh_input(const std::filesystem::path& path, const FitOptions& options);
// Every selected label of a label volume (inputs/volume.cpp), each finished by `finished`.
LabelsFit fit_volume_labels(const std::filesystem::path& path, const LabelSelection& selection,
                            const FitOptions& options, const LabelProgress& progress);
// The last stage of every fit (fit_input.cpp), the one place a fit is certified: the fold
// certificate of each region, untangling where it finds a fold (contour, label-volume and mesh
// fits; said in the notes and in FitResult::untangling), each region's final certificate in its
// NamedSolid::certificate, and the refusal (DataError) of a fit not proven fold-free unless
// FitOptions::allow_folds.
FitResult finished(FitResult r, const FitOptions& options);

// A solid file's object of either form (the file's root, or one embedded in another file, such as
// a nested file's "inner"); `regions_path`, when given, receives the JSON path of "regions".
SolidsFile read_solids_node(const Node& root, std::string* regions_path = nullptr);

// Output writers, the table of outputs.cpp: each writes `path` directly (the caller makes it
// atomic). The meshes take every region, each sampled at output_resolution(its solid, options).
void write_vtu(const std::filesystem::path& path, const Regions& regions,
               const OutputOptions& options);
// Exact: VTK_BEZIER_HEXAHEDRON cells, one per knot-span box of each region (bezier.hpp).
void write_bezier_vtu(const std::filesystem::path& path, const Regions& regions,
                      const OutputOptions& options);
void write_vtp(const std::filesystem::path& path, const Regions& regions,
               const OutputOptions& options);
void write_obj(const std::filesystem::path& path, const Regions& regions,
               const OutputOptions& options);
// The first region's control lattice (the table gives .vts one region).
void write_vts(const std::filesystem::path& path, const Regions& regions,
               const OutputOptions& options);
// The solid file (solid_file.cpp) of every region, with options' units, name and source.
void write_solids_output(const std::filesystem::path& path, const Regions& regions,
                         const OutputOptions& options);
void write_fibres_vtp(const std::filesystem::path& path, const MuscleFibres& fibres,
                      const FibreOutputOptions& options);
// Exact: VTK_BEZIER_CURVE cells, one per knot span of each fibre.
void write_fibres_bezier_vtu(const std::filesystem::path& path, const MuscleFibres& fibres,
                             const FibreOutputOptions& options);

}  // namespace bsolid::io::detail
