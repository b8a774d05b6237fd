// The output formats (include/bsolid/io/outputs.hpp): one table, each format's extensions, what it
// holds, how many regions it takes and its writer; the writers live with their adapters
// (outputs/vtk.cpp, outputs/obj.cpp, solid_file.cpp) and write the path they are given directly.
#include <bsolid/fold_certificate.hpp>
#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/outputs.hpp>
#include "io/path_util.hpp"

#include "io/plugins.hpp"

#include <algorithm>
#include <functional>
#include <memory>

namespace bsolid::io {

namespace {

using Writer =
    std::function<void(const std::filesystem::path&, const Regions&, const OutputOptions&)>;

struct OutputPlugin {
  OutputFormat format;
  Writer write;
  /// For a format with max_regions: what it holds, and where the other regions go instead, for
  /// the message refusing a muscle of more regions.
  std::string holds = {}, instead = {};
};

// Adding a format: one entry here and its writer (declared in plugins.hpp); docs/api.md.
const std::vector<OutputPlugin>& plugins() {
  static const std::vector<OutputPlugin> table = {
      {.format = {.extensions = {".vtu"},
                  .description = "volume mesh of hexahedra, sampled (MaterialCoordinates, "
                                 "FibreDirection, JacobianDeterminant)",
                  .sampled = true,
                  .certified = true},
       .write = detail::write_vtu},
      {.format = {.extensions = {".bezier.vtu"},
                  .description = "the solid exactly: one Bezier hexahedron per knot-span box"},
       .write = detail::write_bezier_vtu},
      {.format = {.extensions = {".vtp"},
                  .description = "the boundary surface, sampled: triangles with normals",
                  .sampled = true},
       .write = detail::write_vtp},
      {.format = {.extensions = {".obj"},
                  .description = "the same boundary surface as OBJ text (single precision)",
                  .sampled = true},
       .write = detail::write_obj},
      {.format = {.extensions = {".vts"},
                  .description = "the control lattice as a structured grid (one region only)",
                  .max_regions = 1},
       .write = detail::write_vts,
       .holds = "a .vts holds one control lattice",
       .instead = "their lattices are in the .json; the meshes take them all"},
      {.format = {.extensions = {".json"},
                  .description = "the solid file: the exact solid, every region"},
       .write = detail::write_solids_output},
  };
  return table;
}

// The table's entry for this path's extension; throws Error naming the path for an unknown one.
const OutputPlugin& plugin_for(const std::filesystem::path& path) {
  const std::string e = detail::pick_extension(path, output_extensions());
  for (const auto& p : plugins())
    if (std::find(p.format.extensions.begin(), p.format.extensions.end(), e) !=
        p.format.extensions.end())
      return p;
  detail::unknown_extension(path, output_extensions(), "output");
}

}  // namespace

std::vector<OutputFormat> output_formats() {
  std::vector<OutputFormat> formats;
  for (const auto& p : plugins()) formats.push_back(p.format);
  return formats;
}

std::vector<std::string> output_extensions() {
  std::vector<std::string> all;
  for (const auto& p : plugins())
    all.insert(all.end(), p.format.extensions.begin(), p.format.extensions.end());
  return all;
}

std::string output_kind(const std::filesystem::path& path) {
  return plugin_for(path).format.extensions.front();
}

void check_output_paths(const std::vector<std::filesystem::path>& paths) {
  for (const auto& p : paths) {
    plugin_for(p);
    check_writable(p);
  }
}

namespace {
// The region count against the format's limit.
void check_regions(const std::filesystem::path& path, std::size_t regions) {
  if (regions == 0) throw Error("no solid to write");
  const OutputPlugin& out = plugin_for(path);
  if (out.format.max_regions != 0 && regions > out.format.max_regions)
    throw OptionError(path.string(), "",  // the output chosen does not apply to this muscle
                      out.holds + ", and this muscle has " + std::to_string(regions) +
                          " regions (" + out.instead + ")");
}
}  // namespace

void check_output_paths(const std::vector<std::filesystem::path>& paths, std::size_t regions) {
  check_output_paths(paths);
  for (const auto& p : paths) check_regions(p, regions);
}

std::array<int, 3> output_resolution(const BSplineSolid& solid, const OutputOptions& options) {
  if (options.resolution) return *options.resolution;
  std::array<int, 3> r{};
  for (int d = 0; d < 3; ++d) {
    const int spans = solid.stored_count(d) - solid.degree(d);
    r[d] = std::max(2, 4 * spans + (solid.closed(d) ? 0 : 1));
  }
  return r;
}

namespace {
// Writes `path`'s format to `tmp`.
void write_one(const std::filesystem::path& path, const std::filesystem::path& tmp,
               const Regions& regions, const OutputOptions& options) {
  const OutputPlugin& out = plugin_for(path);
  for (const auto& r : regions) {
    const auto res = output_resolution(r.solid, options);
    for (int d = 0; d < 3; ++d)
      if (res[d] < 2)
        throw Error(path.string() + ": resolution must be at least 2 in every direction");
  }
  out.write(tmp, regions, options);
}
}  // namespace

namespace {
// `regions` with the fold certificate of each region that an output in `paths` shows
// (OutputFormat::certified): a region that has none (a solid read from a file, not fitted) is
// certified here, once for all the outputs; a fit's regions come with theirs. `filled` holds the
// copy when one is needed.
const Regions& certified(const std::vector<std::filesystem::path>& paths, const Regions& regions,
                         Regions& filled) {
  const bool shown = std::any_of(paths.begin(), paths.end(),
                                 [](const auto& p) { return plugin_for(p).format.certified; });
  const bool missing = std::any_of(regions.begin(), regions.end(),
                                   [](const NamedSolid& r) { return !r.certificate; });
  if (!shown || !missing) return regions;
  filled = regions;
  for (NamedSolid& r : filled)
    if (!r.certificate)
      r.certificate = std::make_shared<const FoldCertificate>(certify_jacobian(r.solid));
  return filled;
}
}  // namespace

void write_output_to(const std::filesystem::path& to, const std::filesystem::path& path,
                     const Regions& regions, const OutputOptions& options) {
  check_regions(path, regions.size());
  Regions filled;
  write_one(path, to, certified({path}, regions, filled), options);
}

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
  Regions filled;
  const Regions& all = certified(paths, regions, filled);
  write_all_atomically(paths, [&](std::size_t i, const std::filesystem::path& tmp) {
    write_one(paths[i], tmp, all, options);
  });
}

}  // namespace bsolid::io
