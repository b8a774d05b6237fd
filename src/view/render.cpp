// bsrender's drawing (include/bsolid/view/render.hpp): inputs to VTK poly data, actors, an off
// screen window, a PNG.
#include "../path_util.hpp"
#include "../vtk_util.hpp"
#include "scene.hpp"

#include <bsolid/errors.hpp>
#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/solid_file.hpp>
#include <bsolid/view/display.hpp>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <string>

namespace bsolid::view {

namespace {

const char* const kViewNames[] = {"anterior", "posterior", "lateral",
                                  "medial",   "superior",  "inferior"};

using io::detail::lower_extension;

// Reads a VTK XML file with `Reader`; throws DataError with VTK's reason on failure.
template <class Reader>
vtkSmartPointer<vtkDataObject> read_xml(const std::filesystem::path& path, const char* what) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw DataError(file, "", "no such file");
  vtkNew<Reader> reader;
  if (!reader->CanReadFile(file.c_str()))
    throw DataError(file, "", std::string("not a VTK XML ") + what + " file");
  reader->SetFileName(file.c_str());
  detail::VtkErrors errors;
  errors.watch(reader);
  // The XML parser reports a broken file on VTK's output window too; the DataError says it once.
  const int display = vtkObject::GetGlobalWarningDisplay();
  vtkObject::GlobalWarningDisplayOff();
  reader->Update();
  vtkObject::SetGlobalWarningDisplay(display);
  vtkDataObject* out = reader->GetOutputDataObject(0);
  if (!errors.text().empty() || !out)
    throw DataError(file, "",
                    std::string("VTK cannot read this ") + what + " file" +
                        (errors.text().empty() ? "" : " (VTK: " + errors.text() + ")"));
  io::detail::check_cell_ids(out, file);
  return out;
}

vtkSmartPointer<vtkPolyData> read_vtp(const std::filesystem::path& path) {
  vtkSmartPointer<vtkPolyData> pd =
      vtkPolyData::SafeDownCast(read_xml<vtkXMLPolyDataReader>(path, "PolyData"));
  if (!pd || pd->GetNumberOfPoints() == 0)
    throw DataError(path.string(), "", "the PolyData file has no points");
  if (pd->GetNumberOfPolys() + pd->GetNumberOfStrips() == 0 && pd->GetNumberOfLines() == 0)
    throw DataError(path.string(), "", "the PolyData file has neither polygons nor lines");
  return pd;
}

bool is_fibres(vtkPolyData* pd) {
  return pd->GetNumberOfPolys() + pd->GetNumberOfStrips() == 0 && pd->GetNumberOfLines() > 0;
}

vtkSmartPointer<vtkPolyData> with_normals(vtkPolyData* pd) {
  if (pd->GetPointData()->GetNormals()) return pd;
  vtkNew<vtkPolyDataNormals> n;
  n->SetInputData(pd);
  n->SetFeatureAngle(60);
  n->Update();
  return n->GetOutput();
}

void scale_points(vtkPolyData* pd, double s) {
  if (s == 1.0) return;
  vtkPoints* p = pd->GetPoints();
  for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i) {
    double x[3];
    p->GetPoint(i, x);
    p->SetPoint(i, s * x[0], s * x[1], s * x[2]);
  }
  p->Modified();
}

struct Item {
  InputKind kind;
  std::string file;
  vtkSmartPointer<vtkPolyData> data;  // surfaces, or fibre polylines before the tube filter
};

