#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/io/solid_file.hpp>
#include "path_util.hpp"

#include "plugins.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace bsolid::io {

using detail::lower_format_extension;

std::vector<std::string> output_extensions() {
  return {".vtu", ".bezier.vtu", ".vtp", ".obj", ".vts", ".json"};
}

OutputKind output_kind(const std::filesystem::path& path) {
  const std::string e = lower_format_extension(path);
  if (e == ".vtu") return OutputKind::VolumeMesh;
  if (e == ".bezier.vtu") return OutputKind::BezierVolume;
  if (e == ".vtp") return OutputKind::Surface;
  if (e == ".obj") return OutputKind::SurfaceObj;
  if (e == ".vts") return OutputKind::Lattice;
  if (e == ".json") return OutputKind::SolidFile;
  throw Error(path.string() + ": unknown output extension \"" + path.extension().string() +
              "\" (use .vtu, .bezier.vtu, .vtp, .obj, .vts or .json)");
}

void check_output_paths(const std::vector<std::filesystem::path>& paths) {
  for (const auto& p : paths) {
    output_kind(p);
    check_writable(p);
  }
}

void check_output_paths(const std::vector<std::filesystem::path>& paths, std::size_t regions) {
  check_output_paths(paths);
  if (regions == 0) throw Error("no solid to write");
  for (const auto& p : paths)
    if (regions > 1 && output_kind(p) == OutputKind::Lattice)
      throw Error(p.string() + ": a .vts holds one control lattice, and this muscle has " +
                  std::to_string(regions) +
                  " regions (their lattices are in the .json; the meshes take them all)");
}

std::array<int, 3> output_resolution(const BSplineSolid& solid, const OutputOptions& options) {
  if (options.resolution) return *options.resolution;
  std::array<int, 3> r{};
  for (int d = 0; d < 3; ++d) {
    const int spans = solid.count(d) - solid.degree(d);
    r[d] = std::max(2, 4 * spans + (solid.closed(d) ? 0 : 1));
  }
  return r;
}

namespace {
// Writes `path`'s kind of output to `tmp`.
void write_kind(const std::filesystem::path& path, const std::filesystem::path& tmp,
                const Regions& regions, const OutputOptions& options) {
  const OutputKind kind = output_kind(path);
  for (const auto& r : regions) {
    const auto res = output_resolution(r.solid, options);
    for (int d = 0; d < 3; ++d)
      if (res[d] < 2)
        throw Error(path.string() + ": resolution must be at least 2 in every direction");
  }
  switch (kind) {
    case OutputKind::VolumeMesh:
      detail::write_vtu(tmp, regions, options);
      break;
    case OutputKind::BezierVolume:
      detail::write_bezier_vtu(tmp, regions, options);
      break;
    case OutputKind::Surface:
      detail::write_vtp(tmp, regions, options);
      break;
    case OutputKind::SurfaceObj:
      detail::write_obj(tmp, regions, options);
      break;
    case OutputKind::Lattice:
      detail::write_vts(tmp, regions.front().solid, options);
      break;
    case OutputKind::SolidFile: {
      const std::string text =
          solids_file_text(SolidsFile{options.units, options.name, options.source, regions});
      std::FILE* fp = std::fopen(tmp.c_str(), "wb");
      bool ok = fp && std::fwrite(text.data(), 1, text.size(), fp) == text.size();
      if (fp && std::fclose(fp) != 0) ok = false;
      if (!ok) throw Error(path.string() + ": cannot write the file");
      break;
    }
  }
}
}  // namespace

void write_output(const std::filesystem::path& path, const BSplineSolid& solid,
                  const OutputOptions& options) {
  write_outputs({path}, solid, options);
}

void write_outputs(const std::vector<std::filesystem::path>& paths, const BSplineSolid& solid,
                   const OutputOptions& options) {
  write_outputs(paths, Regions{{"", solid}}, options);
}

void write_outputs(const std::vector<std::filesystem::path>& paths, const Regions& regions,
                   const OutputOptions& options) {
  check_output_paths(paths, regions.size());
  write_all_atomically(paths, [&](std::size_t i, const std::filesystem::path& tmp) {
    write_kind(paths[i], tmp, regions, options);
  });
}

}  // namespace bsolid::io
