// Fibre polylines (include/bsolid/io/fibre_output.hpp), a table of formats as for the solid's
// outputs: .vtp and .bezier.vtu through VTK (outputs/vtk.cpp), .obj written here as text, since
// OpenMesh keeps surfaces and has no polylines.
#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/fibre_output.hpp>
#include "io/path_util.hpp"

#include "io/plugins.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace bsolid::io {

namespace {

// One group per region; "v" lines then the fibre's "l" line, with its data in a comment before it.
void write_obj_lines(const std::filesystem::path& path, const MuscleFibres& fibres,
                     const FibreOutputOptions& options) {
  std::FILE* fp = std::fopen(path.c_str(), "wb");
  if (!fp) throw Error(path.string() + ": cannot write the fibres");
  std::size_t total = 0;
  for (const auto& r : fibres.regions) total += r.fibres.size();
  const double deg = 180 / std::numbers::pi;
  bool ok = std::fprintf(fp,
                         "# bsfibres: %zu fibres traced as w-streamlines of %s%s%s, units %s%s%s\n"
                         "# per fibre: region, seed (u, v), length (%s), pennation and attachment "
                         "angles at origin and insertion (degrees)\n",
                         total, options.name.empty() ? "a solid" : options.name.c_str(),
                         options.source.empty() ? "" : " from ", options.source.c_str(),
                         options.units.c_str(), options.seeds.empty() ? "" : ", seeds ",
                         options.seeds.c_str(), options.units.c_str()) > 0;
  std::size_t next_vertex = 1;  // OBJ counts from 1
  for (std::size_t r = 0; r < fibres.regions.size() && ok; ++r) {
    std::string g = r < options.region_names.size() && !options.region_names[r].empty()
                        ? options.region_names[r]
                        : "region_" + std::to_string(r);
    for (char& c : g)
      if (std::isspace(static_cast<unsigned char>(c))) c = '_';  // one group name, not several
    ok = std::fprintf(fp, "g %s\n", g.c_str()) > 0;
    const RegionFibres& rf = fibres.regions[r];
    for (std::size_t i = 0; i < rf.fibres.size() && ok; ++i) {
      const TracedFibre& f = rf.fibres[i];
      const FibreMeasures& m = rf.measures[i];
      ok = std::fprintf(fp,
                        "# fibre %zu: region %zu seed %.9g %.9g length %.9g pennation %.6g %.6g "
                        "attachment %.6g %.6g\n",
                        i, r, f.u, f.v, f.length, m.pennation_start * deg, m.pennation_end * deg,
                        m.attachment_start * deg, m.attachment_end * deg) > 0;
      for (const Point& p : f.points)
        ok = ok && std::fprintf(fp, "v %.10g %.10g %.10g\n", p.x, p.y, p.z) > 0;
      ok = ok && std::fputc('l', fp) != EOF;
      for (std::size_t k = 0; k < f.points.size() && ok; ++k)
        ok = std::fprintf(fp, " %zu", next_vertex + k) > 0;
      ok = ok && std::fputc('\n', fp) != EOF;
      next_vertex += f.points.size();
    }
  }
  if (std::fclose(fp) != 0) ok = false;
  if (!ok) throw Error(path.string() + ": cannot write the fibres");
}

using Writer = std::function<void(const std::filesystem::path&, const MuscleFibres&,
                                  const FibreOutputOptions&)>;

// The fibre formats, as outputs.cpp's table is for the solid: adding one is an entry here and its
// writer.
const std::vector<std::pair<std::string, Writer>>& plugins() {
  static const std::vector<std::pair<std::string, Writer>> table = {
      {".vtp", detail::write_fibres_vtp},
      {".obj", write_obj_lines},
      {".bezier.vtu", detail::write_fibres_bezier_vtu},
  };
  return table;
}

// The writer of this path's extension; throws Error naming the path for an unknown one.
const Writer& writer_for(const std::filesystem::path& p) {
  const std::string e = detail::pick_extension(p, fibre_output_extensions());
  for (const auto& [extension, write] : plugins())
    if (extension == e) return write;
  detail::unknown_extension(p, fibre_output_extensions(), "fibre output");
}

}  // namespace

std::vector<std::string> fibre_output_extensions() {
  std::vector<std::string> all;
  for (const auto& [extension, write] : plugins()) all.push_back(extension);
  return all;
}

void check_fibre_output_paths(const std::vector<std::filesystem::path>& paths) {
  for (const auto& p : paths) {
    writer_for(p);
    check_writable(p);
  }
}

void write_fibre_outputs(const std::vector<std::filesystem::path>& paths,
                         const MuscleFibres& fibres, const FibreOutputOptions& options) {
  check_fibre_output_paths(paths);
  write_all_atomically(paths, [&](std::size_t i, const std::filesystem::path& tmp) {
    writer_for(paths[i])(tmp, fibres, options);
  });
}

}  // namespace bsolid::io
