// Uses bsolid::bsolid: fit, write the solid file and a VTK mesh, read the solid file back.
#include <bsolid/bsolid.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/io/solid_file.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

struct Box {
  bsolid::Axes3 closed() const { return {false, false, false}; }
  bsolid::Point operator()(double u, double v, double w) const { return {2 * u, 3 * v, 4 * w}; }
};

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : ".";
  const auto solid = bsolid::fit_solid(Box{}, bsolid::SolidShape{{2, 3, 4}, {1, 2, 3}});
  bsolid::io::write_solid_file(dir / "box.json", {solid, "mm", "box", "consumer"});
  bsolid::io::write_output(dir / "box.vtu", solid);
  const auto back = bsolid::io::read_solid_file(dir / "box.json");
  const double V = bsolid::volume(back.solid);
  std::printf("volume %.12f (exact 24)\n", V);
  // The box lies in the spline space, so the fit and the volume are exact to rounding.
  return std::abs(V - 24.0) < 1e-9 && std::filesystem::exists(dir / "box.vtu") ? 0 : 1;
}
