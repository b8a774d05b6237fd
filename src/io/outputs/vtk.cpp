// The VTK outputs (docs in include/bsolid/io/outputs.hpp): .vtu volume mesh, .vtp boundary surface,
// .vts control lattice. The sampling is tessellate.hpp's; this file only converts it to VTK data
// sets and writes them as binary, compressed XML. The .bezier.vtu outputs convert bezier.hpp's
// exact Bezier form instead of a sampling.
#include <bsolid/bezier.hpp>
#include <bsolid/fold_certificate.hpp>
#include <bsolid/tessellate.hpp>

#include "io/plugins.hpp"
#include "io/vtk_util.hpp"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkHigherOrderHexahedron.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLStructuredGridWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

namespace bsolid::io::detail {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw Error(path.string() + ": " + what);
}

// Tessellation errors (a resolution too small for a closed direction) name the file being written.
template <class F>
auto sampled(const std::filesystem::path& path, F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    fail(path, e.what());
  }
}

vtkSmartPointer<vtkPoints> make_points(const std::vector<Point>& x) {
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();  // model coordinates keep full precision in the file
  pts->SetNumberOfPoints(static_cast<vtkIdType>(x.size()));
  for (std::size_t n = 0; n < x.size(); ++n)
    pts->SetPoint(static_cast<vtkIdType>(n), x[n].x, x[n].y, x[n].z);
  return pts;
}

template <std::size_t K>
vtkSmartPointer<vtkCellArray> make_cells(const std::vector<std::array<std::size_t, K>>& cells) {
  auto c = vtkSmartPointer<vtkCellArray>::New();
  c->AllocateExact(static_cast<vtkIdType>(cells.size()), static_cast<vtkIdType>(K * cells.size()));
  vtkIdType ids[K];
  for (const auto& cell : cells) {
    for (std::size_t r = 0; r < K; ++r) ids[r] = static_cast<vtkIdType>(cell[r]);
    c->InsertNextCell(static_cast<vtkIdType>(K), ids);
  }
  return c;
}

vtkSmartPointer<vtkIntArray> make_ints(const char* name, const std::vector<int>& v) {
  auto a = vtkSmartPointer<vtkIntArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(1);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size()));
  for (std::size_t n = 0; n < v.size(); ++n) a->SetValue(static_cast<vtkIdType>(n), v[n]);
  return a;
}

// Units, name and source travel with the data set so a viewer can label it.
void add_field_data(vtkDataObject* data, const OutputOptions& options) {
  const auto add = [&](const char* name, const std::string& value) {
    if (!value.empty()) add_text_field(data, name, {value});
  };
  add("Units", options.units);
  add("Name", options.name);
  add("Source", options.source);
}

// Collects the writer's error messages, which otherwise go to VTK's output window (stderr) with
// nothing in our exception to say why.
struct ErrorLog {
  std::string text;
  // A VTK error reads "ERROR: In <source>, line <n>\n<Class> (<address>): <message>\n": the
  // message alone is what a user can act on.
  static void record(vtkObject*, unsigned long, void* client, void* call) {
    auto* log = static_cast<ErrorLog*>(client);
    std::string m = call ? static_cast<const char*>(call) : "unknown error";
    while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
    if (const auto nl = m.rfind('\n'); nl != std::string::npos) m.erase(0, nl + 1);
    if (const auto at = m.find("): "); at != std::string::npos && m.find(" (0x") < at)
      m.erase(0, at + 3);
    if (log->text.empty()) log->text = m;
  }
};

template <class Writer>
void write_xml(const std::filesystem::path& path, vtkDataObject* data, const char* what) {
  vtkNew<XmlWriter<Writer>> writer;
  ErrorLog log;
  vtkNew<vtkCallbackCommand> on_error;
  on_error->SetCallback(&ErrorLog::record);
  on_error->SetClientData(&log);
  writer->AddObserver(vtkCommand::ErrorEvent, on_error);
  // The pipeline executive reports the writer's failure once more, in a page of pipeline state.
  writer->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, on_error);
  // The document is built in memory and written here: a write to the file that fails mid-piece
  // (a full disk) is then ours to report. Write() returns 0 on failure; a message without a
  // failed return (or the reverse) still fails.
  const std::string* text = write_xml_to_memory(writer.Get(), data);
  if (!text || !log.text.empty())
    fail(path, std::string("cannot write the ") + what +
                   (log.text.empty() ? std::string() : " (VTK: " + log.text + ")"));
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text->data(), static_cast<std::streamsize>(text->size()));
  out.close();
  if (!out)
    fail(path, std::string("cannot write the ") + what + ": " + std::strerror(errno) +
                   " (disk full or a file size limit?)");
}

