#pragma once
// Implemented in src/io/fibre_output.cpp (the .vtp and .bezier.vtu writers in
// src/io/outputs/vtk.cpp).
//
// Fibres traced in a muscle's solids (bsfibres; Sect. 5.2, Fig. 7) as polylines, chosen by
// extension (docs/formats/outputs.md, "Fibres"):
//   .vtp  VTK polylines with cell data Length, PennationAngle and AttachmentAngle (origin and
//         insertion ends, degrees), Region and Seed (u, v), point data MaterialCoordinates
//   .bezier.vtu  the fibres exactly, as VTK_BEZIER_CURVE cells (one per knot span of each fibre)
//         with cell data Fibre, Region, Seed and Length, point data MaterialCoordinates
//   .obj  OBJ polylines ("l"), one group ("g") per region, each fibre's data in a comment line
#include <bsolid/architecture.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace bsolid::io {

struct FibreOutputOptions {
  std::string units = "mm";
  std::string name;                       ///< the muscle's
  std::string source;                     ///< the solid file the fibres were traced in
  std::vector<std::string> region_names;  ///< one per region of the MuscleFibres, may be empty
  std::string seeds;                      ///< how the seeds were chosen ("sobol", "random", "grid")
};

/// The extensions write_fibre_outputs understands.
std::vector<std::string> fibre_output_extensions();

/// Checks before any work that every path has a known extension and a writable folder.
void check_fibre_output_paths(const std::vector<std::filesystem::path>& paths);

/// Writes every path (all to temporaries first, then all renamed: a failure leaves none).
void write_fibre_outputs(const std::vector<std::filesystem::path>& paths,
                         const MuscleFibres& fibres, const FibreOutputOptions& options = {});

}  // namespace bsolid::io
