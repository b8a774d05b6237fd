#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/limits.hpp>
#include <bsolid/io/solid_file.hpp>
#include <bsolid/measures.hpp>

#include "io/json_util.hpp"
#include "io/plugins.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace bsolid::io {

using detail::Node;

namespace {

// The solid keys (degree, periodic, knots, control_points) of `root`, the file's top level or one
// entry of "regions".
BSplineSolid read_solid_keys(const Node& root) {
  // The basis evaluation keeps kMaxDegree + 1 values on the stack: a higher degree must not reach
  // it.
  const auto degree = root["degree"].fixed<3>([](Node n) {
    const int p = n.integer();
    if (p < 1 || p > kMaxDegree)
      n.fail("degree " + std::to_string(p) + " is out of range (1 to " +
             std::to_string(kMaxDegree) + ")");
    return p;
  });
  const auto periodic = root["periodic"].fixed<3>([](Node n) { return n.boolean(); });
  std::array<KnotVector, 3> kv;
  const Node knots = root["knots"];
  if (!knots.value.is_array() || knots.size() != 3) knots.fail("expected three knot vectors");
  for (int d = 0; d < 3; ++d) {
    const Node k = knots[d];
    k.array();
    kv[d].degree = degree[d];
    kv[d].periodic = periodic[d];
    for (std::size_t i = 0; i < k.size(); ++i) kv[d].knots.push_back(k[i].number());
    try {
      validate_knots(kv[d]);
    } catch (const InvalidKnots& e) {
      k.fail(e.what());
    }
    if (kv[d].lower() != 0.0 || kv[d].upper() != 1.0)
      k.fail("the domain [t_p, t_n] must be [0, 1], got [" + std::to_string(kv[d].lower()) + ", " +
             std::to_string(kv[d].upper()) + "]");
  }
  const Node cp = root["control_points"];
  const std::uint64_t expected = saturating_product({kv[0].size(), kv[1].size(), kv[2].size()});
  check_limit(kControlPointLimit, expected, root.file, cp.path);
  std::vector<Point> q = cp.points();
  // Volumes and det J multiply three coordinates: past 1e100 they overflow to infinity and NaN
  // (bsinfo printed "volume nan" for a control point at -1e308; the CLI fuzzer).
  constexpr double kCoordinateLimit = 1e100;
  for (std::size_t i = 0; i < q.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (std::abs(q[i][a]) > kCoordinateLimit) {
        char value[32];
        std::snprintf(value, sizeof value, "%g", q[i][a]);
        cp[i].fail(std::string("coordinate ") + value +
                   " is beyond 1e100 in size: a volume, a product of three, would overflow");
      }
  if (q.size() != expected)
    cp.fail("expected " + std::to_string(kv[0].size()) + " x " + std::to_string(kv[1].size()) +
            " x " + std::to_string(kv[2].size()) + " = " + std::to_string(expected) +
            " control points (knots minus degree minus one per direction), got " +
            std::to_string(q.size()));
  // A closed direction writes its wrapped points out: they must repeat the first p.
  const std::array<int, 3> n{kv[0].size(), kv[1].size(), kv[2].size()};
  for (int d = 0; d < 3; ++d) {
    if (!periodic[d]) continue;
    const int m = kv[d].distinct();
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          int idx[3] = {i, j, k};
          if (idx[d] < m) continue;
          const std::size_t at = (static_cast<std::size_t>(k) * n[1] + j) * n[0] + i;
          idx[d] -= m;
          const std::size_t src =
              (static_cast<std::size_t>(idx[2]) * n[1] + idx[1]) * n[0] + idx[0];
          if (glm::length(q[at] - q[src]) > 1e-9 * (1.0 + glm::length(q[src])))
            cp[at].fail(std::string("direction ") + "uvw"[d] +
                        " is periodic, but this wrapped control point differs from control point " +
                        std::to_string(src) + " it must repeat");
        }
  }
  return BSplineSolid(std::move(kv), std::move(q));
}

SolidsFile read_any(const std::filesystem::path& path, std::string* regions_path) {
  const std::string file = path.string();
  const auto doc = detail::parse_json_file(path);
  return detail::read_solids_node(Node{doc, file, ""}, regions_path);
}

}  // namespace