// The fold certificate on the mesh: JacobianDeterminant exactly 0 on a collapsed face (not rounding
// noise of either sign), and per cell the proven sign of det J on its knot-span box (FoldSign:
// +1 positive, -1 negative, 0 both signs inside, 2 not proven). The certificate is the region's own
// (outputs.cpp gives every region of a .vtu one).
void mark_folds(const std::filesystem::path& path, const NamedSolid& region, VolumeTessellation& m,
                std::vector<int>& fold_sign) {
  const BSplineSolid& solid = region.solid;
  if (!region.certificate) fail(path, "no fold certificate given for the volume mesh");
  const FoldCertificate& cert = *region.certificate;
  const BezierSolid b = bezier_solid(solid);
  if (cert.spans != std::array<int, 3>{b.spans(0), b.spans(1), b.spans(2)} ||
      cert.span_sign.size() != std::size_t(b.spans(0)) * b.spans(1) * b.spans(2))
    fail(path, "the fold certificate given is not of this solid (its knot-span boxes differ)");
  for (const CollapsedFace& f : cert.collapsed) {
    const auto& kv = solid.knots(f.direction);
    const double at = f.end ? kv.upper() : kv.lower(), tol = 1e-12 * kv.period();
    for (std::size_t n = 0; n < m.material.size(); ++n)
      if (std::abs(m.material[n][f.direction] - at) <= tol) m.jacobian[n] = 0;
  }
  for (const auto& cell : m.cells) {
    int span[3];
    for (int d = 0; d < 3; ++d) {
      // The cell's centre; across a closed seam its corners read both ends of the period.
      const double first = m.material[cell[0]][d], period = solid.knots(d).period();
      double sum = 0;
      for (std::size_t id : cell) {
        double x = m.material[id][d];
        if (solid.closed(d) && std::abs(x - first) > 0.5 * period)
          x += x < first ? period : -period;
        sum += x;
      }
      const double c = solid.to_domain(d, sum / double(cell.size()));
      const auto& br = b.breaks[d];
      span[d] =
          std::clamp(static_cast<int>(std::upper_bound(br.begin(), br.end(), c) - br.begin()) - 1,
                     0, b.spans(d) - 1);
    }
    fold_sign.push_back(cert.span_sign[cert.span_index(span[0], span[1], span[2])]);
  }
}

}  // namespace

void write_vtu(const std::filesystem::path& path, const Regions& regions,
               const OutputOptions& options) {
  // Every region's hexahedra in one grid, region after region, so that a viewer shows the muscle
  // whole and can threshold on Region.
  VolumeTessellation all;
  std::vector<int> region_of_cell, fold_sign;
  std::vector<std::vector<double>> extra(options.point_fields.size());
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const BSplineSolid& solid = regions[r].solid;
    VolumeTessellation m =
        sampled(path, [&] { return tessellate_volume(solid, output_resolution(solid, options)); });
    region_of_cell.insert(region_of_cell.end(), m.cells.size(), static_cast<int>(r));
    mark_folds(path, regions[r], m, fold_sign);
    for (std::size_t f = 0; f < extra.size(); ++f)
      for (const MaterialCoords& u : m.material)
        extra[f].push_back(options.point_fields[f].value(r, u));
    if (r == 0) {  // the common single-region case: no copy
      all = std::move(m);
      continue;
    }
    const std::size_t offset = all.points.size();
    for (auto& c : m.cells) {
      for (auto& id : c) id += offset;
      all.cells.push_back(c);
    }
    all.points.insert(all.points.end(), m.points.begin(), m.points.end());
    all.material.insert(all.material.end(), m.material.begin(), m.material.end());
    all.fibre.insert(all.fibre.end(), m.fibre.begin(), m.fibre.end());
    all.jacobian.insert(all.jacobian.end(), m.jacobian.begin(), m.jacobian.end());
  }
  const VolumeTessellation& m = all;
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(make_points(m.points));
  grid->SetCells(VTK_HEXAHEDRON, make_cells(m.cells));
  vtkPointData* pd = grid->GetPointData();
  pd->AddArray(make_vectors("MaterialCoordinates", m.material));
  pd->SetVectors(make_vectors("FibreDirection", m.fibre));
  vtkNew<vtkDoubleArray> jac;
  jac->SetName("JacobianDeterminant");
  jac->SetNumberOfComponents(1);
  jac->SetNumberOfTuples(static_cast<vtkIdType>(m.jacobian.size()));
  for (std::size_t n = 0; n < m.jacobian.size(); ++n)
    jac->SetValue(static_cast<vtkIdType>(n), m.jacobian[n]);
  pd->AddArray(jac);
  for (std::size_t f = 0; f < extra.size(); ++f) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(options.point_fields[f].name.c_str());
    a->SetNumberOfComponents(1);
    a->SetNumberOfTuples(static_cast<vtkIdType>(extra[f].size()));
    for (std::size_t n = 0; n < extra[f].size(); ++n)
      a->SetValue(static_cast<vtkIdType>(n), extra[f][n]);
    pd->AddArray(a);
  }
  grid->GetCellData()->AddArray(make_ints("Region", region_of_cell));
  grid->GetCellData()->AddArray(make_ints("FoldSign", fold_sign));
  add_field_data(grid, options);
  add_region_names(grid, regions);
  write_xml<vtkXMLUnstructuredGridWriter>(path, grid, "volume mesh");
}

