// bssketch's window (include/bsolid/view/sketch.hpp): bones, the curves being sketched, the solid
// fitted to them, a custom interactor style for picking, dragging and the keys.
#include "scene.hpp"

#include "io/json_util.hpp"
#include "io/path_util.hpp"

#include <bsolid/errors.hpp>
#include <bsolid/fold_certificate.hpp>
#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/fit_input.hpp>
#include <bsolid/io/limits.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/picking.hpp>
#include <bsolid/view/display.hpp>
#include <bsolid/view/sketch.hpp>

#include <nlohmann/json.hpp>

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkGlyph3D.h>
#include <vtkInteractorEventRecorder.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper.h>
#include <vtkPropCollection.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkWorldPointPicker.h>

#include <algorithm>
#include <cassert>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace bsolid::view {

namespace {

enum Part { Origin, Insertion, Axial, Middle };
const char* const kPartNames[] = {"origin", "insertion", "axial", "middle"};
const double kPartColours[4][3] = {
    {0.1, 0.7, 0.2}, {0.15, 0.35, 0.9}, {0.95, 0.8, 0.1}, {0.8, 0.2, 0.8}};

// What the user has drawn: axial holds the inner points only (its ends are the loops' centroids).
using Curves = std::array<std::vector<Point>, 4>;

Point centroid(const std::vector<Point>& p) {
  Point c(0.0);
  for (const Point& x : p) c += x;
  return c / static_cast<double>(std::max<std::size_t>(p.size(), 1));
}

nlohmann::json points_json(const std::vector<Point>& p) {
  nlohmann::json a = nlohmann::json::array();
  for (const Point& x : p) a.push_back({x.x, x.y, x.z});
  return a;
}

struct Bone {
  std::filesystem::path path;
  double scale = 1;
};

class Sketch;

// Left click: add a point (press and release within 3 pixels); left drag on a point of the
// current curve: move it along the bones; left drag elsewhere: rotate (trackball).
class SketchStyle : public vtkInteractorStyleTrackballCamera {
 public:
  static SketchStyle* New();
  vtkTypeMacro(SketchStyle, vtkInteractorStyleTrackballCamera) Sketch* sketch = nullptr;
  void OnLeftButtonDown() override;
  void OnLeftButtonUp() override;
  void OnMouseMove() override;
  void OnKeyPress() override;
  void OnChar() override {}  // the trackball's own keys (w, s, e, ...) would clash with ours

 private:
  int press_[2] = {0, 0};
  int dragging_ = -1;
  bool rotating_ = false;
};
vtkStandardNewMacro(SketchStyle)

    class Sketch {
 public:
  explicit Sketch(const SketchOptions& o) : options_(o) {}

  SketchSummary run();
  SketchSummary run_checked();  // run() once the paths are checked and the log is open

  // Called by the style.
  int point_near(int x, int y) const;
  void click(int x, int y);
  /// Moves point `index` of the current curve to the bone under (x, y); `done` ends the drag and
  /// returns whether it moved the point at all.
  bool drag(int index, int x, int y, bool done);
  void key(const std::string& sym, bool ctrl);

 private:
  void load();
  void build_scene();
  void frame_camera();
  // The bone point under window pixel (x, y): depth-buffer pick with the bones alone drawn.
  std::optional<Point> pick(int x, int y, const char* what);
  void push();  // the current curves become a new undo state
  void refit();
  void certify(const io::FitResult& r);
  void redraw();
  std::string profiles_text(bool with_bones) const;
  void save();
  void say(const std::string& line);

  SketchOptions options_;
  std::vector<Bone> bone_files_;
  io::BoneSet bones_;
  std::string units_ = "mm", name_;
  nlohmann::json fit_block_;
  Curves curves_;
  std::vector<Curves> undo_, redo_;
  Part mode_ = Origin;
  bool show_lattice_ = false, show_fibres_ = false, drag_pushed_ = false;
  std::string status_, fit_message_;
  std::optional<io::Regions> solid_;
  std::optional<Point> fold_at_;  // the worst fold of the live fit, if it folds
  SketchSummary summary_;
  std::ofstream log_;
  std::filesystem::path record_tmp_;  // where the recorder writes until the run succeeds
  double scene_size_ = 1;

