// bsolid::io: a solid file (one region or several) read and written as VTK, both as a sampled
// hexahedral mesh (.vtu) and exactly as Bezier cells (.bezier.vtu), with its volume reported.
//
//   io_convert SOLID.json OUT_STEM     writes OUT_STEM.vtu and OUT_STEM.bezier.vtu
#include <bsolid/bsolid.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/io/solid_file.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: io_convert SOLID.json OUT_STEM\n");
    return 2;
  }
  try {
    const bsolid::io::SolidsFile file = bsolid::io::read_solids(argv[1]);  // validated
    double volume = 0;
    std::size_t boxes = 0;
    for (const auto& region : file.regions) {
      volume += std::abs(bsolid::volume(region.solid));
      const bsolid::BezierSolid b = bsolid::bezier_solid(region.solid);
      boxes += static_cast<std::size_t>(b.spans(0)) * b.spans(1) * b.spans(2);
    }
    const std::string stem = argv[2];
    bsolid::io::OutputOptions options;
    options.units = file.units;
    options.name = file.name;
    options.source = std::filesystem::path(argv[1]).filename().string();
    // Both files or neither (written to temporaries, renamed together).
    bsolid::io::write_outputs({stem + ".vtu", stem + ".bezier.vtu"}, file.regions, options);
    std::printf(
        "%s: %zu region(s), volume %.6g %s^3, %zu Bezier cells\nwrote %s.vtu and %s.bezier.vtu\n",
        argv[1], file.regions.size(), volume, file.units.c_str(), boxes, stem.c_str(),
        stem.c_str());
    return 0;
  } catch (const bsolid::Error& e) {  // bad data: the message names the file and what is wrong
    std::fprintf(stderr, "io_convert: %s\n", e.what());
    return 1;
  }
}