namespace {
// The material coordinate of Bezier point `i` of a direction (spans of degree p between `breaks`):
// the break plus i/p of its span. The Bernstein form of these values is the linear map from the
// cell's parameter to the material one, so a viewer interpolating them gets (u, v, w) exactly.
double bezier_material(const std::vector<double>& breaks, int p, int i) {
  const int spans = static_cast<int>(breaks.size()) - 1, e = std::min(i / p, spans - 1);
  return breaks[e] + (breaks[e + 1] - breaks[e]) * (i - e * p) / p;
}
}  // namespace

void write_bezier_vtu(const std::filesystem::path& path, const Regions& regions,
                      const OutputOptions& options) {
  // One lattice of Bezier points per region, each point stored once (neighbouring boxes share their
  // face; a closed direction's seam is stored on both sides, as MaterialCoordinates differ there).
  std::vector<Point> x;
  std::vector<MaterialCoords> material;
  std::vector<int> region;
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkIntArray> degrees;
  degrees->SetName("HigherOrderDegrees");
  degrees->SetNumberOfComponents(3);
  std::vector<vtkIdType> ids;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const BezierSolid b = bezier_solid(regions[r].solid);
    const std::size_t offset = x.size();
    for (int k = 0; k < b.dim(2); ++k)
      for (int j = 0; j < b.dim(1); ++j)
        for (int i = 0; i < b.dim(0); ++i) {
          x.push_back(b.points[b.index(i, j, k)]);
          material.push_back(MaterialCoords(bezier_material(b.breaks[0], b.degree[0], i),
                                            bezier_material(b.breaks[1], b.degree[1], j),
                                            bezier_material(b.breaks[2], b.degree[2], k)));
        }
    const int* order = b.degree.data();
    ids.resize(static_cast<std::size_t>(order[0] + 1) * (order[1] + 1) * (order[2] + 1));
    // Boxes u fastest, then v, then w; the cell's parametric (r, s, t) is the box's (u, v, w), with
    // r running against u in a left-handed solid so that every cell has positive volume (as the
    // .vtu's hexahedra do).
    const bool mirror = orientation_sign(regions[r].solid) < 0;
    for (int ew = 0; ew < b.spans(2); ++ew)
      for (int ev = 0; ev < b.spans(1); ++ev)
        for (int eu = 0; eu < b.spans(0); ++eu) {
          for (int c = 0; c <= order[2]; ++c)
            for (int bb = 0; bb <= order[1]; ++bb)
              for (int a = 0; a <= order[0]; ++a)
                ids[vtkHigherOrderHexahedron::PointIndexFromIJK(mirror ? order[0] - a : a, bb, c,
                                                                order)] =
                    static_cast<vtkIdType>(offset + b.index({eu, ev, ew}, a, bb, c));
          cells->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
          degrees->InsertNextTypedTuple(order);
          region.push_back(static_cast<int>(r));
        }
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(make_points(x));
  grid->SetCells(VTK_BEZIER_HEXAHEDRON, cells);
  grid->GetPointData()->AddArray(make_vectors("MaterialCoordinates", material));
  grid->GetCellData()->SetHigherOrderDegrees(degrees);
  grid->GetCellData()->AddArray(make_ints("Region", region));
  add_field_data(grid, options);
  add_region_names(grid, regions);
  write_xml<vtkXMLUnstructuredGridWriter>(path, grid, "Bezier volume");
}