Item load(const std::filesystem::path& path, const RenderOptions& options) {
  const bool vtp = lower_extension(path) == ".vtp";
  Item it{vtp ? InputKind::Mesh : input_kind(path), path.string(), nullptr};
  if (vtp) {
    it.data = read_vtp(path);
    if (is_fibres(it.data)) return it.kind = InputKind::Fibres, it;
    scale_points(it.data, options.mesh_scale);
    it.data = with_normals(it.data);
    return it;
  }
  switch (it.kind) {
    case InputKind::Solid:
      it.data = detail::solid_surface(io::read_solids(path).regions);
      break;
    case InputKind::Volume: {
      auto grid = read_xml<vtkXMLUnstructuredGridReader>(path, "UnstructuredGrid");
      vtkNew<vtkDataSetSurfaceFilter> surface;
      surface->SetInputData(grid);
      surface->Update();
      if (surface->GetOutput()->GetNumberOfPolys() == 0)
        throw DataError(it.file, "", "the volume mesh has no cells");
      it.data = with_normals(surface->GetOutput());
      break;
    }
    case InputKind::Fibres:  // .vtp only, above
    case InputKind::Mesh:
      it.data = detail::mesh_polydata(io::read_bone_mesh(path, options.mesh_scale));
      break;
  }
  return it;
}

// The field to colour by: "NAME" or "NAME:K".
struct FieldSpec {
  std::string name;
  int component = -1;  // -1: the value itself (1 component) or the magnitude
};

FieldSpec parse_field(const std::string& text) {
  FieldSpec f{text, -1};
  if (const auto colon = text.rfind(':'); colon != std::string::npos) {
    f.name = text.substr(0, colon);
    const std::string k = text.substr(colon + 1);
    if (k.size() != 1 || !std::isdigit(static_cast<unsigned char>(k[0])))
      throw Error("--color " + text + ": the component after ':' must be a digit 0..9");
    f.component = k[0] - '0';
  }
  if (f.name.empty()) throw Error("--color: no field name");
  return f;
}

// The scalars to colour an item by, as a one-component array on its points or cells; null when
// the item has no such field. Throws for a component the field does not have.
struct Scalars {
  vtkSmartPointer<vtkDoubleArray> values;
  bool on_cells = false;
  bool integral = false;
};

Scalars field_scalars(vtkPolyData* pd, const FieldSpec& f, const std::string& file) {
  Scalars s;
  vtkDataArray* a = pd->GetPointData()->GetArray(f.name.c_str());
  if (!a) {
    a = pd->GetCellData()->GetArray(f.name.c_str());
    s.on_cells = a != nullptr;
  }
  if (!a) return s;
  const int nc = a->GetNumberOfComponents();
  if (f.component >= nc)
    throw Error(file + ": field " + f.name + " has " + std::to_string(nc) +
                " component(s), no component " + std::to_string(f.component));
  s.integral = a->GetDataType() != VTK_FLOAT && a->GetDataType() != VTK_DOUBLE && nc == 1;
  s.values = vtkSmartPointer<vtkDoubleArray>::New();
  s.values->SetName("bsrender colour");
  s.values->SetNumberOfTuples(a->GetNumberOfTuples());
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) {
    double v = 0;
    if (nc == 1 || f.component >= 0) {
      v = a->GetComponent(i, std::max(f.component, 0));
    } else {
      for (int c = 0; c < nc; ++c) v += a->GetComponent(i, c) * a->GetComponent(i, c);
      v = std::sqrt(v);
    }
    s.values->SetValue(i, v);
  }
  return s;
}

// Every point and cell array of an item, for the message when the field is not found.
void list_fields(vtkPolyData* pd, std::set<std::string>& names) {
  for (vtkFieldData* fd : {static_cast<vtkFieldData*>(pd->GetPointData()),
                           static_cast<vtkFieldData*>(pd->GetCellData())})
    for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
      if (const char* n = fd->GetArrayName(i); n && std::string(n) != "Normals") names.insert(n);
}

// Direction from the focal point to the camera, and the camera's up, of a named view.
void view_axes(View v, double dir[3], double up[3]) {
  const double axes[6][6] = {{1, 0, 0, 0, 1, 0},  {-1, 0, 0, 0, 1, 0}, {0, 0, 1, 0, 1, 0},
                             {0, 0, -1, 0, 1, 0}, {0, 1, 0, 1, 0, 0},  {0, -1, 0, 1, 0, 0}};
  const auto& a = axes[static_cast<int>(v)];
  for (int i = 0; i < 3; ++i) dir[i] = a[i], up[i] = a[3 + i];
}

