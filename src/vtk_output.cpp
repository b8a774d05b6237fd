// TEMPORARY during development: replaced by the VTK writers.
#include "plugins.hpp"
namespace bsolid::io::detail {
void write_vtu(const std::filesystem::path&, const BSplineSolid&, const std::array<int, 3>&, const OutputOptions&) { throw Error("vtu: not built yet"); }
void write_vtp(const std::filesystem::path&, const BSplineSolid&, const std::array<int, 3>&, const OutputOptions&) { throw Error("vtp: not built yet"); }
void write_obj(const std::filesystem::path&, const BSplineSolid&, const std::array<int, 3>&, const OutputOptions&) { throw Error("obj: not built yet"); }
void write_vts(const std::filesystem::path&, const BSplineSolid&, const OutputOptions&) { throw Error("vts: not built yet"); }
}