  vtkNew<vtkRenderer> renderer_;
  vtkNew<vtkRenderWindow> window_;
  vtkNew<vtkRenderWindowInteractor> interactor_;
  vtkNew<SketchStyle> style_;
  vtkNew<vtkWorldPointPicker> picker_;
  std::vector<vtkSmartPointer<vtkActor>> bone_actors_;
  vtkNew<vtkActor> solid_actor_, lattice_actor_, fibres_actor_, fold_actor_;
  std::array<vtkSmartPointer<vtkActor>, 4> point_actors_, line_actors_;
  vtkNew<vtkTextActor> overlay_;
  void set_overlay(const std::string& text);
};

void SketchStyle::OnLeftButtonDown() {
  const int* p = Interactor->GetEventPosition();
  press_[0] = p[0], press_[1] = p[1];
  dragging_ = sketch->point_near(p[0], p[1]);
  rotating_ = dragging_ < 0;
  if (rotating_) vtkInteractorStyleTrackballCamera::OnLeftButtonDown();
}

void SketchStyle::OnMouseMove() {
  const int* p = Interactor->GetEventPosition();
  if (dragging_ >= 0) {
    sketch->drag(dragging_, p[0], p[1], false);
    return;
  }
  vtkInteractorStyleTrackballCamera::OnMouseMove();
}

void SketchStyle::OnLeftButtonUp() {
  const int* p = Interactor->GetEventPosition();
  if (dragging_ >= 0) {
    // A press on a point released without moving is a click like any other: it adds a point.
    if (!sketch->drag(dragging_, p[0], p[1], true)) sketch->click(p[0], p[1]);
    dragging_ = -1;
    return;
  }
  if (rotating_) vtkInteractorStyleTrackballCamera::OnLeftButtonUp();
  rotating_ = false;
  if (std::abs(p[0] - press_[0]) <= 3 && std::abs(p[1] - press_[1]) <= 3) sketch->click(p[0], p[1]);
}

void SketchStyle::OnKeyPress() {
  const char* sym = Interactor->GetKeySym();
  std::string s = sym ? sym : "";
  if (s.empty() && Interactor->GetKeyCode()) s = std::string(1, Interactor->GetKeyCode());
  sketch->key(s, Interactor->GetControlKey() != 0);
}

void Sketch::say(const std::string& line) {
  std::fprintf(stderr, "bssketch: %s\n", line.c_str());
  if (log_.is_open()) log_ << line << "\n" << std::flush;
  status_ = line;
}

void Sketch::load() {
  for (const auto& b : options_.bones) bone_files_.push_back({b, options_.bone_scale});
  if (options_.profiles) {
    const std::string file = options_.profiles->string();
    // The inputs' parser: its messages name the byte, and a NUL byte does not end the text.
    const nlohmann::json doc = io::detail::parse_json_file(*options_.profiles);
    const io::detail::Node root{doc, file, ""};
    if (!doc.is_object() || !doc.contains("type") || !doc["type"].is_string() ||
        doc["type"] != "profiles")
      throw DataError(file, "/type", "not a profiles file (\"type\": \"profiles\")");
    if (root.has("units")) units_ = root["units"].string();
    if (root.has("name")) name_ = root["name"].string();
    if (doc.contains("fit")) fit_block_ = doc["fit"];
    const auto read = [&](const char* key) {
      std::vector<Point> out;
      if (!doc.contains(key)) return out;
      const auto& a = doc[key];
      for (std::size_t i = 0; a.is_array() && i < a.size(); ++i) {
        const auto& p = a[i];
        if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
            !p[2].is_number())
          throw DataError(file, std::string("/") + key + "/" + std::to_string(i),
                          "expected a point [x, y, z]");
        out.push_back(Point(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()));
      }
      return out;
    };
    curves_[Origin] = read("origin");
    curves_[Insertion] = read("insertion");
    curves_[Middle] = read("middle");
    std::vector<Point> axial = read("axial");
    // The ends of the axial curve are the loops' centroids in the sketch: keep the inner points.
    if (axial.size() > 2) curves_[Axial].assign(axial.begin() + 1, axial.end() - 1);
    const auto base = options_.profiles->parent_path();
    if (doc.contains("bones"))
      for (const auto& b : doc["bones"]) {
        if (b.is_string())
          bone_files_.push_back({base / b.get<std::string>(), 1});
        else if (b.is_object() && b.contains("file") && b["file"].is_string() &&
                 (!b.contains("scale") || b["scale"].is_number()))
          bone_files_.push_back({base / b["file"].get<std::string>(), b.value("scale", 1.0)});
        else
          throw DataError(file, "/bones",
                          "expected a file name or {\"file\": ..., \"scale\": ...}");
      }
  }
  if (bone_files_.empty() && options_.bone_meshes.empty())
    throw Error("no bones to sketch on: give bone meshes, a model's bodies or --profiles");
  std::vector<io::BoneMesh> meshes;
  for (const auto& b : bone_files_) meshes.push_back(io::read_bone_mesh(b.path, b.scale));
  for (const auto& m : options_.bone_meshes) meshes.push_back(m);
  bones_ = io::BoneSet(std::move(meshes));
  // Loaded origin and insertion points move onto the bones, as bsfit's snapping would.
  for (Part p : {Origin, Insertion}) {
    double moved = 0;
    for (Point& x : curves_[p]) {
      const io::SurfacePoint s = bones_.closest(x);
      moved = std::max(moved, s.distance);
      x = s.point;
    }
    if (!curves_[p].empty())
      say(std::string("snapped the loaded ") + kPartNames[p] +
          " points onto the bones (moved up to " + std::to_string(moved) + " " + units_ + ")");
  }
}

