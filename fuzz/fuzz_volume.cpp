// libFuzzer target for the label volumes: the first byte picks the format (.nrrd .nii .mha .vti),
// the rest is the file, read and sliced into contours by bsfit's volume input.
#include "fuzz_common.hpp"

#include <bsolid/io/fit_input.hpp>

#include <cstdlib>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setenv("BSOLID_MAX_VOXELS", "2000000", 1);  // 2e6 voxels: headers cannot ask for gigabytes
  setenv("BSOLID_MAX_CONTROL_POINTS", "32768", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const ext[4] = {".nrrd", ".nii", ".mha", ".vti"};
  bsolid::fuzz::run_on_file(data + 1, size - 1, ext[data[0] % 4],
                            [](const auto& p) { (void)bsolid::io::fit_input_file(p, {}); });
  return 0;
}
