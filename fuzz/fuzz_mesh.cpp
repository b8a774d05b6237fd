// libFuzzer target for the surface meshes: the first byte picks the format (.obj .stl .ply .off
// .vtp), the rest is the file, read as a bone mesh (the reader every mesh input goes through).
#include "fuzz_common.hpp"

#include <bsolid/io/bone_mesh.hpp>

#include <cstdlib>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setenv("BSOLID_MAX_MESH_ELEMENTS", "1000000", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const ext[5] = {".obj", ".stl", ".ply", ".off", ".vtp"};
  bsolid::fuzz::run_on_file(data + 1, size - 1, ext[data[0] % 5],
                            [](const auto& p) { (void)bsolid::io::read_bone_mesh(p); });
  return 0;
}