void Sketch::build_scene() {
  renderer_->SetBackground(0.18, 0.2, 0.24);
  for (const auto& mesh : bones_.meshes()) {
    vtkNew<vtkPolyDataMapper> m;
    m->SetInputData(detail::mesh_polydata(mesh));
    auto a = vtkSmartPointer<vtkActor>::New();
    a->SetMapper(m);
    a->GetProperty()->SetColor(0.89, 0.85, 0.74);
    renderer_->AddActor(a);
    bone_actors_.push_back(a);
  }
  double b[6];
  renderer_->ComputeVisiblePropBounds(b);
  scene_size_ = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
                          (b[5] - b[4]) * (b[5] - b[4]));
  for (vtkActor* a :
       {solid_actor_.Get(), lattice_actor_.Get(), fibres_actor_.Get(), fold_actor_.Get()}) {
    vtkNew<vtkPolyDataMapper> m;
    a->SetMapper(m);
    a->VisibilityOff();
    a->PickableOff();
    renderer_->AddActor(a);
  }
  solid_actor_->GetProperty()->SetColor(0.8, 0.33, 0.3);
  fold_actor_->GetProperty()->SetColor(1.0, 0.9, 0.1);
  lattice_actor_->GetProperty()->SetColor(0.3, 0.9, 0.9);
  fibres_actor_->GetProperty()->SetColor(0.5, 0.08, 0.1);
  fibres_actor_->GetProperty()->SetLineWidth(1.5);
  for (int p = 0; p < 4; ++p) {
    point_actors_[p] = vtkSmartPointer<vtkActor>::New();
    line_actors_[p] = vtkSmartPointer<vtkActor>::New();
    for (vtkActor* a : {point_actors_[p].Get(), line_actors_[p].Get()}) {
      vtkNew<vtkPolyDataMapper> m;
      a->SetMapper(m);
      a->GetProperty()->SetColor(kPartColours[p][0], kPartColours[p][1], kPartColours[p][2]);
      a->PickableOff();
      renderer_->AddActor(a);
    }
    line_actors_[p]->GetProperty()->SetLineWidth(2.5);
  }
  overlay_->GetTextProperty()->SetFontSize(15);
  overlay_->GetTextProperty()->SetColor(1, 1, 1);
  overlay_->SetDisplayPosition(10, 10);
  renderer_->AddViewProp(overlay_);
  window_->AddRenderer(renderer_);
  window_->SetSize(options_.size[0], options_.size[1]);
  window_->SetMultiSamples(0);
  window_->SetWindowName("bssketch");
  interactor_->SetRenderWindow(window_);
  interactor_->SetPicker(picker_);
  style_->sketch = this;
  interactor_->SetInteractorStyle(style_);
}