SolidsFile detail::read_solids_node(const Node& root, std::string* regions_path) {
  if (!root.value.is_object()) root.fail("expected a JSON object");
  if (!root.has("format") && root.has("type") && root["type"].value.is_string())
    root.fail("this is a \"" + root["type"].string() +
              "\" input, not a solid file: fit it first (bsfit INPUT -o solid.json)");
  if (root["format"].string() != "bsolid")
    root["format"].fail("expected \"bsolid\" (this is not a solid file)");
  const int version = root["version"].integer();
  if (version != 1)
    root["version"].fail("unsupported version " + std::to_string(version) +
                         " (this build reads 1)");
  SolidsFile out;
  if (root.has("units")) out.units = root["units"].string();
  if (root.has("name")) out.name = root["name"].string();
  if (root.has("source") && root["source"].value.is_string()) out.source = root["source"].string();
  if (root.has("frame")) {
    out.frame = root["frame"].string();
    if (out.frame != "LPS" && out.frame != "RAS")
      root["frame"].fail("unknown frame \"" + out.frame +
                         "\" (known: LPS, RAS; leave it out for OpenSim's, +y superior)");
  }
  if (!root.has("regions")) {
    out.regions.push_back({"", read_solid_keys(root)});
    return out;
  }
  // Both forms at once would leave a reader to guess which solid is meant.
  for (const char* key : {"degree", "periodic", "knots", "control_points"})
    if (root.has(key))
      root[key].fail("a multi-region file keeps its solids under \"regions\"; \"" +
                     std::string(key) + "\" does not belong at the top level");
  if (root.has("separate_muscles")) out.separate_muscles = root["separate_muscles"].boolean();
  const Node regions = root["regions"];
  regions.array(1);
  if (regions_path) *regions_path = regions.path;
  std::map<std::string, std::string> seen;  // name -> JSON path
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const Node reg = regions[r];
    if (!reg.value.is_object())
      reg.fail(std::string("expected a region object, got ") + reg.value.type_name());
    const Node name = reg["name"];
    const std::string n = name.string();
    if (n.empty()) name.fail("a region needs a name");
    if (auto it = seen.find(n); it != seen.end())
      name.fail("duplicate region name \"" + n + "\" (also at " + it->second + ")");
    seen[n] = name.path;
    out.regions.push_back({n, read_solid_keys(reg)});
    if (reg.has("color")) {
      const Node c = reg["color"];
      if (!c.value.is_array() || c.size() != 3) c.fail("expected a colour [r, g, b] in [0, 1]");
      std::array<double, 3> rgb{};
      for (int i = 0; i < 3; ++i) {
        rgb[i] = c[i].number();
        if (!(rgb[i] >= 0 && rgb[i] <= 1))
          c[i].fail("a colour component is in [0, 1], got " + std::to_string(rgb[i]));
      }
      out.regions.back().color = rgb;
    }
  }
  return out;
}

namespace {

void put_number(std::ostringstream& os, double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  os << buf;
}
std::string quoted(const std::string& s) {
  return nlohmann::json(s).dump();
}

// The solid keys, each line indented by `in`; the last line has no trailing comma.
void put_solid_keys(std::ostringstream& os, const BSplineSolid& s, const std::string& in) {
  os << in << "\"degree\": [" << s.degree(0) << ", " << s.degree(1) << ", " << s.degree(2)
     << "],\n";
  os << in << "\"periodic\": [";
  for (int d = 0; d < 3; ++d) os << (d ? ", " : "") << (s.closed(d) ? "true" : "false");
  os << "],\n"
     << in << "\"counts\": [" << s.stored_count(0) << ", " << s.stored_count(1) << ", "
     << s.stored_count(2) << "],\n";
  os << in << "\"knots\": [\n";
  for (int d = 0; d < 3; ++d) {
    os << in << "  [";
    const auto& t = s.knots(d).knots;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (i) os << ", ";
      put_number(os, t[i]);
    }
    os << (d < 2 ? "],\n" : "]\n");
  }
  os << in << "],\n" << in << "\"control_points\": [\n";
  const auto& q = s.control_points();
  for (std::size_t i = 0; i < q.size(); ++i) {
    os << in << "  [";
    put_number(os, q[i].x);
    os << ", ";
    put_number(os, q[i].y);
    os << ", ";
    put_number(os, q[i].z);
    os << (i + 1 < q.size() ? "],\n" : "]\n");
  }
  os << in << "]\n";
}

void put_header(std::ostringstream& os, const std::string& units, const std::string& name,
                const std::string& source, const std::string& frame) {
  os << "{\n  \"format\": \"bsolid\",\n  \"version\": 1,\n  \"units\": " << quoted(units) << ",\n";
  if (!name.empty()) os << "  \"name\": " << quoted(name) << ",\n";
  if (!source.empty()) os << "  \"source\": " << quoted(source) << ",\n";
  if (!frame.empty()) os << "  \"frame\": " << quoted(frame) << ",\n";
}

