// The VTK outputs (docs in include/bsolid/io/outputs.hpp): .vtu volume mesh, .vtp boundary surface,
// .vts control lattice. The sampling is tessellate.hpp's; this file only converts it to VTK data
// sets and writes them as binary, compressed XML.
#include <bsolid/tessellate.hpp>

#include "plugins.hpp"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLStructuredGridWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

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

vtkSmartPointer<vtkDoubleArray> make_vectors(const char* name, const std::vector<Vector>& v) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size()));
  for (std::size_t n = 0; n < v.size(); ++n)
    a->SetTuple3(static_cast<vtkIdType>(n), v[n].x, v[n].y, v[n].z);
  return a;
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

// Units, name and source travel with the data set so a viewer can label it.
void add_field_data(vtkDataObject* data, const OutputOptions& options) {
  const auto add = [&](const char* name, const std::string& value) {
    if (value.empty()) return;
    vtkNew<vtkStringArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    data->GetFieldData()->AddArray(a);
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
  vtkNew<Writer> writer;
  ErrorLog log;
  vtkNew<vtkCallbackCommand> on_error;
  on_error->SetCallback(&ErrorLog::record);
  on_error->SetClientData(&log);
  writer->AddObserver(vtkCommand::ErrorEvent, on_error);
  // The pipeline executive reports the writer's failure once more, in a page of pipeline state.
  writer->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, on_error);
  writer->SetFileName(path.c_str());
  writer->SetInputData(data);
  writer->SetDataModeToBinary();
  writer->SetCompressorTypeToZLib();
  // Write() returns 0 on failure; a message without a failed return (or the reverse) still fails.
  if (writer->Write() == 0 || !log.text.empty())
    fail(path, std::string("cannot write the ") + what +
                   (log.text.empty() ? std::string() : " (VTK: " + log.text + ")"));
}

}  // namespace

void write_vtu(const std::filesystem::path& path, const BSplineSolid& solid,
               const std::array<int, 3>& resolution, const OutputOptions& options) {
  const VolumeTessellation m = sampled(path, [&] { return tessellate_volume(solid, resolution); });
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
  add_field_data(grid, options);
  write_xml<vtkXMLUnstructuredGridWriter>(path, grid, "volume mesh");
}

void write_vtp(const std::filesystem::path& path, const BSplineSolid& solid,
               const std::array<int, 3>& resolution, const OutputOptions& options) {
  const SurfaceTessellation s =
      sampled(path, [&] { return tessellate_surface(solid, resolution); });
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(make_points(s.points));
  poly->SetPolys(make_cells(s.triangles));
  vtkPointData* pd = poly->GetPointData();
  pd->SetNormals(make_vectors("Normals", s.normals));
  pd->AddArray(make_vectors("MaterialCoordinates", s.material));
  add_field_data(poly, options);
  write_xml<vtkXMLPolyDataWriter>(path, poly, "surface");
}

void write_vts(const std::filesystem::path& path, const BSplineSolid& solid,
               const OutputOptions& options) {
  // The distinct control points only: a closed direction's wrapped copies would draw the lattice
  // twice over the seam.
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

}  // namespace bsolid::io::detail