void Sketch::frame_camera() {
  vtkCamera* cam = renderer_->GetActiveCamera();
  cam->ParallelProjectionOff();
  cam->SetViewAngle(30);
  if (options_.camera) {
    const CameraPose& c = *options_.camera;
    cam->SetPosition(c.position.x, c.position.y, c.position.z);
    cam->SetFocalPoint(c.focal.x, c.focal.y, c.focal.z);
    cam->SetViewUp(c.up.x, c.up.y, c.up.z);
  } else {
    // A named view as in bsrender, but in perspective, as the paper's picking is.
    static const double axes[6][6] = {{1, 0, 0, 0, 1, 0}, {-1, 0, 0, 0, 1, 0},
                                      {0, 0, 1, 0, 1, 0}, {0, 0, -1, 0, 1, 0},
                                      {0, 1, 0, 1, 0, 0}, {0, -1, 0, 1, 0, 0}};
    const auto& a = axes[static_cast<int>(options_.view.value_or(View::Anterior))];
    double b[6];
    for (auto& actor : bone_actors_) actor->VisibilityOn();
    renderer_->ComputeVisiblePropBounds(b);
    const double c[3] = {(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
    const double d = 0.5 * scene_size_ / std::sin(15 * 3.14159265358979 / 180) * 1.05;
    cam->SetFocalPoint(c);
    cam->SetPosition(c[0] + d * a[0], c[1] + d * a[1], c[2] + d * a[2]);
    cam->SetViewUp(a[3], a[4], a[5]);
  }
  renderer_->ResetCameraClippingRange();
}

int Sketch::point_near(int x, int y) const {
  const auto& pts = curves_[mode_];
  int best = -1;
  double best_d = 6;  // pixels
  for (std::size_t i = 0; i < pts.size(); ++i) {
    vtkRenderer* r = renderer_.Get();
    r->SetWorldPoint(pts[i].x, pts[i].y, pts[i].z, 1);
    r->WorldToDisplay();
    const double* dp = r->GetDisplayPoint();
    const double d = std::hypot(dp[0] - x, dp[1] - y);
    if (d < best_d) best_d = d, best = static_cast<int>(i);
  }
  return best;
}

std::optional<Point> Sketch::pick(int x, int y, const char* what) {
  // A replayed event can name any pixel; the depth read below must stay inside the window.
  const int* window_size = window_->GetSize();
  if (x < 0 || y < 0 || x >= window_size[0] || y >= window_size[1]) {
    ++summary_.misses;
    char buf[200];
    std::snprintf(buf, sizeof buf, "miss: pixel (%d, %d) is outside the %dx%d window for the %s", x,
                  y, window_size[0], window_size[1], what);
    say(buf);
    return std::nullopt;
  }
  // Only the bones in the depth buffer, and the clipping planes tight around them (the paper's
  // precision remark: depth resolution shrinks as far / near grows).
  std::vector<vtkProp*> hidden;
  vtkPropCollection* props = renderer_->GetViewProps();
  props->InitTraversal();
  while (vtkProp* p = props->GetNextProp()) {
    bool bone = false;
    for (auto& b : bone_actors_) bone = bone || b.Get() == p;
    if (!bone && p->GetVisibility()) p->VisibilityOff(), hidden.push_back(p);
  }
  renderer_->ResetCameraClippingRange();
  window_->Render();
  // Pixel (x, y) covers window points [x, x + 1) x [y, y + 1); its depth sample is at the centre,
  // so the picker unprojects the centre too.
  const double wx = x + 0.5, wy = y + 0.5;
  const double z = renderer_->GetZ(x, y);
  picker_->Pick(wx, wy, 0, renderer_);
  double world[3];
  picker_->GetPickPosition(world);
  vtkCamera* cam = renderer_->GetActiveCamera();
  const double* range = cam->GetClippingRange();
  const double near = range[0], far = range[1];
  Camera c;
  const int* size = window_->GetSize();
  c.viewport = glm::dvec4(0, 0, size[0], size[1]);
  vtkMatrix4x4* mv = cam->GetModelViewTransformMatrix();
  vtkMatrix4x4* pr =
      cam->GetProjectionTransformMatrix(static_cast<double>(size[0]) / size[1], -1, 1);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      c.model_view[j][i] = mv->GetElement(i, j), c.projection[j][i] = pr->GetElement(i, j);
  for (vtkProp* p : hidden) p->VisibilityOn();
  if (!(z < 1.0)) {
    ++summary_.misses;
    char buf[200];
    std::snprintf(buf, sizeof buf, "miss: no bone under pixel (%d, %d) for the %s", x, y, what);
    say(buf);
    return std::nullopt;
  }
  const Point p(world[0], world[1], world[2]);
  const std::optional<io::SurfacePoint> exact = bones_.intersect(pick_ray({wx, wy}, c));
  const double precision = depth_precision({wx, wy, z}, summary_.depth_bits, c);
  char buf[400];
  if (exact) {
    const double err = glm::length(exact->point - p);
    summary_.worst_error = std::max(summary_.worst_error, err);
    std::snprintf(buf, sizeof buf,
                  "pick %s: pixel (%d, %d) depth %.7f -> (%.4f, %.4f, %.4f) on %s; exact ray pick "
                  "differs by %.3g %s (depth precision %.3g %s, %d bits, near %.4g far %.4g)",
                  what, x, y, z, p.x, p.y, p.z, bones_.meshes()[exact->mesh].name.c_str(), err,
                  units_.c_str(), precision, units_.c_str(), summary_.depth_bits, near, far);
  } else {
    std::snprintf(buf, sizeof buf,
                  "pick %s: pixel (%d, %d) depth %.7f -> (%.4f, %.4f, %.4f); the exact ray misses "
                  "the bones (a silhouette pixel)",
                  what, x, y, z, p.x, p.y, p.z);
  }
  say(buf);
  ++summary_.picks;
  return p;
}

// Axial and middle points stand off the bone along its normal there.
Point lifted(const io::BoneSet& bones, const Point& p, double lift) {
  const io::SurfacePoint s = bones.closest(p);
  return p + lift * bones.normal(s);
}

void Sketch::click(int x, int y) {
  const auto p = pick(x, y, kPartNames[mode_]);
  if (!p) {
    redraw();
    return;
  }
  push();
  curves_[mode_].push_back(
      mode_ == Origin || mode_ == Insertion ? *p : lifted(bones_, *p, options_.lift));
  refit();
}

bool Sketch::drag(int index, int x, int y, bool done) {
  if (done) {
    const bool moved = drag_pushed_;
    if (moved) refit();
    drag_pushed_ = false;
    return moved;
  }
  const auto p = pick(x, y, kPartNames[mode_]);
  if (!p) return false;                            // off the bones: the point stays where it was
  if (!drag_pushed_) push(), drag_pushed_ = true;  // one undo state per drag
  curves_[mode_][index] =
      mode_ == Origin || mode_ == Insertion ? *p : lifted(bones_, *p, options_.lift);
  redraw();
  return true;
}

void Sketch::push() {
  undo_.push_back(curves_);
  redo_.clear();
}

std::string Sketch::profiles_text(bool with_bones) const {
  nlohmann::json j;
  j["type"] = "profiles";
  j["units"] = units_;
  if (!name_.empty()) j["name"] = name_;
  j["origin"] = points_json(curves_[Origin]);
  j["insertion"] = points_json(curves_[Insertion]);
  std::vector<Point> axial;
  axial.push_back(centroid(curves_[Origin]));
  axial.insert(axial.end(), curves_[Axial].begin(), curves_[Axial].end());
  axial.push_back(centroid(curves_[Insertion]));
  j["axial"] = points_json(axial);
  if (curves_[Middle].size() >= 3) j["middle"] = points_json(curves_[Middle]);
  if (with_bones) {
    // Relative to the saved file's folder, as the profiles format reads them.
    const auto folder = std::filesystem::absolute(options_.save).parent_path();
    nlohmann::json bones = nlohmann::json::array();
    for (const auto& b : bone_files_) {
      std::error_code ec;
      auto rel = std::filesystem::relative(std::filesystem::absolute(b.path), folder, ec);
      const std::string f =
          ec || rel.empty() ? std::filesystem::absolute(b.path).string() : rel.string();
      if (b.scale == 1)
        bones.push_back(f);
      else
        bones.push_back({{"file", f}, {"scale", b.scale}});
    }
    j["bones"] = bones;
  }
  nlohmann::json fit = fit_block_.is_object() ? fit_block_ : nlohmann::json::object();
  // The live fit needs no snapping (the points are on the bones); a saved file keeps the user's.
  if (!with_bones) fit["snap"] = false;
  if (!fit.empty()) j["fit"] = fit;
  return j.dump(1);
}

void Sketch::refit() {
  solid_.reset();
  if (curves_[Origin].size() < 3 || curves_[Insertion].size() < 3) {
    fit_message_ = "solid: needs 3 origin and 3 insertion points";
  } else {
    try {
      const auto t0 = std::chrono::steady_clock::now();
      io::FitOptions how;
      how.allow_folds = true;  // drawn so that the user sees the fold; never written (run())
      how.untangle = options_.untangle;
      const io::FitResult r = io::fit_input_text(profiles_text(false), options_.save, how);
      solid_ = r.regions;
      char buf[200];
      std::snprintf(buf, sizeof buf, "solid: %d x %d x %d control points, fitted in %.2f s",
                    r.solid.distinct(0), r.solid.distinct(1), r.solid.distinct(2),
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      fit_message_ = buf;
      certify(r);
    } catch (const Error& e) {
      fit_message_ = std::string("solid: ") + e.what();
    }
  }
  summary_.solid_fitted = solid_.has_value();
  if (!solid_) summary_.fold_free = false, summary_.certificate.clear(), fold_at_.reset();
  if (log_.is_open()) log_ << fit_message_ << "\n" << std::flush;
  redraw();
}

// The certificate line of a live fit (its one region) and the place of its worst fold.
void Sketch::certify(const io::FitResult& r) {
  const io::NamedSolid& region = r.regions.front();
  assert(region.certificate);
  const FoldCertificate& c = *region.certificate;
  std::string line = describe(c, units_);
  if (!r.untangling.empty() && r.untangling.front().moved()) {
    char moved[64];
    std::snprintf(moved, sizeof moved, "%.3g", r.untangling.front().boundary_max);
    line =
        "untangled (the boundary moved at most " + std::string(moved) + " " + units_ + "); " + line;
  }
  if (!r.untangling.empty() && r.untangling.front().status == io::Untangling::Status::Failed)
    line = "untangling tried (" + std::to_string(r.untangling.front().rounds) +
           " rounds) and could not prove it fold-free; " + line;
  summary_.fold_free = c.fold_free();
  summary_.certificate = line;
  fold_at_.reset();
  if (c.folded()) {
    const MaterialCoords& m = c.folds.front().point;
    fold_at_ = region.solid.evaluate(m.u, m.v, m.w);
    line += "; marked in yellow; not saved as a solid (bsfit refuses it too)";
  }
  fit_message_ += "\n" + line;
}

void Sketch::redraw() {
  // The curves: points as spheres, loops closed.
  for (int p = 0; p < 4; ++p) {
    std::vector<Point> pts = curves_[p];
    if (p == Axial && curves_[Origin].size() >= 3 && curves_[Insertion].size() >= 3) {
      pts.insert(pts.begin(), centroid(curves_[Origin]));
      pts.push_back(centroid(curves_[Insertion]));
    }
    vtkNew<vtkPoints> points;
    for (const Point& x : pts) points->InsertNextPoint(x.x, x.y, x.z);
    vtkNew<vtkPolyData> cloud;
    cloud->SetPoints(points);
    vtkNew<vtkSphereSource> ball;
    ball->SetRadius(0.006 * scene_size_);
    vtkNew<vtkGlyph3D> glyphs;
    glyphs->SetInputData(cloud);
    glyphs->SetSourceConnection(ball->GetOutputPort());
    glyphs->Update();
    vtkPolyDataMapper::SafeDownCast(point_actors_[p]->GetMapper())
        ->SetInputData(glyphs->GetOutput());
    vtkNew<vtkCellArray> line;
    const bool loop = p != Axial && pts.size() >= 3;
    if (pts.size() >= 2) {
      line->InsertNextCell(static_cast<vtkIdType>(pts.size() + (loop ? 1 : 0)));
      for (std::size_t i = 0; i < pts.size(); ++i) line->InsertCellPoint(static_cast<vtkIdType>(i));
      if (loop) line->InsertCellPoint(0);
    }
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(points);
    poly->SetLines(line);
    vtkPolyDataMapper::SafeDownCast(line_actors_[p]->GetMapper())->SetInputData(poly);
    // The current curve stands out.
    point_actors_[p]->GetProperty()->SetOpacity(p == mode_ ? 1.0 : 0.6);
  }
  solid_actor_->SetVisibility(solid_.has_value());
  lattice_actor_->SetVisibility(solid_.has_value() && show_lattice_);
  fibres_actor_->SetVisibility(solid_.has_value() && show_fibres_);
  fold_actor_->SetVisibility(fold_at_.has_value());
  if (fold_at_) {
    vtkNew<vtkSphereSource> marker;
    marker->SetCenter(fold_at_->x, fold_at_->y, fold_at_->z);
    marker->SetRadius(0.02 * scene_size_);
    marker->SetThetaResolution(16), marker->SetPhiResolution(12);
    marker->Update();
    vtkPolyDataMapper::SafeDownCast(fold_actor_->GetMapper())->SetInputData(marker->GetOutput());
  }
  if (solid_) {
    vtkPolyDataMapper::SafeDownCast(solid_actor_->GetMapper())
        ->SetInputData(detail::solid_surface(*solid_));
    vtkPolyDataMapper::SafeDownCast(solid_actor_->GetMapper())->ScalarVisibilityOff();
    solid_actor_->GetProperty()->SetOpacity(show_fibres_ || show_lattice_ ? 0.35 : 1.0);
    const BSplineSolid& s = (*solid_)[0].solid;
    // The lattice: control points joined along each direction.
    vtkNew<vtkPoints> q;
    vtkNew<vtkCellArray> edges;
    const int m[3] = {s.distinct(0), s.distinct(1), s.distinct(2)};
    const auto id = [&](int i, int j, int k) {
      return static_cast<vtkIdType>((k * m[1] + j) * m[0] + i);
    };
    for (int k = 0; k < m[2]; ++k)
      for (int j = 0; j < m[1]; ++j)
        for (int i = 0; i < m[0]; ++i) {
          const Point& x = s.control_point(i, j, k);
          q->InsertNextPoint(x.x, x.y, x.z);
        }
    for (int k = 0; k < m[2]; ++k)
      for (int j = 0; j < m[1]; ++j)
        for (int i = 0; i < m[0]; ++i) {
          const vtkIdType a = id(i, j, k);
          if (i + 1 < m[0]) edges->InsertNextCell({a, id(i + 1, j, k)});
          if (j + 1 < m[1] || s.closed(1)) edges->InsertNextCell({a, id(i, (j + 1) % m[1], k)});
          if (k + 1 < m[2]) edges->InsertNextCell({a, id(i, j, k + 1)});
        }
    vtkNew<vtkPolyData> lattice;
    lattice->SetPoints(q);
    lattice->SetLines(edges);
    vtkPolyDataMapper::SafeDownCast(lattice_actor_->GetMapper())->SetInputData(lattice);
    // Fibres: the curves w -> x(u, v, w) on a few (u, v).
    vtkNew<vtkPoints> f;
    vtkNew<vtkCellArray> lines;
    const auto& ku = s.knots(0);
    const auto& kv = s.knots(1);
    const auto& kw = s.knots(2);
    for (double u : {0.35, 0.7, 0.95})
      for (int j = 0; j < 16; ++j) {
        const double uu = ku.lower() + u * (ku.upper() - ku.lower());
        const double vv = kv.lower() + (j + 0.5 * u) / 16.0 * (kv.upper() - kv.lower());
        lines->InsertNextCell(33);
        for (int k = 0; k <= 32; ++k) {
          const Point x = s.evaluate(uu, vv, kw.lower() + k / 32.0 * (kw.upper() - kw.lower()));
          lines->InsertCellPoint(f->InsertNextPoint(x.x, x.y, x.z));
        }
      }
    vtkNew<vtkPolyData> fibres;
    fibres->SetPoints(f);
    fibres->SetLines(lines);
    vtkPolyDataMapper::SafeDownCast(fibres_actor_->GetMapper())->SetInputData(fibres);
  }
  std::ostringstream text;
  text << "mode " << kPartNames[mode_] << " (o i a m)   points: origin " << curves_[Origin].size()
       << ", insertion " << curves_[Insertion].size() << ", axial " << curves_[Axial].size()
       << ", middle " << curves_[Middle].size() << "\n"
       << fit_message_ << "\n"
       << status_ << "\n"
       << "click adds, drag a point moves it, x delete, n clear, u undo, r redo\n"
       << "s save, l lattice, f fibres, c camera, h help, q quit";
  set_overlay(text.str());
  renderer_->ResetCameraClippingRange();
  window_->Render();
}

// The overlay's lines, each broken at spaces so that it fits the window's width as VTK measures
// it (a long status line on a narrow window would run off its edge).
void Sketch::set_overlay(const std::string& text) {
  const double room = std::max(40, window_->GetSize()[0] - 20);
  const auto width = [&](const std::string& line) {
    overlay_->SetInput(line.empty() ? " " : line.c_str());
    double box[4];
    overlay_->GetBoundingBox(renderer_, box);
    return box[1] - box[0];
  };
  std::string out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::string current;
    std::istringstream words(line);
    for (std::string word; words >> word;) {
      const std::string longer = current.empty() ? word : current + " " + word;
      if (!current.empty() && width(longer) > room) {
        out += current + "\n";
        current = word;
      } else {
        current = longer;
      }
    }
    out += current + "\n";
  }
  if (!out.empty()) out.pop_back();
  overlay_->SetInput(out.c_str());
}

void Sketch::save() {
  const std::string text = profiles_text(true);
  io::write_atomically(options_.save, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    out << text << "\n";
    if (!out.flush()) throw Error(tmp.string() + ": cannot write the profiles");
  });
  ++summary_.saves;
  summary_.save_error.clear();
  say("saved " + options_.save.string());
}

void Sketch::key(const std::string& sym, bool ctrl) {
  const std::string k =
      sym.size() == 1 ? std::string(1, static_cast<char>(std::tolower(sym[0]))) : sym;
  const int* pos = interactor_->GetEventPosition();
  if (k == "o" || k == "i" || k == "a" || k == "m") {
    mode_ = k == "o" ? Origin : k == "i" ? Insertion : k == "a" ? Axial : Middle;
    say(std::string("mode ") + kPartNames[mode_]);
    redraw();
  } else if ((k == "u" || (ctrl && k == "z")) && !undo_.empty()) {
    redo_.push_back(curves_);
    curves_ = undo_.back();
    undo_.pop_back();
    say("undo");
    refit();
  } else if ((k == "r" || (ctrl && k == "y")) && !redo_.empty()) {
    undo_.push_back(curves_);
    curves_ = redo_.back();
    redo_.pop_back();
    say("redo");
    refit();
  } else if ((k == "x" || k == "Delete" || k == "BackSpace") && !curves_[mode_].empty()) {
    int i = point_near(pos[0], pos[1]);
    if (i < 0) i = static_cast<int>(curves_[mode_].size()) - 1;
    push();
    curves_[mode_].erase(curves_[mode_].begin() + i);
    say(std::string("deleted ") + kPartNames[mode_] + " point " + std::to_string(i));
    refit();
  } else if (k == "n" && !curves_[mode_].empty()) {
    push();
    curves_[mode_].clear();
    say(std::string("cleared the ") + kPartNames[mode_] + " curve");
    refit();
  } else if (k == "s") {
    try {
      save();
    } catch (const Error& e) {
      ++summary_.failed_saves;
      summary_.save_error = e.what();
      say(std::string("cannot save: ") + e.what());
    }
    redraw();
  } else if (k == "l" || k == "f") {
    (k == "l" ? show_lattice_ : show_fibres_) ^= true;
    redraw();
  } else if (k == "c") {
    frame_camera();
    redraw();
  } else if (k == "h") {
    say("keys: o i a m modes; click adds; drag moves; x delete; n clear; u/r undo/redo; s save; "
        "l lattice; f fibres; c camera; q quit");
    redraw();
  } else if (k == "q" || k == "Escape") {
    interactor_->TerminateApp();
  }
}

SketchSummary Sketch::run() {
  // Every path is checked before anything is opened or written.
  if (options_.log) io::check_writable(*options_.log);
  io::check_writable(options_.save);
  if (options_.screenshot) {
    if (io::detail::lower_extension(*options_.screenshot) != ".png")
      throw OptionError("", "", options_.screenshot->string() + ": the screenshot must be a .png");
    io::check_writable(*options_.screenshot);
  }
  if (options_.record) io::check_writable(*options_.record);
  if (options_.solid) io::check_output_paths({*options_.solid});
  if (options_.play) {
    std::ifstream events(*options_.play);
    std::string first;
    std::getline(events, first);
    if (first.rfind("# StreamVersion", 0) != 0)
      throw DataError(options_.play->string(), "",
                      "not a vtkInteractorEventRecorder file (its first line is \"# StreamVersion "
                      "1.1\")");
  }
  if (options_.size[0] < 64 || options_.size[1] < 64)
    throw OptionError("", "", "window size must be at least 64x64 pixels");
  // The log and the recording are staged like every output: a run that fails leaves neither
  // behind, and an existing one as it was.
  if (options_.record) record_tmp_ = io::temporary_beside(*options_.record);
  const io::LiveTemporary live_record =
      record_tmp_.empty() ? io::LiveTemporary() : io::LiveTemporary(record_tmp_);
  std::filesystem::path tmp;
  io::LiveTemporary live_log;  // both removed if a signal ends bssketch (tools/common.cpp)
  try {
    if (options_.log) {
      tmp = io::temporary_beside(*options_.log);
      live_log = io::LiveTemporary(tmp);
      log_.open(tmp);
      if (!log_) throw Error(options_.log->string() + ": cannot write the log");
    }
    SketchSummary s = run_checked();  // the recorder, closed when it returns
    if (options_.log) {
      log_.close();
      if (!log_) throw Error(options_.log->string() + ": writing the log failed (disk full?)");
      std::filesystem::rename(tmp, *options_.log);
    }
    if (options_.record) std::filesystem::rename(record_tmp_, *options_.record);
    return s;
  } catch (...) {
    if (log_.is_open()) log_.close();
    std::error_code ec;
    if (!tmp.empty()) std::filesystem::remove(tmp, ec);
    if (!record_tmp_.empty()) std::filesystem::remove(record_tmp_, ec);
    throw;
  }
}

SketchSummary Sketch::run_checked() {
  load();
  if (!display_available()) throw Error("no X display to open a window on");
  build_scene();
  frame_camera();
  if (options_.play) window_->SetOffScreenRendering(1);
  interactor_->Initialize();
  window_->Render();
  summary_.depth_bits = window_->GetDepthBufferSize();
  say("depth buffer " + std::to_string(summary_.depth_bits) + " bits; " +
      std::to_string(bones_.meshes().size()) + " bone(s)");
  refit();
  vtkNew<vtkInteractorEventRecorder> player, recorder;
  if (options_.record) {
    // Records whatever reaches the interactor: the user's events, or a replay's.
    recorder->SetInteractor(interactor_);
    recorder->SetFileName(record_tmp_.c_str());
    recorder->On();
    recorder->Record();
  }
  if (options_.play) {
    io::check_input_file(*options_.play);
    player->SetInteractor(interactor_);
    player->SetFileName(options_.play->c_str());
    player->Play();
    player->Off();
  } else {
    interactor_->Start();
  }
  if (options_.record) {
    recorder->Stop();
    recorder->Off();
  }
  if (options_.screenshot) {
    redraw();
    detail::write_png(window_, *options_.screenshot);
  }
  if (options_.solid && solid_ && summary_.fold_free) {
    io::OutputOptions out;
    out.units = units_;
    out.name = name_;
    out.source = "bssketch";
    io::write_outputs({*options_.solid}, *solid_, out);
    summary_.solid_written = true;
  }
  return summary_;
}

}  // namespace

SketchSummary run_sketch(const SketchOptions& options) {
  Sketch s(options);
  return s.run();
}

}  // namespace bsolid::view
