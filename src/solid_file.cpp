#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/solid_file.hpp>

#include "json_util.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace bsolid::io {

using detail::Node;

SolidFile read_solid_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  const auto doc = detail::parse_json_file(path);
  const Node root{doc, file, ""};
  if (!root.value.is_object()) root.fail("expected a JSON object");
  if (root["format"].string() != "bsolid")
    root["format"].fail("expected \"bsolid\" (this is not a solid file)");
  const int version = root["version"].integer();
  if (version != 1) root["version"].fail("unsupported version " + std::to_string(version) + " (this build reads 1)");
  SolidFile out;
  if (root.has("units")) out.units = root["units"].string();
  if (root.has("name")) out.name = root["name"].string();
  if (root.has("source") && root["source"].value.is_string()) out.source = root["source"].string();
  const auto degree = root["degree"].fixed<3>([](Node n) { return n.integer(); });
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
  std::vector<Point> q = cp.points();
  const std::size_t expected = static_cast<std::size_t>(kv[0].size()) * kv[1].size() * kv[2].size();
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
          const std::size_t src = (static_cast<std::size_t>(idx[2]) * n[1] + idx[1]) * n[0] + idx[0];
          if (glm::length(q[at] - q[src]) > 1e-9 * (1.0 + glm::length(q[src])))
            cp[at].fail(std::string("direction ") + "uvw"[d] +
                        " is periodic, but this wrapped control point differs from control point " +
                        std::to_string(src) + " it must repeat");
        }
  }
  out.solid = BSplineSolid(std::move(kv), std::move(q));
  return out;
}

namespace {
void put_number(std::ostringstream& os, double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  os << buf;
}
std::string quoted(const std::string& s) { return nlohmann::json(s).dump(); }
}  // namespace

std::string solid_file_text(const SolidFile& f) {
  const BSplineSolid& s = f.solid;
  std::ostringstream os;
  os << "{\n  \"format\": \"bsolid\",\n  \"version\": 1,\n  \"units\": " << quoted(f.units) << ",\n";
  if (!f.name.empty()) os << "  \"name\": " << quoted(f.name) << ",\n";
  if (!f.source.empty()) os << "  \"source\": " << quoted(f.source) << ",\n";
  os << "  \"degree\": [" << s.degree(0) << ", " << s.degree(1) << ", " << s.degree(2) << "],\n";
  os << "  \"periodic\": [";
  for (int d = 0; d < 3; ++d) os << (d ? ", " : "") << (s.closed(d) ? "true" : "false");
  os << "],\n  \"counts\": [" << s.count(0) << ", " << s.count(1) << ", " << s.count(2) << "],\n";
  os << "  \"knots\": [\n";
  for (int d = 0; d < 3; ++d) {
    os << "    [";
    const auto& t = s.knots(d).knots;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (i) os << ", ";
      put_number(os, t[i]);
    }
    os << (d < 2 ? "],\n" : "]\n");
  }
  os << "  ],\n  \"control_points\": [\n";
  const auto& q = s.control_points();
  for (std::size_t i = 0; i < q.size(); ++i) {
    os << "    [";
    put_number(os, q[i].x);
    os << ", ";
    put_number(os, q[i].y);
    os << ", ";
    put_number(os, q[i].z);
    os << (i + 1 < q.size() ? "],\n" : "]\n");
  }
  os << "  ]\n}\n";
  return os.str();
}

void write_solid_file(const std::filesystem::path& path, const SolidFile& file) {
  const std::string text = solid_file_text(file);
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw Error(path.string() + ": cannot write the file");
  });
}

}  // namespace bsolid::io
