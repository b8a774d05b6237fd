// libFuzzer target for the label tables (bsfit --label-names): the first byte picks the form by
// extension (.ctbl/.txt: 3D Slicer or ITK-SNAP lines, .csv, .json), the rest is the table.
#include "fuzz_common.hpp"

#include <bsolid/io/label_table.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const ext[4] = {".ctbl", ".txt", ".csv", ".json"};
  bsolid::fuzz::run_on_file(data + 1, size - 1, ext[data[0] % 4], [](const auto& p) {
    for (const auto& [index, info] : bsolid::io::read_label_table(p))
      if (info.name.empty()) __builtin_trap();  // the reader promises a name for every label
  });
  return 0;
}
