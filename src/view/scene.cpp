#include "scene.hpp"

#include "io/vtk_util.hpp"

#include <bsolid/errors.hpp>
#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/tessellate.hpp>

#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyDataNormals.h>
#include <vtkRenderWindow.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <fstream>

namespace bsolid::view::detail {

namespace {
// On a collapsed face (the u = 0 axis of a muscle) the face's two tangents are parallel, so det J
// is 0 by construction; evaluating it gives rounding noise of either sign instead (-2.2e-10
// against 1.8e6 on the contour soleus), which would show as a fold. The .vtu output zeroes the
// same points (outputs/vtk.cpp's mark_folds).
bool on_collapsed_face(const BSplineSolid& solid, const SurfaceTessellation& s,
                       const MaterialCoords& m) {
  for (const BoundaryFace& f : s.faces) {
    if (f.status != FaceStatus::Collapsed) continue;
    const KnotVector& kv = solid.knots(f.direction);
    if (m[f.direction] == (f.upper ? kv.upper() : kv.lower())) return true;
  }
  return false;
}
}  // namespace

vtkSmartPointer<vtkPolyData> solid_surface(const io::Regions& regions) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> tris;
  std::vector<Vector> normals;
  std::vector<MaterialCoords> material;
  vtkNew<vtkDoubleArray> jac;
  jac->SetName("JacobianDeterminant");
  vtkNew<vtkIntArray> region;
  region->SetName("Region");
  vtkNew<vtkDoubleArray> tcoords;
  tcoords->SetName("TCoords");
  tcoords->SetNumberOfComponents(2);
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const BSplineSolid& solid = regions[r].solid;
    const SurfaceTessellation s = with_texture_coordinates(
        solid, tessellate_surface(solid, io::output_resolution(solid, {})));
    const vtkIdType offset = points->GetNumberOfPoints();
    for (std::size_t n = 0; n < s.points.size(); ++n) {
      points->InsertNextPoint(s.points[n].x, s.points[n].y, s.points[n].z);
      const MaterialCoords& m = s.material[n];
      jac->InsertNextValue(
          on_collapsed_face(solid, s, m) ? 0.0 : solid.jacobian_determinant(m.u, m.v, m.w));
      tcoords->InsertNextTuple(s.texture[n].data());
    }
    normals.insert(normals.end(), s.normals.begin(), s.normals.end());
    material.insert(material.end(), s.material.begin(), s.material.end());
    for (const auto& t : s.triangles) {
      const vtkIdType ids[3] = {offset + static_cast<vtkIdType>(t[0]),
                                offset + static_cast<vtkIdType>(t[1]),
                                offset + static_cast<vtkIdType>(t[2])};
      tris->InsertNextCell(3, ids);
      region->InsertNextValue(static_cast<int>(r));
    }
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(tris);
  poly->GetPointData()->SetNormals(io::detail::make_vectors("Normals", normals));
  poly->GetPointData()->AddArray(io::detail::make_vectors("MaterialCoordinates", material));
  poly->GetPointData()->AddArray(jac);
  poly->GetPointData()->SetTCoords(tcoords);
  poly->GetCellData()->AddArray(region);
  io::detail::add_region_names(poly, regions);
  return poly;
}

vtkSmartPointer<vtkPolyData> mesh_polydata(const io::BoneMesh& mesh) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (const Point& p : mesh.vertices) points->InsertNextPoint(p.x, p.y, p.z);
  vtkNew<vtkCellArray> tris;
  for (const auto& t : mesh.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    tris->InsertNextCell(3, ids);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetPolys(tris);
  // Smooth shading; splitting at sharp edges keeps the ends of capsule-like bones crisp.
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(poly);
  normals->SetFeatureAngle(60);
  normals->Update();
  return normals->GetOutput();
}

void write_png(vtkRenderWindow* window, const std::filesystem::path& png) {
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputConnection(grab->GetOutputPort());
  writer->WriteToMemoryOn();
  writer->Write();
  vtkUnsignedCharArray* bytes = writer->GetResult();
  if (!bytes || bytes->GetNumberOfTuples() == 0)
    throw Error(png.string() + ": VTK made no PNG data");
  io::write_atomically(png, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes->GetPointer(0)),
              static_cast<std::streamsize>(bytes->GetNumberOfTuples()));
    if (!out.flush()) throw Error(tmp.string() + ": cannot write the picture");
  });
}

void VtkErrors::watch(vtkObject* object) {
  vtkNew<vtkCallbackCommand> cb;
  cb->SetCallback(&VtkErrors::record);
  cb->SetClientData(this);
  object->AddObserver(vtkCommand::ErrorEvent, cb);
  if (auto* alg = vtkAlgorithm::SafeDownCast(object))
    alg->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, cb);
}

// A VTK error reads "ERROR: In <source>, line <n>\n<Class> (<address>): <message>\n": the message
// alone is what a user can act on.
void VtkErrors::record(vtkObject*, unsigned long, void* client, void* call) {
  auto* self = static_cast<VtkErrors*>(client);
  std::string m = call ? static_cast<const char*>(call) : "unknown error";
  while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
  if (const auto nl = m.rfind('\n'); nl != std::string::npos) m.erase(0, nl + 1);
  if (const auto at = m.find("): "); at != std::string::npos && m.find(" (0x") < at)
    m.erase(0, at + 3);
  if (self->text_.empty()) self->text_ = m;
}

}  // namespace bsolid::view::detail
