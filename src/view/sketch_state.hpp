#pragma once
// Inside bsolid_view: what bssketch's user has drawn and what follows from it, apart from the
// window that shows it (sketch.cpp): the four curves, the undo history, the profiles text, the live
// fit with its certificate, and the keys that only change these. Includes no VTK, so that
// tests/view_sketch_state.cpp tests it without a window.
#include <bsolid/io/bone_mesh.hpp>
#include <bsolid/io/named_solid.hpp>
#include <bsolid/types.hpp>
#include <bsolid/view/sketch.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace bsolid::io {
struct FitResult;
}

namespace bsolid::view::detail {

class SketchState {
 public:
  enum Part { Origin, Insertion, Axial, Middle };
  static const char* part_name(Part p);
  /// What the user has drawn, by Part: Axial holds the inner points only (its ends are the loops'
  /// centroids).
  using Curves = std::array<std::vector<Point>, 4>;
  struct BoneFile {
    std::filesystem::path path;
    double scale = 1;
  };
  using Lines = std::function<void(const std::string&)>;

  /// `save`: where s saves (the saved bones are relative to its folder; the live fit's messages
  /// name it). `untangle`: SketchOptions::untangle. `say` takes the status lines (what each action
  /// did), `log` the live fit's lines, which the caller keeps in its log alone.
  SketchState(std::filesystem::path save, bool untangle, Lines say = {}, Lines log = {});

  // ---- loading ----
  void add_bone_file(const std::filesystem::path& path, double scale);
  /// Reads a profiles file: its curves (the axial curve without its ends), units, name, fit block
  /// and bones (after those added). Throws DataError.
  void load_profiles(const std::filesystem::path& file);
  /// Moves the origin and insertion points onto the bones, as bsfit's snapping would, and says how
  /// far for each loop that has points.
  void snap_loops(const io::BoneSet& bones);

  const std::vector<BoneFile>& bone_files() const { return bone_files_; }
  const std::string& units() const { return units_; }
  const std::string& name() const { return name_; }
  const Curves& curves() const { return curves_; }
  Part mode() const { return mode_; }
  /// Whether the current curve's points lie on the bones (the loops) or stand off them.
  bool on_bone() const { return mode_ == Origin || mode_ == Insertion; }
  bool show_lattice() const { return show_lattice_; }
  bool show_fibres() const { return show_fibres_; }
  std::size_t undo_depth() const { return undo_.size(); }
  std::size_t redo_depth() const { return redo_.size(); }

  // ---- edits of the current curve: each is one undo state, and the solid is fitted again ----
  void set_mode(Part p);
  void add(const Point& p);
  /// Moves point `index` during a drag; the drag's first move makes its one undo state. No refit
  /// until end_move, so that a drag stays quick.
  void move(int index, const Point& p);
  /// Ends a drag: fits again if it moved a point; returns whether it did.
  bool end_move();
  /// Deletes point `index`, the last when `index` < 0. Requires a point.
  void remove(int index);
  /// Deletes every point. Requires a point.
  void clear();
  /// False, changing nothing, when there is nothing to undo (redo).
  bool undo();
  bool redo();

  // ---- keys ----
  /// What the window still has to do after a key.
  enum class KeyEffect { None, Redraw, Camera, Quit };
  /// Acts on a key (as bssketch's help lists them); `point_under_cursor` (-1: none) is asked only
  /// for a delete.
  KeyEffect key(const std::string& sym, bool ctrl, const std::function<int()>& point_under_cursor);

  // ---- the live fit ----
  /// Fits the curves as bsfit fits the profiles text (folds allowed, so that the user sees them);
  /// needs 3 origin and 3 insertion points. Logs fit_message().
  void refit();
  /// The last fit's regions (one), none when it did not fit.
  const std::optional<io::Regions>& solid() const { return solid_; }
  /// The worst fold of the last fit, if it folds.
  const std::optional<Point>& fold_at() const { return fold_at_; }
  /// What the last fit made, or why it made nothing, and its certificate line.
  const std::string& fit_message() const { return fit_message_; }
  bool fold_free() const { return fold_free_; }
  /// The last fit's certificate (describe()) with what untangling did; empty when not fitted.
  const std::string& certificate() const { return certificate_; }

  // ---- saving ----
  /// The profiles file of the curves, the bones listed; `as_saved`: as saved (the fit block as
  /// loaded), else as fitted live (no snapping: the points are on the bones already; the bones
  /// give the leads' normals).
  std::string profiles_text(bool as_saved) const;
  /// Writes profiles_text(true) atomically to `save`. Throws Error when it cannot.
  void save();
  /// The summary's saves and fit fields.
  void report(SketchSummary& s) const;

 private:
  void push();  // the current curves become a new undo state
  void certify(const io::FitResult& r);
  void say(const std::string& line) const;
  void save_reporting_errors();

  std::filesystem::path save_path_;
  bool untangle_;
  Lines say_, log_;
  std::vector<BoneFile> bone_files_;
  std::string units_ = "mm", name_;
  nlohmann::json fit_block_;
  Curves curves_;
  std::vector<Curves> undo_, redo_;
  Part mode_ = Origin;
  bool show_lattice_ = false, show_fibres_ = false, drag_pushed_ = false;
  std::optional<io::Regions> solid_;
  std::optional<Point> fold_at_;
  std::string fit_message_, certificate_;
  bool fold_free_ = false;
  int saves_ = 0, failed_saves_ = 0;
  std::string save_error_;
};

}  // namespace bsolid::view::detail
