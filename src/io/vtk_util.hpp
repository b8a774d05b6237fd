#pragma once
// Private, shared by the VTK adapters (and bsolid_view): running a reader with its errors caught,
// not printed; the data arrays every writer and the pictures attach.
#include <bsolid/io/named_solid.hpp>
#include <bsolid/types.hpp>

#include <bsolid/errors.hpp>

#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLStructuredDataWriter.h>
#include <vtkXMLUnstructuredDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <new>
#include <string>
#include <type_traits>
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

/// A VTK XML writer (vtkXMLUnstructuredGridWriter, vtkXMLPolyDataWriter, ...) that survives a
/// failed write. VTK 9.1's writers free their appended-mode position arrays when the stream fails
/// (ErrorCode OutOfDiskSpaceError), but leave them uninitialised in binary (inline) mode: a stream
/// that fails (a full disk, or the in-memory document failing to grow under a memory limit) freed
/// garbage and crashed (issue 28: SIGSEGV after 42 s under ulimit -v). Here they start null.
template <class Base>
class XmlWriter : public Base {
 public:
  static XmlWriter* New() {
    auto* w = new XmlWriter;
    w->InitializeObjectBase();
    return w;
  }
  /// The document written with WriteToOutputStringOn, without the copy GetOutputString makes.
  const std::string& output() const { return this->OutputString; }
  /// True when the writer's stream failed (VTK calls every stream failure "out of disk space").
  bool stream_failed() const { return this->ErrorCode == vtkErrorCode::OutOfDiskSpaceError; }

 protected:
  XmlWriter() {
    if constexpr (std::is_base_of_v<vtkXMLUnstructuredDataWriter, Base>)
      this->NumberOfPointsPositions = nullptr;
    if constexpr (std::is_base_of_v<vtkXMLUnstructuredGridWriter, Base>)
      this->NumberOfCellsPositions = nullptr;
    if constexpr (std::is_base_of_v<vtkXMLPolyDataWriter, Base>) {
      this->NumberOfVertsPositions = nullptr;
      this->NumberOfLinesPositions = nullptr;
      this->NumberOfStripsPositions = nullptr;
      this->NumberOfPolysPositions = nullptr;
    }
    if constexpr (std::is_base_of_v<vtkXMLStructuredDataWriter, Base>)
      this->ExtentPositions = nullptr;
  }
};

/// Writes `data` with `writer` (binary, zlib) into memory and returns the document; a stream that
/// failed there could not grow: std::bad_alloc, which the tools report as out of memory. Returns
/// nullptr when Write() failed otherwise (the caller names the file and the VTK message).
template <class Base>
const std::string* write_xml_to_memory(XmlWriter<Base>* writer, vtkDataObject* data) {
  writer->WriteToOutputStringOn();
  writer->SetInputData(data);
  writer->SetDataModeToBinary();
  writer->SetCompressorTypeToZLib();
  const int ok = writer->Write();
  if (writer->stream_failed()) throw std::bad_alloc();
  return ok ? &writer->output() : nullptr;
}

/// Throws DataError(file, ...) unless every cell of `cells` names points 0..points-1 and its
/// offsets run from 0 up to the connectivity's length: VTK's XML readers take both as written,
/// and a negative or too large id crashes a mapper or filter that follows.
inline void check_cell_array(vtkCellArray* cells, vtkIdType points, const char* what,
                             const std::string& file) {
  if (!cells || cells->GetNumberOfCells() == 0) return;
  vtkDataArray* conn = cells->GetConnectivityArray();
  vtkDataArray* off = cells->GetOffsetsArray();
  const vtkIdType n = conn->GetNumberOfValues(), m = off->GetNumberOfValues();
  for (vtkIdType i = 0; i < m; ++i) {
    const double o = off->GetComponent(i, 0);
    if ((i == 0 && o != 0) || (i > 0 && o < off->GetComponent(i - 1, 0)) ||
        (i == m - 1 && o != static_cast<double>(n)))
      throw DataError(file, "",
                      std::string("the ") + what + "' offsets are not increasing from 0 to " +
                          std::to_string(n) + " (offset " + std::to_string(i) + ")");
  }
  for (vtkIdType i = 0; i < n; ++i) {
    const double id = conn->GetComponent(i, 0);
    if (id < 0 || id >= static_cast<double>(points))
      throw DataError(file, "",
                      std::string("the ") + what + " name point " +
                          std::to_string(static_cast<long long>(id)) + ", but the file has " +
                          std::to_string(points) + " points (0-based)");
  }
}

/// check_cell_array on every cell array of a PolyData or UnstructuredGrid.
inline void check_cell_ids(vtkDataObject* data, const std::string& file) {
  if (auto* pd = vtkPolyData::SafeDownCast(data)) {
    const vtkIdType n = pd->GetNumberOfPoints();
    check_cell_array(pd->GetVerts(), n, "vertices", file);
    check_cell_array(pd->GetLines(), n, "lines", file);
    check_cell_array(pd->GetPolys(), n, "polygons", file);
    check_cell_array(pd->GetStrips(), n, "strips", file);
  } else if (auto* ug = vtkUnstructuredGrid::SafeDownCast(data)) {
    check_cell_array(ug->GetCells(), ug->GetNumberOfPoints(), "cells", file);
  }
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

/// The same for material coordinates: (u, v, w) as the three components.
inline vtkSmartPointer<vtkDoubleArray> make_vectors(const char* name,
                                                    const std::vector<MaterialCoords>& m) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(static_cast<vtkIdType>(m.size()));
  for (std::size_t n = 0; n < m.size(); ++n)
    a->SetTuple3(static_cast<vtkIdType>(n), m[n].u, m[n].v, m[n].w);
  return a;
}

/// Text as field data that meshio reads too (it refuses VTK's String arrays with "Illegal data
/// type 'String'"): one UInt8 array of the values' UTF-8 bytes, each value ended by a 0 byte
/// (docs/formats/outputs.md). No values, no array.
inline void add_text_field(vtkDataObject* data, const char* name,
                           const std::vector<std::string>& values) {
  if (values.empty()) return;
  vtkNew<vtkUnsignedCharArray> a;
  a->SetName(name);
  for (const std::string& v : values) {
    for (const char c : v) a->InsertNextValue(static_cast<unsigned char>(c));
    a->InsertNextValue(0);
  }
  data->GetFieldData()->AddArray(a);
}

/// Field data RegionNames[i] naming Region i; left out for the one unnamed solid of a
/// single-region input.
inline void add_region_names(vtkDataObject* data, const Regions& regions) {
  if (regions.size() == 1 && regions[0].name.empty()) return;
  std::vector<std::string> names;
  for (const auto& r : regions) names.push_back(r.name);
  add_text_field(data, "RegionNames", names);
}

}  // namespace bsolid::io::detail
