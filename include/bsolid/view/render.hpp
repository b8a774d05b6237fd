#pragma once
// Implemented in src/view/render.cpp.
//
// Pictures of solids, fibres and bones (bsrender): the inputs drawn off screen with VTK and saved
// as a PNG. This header includes none of VTK; the adapter is src/view/render.cpp (library
// bsolid_view, which alone links VTK's rendering modules).
//
// Anatomical frame (OpenSim's, for a right leg): +x anterior, +y superior, +z lateral. A named
// view puts the camera on that side of the scene looking at its centre, with a parallel
// projection so that lengths on the picture are proportional to lengths in the model:
//   anterior  camera at +x, up +y        posterior camera at -x, up +y
//   lateral   camera at +z, up +y        medial    camera at -z, up +y
//   superior  camera at +y, up +x        inferior  camera at -y, up +x
// (so anterior is at the top of the superior and inferior views); right and left are the
// lateral and medial views of that right leg.
//
// Solid files fitted from a label volume declare the image's frame ("frame": "LPS" or "RAS",
// +z superior); the named views then follow it (LPS: +x left, +y posterior; RAS: +x right, +y
// anterior): anterior, posterior, left and right with up +z, superior and inferior with anterior
// up. Lateral and medial depend on the muscle's side there, so they are refused: use left or right.
#include <bsolid/types.hpp>

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace bsolid::view {

enum class View { Anterior, Posterior, Lateral, Medial, Superior, Inferior, Left, Right };

/// The names of the views, in enum order ("anterior", ..., "inferior").
std::vector<std::string> view_names();
/// The view called `name`; throws Error listing the names for an unknown one.
View parse_view(const std::string& name);

/// A perspective camera: where it is, what it looks at, which way is up (model units).
struct CameraPose {
  Point position{0.0};
  Point focal{0.0};
  Vector up{0, 1, 0};
};

/// What an input file is drawn as, chosen from its extension and content (see input_kind).
enum class InputKind {
  Solid,   ///< .json solid file (docs/formats/solid.md): its boundary surface, every region
  Volume,  ///< .vtu volume mesh (bsfit's output): its outer surface, with its point data
  Fibres,  ///< .vtp of polylines (bsfibres' output): tubes
  Mesh,    ///< .vtp of polygons, .obj .off .ply .stl: a surface (a bone, a bsfit surface)
};

struct RenderOptions {
  std::optional<View> view;  ///< default anterior when no camera is given either
  std::optional<CameraPose> camera;
  /// Overrides a named view's up (model axes; made perpendicular to the view direction). Data in
  /// an image frame (LPS/RAS: superior +z) needs it, since the named views assume OpenSim's +y.
  std::optional<Vector> up;
  /// Colour by this point or cell field of the inputs that have it ("NAME", or "NAME:K" for
  /// component K of a vector field: a vector field without K is an error that lists its
  /// components, never its magnitude), with a colour bar. Maps: viridis, but cool-warm centred on
  /// 0 (a range symmetric about 0) for JacobianDeterminant. Empty: fixed colours (region colours,
  /// else a palette). A solid file offers JacobianDeterminant (model units^3), MaterialCoordinates
  /// and Region.
  std::string color;
  std::array<int, 2> size{800, 600};  ///< picture width and height, pixels
  double mesh_scale = 1.0;            ///< multiplies mesh coordinates (1000: OpenSim metres to mm)
  double tube_radius = 0;             ///< fibre tube radius, model units; 0: 0.25% of the scene
  bool color_bar = true;              ///< with `color`
  /// A legend naming every thing drawn in a fixed colour (region or input), when there are two or
  /// more.
  bool legend = true;
  /// Stripes along the fibre direction (w) on the inputs with texture coordinates: solid files
  /// and bsfit's .vtp surfaces (TCoords, from (v, w)).
  bool striations = false;
};

/// The kind an input is drawn as; throws Error naming the file for an unknown extension. A .vtp
/// is read to tell fibres (lines only) from surfaces.
InputKind input_kind(const std::filesystem::path& path);

/// One line of the legend: a region of a solid file or an input, and its colour (sRGB in [0, 1]).
struct LegendEntry {
  std::string label;
  std::array<double, 3> color{};
};

/// What render_png drew: for the summary line and for tests.
struct RenderSummary {
  std::vector<InputKind> kinds;                 ///< one per input
  std::array<double, 2> color_range{0.0, 0.0};  ///< the colour bar's range (with `color`)
  std::array<double, 2> value_range{0.0, 0.0};  ///< the field's values (with `color`)
  std::string color_title;                      ///< the bar's title: NAME, or NAME[K]
  std::string color_map;                        ///< "viridis" or "cool-warm"
  /// The frame the named view followed: "LPS" or "RAS" (declared by the solid files), or "" for
  /// OpenSim's.
  std::string frame;
  std::vector<std::string> colored;  ///< inputs that had the field (with `color`)
  /// Everything drawn in a fixed colour, in input order (shown as a legend when there are two or
  /// more and RenderOptions::legend).
  std::vector<LegendEntry> entries;
  bool legend = false;                ///< a legend was drawn
  std::vector<std::string> striated;  ///< inputs drawn with striations
};

/// Reads every input (all before any drawing; a bad one throws DataError or Error naming it),
/// draws them off screen with `options` and writes the picture to `png` atomically. Throws Error
/// when `options.color` is given and no input has that field (the message lists the fields they
/// have), and when there is no X display (call ensure_display first).
RenderSummary render_png(const std::vector<std::filesystem::path>& inputs,
                         const std::filesystem::path& png, const RenderOptions& options = {});

}  // namespace bsolid::view
