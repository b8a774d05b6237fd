#pragma once
// Private, shared by the VTK readers: running a reader with its errors caught, not printed.
#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkObject.h>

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

}  // namespace bsolid::io::detail