void write_vtp(const std::filesystem::path& path, const Regions& regions,
               const OutputOptions& options) {
  SurfaceTessellation all;
  std::vector<int> region_of_cell;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const BSplineSolid& solid = regions[r].solid;
    SurfaceTessellation s = sampled(path, [&] {
      return with_texture_coordinates(solid,
                                      tessellate_surface(solid, output_resolution(solid, options)));
    });
    region_of_cell.insert(region_of_cell.end(), s.triangles.size(), static_cast<int>(r));
    if (r == 0) {
      all = std::move(s);
      continue;
    }
    const std::size_t offset = all.points.size();
    for (auto& t : s.triangles) {
      for (auto& id : t) id += offset;
      all.triangles.push_back(t);
    }
    all.points.insert(all.points.end(), s.points.begin(), s.points.end());
    all.normals.insert(all.normals.end(), s.normals.begin(), s.normals.end());
    all.material.insert(all.material.end(), s.material.begin(), s.material.end());
    all.texture.insert(all.texture.end(), s.texture.begin(), s.texture.end());
  }
  const SurfaceTessellation& s = all;
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(make_points(s.points));
  poly->SetPolys(make_cells(s.triangles));
  vtkPointData* pd = poly->GetPointData();
  pd->SetNormals(make_vectors("Normals", s.normals));
  pd->AddArray(make_vectors("MaterialCoordinates", s.material));
  // (v, w) scaled to [0, 1], for a striation texture along the muscle (with_texture_coordinates).
  vtkNew<vtkDoubleArray> tcoords;
  tcoords->SetName("TCoords");
  tcoords->SetNumberOfComponents(2);
  tcoords->SetNumberOfTuples(static_cast<vtkIdType>(s.texture.size()));
  for (std::size_t n = 0; n < s.texture.size(); ++n)
    tcoords->SetTypedTuple(static_cast<vtkIdType>(n), s.texture[n].data());
  pd->SetTCoords(tcoords);
  poly->GetCellData()->AddArray(make_ints("Region", region_of_cell));
  add_field_data(poly, options);
  add_region_names(poly, regions);
  write_xml<vtkXMLPolyDataWriter>(path, poly, "surface");
}

void write_vts(const std::filesystem::path& path, const Regions& regions,
               const OutputOptions& options) {
  // One region (the format's max_regions); the distinct control points only: a closed direction's
  // wrapped copies would draw the lattice twice over the seam.
  const BSplineSolid& solid = regions.front().solid;
  const int m[3] = {solid.distinct(0), solid.distinct(1), solid.distinct(2)};
  std::vector<Point> q;
  vtkNew<vtkIntArray> index;
  index->SetName("ControlIndex");
  index->SetNumberOfComponents(3);
  q.reserve(static_cast<std::size_t>(m[0]) * m[1] * m[2]);
  for (int k = 0; k < m[2]; ++k)
    for (int j = 0; j < m[1]; ++j)
      for (int i = 0; i < m[0]; ++i) {
        q.push_back(solid.control_point(i, j, k));
        const int ijk[3] = {i, j, k};
        index->InsertNextTypedTuple(ijk);
      }
  vtkNew<vtkStructuredGrid> grid;
  grid->SetDimensions(m[0], m[1], m[2]);
  grid->SetPoints(make_points(q));
  grid->GetPointData()->AddArray(index);
  add_field_data(grid, options);
  write_xml<vtkXMLStructuredGridWriter>(path, grid, "control lattice");
}

