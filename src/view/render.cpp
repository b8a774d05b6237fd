// bsrender's drawing (include/bsolid/view/render.hpp): inputs to VTK poly data, actors, an off
// screen window, a PNG.
#include "io/path_util.hpp"
#include "io/vtk_util.hpp"
#include "scene.hpp"

#include <bsolid/errors.hpp>
#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/fit_input.hpp>
#include <bsolid/io/limits.hpp>
#include <bsolid/io/solid_file.hpp>
#include <bsolid/view/display.hpp>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkLegendBoxActor.h>
#include <vtkLookupTable.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>
#include <vtkTexture.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <string>

namespace bsolid::view {

namespace {

const char* const kViewNames[] = {"anterior", "posterior", "lateral", "medial",
                                  "superior", "inferior",  "left",    "right"};
constexpr int kViews = 8;

using io::detail::lower_extension;

// Reads a VTK XML file with `Reader`; throws DataError with VTK's reason on failure.
template <class Reader>
vtkSmartPointer<vtkDataObject> read_xml(const std::filesystem::path& path, const char* what) {
  const std::string file = path.string();
  io::check_input_file(path);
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
  io::Regions regions{};              // solid files: for the regions' names and colours
  std::string frame{};                // solid files: the declared frame (SolidFile::frame)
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
    case InputKind::Solid: {
      io::SolidsFile f = io::read_solids(path);
      it.regions = std::move(f.regions);
      it.frame = f.frame;
      it.data = detail::solid_surface(it.regions);
      break;
    }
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
      throw OptionError("", "",
                        "--color " + text + ": the component after ':' must be a digit 0..9");
    f.component = k[0] - '0';
  }
  if (f.name.empty()) throw OptionError("", "", "--color: no field name");
  return f;
}

// The scalars to colour an item by, as a one-component array on its points or cells; null when
// the item has no such field. Throws for a component the field does not have.
struct Scalars {
  vtkSmartPointer<vtkDoubleArray> values;
  bool on_cells = false;
  bool integral = false;
  int components = 1;  // of the field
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
  // A vector's magnitude mixes quantities (PennationAngle: the origin's and the insertion's angle)
  // into a number that is neither, so one component must be chosen.
  if (nc > 1 && f.component < 0) {
    std::string list;
    for (int c = 0; c < nc; ++c) {
      const char* cn = a->GetComponentName(c);
      list += (c ? ", " : "") + f.name + ":" + std::to_string(c) +
              (cn && *cn ? std::string(" (") + cn + ")" : "");
    }
    throw OptionError(file, "",
                      "--color " + f.name + ": a field of " + std::to_string(nc) +
                          " components; colour by one of them: " + list);
  }
  if (f.component >= nc)
    throw OptionError(file, "",
                      "field " + f.name + " has " + std::to_string(nc) +
                          " component(s), no component " + std::to_string(f.component));
  s.integral = a->GetDataType() != VTK_FLOAT && a->GetDataType() != VTK_DOUBLE && nc == 1;
  s.values = vtkSmartPointer<vtkDoubleArray>::New();
  s.values->SetName("bsrender colour");
  s.values->SetNumberOfTuples(a->GetNumberOfTuples());
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    s.values->SetValue(i, a->GetComponent(i, std::max(f.component, 0)));
  s.components = nc;
  return s;
}

// Every point and cell array of an item, for the message when the field is not found.
void list_fields(vtkPolyData* pd, std::set<std::string>& names) {
  for (vtkFieldData* fd : {static_cast<vtkFieldData*>(pd->GetPointData()),
                           static_cast<vtkFieldData*>(pd->GetCellData())})
    for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
      if (const char* n = fd->GetArrayName(i); n && std::string(n) != "Normals") names.insert(n);
}

// Direction from the focal point to the camera, and the camera's up, of a named view in `frame`
// ("" OpenSim's, "LPS", "RAS"; render.hpp); throws Error for lateral or medial in an image frame.
void view_axes(View v, double dir[3], double up[3], const std::string& frame = "") {
  // Rows: anterior, posterior, lateral, medial, superior, inferior, left, right.
  static const double opensim[kViews][6] = {
      {1, 0, 0, 0, 1, 0}, {-1, 0, 0, 0, 1, 0}, {0, 0, 1, 0, 1, 0},  {0, 0, -1, 0, 1, 0},
      {0, 1, 0, 1, 0, 0}, {0, -1, 0, 1, 0, 0}, {0, 0, -1, 0, 1, 0}, {0, 0, 1, 0, 1, 0}};
  static const double lps[kViews][6] = {
      {0, -1, 0, 0, 0, 1}, {0, 1, 0, 0, 0, 1},   {0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0},
      {0, 0, 1, 0, -1, 0}, {0, 0, -1, 0, -1, 0}, {1, 0, 0, 0, 0, 1}, {-1, 0, 0, 0, 0, 1}};
  static const double ras[kViews][6] = {
      {0, 1, 0, 0, 0, 1}, {0, -1, 0, 0, 0, 1}, {0, 0, 0, 0, 0, 0},  {0, 0, 0, 0, 0, 0},
      {0, 0, 1, 0, 1, 0}, {0, 0, -1, 0, 1, 0}, {-1, 0, 0, 0, 0, 1}, {1, 0, 0, 0, 0, 1}};
  const int i = static_cast<int>(v);
  if (!frame.empty() && (v == View::Lateral || v == View::Medial))
    throw OptionError(
        "", "",
        std::string("the ") + kViewNames[i] + " view is ambiguous in the " + frame +
            " frame the solid files declare (which side is lateral depends on the muscle): "
            "use --view left or --view right");
  const auto& a = frame == "LPS" ? lps[i] : frame == "RAS" ? ras[i] : opensim[i];
  for (int k = 0; k < 3; ++k) dir[k] = a[k], up[k] = a[3 + k];
}

// The length of the box `bounds` (xmin, xmax, ymin, ymax, zmin, zmax) corner to corner.
double diagonal(const double bounds[6]) {
  return std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
                   (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
                   (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
}

// A parallel camera looking along -dir at the centre of `bounds`, scaled so that the bounds'
// projection fills the picture but for `margin` of it on each side.
void frame_parallel(vtkCamera* cam, const double bounds[6], const double dir[3], const double up[3],
                    double aspect, double margin) {
  const double c[3] = {(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2,
                       (bounds[4] + bounds[5]) / 2};
  const double diag = diagonal(bounds);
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

using Rgb = std::array<double, 3>;

// viridis (van der Walt and Smith; matplotlib's default map, CC0): entries round(i * 255 / 32),
// i = 0..32, of its published 256-entry table. Interpolating linearly between them at i / 32 stays
// within 1.7/255 of every entry of the table.
constexpr Rgb kViridis[33] = {
    {0.267004, 0.004874, 0.329415}, {0.277018, 0.050344, 0.375715}, {0.282327, 0.094955, 0.417331},
    {0.282884, 0.135920, 0.453427}, {0.278826, 0.175490, 0.483397}, {0.270595, 0.214069, 0.507052},
    {0.258965, 0.251537, 0.524736}, {0.244972, 0.287675, 0.537260}, {0.229739, 0.322361, 0.545706},
    {0.214298, 0.355619, 0.551184}, {0.199430, 0.387607, 0.554642}, {0.185556, 0.418570, 0.556753},
    {0.172719, 0.448791, 0.557885}, {0.160665, 0.478540, 0.558115}, {0.149039, 0.508051, 0.557250},
    {0.137770, 0.537492, 0.554906}, {0.127568, 0.566949, 0.550556}, {0.121148, 0.592739, 0.544641},
    {0.120081, 0.622161, 0.534946}, {0.130067, 0.651384, 0.521608}, {0.153894, 0.680203, 0.504172},
    {0.191090, 0.708366, 0.482284}, {0.239374, 0.735588, 0.455688}, {0.296479, 0.761561, 0.424223},
    {0.360741, 0.785964, 0.387814}, {0.430983, 0.808473, 0.346476}, {0.506271, 0.828786, 0.300362},
    {0.585678, 0.846661, 0.249897}, {0.668054, 0.861999, 0.196293}, {0.751884, 0.874951, 0.143228},
    {0.835270, 0.886029, 0.102646}, {0.916242, 0.896091, 0.100717}, {0.993248, 0.906157, 0.143936}};

Rgb viridis(double t) {
  t = std::clamp(t, 0.0, 1.0) * 32;
  const int i = std::min(static_cast<int>(t), 31);
  const double f = t - i;
  Rgb c{};
  for (int k = 0; k < 3; ++k) c[k] = kViridis[i][k] + f * (kViridis[i + 1][k] - kViridis[i][k]);
  return c;
}

enum class ColorMap { Viridis, CoolWarm };

// A lookup table of `n` entries over [lo, hi]. CoolWarm is Moreland's diverging map (2009: blue
// (0.230, 0.299, 0.754) through grey-white (0.865, 0.865, 0.865) to red (0.706, 0.016, 0.150),
// interpolated in his Msh space, VTK's "diverging" colour space).
vtkSmartPointer<vtkLookupTable> make_lut(ColorMap map, double lo, double hi, int n) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(n);
  lut->SetTableRange(lo, hi > lo ? hi : lo + 1);
  vtkNew<vtkColorTransferFunction> diverging;
  diverging->SetColorSpaceToDiverging();
  diverging->AddRGBPoint(0, 0.230, 0.299, 0.754);
  diverging->AddRGBPoint(1, 0.706, 0.016, 0.150);
  for (int i = 0; i < n; ++i) {
    const double t = n > 1 ? double(i) / (n - 1) : 0.5;
    Rgb c{};
    if (map == ColorMap::Viridis)
      c = viridis(t);
    else
      diverging->GetColor(t, c.data());
    lut->SetTableValue(i, c[0], c[1], c[2], 1.0);
  }
  return lut;
}

// Fixed colours: Tableau 10's hues (without its grey, its red replaced by bsrender's muscle red,
// so that one muscle looks as before), then the same hues darker and lighter by turns, so that the
// first 81 things drawn differ. Bones take tones of ivory and grey the same way.
constexpr Rgb kPalette[] = {{0.80, 0.33, 0.30}, {0.12, 0.47, 0.71}, {0.17, 0.63, 0.17},
                            {1.00, 0.50, 0.05}, {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29},
                            {0.89, 0.47, 0.76}, {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};
constexpr Rgb kBoneTones[] = {
    {0.89, 0.85, 0.74}, {0.78, 0.78, 0.76}, {0.93, 0.78, 0.62}, {0.70, 0.67, 0.58}};

template <std::size_t N>
Rgb palette_color(const Rgb (&table)[N], std::size_t i) {
  const Rgb& base = table[i % N];
  const std::size_t round = std::min<std::size_t>(i / N, 8);
  if (round == 0) return base;
  // Rounds 1, 3, 5, 7 mix towards black, 2, 4, 6, 8 towards white, by 0.2 more every other round.
  const double by = 0.2 * double((round + 1) / 2), toward = round % 2 ? 0.0 : 1.0;
  return {base[0] + by * (toward - base[0]), base[1] + by * (toward - base[1]),
          base[2] + by * (toward - base[2])};
}

// Hands out palette colours in order, skipping any within 0.12 (per component) of a colour a
// solid file gives its regions, so that a palette colour never repeats one of theirs.
class ColorSource {
 public:
  explicit ColorSource(std::vector<Rgb> taken) : taken_(std::move(taken)) {}
  Rgb next(bool bone) {
    for (;;) {
      const Rgb c =
          bone ? palette_color(kBoneTones, bones_++) : palette_color(kPalette, muscles_++);
      const bool near = std::any_of(taken_.begin(), taken_.end(), [&](const Rgb& t) {
        return std::abs(t[0] - c[0]) < 0.12 && std::abs(t[1] - c[1]) < 0.12 &&
               std::abs(t[2] - c[2]) < 0.12;
      });
      if (!near || muscles_ + bones_ > 200) return c;
    }
  }

 private:
  std::vector<Rgb> taken_;
  std::size_t muscles_ = 0, bones_ = 0;
};

// The legend's label of region r of a solid file: its name, else the file's name (and the region's
// number when the file has several).
std::string region_label(const Item& it, std::size_t r) {
  if (!it.regions[r].name.empty()) return it.regions[r].name;
  const std::string file = std::filesystem::path(it.file).filename().string();
  return it.regions.size() == 1 ? file : file + " region " + std::to_string(r);
}

// A square in `color`, the legend's swatch. The colour is the square's own scalars: an entry's
// colour would also colour its text, and light colours (yellow) do not read on white.
vtkSmartPointer<vtkPolyData> swatch(const Rgb& color) {
  vtkNew<vtkPoints> p;
  p->InsertNextPoint(0, 0, 0);
  p->InsertNextPoint(1, 0, 0);
  p->InsertNextPoint(1, 1, 0);
  p->InsertNextPoint(0, 1, 0);
  vtkNew<vtkCellArray> quad;
  const vtkIdType ids[4] = {0, 1, 2, 3};
  quad->InsertNextCell(4, ids);
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(1);
  for (int k = 0; k < 3; ++k)
    rgb->SetComponent(0, k, std::clamp(std::lround(255 * color[k]), 0L, 255L));
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(p);
  pd->SetPolys(quad);
  pd->GetCellData()->SetScalars(rgb);
  return pd;
}

// Striations: kStripes stripes across the texture's s (around the muscle), constant along t (along
// it), as a raised cosine between 55% and 100% of the surface's colour (the texture modulates it).
constexpr int kStripes = 32;
vtkSmartPointer<vtkTexture> stripe_texture() {
  constexpr int per = 16;  // texels per stripe
  vtkNew<vtkImageData> image;
  image->SetDimensions(kStripes * per, 2, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < kStripes * per; ++x) {
      const double phase = 2 * vtkMath::Pi() * (x + 0.5) / per;
      const auto g =
          static_cast<unsigned char>(std::lround(255 * (0.775 + 0.225 * std::cos(phase))));
      auto* px = static_cast<unsigned char*>(image->GetScalarPointer(x, y, 0));
      px[0] = px[1] = px[2] = g;
    }
  auto tex = vtkSmartPointer<vtkTexture>::New();
  tex->SetInputData(image);
  tex->InterpolateOn();
  tex->RepeatOn();
  return tex;
}

// Everything about the request that can be refused before any input is read: the picture's
// size and name, and a camera that can look.
void check_request(const std::vector<std::filesystem::path>& inputs,
                   const std::filesystem::path& png, const RenderOptions& options) {
  if (inputs.empty()) throw Error("nothing to draw: no inputs");
  if (options.size[0] < 16 || options.size[1] < 16 || options.size[0] > 8192 ||
      options.size[1] > 8192)
    throw OptionError("", "",
                      "picture size " + std::to_string(options.size[0]) + "x" +
                          std::to_string(options.size[1]) + " is outside 16..8192 pixels");
  if (lower_extension(png) != ".png")
    throw OptionError("", "", png.string() + ": the picture must be a .png");
  io::check_writable(png);

  if (const auto& c = options.camera) {
    const Vector d = c->focal - c->position;
    if (!(glm::length(d) > 0) ||
        !(glm::length(glm::cross(d, c->up)) > 1e-9 * glm::length(d) * glm::length(c->up)))
      throw OptionError(
          "", "",
          "--camera: the position must differ from the focal point, and up must not be "
          "along the view direction");
  }
  if (options.up && options.camera) throw OptionError("", "", "--up: a --camera gives its own up");
}

// The frame the named views follow: the one the solid files declare, all the same ("" without
// solid files); throws Error when they differ.
std::string declared_frame(const std::vector<Item>& items) {
  const Item* first = nullptr;
  for (const auto& it : items) {
    if (it.kind != InputKind::Solid) continue;
    if (first && it.frame != first->frame)
      throw Error("the solid files declare different frames (" + first->file + ": " +
                  (first->frame.empty() ? "none, OpenSim's" : first->frame) + ", " + it.file +
                  ": " + (it.frame.empty() ? "none, OpenSim's" : it.frame) +
                  "): draw them apart, or give --camera");
    first = first ? first : &it;
  }
  return first ? first->frame : "";
}

// Refuses a named view that `frame` makes ambiguous, and an --up along the view's direction.
void check_view(const RenderOptions& options, const std::string& frame) {
  if (!options.camera) {
    double dir[3], up[3];
    view_axes(options.view.value_or(View::Anterior), dir, up, frame);
  }
  if (options.up) {
    double dir[3], up[3];
    view_axes(options.view.value_or(View::Anterior), dir, up, frame);
    const Vector d(dir[0], dir[1], dir[2]), u = *options.up;
    if (!(glm::length(glm::cross(d, u)) > 1e-6 * glm::length(u)))
      throw OptionError("", "",
                        std::string("--up: zero or along the direction of the ") +
                            kViewNames[static_cast<int>(options.view.value_or(View::Anterior))] +
                            " view; up must point across it");
  }
}

// The colouring by a field (RenderOptions::color): its values on the items that have it, one
// range over all of them, and the map.
struct FieldColours {
  std::vector<Scalars> scalars;  // one per item; no values where the item lacks the field
  double lo = INFINITY, hi = -INFINITY;
  bool integral = true;
  ColorMap map = ColorMap::Viridis;
};

// The field `color` names on every item (none when it is empty); fills the summary's colour
// fields. Throws OptionError when no item has the field, listing the fields they have.
FieldColours field_colours(const std::vector<Item>& items, const std::string& color,
                           RenderSummary& summary) {
  FieldColours c;
  c.scalars.resize(items.size());
  if (color.empty()) return c;
  const FieldSpec f = parse_field(color);
  std::set<std::string> fields;
  int components = 1;
  for (std::size_t i = 0; i < items.size(); ++i) {
    c.scalars[i] = field_scalars(items[i].data, f, items[i].file);
    list_fields(items[i].data, fields);
    if (!c.scalars[i].values) continue;
    summary.colored.push_back(items[i].file);
    components = std::max(components, c.scalars[i].components);
    double r[2];
    c.scalars[i].values->GetRange(r);
    c.lo = std::min(c.lo, r[0]), c.hi = std::max(c.hi, r[1]);
    c.integral = c.integral && c.scalars[i].integral;
  }
  if (summary.colored.empty()) {
    std::string all;
    for (const auto& n : fields) all += (all.empty() ? "" : ", ") + n;
    throw OptionError("", "",
                      "--color " + color + ": no input has a field " + f.name +
                          " (their fields: " + (all.empty() ? "none" : all) + ")");
  }
  summary.value_range = {c.lo, c.hi};
  summary.color_title = components > 1 ? f.name + "[" + std::to_string(f.component) + "]" : f.name;
  // det J's sign is what matters (a fold is negative): a diverging map with 0 at its centre.
  if (f.name == "JacobianDeterminant" && !c.integral) {
    c.map = ColorMap::CoolWarm;
    const double m = std::max(std::abs(c.lo), std::abs(c.hi));
    c.lo = -m, c.hi = m;
  }
  summary.color_map = c.map == ColorMap::Viridis ? "viridis" : "cool-warm";
  summary.color_range = {c.lo, c.hi};
  return c;
}

// The lookup table of a field colouring: one entry per value for integral fields (at most 256).
vtkSmartPointer<vtkLookupTable> field_lut(const FieldColours& c) {
  const int n = c.integral ? static_cast<int>(c.hi - c.lo) + 1 : 256;
  return make_lut(c.map, c.lo, c.hi, std::clamp(n, 1, 256));
}

// Fixed colours for what is not coloured by the field: a region's own, else the palette's next;
// one per region of a solid file, else one per item (none for items the field colours). Each is
// a legend entry of the summary.
std::vector<std::vector<Rgb>> fixed_colours(const std::vector<Item>& items,
                                            const FieldColours& field, RenderSummary& summary) {
  std::vector<Rgb> own;
  for (const auto& it : items)
    for (const auto& r : it.regions)
      if (r.color) own.push_back(*r.color);
  ColorSource palette(own);
  std::vector<std::vector<Rgb>> fixed(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (field.scalars[i].values) continue;
    const Item& it = items[i];
    if (it.kind == InputKind::Solid) {
      for (std::size_t r = 0; r < it.regions.size(); ++r) {
        fixed[i].push_back(it.regions[r].color ? *it.regions[r].color : palette.next(false));
        summary.entries.push_back({region_label(it, r), fixed[i].back()});
      }
    } else {
      // A surface from bsfit (.vtp, with material coordinates) is a muscle, not a bone.
      const bool bone =
          it.kind == InputKind::Mesh && !it.data->GetPointData()->GetArray("MaterialCoordinates");
      fixed[i].push_back(palette.next(bone));
      summary.entries.push_back({std::filesystem::path(it.file).filename().string(), fixed[i][0]});
    }
  }
  return fixed;
}

// The box of every input together, which the camera frames.
std::array<double, 6> scene_bounds(const std::vector<Item>& items) {
  // Empty bounds that any point widens (vtkMath::UninitializeBounds' (1, -1) would keep 1 in
  // every range: a model far from the origin was framed as if it reached to 1).
  std::array<double, 6> scene = {INFINITY, -INFINITY, INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (const auto& it : items) {
    double b[6];
    it.data->GetBounds(b);
    for (int i = 0; i < 3; ++i) {
      if (!(scene[2 * i] <= b[2 * i])) scene[2 * i] = b[2 * i];
      if (!(scene[2 * i + 1] >= b[2 * i + 1])) scene[2 * i + 1] = b[2 * i + 1];
    }
  }
  return scene;
}

// An item's data with the field's values, or with each cell's region colour (direct RGB) when a
// solid file has several regions in fixed colours, on a shallow copy so that the colours go on
// this actor's data only; the item's data itself otherwise.
vtkSmartPointer<vtkPolyData> coloured_data(const Item& it, const Scalars& field,
                                           const std::vector<Rgb>& fixed) {
  vtkSmartPointer<vtkPolyData> pd = it.data;
  if (!field.values && fixed.size() <= 1) return pd;
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->ShallowCopy(pd);
  if (field.values) {
    if (field.on_cells)
      copy->GetCellData()->SetScalars(field.values);
    else
      copy->GetPointData()->SetScalars(field.values);
  } else {
    vtkDataArray* region = pd->GetCellData()->GetArray("Region");
    vtkNew<vtkUnsignedCharArray> rgb;
    rgb->SetName("bsrender region colours");
    rgb->SetNumberOfComponents(3);
    rgb->SetNumberOfTuples(pd->GetNumberOfCells());
    for (vtkIdType c = 0; c < pd->GetNumberOfCells(); ++c) {
      const auto r = static_cast<std::size_t>(region ? region->GetComponent(c, 0) : 0);
      const Rgb& col = fixed[std::min(r, fixed.size() - 1)];
      for (int k = 0; k < 3; ++k)
        rgb->SetComponent(c, k, std::clamp(std::lround(255 * col[k]), 0L, 255L));
    }
    copy->GetCellData()->SetScalars(rgb);
  }
  return copy;
}

// What every actor of one picture shares.
struct ActorStyle {
  vtkLookupTable* lut = nullptr;    // with a field
  vtkTexture* stripes = nullptr;    // with --striations
  bool see_through_solids = false;  // fibres inside a solid show through it
  double tube_radius = 0;
};

// One item's actor, in its colours, added to `renderer`; notes a striated item in the summary.
void add_actor(vtkRenderer* renderer, const Item& it, const Scalars& field,
               const std::vector<Rgb>& fixed, const ActorStyle& style, RenderSummary& summary) {
  vtkSmartPointer<vtkPolyData> pd = coloured_data(it, field, fixed);
  const bool per_region = !field.values && fixed.size() > 1;
  vtkNew<vtkPolyDataMapper> mapper;
  if (it.kind == InputKind::Fibres) {
    vtkNew<vtkTubeFilter> tubes;
    tubes->SetInputData(pd);
    tubes->SetRadius(style.tube_radius);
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
  if (field.values) {
    mapper->ScalarVisibilityOn();
    mapper->SetScalarModeToDefault();
    mapper->SetLookupTable(style.lut);
    mapper->UseLookupTableScalarRangeOn();
  } else if (per_region) {
    mapper->ScalarVisibilityOn();
    mapper->SetScalarModeToUseCellData();
    mapper->SetColorModeToDirectScalars();
  } else {
    mapper->ScalarVisibilityOff();
    prop->SetColor(fixed[0][0], fixed[0][1], fixed[0][2]);
  }
  if (style.stripes && it.kind != InputKind::Fibres && pd->GetPointData()->GetTCoords()) {
    actor->SetTexture(style.stripes);
    summary.striated.push_back(it.file);
  }
  if (style.see_through_solids && (it.kind == InputKind::Solid || it.kind == InputKind::Volume))
    prop->SetOpacity(0.3);
  prop->SetAmbient(0.15);  // surfaces seen edge-on stay visible
  prop->SetSpecular(0.2);
  prop->SetSpecularPower(20);
  renderer->AddActor(actor);
}

// Strips on the right, so that neither covers the model: the legend (20% of the width), then the
// colour bar (16%); the model keeps the rest. Widths are fractions of the picture's.
struct Layout {
  double legend_w = 0, bar_w = 0, model_w = 1;
};

Layout layout(bool legend, bool bar) {
  Layout l;
  l.legend_w = legend ? 0.2 : 0.0;
  l.bar_w = bar ? 0.16 : 0.0;
  l.model_w = 1 - l.legend_w - l.bar_w;
  return l;
}

// The legend strip: a swatch and a name per entry, from the top down.
void add_legend(vtkRenderWindow* window, const Layout& l, const std::vector<LegendEntry>& entries,
                const std::array<int, 2>& size) {
  vtkNew<vtkRenderer> legend_renderer;
  legend_renderer->SetViewport(l.model_w, 0, l.model_w + l.legend_w, 1);
  legend_renderer->SetBackground(1, 1, 1);
  window->AddRenderer(legend_renderer);
  vtkNew<vtkLegendBoxActor> legend;
  const auto n = static_cast<int>(entries.size());
  legend->SetNumberOfEntries(n);
  double no_color[3] = {-1, -1, -1};  // text in the entry text property's colour
  for (int e = 0; e < n; ++e)
    legend->SetEntry(e, swatch(entries[e].color).GetPointer(), entries[e].label.c_str(), no_color);
  legend->BorderOff();
  legend->ScalarVisibilityOn();  // swatches in their own scalars' colours
  vtkTextProperty* t = legend->GetEntryTextProperty();
  t->SetColor(0, 0, 0);
  t->ShadowOff();
  t->BoldOff();
  t->ItalicOff();
  // An entry a fifteenth of the picture high (at least 14 pixels), from the top down; VTK fits
  // the text into it.
  const double entry = std::max(14.0, size[1] / 15.0) / size[1];
  const double h = std::min(0.92, n * entry);
  legend->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  legend->GetPositionCoordinate()->SetValue(0.04, 0.96 - h);
  legend->GetPosition2Coordinate()->SetCoordinateSystemToNormalizedViewport();
  legend->GetPosition2Coordinate()->SetValue(0.92, h);
  legend_renderer->AddViewProp(legend);
}

// The colour bar strip: the field's table, titled, with labels sized by the picture.
void add_colour_bar(vtkRenderWindow* window, const Layout& l, vtkLookupTable* lut,
                    const FieldColours& field, const std::string& title,
                    const std::array<int, 2>& size) {
  vtkNew<vtkRenderer> bar_renderer;
  bar_renderer->SetViewport(1 - l.bar_w, 0, 1, 1);
  bar_renderer->SetBackground(1, 1, 1);
  window->AddRenderer(bar_renderer);
  vtkNew<vtkScalarBarActor> sb;
  sb->SetLookupTable(lut);
  sb->SetTitle(title.c_str());
  sb->SetNumberOfLabels(
      field.integral ? std::clamp(static_cast<int>(field.hi - field.lo) + 1, 2, 11) : 5);
  sb->SetLabelFormat(field.integral ? "%.0f" : "%-#6.3g");
  sb->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  sb->GetPositionCoordinate()->SetValue(0.05, 0.08);
  sb->SetWidth(0.9);
  sb->SetHeight(0.84);
  sb->SetBarRatio(0.3);
  // Text sized by the picture, not squeezed to the bar's width (which makes titles unreadable).
  sb->UnconstrainedFontSizeOn();
  const int font = std::max(8, size[1] / 30);
  // A long title (JacobianDeterminant) shrinks to the strip's width: ~0.6 font sizes a glyph.
  const double strip = l.bar_w * size[0];
  const int fits = static_cast<int>(0.95 * strip / (0.6 * std::max<std::size_t>(title.size(), 1)));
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

// The camera: --camera's perspective pose, else the named view's parallel one framing `scene`
// in a viewport of width : height `aspect`.
void place_camera(vtkCamera* cam, const RenderOptions& options, const std::string& frame,
                  const std::array<double, 6>& scene, double aspect) {
  if (options.camera) {
    const CameraPose& c = *options.camera;
    cam->ParallelProjectionOff();
    cam->SetPosition(c.position.x, c.position.y, c.position.z);
    cam->SetFocalPoint(c.focal.x, c.focal.y, c.focal.z);
    cam->SetViewUp(c.up.x, c.up.y, c.up.z);
    cam->SetViewAngle(30);
    return;
  }
  double dir[3], up[3];
  view_axes(options.view.value_or(View::Anterior), dir, up, frame);
  if (options.up) {
    // Perpendicular to the view direction (check_view refused one along it).
    const Vector d(dir[0], dir[1], dir[2]);
    const Vector u = glm::normalize(*options.up - glm::dot(*options.up, d) * d);
    for (int k = 0; k < 3; ++k) up[k] = u[k];
  }
  frame_parallel(cam, scene.data(), dir, up, aspect, 0.04);
}

// The off-screen render of the items in their colours, with the legend and colour bar the
// summary asks for, written to `png`.
void draw(const std::vector<Item>& items, const FieldColours& field,
          const std::vector<std::vector<Rgb>>& fixed, const RenderOptions& options,
          RenderSummary& summary, const std::filesystem::path& png) {
  if (!display_available())
    throw Error("no X display to draw with (DISPLAY unset or unreachable): see ensure_display");
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1, 1, 1);
  vtkSmartPointer<vtkLookupTable> lut;
  if (!summary.colored.empty()) lut = field_lut(field);
  vtkSmartPointer<vtkTexture> stripes;
  if (options.striations) stripes = stripe_texture();
  const std::array<double, 6> scene = scene_bounds(items);
  ActorStyle style;
  style.lut = lut;
  style.stripes = stripes;
  for (const auto& it : items)
    style.see_through_solids = style.see_through_solids || it.kind == InputKind::Fibres;
  style.tube_radius =
      options.tube_radius > 0 ? options.tube_radius : 0.0025 * diagonal(scene.data());
  for (std::size_t i = 0; i < items.size(); ++i)
    add_actor(renderer, items[i], field.scalars[i], fixed[i], style, summary);

  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(options.size[0], options.size[1]);
  window->AddRenderer(renderer);
  const bool bar = options.color_bar && !summary.colored.empty();
  const Layout l = layout(summary.legend, bar);
  renderer->SetViewport(0, 0, l.model_w, 1);
  if (summary.legend) add_legend(window, l, summary.entries, options.size);
  if (bar) add_colour_bar(window, l, lut, field, summary.color_title, options.size);
  place_camera(renderer->GetActiveCamera(), options, summary.frame, scene,
               l.model_w * options.size[0] / options.size[1]);
  renderer->ResetCameraClippingRange();
  detail::VtkErrors errors;
  errors.watch(window);
  window->Render();
  if (!errors.text().empty()) throw Error("cannot draw: VTK: " + errors.text());
  detail::write_png(window, png);
}

}  // namespace

std::vector<std::string> view_names() {
  return {std::begin(kViewNames), std::end(kViewNames)};
}

View parse_view(const std::string& name) {
  for (int i = 0; i < kViews; ++i)
    if (name == kViewNames[i]) return static_cast<View>(i);
  std::string all;
  for (const auto& n : view_names()) all += (all.empty() ? "" : ", ") + n;
  throw OptionError("", "", "unknown view \"" + name + "\" (views: " + all + ")");
}

InputKind input_kind(const std::filesystem::path& path) {
  io::check_input_file(path);  // a pipe or device is no input whatever its name
  const std::string e = lower_extension(path);
  if (e == ".json") return InputKind::Solid;
  if (e == ".vtu") return InputKind::Volume;
  if (e == ".vtp") return is_fibres(read_vtp(path)) ? InputKind::Fibres : InputKind::Mesh;
  // The fit inputs' table (io/fit_input.hpp): bsrender draws every surface mesh bsfit reads.
  if (io::input_file_kind(path) == io::InputFileKind::SurfaceMesh) return InputKind::Mesh;
  throw Error(path.string() +
              ": unknown input kind (bsrender draws .json solid files, .vtu volume meshes, .vtp "
              "fibres or surfaces, .obj .off .ply .stl meshes)");
}

RenderSummary render_png(const std::vector<std::filesystem::path>& inputs,
                         const std::filesystem::path& png, const RenderOptions& options) {
  check_request(inputs, png, options);
  std::vector<Item> items;
  for (const auto& p : inputs) items.push_back(load(p, options));
  RenderSummary summary;
  for (const auto& it : items) summary.kinds.push_back(it.kind);
  summary.frame = declared_frame(items);
  check_view(options, summary.frame);
  const FieldColours field = field_colours(items, options.color, summary);
  const std::vector<std::vector<Rgb>> fixed = fixed_colours(items, field, summary);
  summary.legend = options.legend && summary.entries.size() >= 2;
  draw(items, field, fixed, options, summary, png);
  return summary;
}

}  // namespace bsolid::view
