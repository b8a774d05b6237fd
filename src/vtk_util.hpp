#pragma once
// Private, shared by the VTK adapters (and bsolid_view): running a reader with its errors caught,
// not printed; the data arrays every writer and the pictures attach.
#include <bsolid/io/named_solid.hpp>
#include <bsolid/types.hpp>

#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDataObject.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>

#include <vector>

namespace bsolid::io::detail {

/// Runs `reader->Update()` with VTK's output window silenced (the XML parser and the pipeline
/// report a broken file there as well); true when the reader reported an error, which the caller
/// turns into one DataError naming the file.
inline bool update_quietly(vtkAlgorithm* reader) {
  struct Flag {
    bool failed = false;
  } flag;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetClientData(&flag);
  cb->SetCallback([](vtkObject*, unsigned long, void* data, void*) {
    static_cast<Flag*>(data)->failed = true;
  });
  const unsigned long tag = reader->AddObserver(vtkCommand::ErrorEvent, cb);
  const int display = vtkObject::GetGlobalWarningDisplay();
  vtkObject::GlobalWarningDisplayOff();
  reader->Update();
  vtkObject::SetGlobalWarningDisplay(display);
  reader->RemoveObserver(tag);  // the flag lives on this stack frame only
  return flag.failed;
}

/// A 3-component double array named `name` holding `v` (point data such as Normals).
inline vtkSmartPointer<vtkDoubleArray> make_vectors(const char* name,
                                                    const std::vector<Vector>& v) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size()));
  for (std::size_t n = 0; n < v.size(); ++n)
    a->SetTuple3(static_cast<vtkIdType>(n), v[n].x, v[n].y, v[n].z);
  return a;
}

/// Field data RegionNames[i] naming Region i; left out for the one unnamed solid of a
/// single-region input.
inline void add_region_names(vtkDataObject* data, const Regions& regions) {
  if (regions.size() == 1 && regions[0].name.empty()) return;
  vtkNew<vtkStringArray> a;
  a->SetName("RegionNames");
  for (const auto& r : regions) a->InsertNextValue(r.name);
  data->GetFieldData()->AddArray(a);
}

}  // namespace bsolid::io::detail
