// libFuzzer target for the OpenSim model reader (tinyxml2): an .osim file is read, posed at its
// default coordinates, and every muscle's path length and moment arms evaluated, so the joint
// functions and path points a mutated file declares are all exercised.
#include "fuzz_common.hpp"

#include <bsolid/io/osim.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  bsolid::fuzz::run_on_file(data, size, ".osim", [](const std::filesystem::path& p) {
    const bsolid::io::OsimModel model = bsolid::io::read_osim(p);
    (void)model.pose();
    for (const auto& m : model.muscles()) {
      (void)model.path_length(m.name);
      for (const auto& c : model.coordinates()) (void)model.moment_arm(m.name, c.name);
    }
  });
  return 0;
}
