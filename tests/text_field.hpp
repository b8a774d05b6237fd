#pragma once
// Shared by the tests of the VTK outputs: the values of a text field array as the writers store
// them (UInt8 bytes, each value ended by a 0 byte; see docs/formats/outputs.md). Empty when the
// array is missing or not of that kind.
#include <vtkDataObject.h>
#include <vtkFieldData.h>
#include <vtkUnsignedCharArray.h>

#include <string>
#include <vector>

inline std::vector<std::string> text_field(vtkDataObject* data, const char* name) {
  auto* a = vtkUnsignedCharArray::SafeDownCast(data->GetFieldData()->GetAbstractArray(name));
  std::vector<std::string> values;
  if (!a) return values;
  std::string current;
  for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i) {
    const unsigned char c = a->GetValue(i);
    if (c == 0) {
      values.push_back(current);
      current.clear();
    } else {
      current.push_back(static_cast<char>(c));
    }
  }
  return values;
}