// `text` into `to` (a temporary of `path`, which messages name).
void write_text_to(const std::filesystem::path& to, const std::string& text,
                   const std::filesystem::path& path) {
  std::FILE* fp = std::fopen(to.c_str(), "wb");
  bool ok = fp && std::fwrite(text.data(), 1, text.size(), fp) == text.size();
  if (fp && std::fclose(fp) != 0) ok = false;
  if (!ok) throw Error(path.string() + ": cannot write the file");
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  write_atomically(path, [&](const std::filesystem::path& tmp) { write_text_to(tmp, text, path); });
}

}  // namespace

SolidFile read_solid_file(const std::filesystem::path& path) {
  std::string regions_path;
  SolidsFile all = read_any(path, &regions_path);
  if (all.regions.size() > 1)
    throw DataError(
        path.string(), regions_path,
        "the file holds " + std::to_string(all.regions.size()) +
            " regions, and a single solid is expected here (bsinfo, bsfibres and bsrender "
            "take every region; in code, io::read_solids)");
  SolidFile out{std::move(all.regions[0].solid), all.units, all.name, all.source, all.frame};
  if (out.name.empty()) out.name = all.regions[0].name;
  return out;
}

namespace {
std::string shortest(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", x);
  return text;
}
}  // namespace

void require_volume(const SolidsFile& solids, const std::filesystem::path& file,
                    const std::string& purpose) {
  for (std::size_t r = 0; r < solids.regions.size(); ++r) {
    const BSplineSolid& s = solids.regions[r].solid;
    Point lo = s.control_point(0, 0, 0), hi = lo;
    for (const Point& q : s.control_points()) lo = glm::min(lo, q), hi = glm::max(hi, q);
    const double diagonal = glm::length(hi - lo);
    const double v = volume(s);
    if (std::abs(v) > 1e-9 * diagonal * diagonal * diagonal) continue;
    const std::string& name = solids.regions[r].name;
    throw DataError(file.string(), solids.regions.size() > 1 ? "/regions/" + std::to_string(r) : "",
                    (name.empty() ? std::string("the solid") : "region \"" + name + "\"") +
                        " encloses no volume (" + shortest(v) + " " + solids.units +
                        "^3 for control points spanning " + shortest(diagonal) + " " +
                        solids.units + "): " + purpose + " needs one");
  }
}

void require_volume(const SolidFile& solid, const std::filesystem::path& file,
                    const std::string& purpose) {
  SolidsFile one;
  one.units = solid.units;
  one.regions.push_back({"", solid.solid});
  require_volume(one, file, purpose);
}

SolidsFile read_solids(const std::filesystem::path& path) {
  return read_any(path, nullptr);
}

std::string solid_file_text(const SolidFile& f) {
  std::ostringstream os;
  put_header(os, f.units, f.name, f.source, f.frame);
  put_solid_keys(os, f.solid, "  ");
  os << "}\n";
  return os.str();
}

std::string solids_file_text(const SolidsFile& f) {
  if (f.regions.empty()) throw Error("solid file: no solid to write");
  if (f.regions.size() == 1 && f.regions[0].name.empty())
    return solid_file_text({f.regions[0].solid, f.units, f.name, f.source, f.frame});
  std::set<std::string> names;
  for (const auto& r : f.regions) {
    if (r.name.empty()) throw Error("solid file: every region of a multi-region file needs a name");
    if (!names.insert(r.name).second)
      throw Error("solid file: duplicate region name \"" + r.name + "\"");
  }
  std::ostringstream os;
  put_header(os, f.units, f.name, f.source, f.frame);
  if (f.separate_muscles) os << "  \"separate_muscles\": true,\n";
  os << "  \"regions\": [\n";
  for (std::size_t r = 0; r < f.regions.size(); ++r) {
    os << "    {\n      \"name\": " << quoted(f.regions[r].name) << ",\n";
    if (const auto& c = f.regions[r].color) {
      os << "      \"color\": [";
      for (int i = 0; i < 3; ++i) {
        if (i) os << ", ";
        put_number(os, (*c)[i]);
      }
      os << "],\n";
    }
    put_solid_keys(os, f.regions[r].solid, "      ");
    os << (r + 1 < f.regions.size() ? "    },\n" : "    }\n");
  }
  os << "  ]\n}\n";
  return os.str();
}

void write_solid_file(const std::filesystem::path& path, const SolidFile& file) {
  write_text(path, solid_file_text(file));
}

void write_solids(const std::filesystem::path& path, const SolidsFile& file) {
  write_text(path, solids_file_text(file));
}

void detail::write_solids_output(const std::filesystem::path& path, const Regions& regions,
                                 const OutputOptions& options) {
  write_text_to(path,
                solids_file_text(SolidsFile{options.units, options.name, options.source, regions,
                                            options.separate_muscles, options.frame}),
                path);
}

}  // namespace bsolid::io
