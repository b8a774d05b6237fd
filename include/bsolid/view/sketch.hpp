#pragma once
// Implemented in src/view/sketch.cpp (the window: scene, camera, picking, drawing, replay) and
// src/view/sketch_state.cpp (what is drawn: the curves, undo, the profiles text, the live fit and
// the keys that change them; no VTK).
//
// Interactive sketching of profile curves on bones (bssketch; Sect. 6.2 of the paper). This
// header includes none of VTK; the adapter is src/view/sketch.cpp (library bsolid_view).
//
// A window shows the bones. Keys choose what a click adds to: o origin loop, i insertion loop,
// a axial curve, m middle loop. A click picks the point under the cursor through the depth buffer
// (vtkWorldPointPicker) with only the bones drawn and the clipping planes tight around them; a
// click on the background is a miss, reported. Origin and insertion points lie on the bone
// surface; axial and middle points are lifted off it along the surface normal by `lift`. The axial
// curve saved runs from the origin loop's centroid through the axial points to the insertion
// loop's centroid. Dragging a point moves it along the bone surface; x deletes the point under the
// cursor (else the last), n clears the curve, u undoes, r redoes, s saves, l and f show the
// control lattice and fibres, c resets the camera, h prints help, q quits. The solid is fitted
// again after every change (the profiles input of bsfit, without snapping: the points are on the
// bones already; untangled as bsfit untangles, unless `untangle` is off) and drawn shaded, with
// its fold certificate in the overlay: "no fold (proven)", or FOLDED with the worst point, which a
// marker shows on the solid. A folded solid is drawn so that the user sees the fold they made, but
// never written (`solid`), as bsfit refuses it.
#include <bsolid/io/bone_mesh.hpp>
#include <bsolid/types.hpp>
#include <bsolid/view/render.hpp>

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace bsolid::view {

struct SketchOptions {
  std::vector<std::filesystem::path> bones;  ///< bone meshes besides the profiles file's
  double bone_scale = 1;                     ///< for `bones` (1000: OpenSim metres to mm)
  /// Bone meshes given in memory, in the sketch's units (e.g. an OpenSim model's bodies posed in
  /// ground, io::posed_bone_meshes); the saved profiles file does not list them.
  std::vector<io::BoneMesh> bone_meshes;
  /// Start from these profiles (their bones are drawn too; their origin and insertion points are
  /// snapped onto the bones, as bsfit would).
  std::optional<std::filesystem::path> profiles;
  std::filesystem::path save = "profiles.json";  ///< where s saves
  double lift = 10;          ///< axial and middle points off the bone, model units
  std::optional<View> view;  ///< initial camera from this side (perspective); default anterior
  std::optional<CameraPose> camera;
  std::array<int, 2> size{1000, 800};
  /// Replay this vtkInteractorEventRecorder file ("EventName X Y ctrl shift keycode repeat
  /// keysym" lines), then stop instead of waiting for the user.
  std::optional<std::filesystem::path> play;
  std::optional<std::filesystem::path> record;      ///< record the session's events to this file
  std::optional<std::filesystem::path> screenshot;  ///< PNG of the window at the end
  std::optional<std::filesystem::path> log;         ///< the pick log, besides stderr
  /// The last fitted solid at the end, as a bsfit output (.json, .vtu, ...); none if not fitted
  /// or not proven fold-free.
  std::optional<std::filesystem::path> solid;
  /// Untangle each live fit as bsfit does (off: see the fit as the picks make it, folds included).
  bool untangle = true;
};

struct SketchSummary {
  int picks = 0;              ///< clicks and drags that landed on a bone
  int misses = 0;             ///< clicks on the background
  double worst_error = 0;     ///< largest distance of a depth pick from the exact ray pick
  int depth_bits = 0;         ///< of the window's depth buffer
  int saves = 0;              ///< profiles files written
  int failed_saves = 0;       ///< saves that could not be written (the session goes on)
  std::string save_error;     ///< why the last save failed; empty when it succeeded
  bool solid_fitted = false;  ///< the last state fitted a solid
  bool fold_free = false;     ///< ... and its fold certificate proves it fold-free
  /// The last fit's certificate (describe() of fold_certificate.hpp), with what untangling did.
  std::string certificate;
  bool solid_written = false;  ///< `solid` was written
};

/// Opens the window and runs the session (or the replay). Throws DataError / Error for bad
/// bones, profiles or options before the window opens.
SketchSummary run_sketch(const SketchOptions& options);

}  // namespace bsolid::view