// A parallel camera looking along -dir at the centre of `bounds`, scaled so that the bounds'
// projection fills the picture but for `margin` of it on each side.
void frame_parallel(vtkCamera* cam, const double bounds[6], const double dir[3], const double up[3],
                    double aspect, double margin) {
  const double c[3] = {(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2,
                       (bounds[4] + bounds[5]) / 2};
  const double diag = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
                                (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
                                (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
  // right = up x dir points to the picture's right for a camera looking along -dir.
  const double right[3] = {up[1] * dir[2] - up[2] * dir[1], up[2] * dir[0] - up[0] * dir[2],
                           up[0] * dir[1] - up[1] * dir[0]};
  double half_w = 0, half_h = 0;
  for (int k = 0; k < 8; ++k) {
    const double p[3] = {bounds[k & 1 ? 1 : 0] - c[0], bounds[k & 2 ? 3 : 2] - c[1],
                         bounds[k & 4 ? 5 : 4] - c[2]};
    half_w = std::max(half_w, std::abs(p[0] * right[0] + p[1] * right[1] + p[2] * right[2]));
    half_h = std::max(half_h, std::abs(p[0] * up[0] + p[1] * up[1] + p[2] * up[2]));
  }
  cam->ParallelProjectionOn();
  cam->SetFocalPoint(c);
  const double d = diag > 0 ? 2 * diag : 1;
  cam->SetPosition(c[0] + d * dir[0], c[1] + d * dir[1], c[2] + d * dir[2]);
  cam->SetViewUp(up);
  const double scale = std::max(half_h, half_w / aspect) / (1 - 2 * margin);
  cam->SetParallelScale(scale > 0 ? scale : 1);
}

}  // namespace

std::vector<std::string> view_names() {
  return {std::begin(kViewNames), std::end(kViewNames)};
}

View parse_view(const std::string& name) {
  for (int i = 0; i < 6; ++i)
    if (name == kViewNames[i]) return static_cast<View>(i);
  std::string all;
  for (const auto& n : view_names()) all += (all.empty() ? "" : ", ") + n;
  throw Error("unknown view \"" + name + "\" (views: " + all + ")");
}

InputKind input_kind(const std::filesystem::path& path) {
  const std::string e = lower_extension(path);
  if (e == ".json") return InputKind::Solid;
  if (e == ".vtu") return InputKind::Volume;
  if (e == ".vtp") return is_fibres(read_vtp(path)) ? InputKind::Fibres : InputKind::Mesh;
  for (const auto& m : io::bone_mesh_extensions())
    if (e == m) return InputKind::Mesh;
  throw Error(path.string() +
              ": unknown input kind (bsrender draws .json solid files, .vtu volume meshes, .vtp "
              "fibres or surfaces, .obj .off .ply .stl meshes)");
}

RenderSummary render_png(const std::vector<std::filesystem::path>& inputs,
                         const std::filesystem::path& png, const RenderOptions& options) {
  if (inputs.empty()) throw Error("nothing to draw: no inputs");
  if (options.size[0] < 16 || options.size[1] < 16 || options.size[0] > 8192 ||
      options.size[1] > 8192)
    throw Error("picture size " + std::to_string(options.size[0]) + "x" +
                std::to_string(options.size[1]) + " is outside 16..8192 pixels");
  if (lower_extension(png) != ".png") throw Error(png.string() + ": the picture must be a .png");
  io::check_writable(png);

  if (const auto& c = options.camera) {
    const Vector d = c->focal - c->position;
    if (!(glm::length(d) > 0) ||
        !(glm::length(glm::cross(d, c->up)) > 1e-9 * glm::length(d) * glm::length(c->up)))
      throw Error(
          "--camera: the position must differ from the focal point, and up must not be "
          "along the view direction");
  }
  std::vector<Item> items;
  for (const auto& p : inputs) items.push_back(load(p, options));
  RenderSummary summary;
  for (const auto& it : items) summary.kinds.push_back(it.kind);

  // Colours: the field's values on the items that have it, one range over all of them.
  std::vector<Scalars> scalars(items.size());
  double lo = INFINITY, hi = -INFINITY;
  bool integral = true;
  if (!options.color.empty()) {
    const FieldSpec f = parse_field(options.color);
    std::set<std::string> fields;
    for (std::size_t i = 0; i < items.size(); ++i) {
      scalars[i] = field_scalars(items[i].data, f, items[i].file);
      list_fields(items[i].data, fields);
      if (!scalars[i].values) continue;
      summary.colored.push_back(items[i].file);
      double r[2];
      scalars[i].values->GetRange(r);
      lo = std::min(lo, r[0]), hi = std::max(hi, r[1]);
      integral = integral && scalars[i].integral;
    }
    if (summary.colored.empty()) {
      std::string all;
      for (const auto& n : fields) all += (all.empty() ? "" : ", ") + n;
      throw Error("--color " + options.color + ": no input has a field " + f.name +
                  " (their fields: " + (all.empty() ? "none" : all) + ")");
    }
    summary.color_range = {lo, hi};
  }

  if (!display_available())
    throw Error("no X display to draw with (DISPLAY unset or unreachable): see ensure_display");
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1, 1, 1);
  vtkNew<vtkLookupTable> lut;
  if (!summary.colored.empty()) {
    const int n = integral ? static_cast<int>(hi - lo) + 1 : 256;
    lut->SetNumberOfTableValues(std::clamp(n, 1, 256));
    lut->SetHueRange(0.667, 0.0);  // blue (low) to red (high)
    lut->SetTableRange(lo, hi > lo ? hi : lo + 1);
    lut->Build();
  }

  bool any_fibres = false;
  for (const auto& it : items) any_fibres = any_fibres || it.kind == InputKind::Fibres;
  double scene[6];
  vtkMath::UninitializeBounds(scene);
  for (const auto& it : items) {
    double b[6];
    it.data->GetBounds(b);
    for (int i = 0; i < 3; ++i) {
      if (!(scene[2 * i] <= b[2 * i])) scene[2 * i] = b[2 * i];
      if (!(scene[2 * i + 1] >= b[2 * i + 1])) scene[2 * i + 1] = b[2 * i + 1];
    }
  }
  const double diag = std::sqrt((scene[1] - scene[0]) * (scene[1] - scene[0]) +
                                (scene[3] - scene[2]) * (scene[3] - scene[2]) +
                                (scene[5] - scene[4]) * (scene[5] - scene[4]));

  for (std::size_t i = 0; i < items.size(); ++i) {
    const Item& it = items[i];
    vtkSmartPointer<vtkPolyData> pd = it.data;
    if (scalars[i].values) {
      // A shallow copy, so the field goes on this actor's data only.
      auto copy = vtkSmartPointer<vtkPolyData>::New();
      copy->ShallowCopy(pd);
      if (scalars[i].on_cells)
        copy->GetCellData()->SetScalars(scalars[i].values);
      else
        copy->GetPointData()->SetScalars(scalars[i].values);
      pd = copy;
    }
    vtkNew<vtkPolyDataMapper> mapper;
    if (it.kind == InputKind::Fibres) {
      vtkNew<vtkTubeFilter> tubes;
      tubes->SetInputData(pd);
      tubes->SetRadius(options.tube_radius > 0 ? options.tube_radius : 0.0025 * diag);
      tubes->SetNumberOfSides(8);
      tubes->CappingOn();
      tubes->Update();
      mapper->SetInputConnection(tubes->GetOutputPort());
    } else {
      mapper->SetInputData(pd);
    }
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    vtkProperty* prop = actor->GetProperty();
    if (scalars[i].values) {
      mapper->ScalarVisibilityOn();
      mapper->SetScalarModeToDefault();
      mapper->SetLookupTable(lut);
      mapper->UseLookupTableScalarRangeOn();
    } else {
      mapper->ScalarVisibilityOff();
      switch (it.kind) {
        case InputKind::Solid:
        case InputKind::Volume:
          prop->SetColor(0.80, 0.33, 0.30);  // muscle
          break;
        case InputKind::Fibres:
          prop->SetColor(0.55, 0.10, 0.12);
          break;
        case InputKind::Mesh:
          prop->SetColor(0.89, 0.85, 0.74);  // bone
          break;
      }
    }
    // Fibres inside a solid show through it.
    if (any_fibres && (it.kind == InputKind::Solid || it.kind == InputKind::Volume))
      prop->SetOpacity(0.3);
    prop->SetAmbient(0.15);  // surfaces seen edge-on stay visible
    prop->SetSpecular(0.2);
    prop->SetSpecularPower(20);
    renderer->AddActor(actor);
  }

  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(options.size[0], options.size[1]);
  window->AddRenderer(renderer);
  // With a colour bar the model keeps to the left 84% of the picture, the bar to the rest.
  const bool bar = options.color_bar && !summary.colored.empty();
  vtkNew<vtkRenderer> bar_renderer;
  if (bar) {
    renderer->SetViewport(0, 0, 0.84, 1);
    bar_renderer->SetViewport(0.84, 0, 1, 1);
    bar_renderer->SetBackground(1, 1, 1);
    window->AddRenderer(bar_renderer);
    vtkNew<vtkScalarBarActor> sb;
    sb->SetLookupTable(lut);
    sb->SetTitle(parse_field(options.color).name.c_str());
    sb->SetNumberOfLabels(integral ? std::clamp(static_cast<int>(hi - lo) + 1, 2, 11) : 5);
    sb->SetLabelFormat(integral ? "%.0f" : "%-#6.3g");
    sb->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    sb->GetPositionCoordinate()->SetValue(0.05, 0.08);
    sb->SetWidth(0.9);
    sb->SetHeight(0.84);
    sb->SetBarRatio(0.3);
    // Text sized by the picture, not squeezed to the bar's width (which makes titles unreadable).
    sb->UnconstrainedFontSizeOn();
    const int font = std::max(8, options.size[1] / 30);
    // A long field name (JacobianDeterminant) shrinks to the strip's width: ~0.6 font sizes a
    // glyph.
    const std::string title = parse_field(options.color).name;
    const double strip = 0.16 * options.size[0];
    const int fits =
        static_cast<int>(0.95 * strip / (0.6 * std::max<std::size_t>(title.size(), 1)));
    sb->GetTitleTextProperty()->SetFontSize(std::max(6, std::min(font * 4 / 5, fits)));
    sb->GetLabelTextProperty()->SetFontSize(font);
    for (vtkTextProperty* t : {sb->GetTitleTextProperty(), sb->GetLabelTextProperty()}) {
      t->SetColor(0, 0, 0);
      t->ShadowOff();
      t->BoldOff();
      t->ItalicOff();
    }
    bar_renderer->AddViewProp(sb);
  }
  const double aspect = (bar ? 0.84 : 1.0) * options.size[0] / options.size[1];

  vtkCamera* cam = renderer->GetActiveCamera();
  if (options.camera) {
    const CameraPose& c = *options.camera;
    cam->ParallelProjectionOff();
    cam->SetPosition(c.position.x, c.position.y, c.position.z);
    cam->SetFocalPoint(c.focal.x, c.focal.y, c.focal.z);
    cam->SetViewUp(c.up.x, c.up.y, c.up.z);
    cam->SetViewAngle(30);
  } else {
    double dir[3], up[3];
    view_axes(options.view.value_or(View::Anterior), dir, up);
    frame_parallel(cam, scene, dir, up, aspect, 0.04);
  }
  renderer->ResetCameraClippingRange();
  detail::VtkErrors errors;
  errors.watch(window);
  window->Render();
  if (!errors.text().empty()) throw Error("cannot draw: VTK: " + errors.text());
  detail::write_png(window, png);
  return summary;
}

}  // namespace bsolid::view