void write_fibres_vtp(const std::filesystem::path& path, const MuscleFibres& fibres,
                      const FibreOutputOptions& options) {
  std::vector<Point> x;
  std::vector<MaterialCoords> material;
  std::vector<int> region;
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkDoubleArray> length, pennation, attachment, seed;
  length->SetName("Length");
  pennation->SetName("PennationAngle");
  pennation->SetNumberOfComponents(2);
  pennation->SetComponentName(0, "origin");
  pennation->SetComponentName(1, "insertion");
  attachment->SetName("AttachmentAngle");
  attachment->SetNumberOfComponents(2);
  attachment->SetComponentName(0, "origin");
  attachment->SetComponentName(1, "insertion");
  seed->SetName("Seed");
  seed->SetNumberOfComponents(2);
  seed->SetComponentName(0, "u");
  seed->SetComponentName(1, "v");
  const double deg = 180 / std::numbers::pi;
  for (std::size_t r = 0; r < fibres.regions.size(); ++r) {
    const RegionFibres& rf = fibres.regions[r];
    for (std::size_t i = 0; i < rf.fibres.size(); ++i) {
      const TracedFibre& f = rf.fibres[i];
      const FibreMeasures& m = rf.measures[i];
      std::vector<vtkIdType> ids;
      for (std::size_t k = 0; k < f.points.size(); ++k) {
        ids.push_back(static_cast<vtkIdType>(x.size()));
        x.push_back(f.points[k]);
        material.push_back(MaterialCoords(f.u, f.v, f.w[k]));
      }
      lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
      length->InsertNextValue(f.length);
      pennation->InsertNextTuple2(m.pennation_start * deg, m.pennation_end * deg);
      attachment->InsertNextTuple2(m.attachment_start * deg, m.attachment_end * deg);
      seed->InsertNextTuple2(f.u, f.v);
      region.push_back(static_cast<int>(r));
    }
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(make_points(x));
  poly->SetLines(lines);
  poly->GetPointData()->AddArray(make_vectors("MaterialCoordinates", material));
  vtkCellData* cd = poly->GetCellData();
  cd->AddArray(length);
  cd->AddArray(pennation);
  cd->AddArray(attachment);
  cd->AddArray(make_ints("Region", region));
  cd->AddArray(seed);
  add_field_data(poly, OutputOptions{std::nullopt, options.units, options.name, options.source});
  add_text_field(poly, "RegionNames", options.region_names);
  if (!options.seeds.empty()) add_text_field(poly, "Seeds", {options.seeds});
  vtkNew<vtkDoubleArray> axis;
  axis->SetName("LineOfAction");
  axis->SetNumberOfComponents(3);
  axis->InsertNextTuple3(fibres.line_of_action.x, fibres.line_of_action.y, fibres.line_of_action.z);
  poly->GetFieldData()->AddArray(axis);
  write_xml<vtkXMLPolyDataWriter>(path, poly, "fibres");
}

void write_fibres_bezier_vtu(const std::filesystem::path& path, const MuscleFibres& fibres,
                             const FibreOutputOptions& options) {
  std::vector<Point> x;
  std::vector<MaterialCoords> material;
  std::vector<int> region, fibre;
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkDoubleArray> length, seed;
  length->SetName("Length");
  seed->SetName("Seed");
  seed->SetNumberOfComponents(2);
  seed->SetComponentName(0, "u");
  seed->SetComponentName(1, "v");
  int count = 0;
  std::vector<vtkIdType> ids;
  for (std::size_t r = 0; r < fibres.regions.size(); ++r)
    for (const TracedFibre& f : fibres.regions[r].fibres) {
      // The fibre is the B-spline curve w -> x(u, v, w) (streamlines.hpp); its Bezier pieces.
      const BezierCurve b = bezier_curve(f.curve.curve());
      const std::size_t offset = x.size();
      const int p = b.degree;
      for (std::size_t i = 0; i < b.points.size(); ++i) {
        x.push_back(b.points[i]);
        material.push_back(
            MaterialCoords(f.u, f.v, bezier_material(b.breaks, p, static_cast<int>(i))));
      }
      ids.resize(p + 1);
      for (int e = 0; e < b.spans(); ++e) {
        // VTK's curve order: the two ends, then the interior points.
        const std::size_t first = offset + static_cast<std::size_t>(e) * p;
        ids[0] = static_cast<vtkIdType>(first);
        ids[1] = static_cast<vtkIdType>(first + p);
        for (int j = 1; j < p; ++j) ids[j + 1] = static_cast<vtkIdType>(first + j);
        cells->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
        length->InsertNextValue(f.length);
        seed->InsertNextTuple2(f.u, f.v);
        region.push_back(static_cast<int>(r));
        fibre.push_back(count);
      }
      ++count;
    }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(make_points(x));
  grid->SetCells(VTK_BEZIER_CURVE, cells);
  grid->GetPointData()->AddArray(make_vectors("MaterialCoordinates", material));
  vtkCellData* cd = grid->GetCellData();
  cd->AddArray(make_ints("Fibre", fibre));
  cd->AddArray(make_ints("Region", region));
  cd->AddArray(seed);
  cd->AddArray(length);
  add_field_data(grid, OutputOptions{std::nullopt, options.units, options.name, options.source});
  add_text_field(grid, "RegionNames", options.region_names);
  write_xml<vtkXMLUnstructuredGridWriter>(path, grid, "Bezier fibres");
}

}  // namespace bsolid::io::detail
