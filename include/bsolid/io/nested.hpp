#pragma once
// Implemented in src/io/nested.cpp.
//
// Nesting (Sect. 7, nesting.hpp) as files: a model embedded in an enveloping solid, stored as the
// material coordinates of its points (the nested file, docs/formats/nested.md), and re-evaluated in
// a changed envelope. The model is a solid file (its control points are embedded), a triangle mesh
// (.obj .off .ply .stl .vtp) or fibre polylines (.vtp from bsfibres, .obj polylines).
#include <bsolid/inversion.hpp>
#include <bsolid/io/solid_file.hpp>
#include <bsolid/nesting.hpp>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace bsolid::io {

enum class EmbeddedKind { Solid, Mesh, Fibres };

/// A model to embed: a solid's regions, or a mesh's triangles, or polylines, over `points`.
struct EmbeddedModel {
  EmbeddedKind kind = EmbeddedKind::Mesh;
  /// Model units; for a solid its control points (stored order, region after region).
  std::vector<Point> points;
  SolidsFile solids;                          ///< kind Solid: the regions (knots, names)
  std::vector<std::array<int, 3>> triangles;  ///< kind Mesh
  std::vector<std::vector<int>> polylines;    ///< kind Fibres: point indices per fibre
  std::string source;                         ///< the file's name
  /// How far the file's coordinates may be from the model they were written from: 2^-22 times
  /// the largest coordinate's magnitude (two to four float ulps there) for formats written in
  /// single precision (.obj .off .ply .stl, Float32 .vtp points), 0 for a solid file (17 digits,
  /// exact). bsembed's default
  /// tolerance is at least this, so bsfit's own .obj of the envelope counts as inside it.
  double precision = 0;
};

/// Reads a model by extension: .json (solid file), .obj .off .ply .stl (meshes, OpenMesh; an .obj
/// of "l" lines only is read as fibres), .vtp (polylines as fibres, else polygons as a mesh).
/// Throws DataError naming the file.
EmbeddedModel read_embeddable(const std::filesystem::path& path);

/// A nested file: the model, its embedding, and the envelope's lattice shape it was made in.
struct NestedFile {
  EmbeddedModel inner;
  Embedding embedding;
  std::string units = "mm";
  std::string outer_source;            ///< the envelope's file name
  std::array<int, 3> outer_degree{};   ///< the envelope's, to check a deformed envelope against
  std::array<int, 3> outer_control{};  ///< distinct control points per direction
  std::array<bool, 3> outer_periodic{};
};

/// The nested file's text and reader (docs/formats/nested.md); the reader throws DataError.
void write_nested(const std::filesystem::path& path, const NestedFile& file);
NestedFile read_nested(const std::filesystem::path& path);

/// Throws DataError(outer_file, "", reason) unless `outer` has the lattice the file was embedded
/// in.
void check_outer(const NestedFile& file, const BSplineSolid& outer, const std::string& outer_file);

/// The extensions write_deformed takes for a kind, for --help and checks.
std::vector<std::string> deformed_extensions(EmbeddedKind kind);

/// Re-evaluates the model in `outer` and writes every path (all or none): a solid to any solid
/// output (outputs.hpp), a mesh to .obj or .vtp, fibres to .vtp or .obj; the meshes carry the
/// envelope's MaterialCoordinates as point data.
void write_deformed(const std::vector<std::filesystem::path>& paths, const NestedFile& file,
                    const BSplineSolid& outer);

}  // namespace bsolid::io
