// libFuzzer target for the JSON readers. The first byte picks one: the solid file, the fit inputs
// (grid, contours, fibres, profiles, chosen by their "type"), the nested file, the simulation.
// The fit inputs are capped to small lattices so that a run measures the reader, not Eq. 2.
#include "fuzz_common.hpp"

#include <bsolid/io/fit_input.hpp>
#include <bsolid/io/nested.hpp>
#include <bsolid/io/simulation.hpp>
#include <bsolid/io/solid_file.hpp>

#include <cstdlib>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Keep each input small: a fuzzed count asks for at most 32^3 control points.
  setenv("BSOLID_MAX_CONTROL_POINTS", "32768", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const int which = data[0] % 4;
  bsolid::fuzz::run_on_file(data + 1, size - 1, ".json", [&](const std::filesystem::path& p) {
    switch (which) {
      case 0:
        (void)bsolid::io::read_solids(p);
        break;
      case 1: {
        // Untangling a folded fit is bounded by its own work budget (about 8 s when it fails, far
        // more at -O1 with ASan): not the reader's cost, and it would trip the per-input timeout.
        bsolid::io::FitOptions options;
        options.untangle = false;
        (void)bsolid::io::fit_input_file(p, options);
        break;
      }
      case 2:
        (void)bsolid::io::read_nested(p);
        break;
      default:
        (void)bsolid::io::read_simulation(p, "mm");
        break;
    }
  });
  return 0;
}
