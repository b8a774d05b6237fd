// bssketch's window (include/bsolid/view/sketch.hpp): the bones, the curves being sketched and the
// solid fitted to them, drawn with VTK; picking, dragging and the keys go through a custom
// interactor style. What the curves are and what follows from them is the state's
// (sketch_state.hpp, no VTK); this file draws it and turns clicks into points.
#include "scene.hpp"
#include "sketch_state.hpp"

#include "io/path_util.hpp"

#include <bsolid/errors.hpp>
#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/limits.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/picking.hpp>
#include <bsolid/view/display.hpp>
#include <bsolid/view/sketch.hpp>

#include <vtkActor.h>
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
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace bsolid::view {

namespace {

using detail::SketchState;
using Part = SketchState::Part;

const double kPartColours[4][3] = {
    {0.1, 0.7, 0.2}, {0.15, 0.35, 0.9}, {0.95, 0.8, 0.1}, {0.8, 0.2, 0.8}};

Point centroid(const std::vector<Point>& p) {
  Point c(0.0);
  for (const Point& x : p) c += x;
  return c / static_cast<double>(std::max<std::size_t>(p.size(), 1));
}

// Axial and middle points stand off the bone along its normal there.
Point lifted(const io::BoneSet& bones, const Point& p, double lift) {
  const io::SurfacePoint s = bones.closest(p);
  return p + lift * bones.normal(s);
}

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
  explicit Sketch(const SketchOptions& o)
      : options_(o),
        state_(
            o.save, o.untangle, [this](const std::string& line) { say(line); },
            [this](const std::string& line) {
              if (log_.is_open()) log_ << line << "\n" << std::flush;
            }) {}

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
  std::optional<Point> outside_window(int x, int y, const char* what);
  std::vector<vtkProp*> hide_all_but_bones();
  Camera window_camera();
  // Logs a depth pick against the exact ray pick through the same pixel centre.
  void log_pick(int x, int y, double z, const Point& p, const Camera& c, const char* what);
  // Where a pick puts a point of the current curve: on the bone, or lifted off it.
  Point placed(const Point& pick) const;
  void redraw();
  void draw_curves();
  void draw_solid();
  void set_overlay(const std::string& text);
  void say(const std::string& line);

  SketchOptions options_;
  SketchState state_;
  io::BoneSet bones_;
  std::string status_;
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
  // A key ends a drag first: undo, delete or a new mode would leave the dragged index past the end
  // of the curve being edited.
  if (dragging_ >= 0) {
    const int* p = Interactor->GetEventPosition();
    sketch->drag(dragging_, p[0], p[1], true);
    dragging_ = -1;
  }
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
  for (const auto& b : options_.bones) state_.add_bone_file(b, options_.bone_scale);
  if (options_.profiles) state_.load_profiles(*options_.profiles);
  if (state_.bone_files().empty() && options_.bone_meshes.empty())
    throw Error("no bones to sketch on: give bone meshes, a model's bodies or --profiles");
  std::vector<io::BoneMesh> meshes;
  for (const auto& b : state_.bone_files()) meshes.push_back(io::read_bone_mesh(b.path, b.scale));
  for (const auto& m : options_.bone_meshes) meshes.push_back(m);
  bones_ = io::BoneSet(std::move(meshes));
  state_.snap_loops(bones_);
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
  const auto& pts = state_.curves()[state_.mode()];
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

std::optional<Point> Sketch::outside_window(int x, int y, const char* what) {
  ++summary_.misses;
  const int* window_size = window_->GetSize();
  char buf[200];
  std::snprintf(buf, sizeof buf, "miss: pixel (%d, %d) is outside the %dx%d window for the %s", x,
                y, window_size[0], window_size[1], what);
  say(buf);
  return std::nullopt;
}

// Every visible prop but the bones, hidden; the caller shows them again.
std::vector<vtkProp*> Sketch::hide_all_but_bones() {
  std::vector<vtkProp*> hidden;
  vtkPropCollection* props = renderer_->GetViewProps();
  props->InitTraversal();
  while (vtkProp* p = props->GetNextProp()) {
    bool bone = false;
    for (auto& b : bone_actors_) bone = bone || b.Get() == p;
    if (!bone && p->GetVisibility()) p->VisibilityOff(), hidden.push_back(p);
  }
  return hidden;
}

// The window's camera as picking.hpp takes it (its matrices column-major, VTK's row-major).
Camera Sketch::window_camera() {
  vtkCamera* cam = renderer_->GetActiveCamera();
  Camera c;
  const int* size = window_->GetSize();
  c.viewport = glm::dvec4(0, 0, size[0], size[1]);
  vtkMatrix4x4* mv = cam->GetModelViewTransformMatrix();
  vtkMatrix4x4* pr =
      cam->GetProjectionTransformMatrix(static_cast<double>(size[0]) / size[1], -1, 1);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      c.model_view[j][i] = mv->GetElement(i, j), c.projection[j][i] = pr->GetElement(i, j);
  return c;
}

std::optional<Point> Sketch::pick(int x, int y, const char* what) {
  // A replayed event can name any pixel; the depth read below must stay inside the window.
  const int* window_size = window_->GetSize();
  if (x < 0 || y < 0 || x >= window_size[0] || y >= window_size[1])
    return outside_window(x, y, what);
  // Only the bones in the depth buffer, and the clipping planes tight around them (the paper's
  // precision remark: depth resolution shrinks as far / near grows).
  const std::vector<vtkProp*> hidden = hide_all_but_bones();
  renderer_->ResetCameraClippingRange();
  window_->Render();
  // Pixel (x, y) covers window points [x, x + 1) x [y, y + 1); its depth sample is at the centre,
  // so the picker unprojects the centre too.
  const double wx = x + 0.5, wy = y + 0.5;
  const double z = renderer_->GetZ(x, y);
  picker_->Pick(wx, wy, 0, renderer_);
  double world[3];
  picker_->GetPickPosition(world);
  const Camera c = window_camera();
  for (vtkProp* p : hidden) p->VisibilityOn();
  if (!(z < 1.0)) {
    ++summary_.misses;
    char buf[200];
    std::snprintf(buf, sizeof buf, "miss: no bone under pixel (%d, %d) for the %s", x, y, what);
    say(buf);
    return std::nullopt;
  }
  const Point p(world[0], world[1], world[2]);
  log_pick(x, y, z, p, c, what);
  ++summary_.picks;
  return p;
}

void Sketch::log_pick(int x, int y, double z, const Point& p, const Camera& c, const char* what) {
  const double wx = x + 0.5, wy = y + 0.5;
  const double* range = renderer_->GetActiveCamera()->GetClippingRange();
  const double near = range[0], far = range[1];
  const std::optional<io::SurfacePoint> exact = bones_.intersect(pick_ray({wx, wy}, c));
  const double precision = depth_precision({wx, wy, z}, summary_.depth_bits, c);
  const std::string& units = state_.units();
  char buf[400];
  if (exact) {
    const double err = glm::length(exact->point - p);
    summary_.worst_error = std::max(summary_.worst_error, err);
    std::snprintf(buf, sizeof buf,
                  "pick %s: pixel (%d, %d) depth %.7f -> (%.4f, %.4f, %.4f) on %s; exact ray pick "
                  "differs by %.3g %s (depth precision %.3g %s, %d bits, near %.4g far %.4g)",
                  what, x, y, z, p.x, p.y, p.z, bones_.meshes()[exact->mesh].name.c_str(), err,
                  units.c_str(), precision, units.c_str(), summary_.depth_bits, near, far);
  } else {
    std::snprintf(buf, sizeof buf,
                  "pick %s: pixel (%d, %d) depth %.7f -> (%.4f, %.4f, %.4f); the exact ray misses "
                  "the bones (a silhouette pixel)",
                  what, x, y, z, p.x, p.y, p.z);
  }
  say(buf);
}

Point Sketch::placed(const Point& pick) const {
  return state_.on_bone() ? pick : lifted(bones_, pick, options_.lift);
}

void Sketch::click(int x, int y) {
  const auto p = pick(x, y, SketchState::part_name(state_.mode()));
  if (p) state_.add(placed(*p));
  redraw();
}

bool Sketch::drag(int index, int x, int y, bool done) {
  if (done) {
    const bool moved = state_.end_move();
    if (moved) redraw();
    return moved;
  }
  const auto p = pick(x, y, SketchState::part_name(state_.mode()));
  if (!p) return false;  // off the bones: the point stays where it was
  state_.move(index, placed(*p));
  redraw();
  return true;
}

// The lattice: control points joined along each direction.
vtkSmartPointer<vtkPolyData> lattice_polydata(const BSplineSolid& s) {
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
  auto lattice = vtkSmartPointer<vtkPolyData>::New();
  lattice->SetPoints(q);
  lattice->SetLines(edges);
  return lattice;
}

// Fibres: the curves w -> x(u, v, w) on a few (u, v).
vtkSmartPointer<vtkPolyData> fibres_polydata(const BSplineSolid& s) {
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
  auto fibres = vtkSmartPointer<vtkPolyData>::New();
  fibres->SetPoints(f);
  fibres->SetLines(lines);
  return fibres;
}

// The curves: points as spheres, loops closed.
void Sketch::draw_curves() {
  const SketchState::Curves& curves = state_.curves();
  for (int p = 0; p < 4; ++p) {
    std::vector<Point> pts = curves[p];
    if (p == Part::Axial && curves[Part::Origin].size() >= 3 &&
        curves[Part::Insertion].size() >= 3) {
      pts.insert(pts.begin(), centroid(curves[Part::Origin]));
      pts.push_back(centroid(curves[Part::Insertion]));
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
    const bool loop = p != Part::Axial && pts.size() >= 3;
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
    point_actors_[p]->GetProperty()->SetOpacity(p == state_.mode() ? 1.0 : 0.6);
  }
}

// The live fit: its surface, lattice and fibres, and the marker on its worst fold.
void Sketch::draw_solid() {
  const std::optional<io::Regions>& solid = state_.solid();
  const std::optional<Point>& fold_at = state_.fold_at();
  solid_actor_->SetVisibility(solid.has_value());
  lattice_actor_->SetVisibility(solid.has_value() && state_.show_lattice());
  fibres_actor_->SetVisibility(solid.has_value() && state_.show_fibres());
  fold_actor_->SetVisibility(fold_at.has_value());
  if (fold_at) {
    vtkNew<vtkSphereSource> marker;
    marker->SetCenter(fold_at->x, fold_at->y, fold_at->z);
    marker->SetRadius(0.02 * scene_size_);
    marker->SetThetaResolution(16), marker->SetPhiResolution(12);
    marker->Update();
    vtkPolyDataMapper::SafeDownCast(fold_actor_->GetMapper())->SetInputData(marker->GetOutput());
  }
  if (!solid) return;
  vtkPolyDataMapper::SafeDownCast(solid_actor_->GetMapper())
      ->SetInputData(detail::solid_surface(*solid));
  vtkPolyDataMapper::SafeDownCast(solid_actor_->GetMapper())->ScalarVisibilityOff();
  solid_actor_->GetProperty()->SetOpacity(state_.show_fibres() || state_.show_lattice() ? 0.35
                                                                                        : 1.0);
  const BSplineSolid& s = (*solid)[0].solid;
  vtkPolyDataMapper::SafeDownCast(lattice_actor_->GetMapper())->SetInputData(lattice_polydata(s));
  vtkPolyDataMapper::SafeDownCast(fibres_actor_->GetMapper())->SetInputData(fibres_polydata(s));
}

void Sketch::redraw() {
  draw_curves();
  draw_solid();
  const SketchState::Curves& curves = state_.curves();
  std::ostringstream text;
  text << "mode " << SketchState::part_name(state_.mode()) << " (o i a m)   points: origin "
       << curves[Part::Origin].size() << ", insertion " << curves[Part::Insertion].size()
       << ", axial " << curves[Part::Axial].size() << ", middle " << curves[Part::Middle].size()
       << "\n"
       << state_.fit_message() << "\n"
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

void Sketch::key(const std::string& sym, bool ctrl) {
  const int* pos = interactor_->GetEventPosition();
  switch (state_.key(sym, ctrl, [&] { return point_near(pos[0], pos[1]); })) {
    case SketchState::KeyEffect::None:
      break;
    case SketchState::KeyEffect::Redraw:
      redraw();
      break;
    case SketchState::KeyEffect::Camera:
      frame_camera();
      redraw();
      break;
    case SketchState::KeyEffect::Quit:
      interactor_->TerminateApp();
      break;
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
  state_.refit();
  redraw();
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
  state_.report(summary_);
  if (options_.solid && state_.solid() && state_.fold_free()) {
    io::OutputOptions out;
    out.units = state_.units();
    out.name = state_.name();
    out.source = "bssketch";
    io::write_outputs({*options_.solid}, *state_.solid(), out);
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
