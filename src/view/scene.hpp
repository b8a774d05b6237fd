#pragma once
// Inside bsolid_view: the inputs as VTK poly data, shared by bsrender (render.cpp) and bssketch
// (sketch.cpp). Not a public header (it includes VTK).
#include <bsolid/io/bone_mesh.hpp>
#include <bsolid/io/named_solid.hpp>
#include <bsolid/view/render.hpp>

#include <vtkObject.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>

#include <filesystem>
#include <string>

namespace bsolid::view::detail {

/// The boundary surface of every region, 4 samples per knot span (io::output_resolution's default),
/// with point data Normals, MaterialCoordinates, JacobianDeterminant (model units^3; exactly 0 on
/// a collapsed face such as the axis u = 0) and TCoords ((v, w) in [0, 1]:
/// with_texture_coordinates), cell data Region and field data RegionNames.
vtkSmartPointer<vtkPolyData> solid_surface(const io::Regions& regions);

/// A bone mesh's triangles with point normals.
vtkSmartPointer<vtkPolyData> mesh_polydata(const io::BoneMesh& mesh);

/// Writes what `window` shows to `png` atomically.
void write_png(vtkRenderWindow* window, const std::filesystem::path& png);

/// Collects the first error a VTK object reports (instead of VTK's output window), so that the
/// exception can say what went wrong.
class VtkErrors {
 public:
  /// Observes ErrorEvent on `object` (and on its executive when it is an algorithm).
  void watch(vtkObject* object);
  const std::string& text() const { return text_; }

 private:
  static void record(vtkObject*, unsigned long, void* client, void* call);
  std::string text_;
};

}  // namespace bsolid::view::detail
