// Bone meshes: OpenMesh and VTK readers into one triangle soup, a manifold check of our own (the
// readers repair or drop what they cannot store, and a silent repair would hide a broken file),
// and CGAL's AABB tree for closest points and ray hits.
#include <bsolid/errors.hpp>
#include <bsolid/io/bone_mesh.hpp>
#include <bsolid/io/limits.hpp>
#include "io/cgal_triangles.hpp"
#include "io/obj_check.hpp"
#include "io/path_util.hpp"
#include "io/vtk_util.hpp"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

namespace bsolid::io {

using detail::lower_extension;

namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

// Keeps every face the file names, as the file names it, before OpenMesh's topology decides
// whether (and how) to store it.
class RecordingImporter : public OpenMesh::IO::ImporterT<PolyMesh> {
 public:
  using ImporterT::ImporterT;
  std::vector<std::vector<int>> faces;
  OpenMesh::FaceHandle add_face(const VHandles& idx) override {
    std::vector<int> f;
    f.reserve(idx.size());
    for (const auto& h : idx) f.push_back(h.idx());
    faces.push_back(std::move(f));
    return ImporterT::add_face(idx);
  }
};

// Fans polygons into triangles; drops triangles with a repeated or invalid vertex or no area.
void add_polygons(BoneMesh& m, const std::vector<std::vector<int>>& faces,
                  const std::string& file) {
  const int nv = static_cast<int>(m.vertices.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& p = faces[f];
    for (int v : p)
      if (v < 0 || v >= nv)
        throw DataError(file, "",
                        "face " + std::to_string(f) + " names vertex " + std::to_string(v) +
                            ", but the file has " + std::to_string(nv) + " vertices");
    for (std::size_t k = 1; k + 1 < p.size(); ++k) {
      const std::array<int, 3> t{p[0], p[k], p[k + 1]};
      const Vector n =
          glm::cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]);
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !(glm::length(n) > 0)) {
        ++m.dropped_degenerate;
        continue;
      }
      m.triangles.push_back(t);
    }
  }
}

// ---- header counts, checked before a reader allocates for them ----
// The readers trust a header's counts: an OFF or PLY that claims 10^12 vertices (or -1, read as
// 2^64 - 1) is allocated for before its data runs out, and a binary PLY without end_header is
// searched to the end of the file and past it. Each count is held to the file's real length: the
// fewest bytes an element can take in that encoding times the count must fit in what follows.

[[noreturn]] void header_fail(const std::string& file, const std::string& why) {
  throw DataError(file, "", why);
}

// A header count: a whole number >= 0 within the mesh limit.
std::uint64_t header_count(const std::string& token, const char* what, const std::string& file) {
  if (token.empty() || token.find_first_not_of("0123456789") != std::string::npos ||
      token.size() > 18)
    header_fail(file, std::string("the header's ") + what + " count \"" + token +
                          "\" is not a whole number >= 0");
  const std::uint64_t n = std::stoull(token);
  check_limit(kMeshElementLimit, n, file);
  return n;
}

void check_fits(std::uint64_t need, std::uint64_t have, const std::string& counts,
                const std::string& file) {
  if (need > have)
    header_fail(file, "the header claims " + counts + ", which needs at least " +
                          std::to_string(need) + " bytes, but the file has " +
                          std::to_string(have) + " after its header (truncated?)");
}

void check_off_header(const std::filesystem::path& path, std::uint64_t size) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  std::string word;
  std::vector<std::string> tokens;
  bool binary = false;
  // "[ST][C][N][4][n]OFF [BINARY]", then the counts, with '#' comments between.
  while (tokens.size() < 4 && in >> word) {
    if (word[0] == '#') {
      std::getline(in, word);
      continue;
    }
    if (tokens.empty()) {
      // The magic word exactly: [ST][C][N][4][n]OFF. With more after it ("OFFolys=", found by
      // fuzz_mesh) OpenMesh read its counts from elsewhere than this check and allocated 7 GB.
      std::size_t at = 0;
      for (const char* prefix : {"ST", "C", "N", "4", "n"})
        if (word.compare(at, std::strlen(prefix), prefix) == 0) at += std::strlen(prefix);
      if (word.compare(at, std::string::npos, "OFF") != 0)
        header_fail(file,
                    "not an OFF file: it must start with OFF (or COFF, NOFF, 4OFF, ...), "
                    "not \"" +
                        word.substr(0, 40) + "\"");
    }
    if (tokens.size() == 1 && word == "BINARY") {
      binary = true;
      break;
    }
    tokens.push_back(word);
    // OpenMesh takes the counts from the line after the magic word's, whatever follows it there:
    // "OFF 1" over "0 000505050500:0 0" (fuzz_mesh) was checked as 1 vertex, and read as 505
    // million faces, 3 GB.
    if (tokens.size() == 1) {
      std::string rest;
      std::getline(in, rest);
      std::istringstream words(rest);
      if (std::string next; words >> next && next[0] != '#') {
        if (next != "BINARY")
          header_fail(file, "the OFF header's first line holds more than its magic word (\"" +
                                next.substr(0, 40) + "\"): the counts go on the next line");
        binary = true;
        break;
      }
    }
  }
  // A binary OFF's counts are binary too; OpenMesh checks them against its own reads.
  if (binary || tokens.empty() || tokens[0].find('4') != std::string::npos ||
      tokens[0].find("nOFF") != std::string::npos)
    return;
  if (tokens.size() < 4) header_fail(file, "the OFF header ends before its vertex and face counts");
  const std::uint64_t nv = header_count(tokens[1], "vertex", file);
  const std::uint64_t nf = header_count(tokens[2], "face", file);
  const auto at = in.tellg();
  const std::uint64_t rest = at < 0 ? 0 : size - static_cast<std::uint64_t>(at);
  // ASCII: a vertex is at least "0 0 0\n" (6 bytes), a face at least "0\n" (2).
  check_fits(6 * nv + 2 * nf, rest,
             std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces", file);
}

// Bytes of one PLY scalar type, 0 when unknown.
int ply_type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

// One PLY element as its header declares it: each property a scalar (list_count 0) or a list
// (the size of its count and of its items).
struct PlyProperty {
  int size = 0, list_count = 0;
  bool integer = false, signed_count = false;
};
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

bool ply_integer_type(const std::string& t) {
  return t != "float" && t != "float32" && t != "double" && t != "float64";
}

// "line N: NAME element K of M" for a message.
std::string ply_where(std::uint64_t line, const PlyElement& e, std::uint64_t k) {
  return "line " + std::to_string(line) + ": " + e.name + " " + std::to_string(k) + " of the " +
         std::to_string(e.count) + " the header declares";
}

// The ASCII data, one element a line: OpenMesh reads tokens in a row, so a header count one more
// than the data takes the next element's numbers for this one, and garbage is read as 0.
void check_ply_ascii(std::istream& in, std::uint64_t line_number,
                     const std::vector<PlyElement>& elements, const std::string& file) {
  std::string line;
  const auto next_line = [&]() {
    while (std::getline(in, line)) {
      ++line_number;
      if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
    }
    return false;
  };
  const auto number = [&](const std::string& t, bool integer, double& x) {
    char* end = nullptr;
    x = std::strtod(t.c_str(), &end);
    return !t.empty() && *end == '\0' && std::isfinite(x) && (!integer || x == std::floor(x));
  };
  for (const PlyElement& e : elements)
    for (std::uint64_t k = 0; k < e.count; ++k) {
      if (!next_line())
        throw DataError(file, "",
                        "the data ends after " + std::to_string(k) + " of the " +
                            std::to_string(e.count) + " " + e.name +
                            " elements the header declares");
      std::istringstream ts(line);
      std::vector<std::string> tokens;
      for (std::string t; ts >> t;) tokens.push_back(t);
      std::size_t at = 0;
      for (const PlyProperty& p : e.properties) {
        std::uint64_t items = 1;
        double x = 0;
        if (p.list_count > 0) {
          if (at >= tokens.size() || !number(tokens[at], true, x) || x < 0)
            throw DataError(
                file, "", ply_where(line_number, e, k) + ": a list does not start with its count");
          items = static_cast<std::uint64_t>(x);
          ++at;
        }
        for (std::uint64_t i = 0; i < items; ++i, ++at) {
          if (at >= tokens.size())
            throw DataError(file, "",
                            ply_where(line_number, e, k) + ": " + std::to_string(tokens.size()) +
                                " values, fewer than its properties need");
          if (!number(tokens[at], p.integer, x))
            throw DataError(file, "",
                            ply_where(line_number, e, k) + ": \"" + tokens[at].substr(0, 40) +
                                "\" is not " + (p.integer ? "a whole number" : "a finite number"));
        }
      }
      if (at != tokens.size())
        throw DataError(file, "",
                        ply_where(line_number, e, k) + ": " + std::to_string(tokens.size()) +
                            " values, its properties need " + std::to_string(at) +
                            " (does the header's count match the data?)");
    }
  if (next_line())
    throw DataError(file, "",
                    "line " + std::to_string(line_number) +
                        ": data after the last element the header declares (its counts are fewer "
                        "than the data's)");
}

// Binary data: walked element by element (a list's count read from the data), so that the data
// must end exactly where the header's counts say.
void check_ply_binary(std::istream& in, std::uint64_t rest, bool big_endian,
                      const std::vector<PlyElement>& elements, const std::string& file) {
  std::uint64_t used = 0;
  const auto fail_short = [&](const PlyElement& e, std::uint64_t k) {
    throw DataError(file, "",
                    "the data ends in " + e.name + " " + std::to_string(k) + " of the " +
                        std::to_string(e.count) +
                        " the header declares (truncated, or a count "
                        "larger than the data?)");
  };
  for (const PlyElement& e : elements) {
    bool lists = false;
    std::uint64_t fixed = 0;
    for (const PlyProperty& p : e.properties)
      lists = lists || p.list_count > 0, fixed += p.list_count > 0 ? 0 : p.size;
    if (!lists) {
      if (fixed * e.count > rest - used)
        fail_short(e, (rest - used) / std::max<std::uint64_t>(fixed, 1));
      used += fixed * e.count;
      in.seekg(static_cast<std::streamoff>(fixed * e.count), std::ios::cur);
      continue;
    }
    for (std::uint64_t k = 0; k < e.count; ++k)
      for (const PlyProperty& p : e.properties) {
        std::uint64_t bytes = static_cast<std::uint64_t>(p.size);
        if (p.list_count > 0) {
          unsigned char c[8] = {};
          if (!in.read(reinterpret_cast<char*>(c), p.list_count)) fail_short(e, k);
          used += static_cast<std::uint64_t>(p.list_count);
          std::uint64_t n = 0;
          for (int b = 0; b < p.list_count; ++b)
            n |= static_cast<std::uint64_t>(c[big_endian ? p.list_count - 1 - b : b]) << (8 * b);
          // A signed count's top bit set is a negative count.
          if (p.signed_count && (n >> (8 * p.list_count - 1)) & 1)
            throw DataError(file, "",
                            e.name + " " + std::to_string(k) + ": a list with a negative count");
          // A face of fewer than 3 corners is where a misread count (a vertex count one more
          // than the data) most often shows.
          if (e.name == "face" && n < 3)
            throw DataError(file, "",
                            "face " + std::to_string(k) + " of the " + std::to_string(e.count) +
                                " the header declares has a list of " + std::to_string(n) +
                                " vertex indices (a face needs 3; do the header's counts match "
                                "the data?)");
          bytes = n * static_cast<std::uint64_t>(p.size);
        }
        if (bytes > rest - used) fail_short(e, k);
        used += bytes;
        in.seekg(static_cast<std::streamoff>(bytes), std::ios::cur);
      }
  }
  if (used < rest)
    throw DataError(file, "",
                    std::to_string(rest - used) +
                        " bytes after the last element the header declares (its counts are fewer "
                        "than the data's)");
}

// A PLY header as read so far: its format, its elements and the bytes their counts need.
struct PlyHeader {
  bool ascii = false, big_endian = false;
  int formats = 0;
  std::vector<PlyElement> elements;
  // The fewest bytes the data can take: `need` for the elements closed so far, `element_bytes`
  // for one of the last element's (still open).
  std::uint64_t need = 0, element_bytes = 0;
  std::string counts;       // "N name, ..." for a message
  std::uint64_t lines = 1;  // header lines read
};

// The last element's bytes, added to what the header needs once its properties are all read.
void close_ply_element(PlyHeader& h) {
  if (!h.elements.empty()) h.need += h.elements.back().count * h.element_bytes;
}

void ply_format(std::istringstream& ls, PlyHeader& h, const std::string& file) {
  // One format line, exactly one of PLY's three (a second one, or "format asciient", made
  // OpenMesh's can_u_read read past its state: found by fuzz_mesh).
  std::string f, version, extra;
  ls >> f >> version >> extra;
  if (h.formats++ > 0 || version != "1.0" || !extra.empty() ||
      (f != "ascii" && f != "binary_little_endian" && f != "binary_big_endian"))
    header_fail(file, "line " + std::to_string(h.lines) +
                          " of the PLY header: expected one \"format ascii 1.0\" (or "
                          "binary_little_endian, binary_big_endian) line");
  h.ascii = f == "ascii";
  h.big_endian = f == "binary_big_endian";
}

void ply_element(std::istringstream& ls, PlyHeader& h, const std::string& file) {
  close_ply_element(h);
  std::string name, n;
  ls >> name >> n;
  const std::uint64_t count = header_count(n, ("\"" + name + "\" element").c_str(), file);
  h.counts += (h.counts.empty() ? "" : ", ") + n + " " + name;
  h.element_bytes = 0;
  h.elements.push_back({name, count, {}});
}

void ply_property(const std::string& line, std::istringstream& ls, PlyHeader& h,
                  const std::string& file) {
  // OpenMesh's can_u_read indexes the current element: a property before any crashed it.
  if (h.elements.empty())
    header_fail(file, "line " + std::to_string(h.lines) +
                          " of the PLY header: a property before any element");
  std::string type;
  ls >> type;
  std::string count_type_word, item_type;
  if (type == "list") {
    std::istringstream again(line);
    std::string skip;
    again >> skip >> skip >> count_type_word >> item_type;
  }
  if (type == "list" ? ply_type_size(count_type_word) == 0 || ply_type_size(item_type) == 0
                     : ply_type_size(type) == 0)
    header_fail(file,
                "line " + std::to_string(h.lines) + " of the PLY header: unknown property type");
  if (type == "list")
    h.elements.back().properties.push_back(
        {ply_type_size(item_type), ply_type_size(count_type_word), ply_integer_type(item_type),
         count_type_word[0] != 'u'});
  else
    h.elements.back().properties.push_back({ply_type_size(type), 0, ply_integer_type(type)});
  // ASCII: a number and a separator; binary: the type's size, or a list's count alone.
  if (h.ascii)
    h.element_bytes += 2;
  else if (type == "list") {
    std::string count_type;
    ls >> count_type;
    h.element_bytes += static_cast<std::uint64_t>(std::max(ply_type_size(count_type), 1));
  } else {
    h.element_bytes += static_cast<std::uint64_t>(std::max(ply_type_size(type), 1));
  }
}

// The header's lines up to end_header, each checked as it is read; `in` is left at the data.
PlyHeader read_ply_header(std::istream& in, const std::string& file) {
  PlyHeader h;
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0)
    header_fail(file, "not a PLY file: its first line must be \"ply\"");
  bool ended = false;
  // A header is a few hundred bytes; 64 KiB without end_header is not a header.
  while (static_cast<std::uint64_t>(in.tellg()) < 65536 && std::getline(in, line)) {
    ++h.lines;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // OpenMesh's header parser crashes on a line it does not expect (found by fuzz_mesh: a
    // mangled "property" keyword): only the PLY header's own words and printable text pass.
    for (unsigned char c : line)
      if (c < 0x20 && c != '\t')
        header_fail(file,
                    "line " + std::to_string(h.lines) + " of the PLY header holds a control byte");
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key != "format" && key != "comment" && key != "obj_info" && key != "element" &&
        key != "property" && key != "end_header")
      header_fail(file, "line " + std::to_string(h.lines) + " of the PLY header starts with \"" +
                            key.substr(0, 40) +
                            "\" (expected format, comment, element, property or end_header)");
    if (key == "end_header") {
      ended = true;
      break;
    }
    if (key == "format")
      ply_format(ls, h, file);
    else if (key == "element")
      ply_element(ls, h, file);
    else if (key == "property")
      ply_property(line, ls, h, file);
  }
  if (!ended)
    header_fail(file, "the PLY header has no end_header line (within its first " +
                          std::to_string(h.lines) + " lines / 64 KiB)");
  close_ply_element(h);
  return h;
}

void check_ply_header(const std::filesystem::path& path, std::uint64_t size) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  const PlyHeader h = read_ply_header(in, file);
  const auto at = in.tellg();
  const std::uint64_t rest = at < 0 ? 0 : size - static_cast<std::uint64_t>(at);
  check_fits(h.need, rest, h.counts, file);
  if (h.ascii)
    check_ply_ascii(in, h.lines, h.elements, file);
  else
    check_ply_binary(in, rest, h.big_endian, h.elements, file);
}

bool finite_number(const std::string& t) {
  char* end = nullptr;
  const double x = std::strtod(t.c_str(), &end);
  return !t.empty() && *end == '\0' && std::isfinite(x);
}

// ASCII STL, line by line: "solid", then per triangle "facet normal x y z", "outer loop", three
// "vertex x y z", "endloop", "endfacet", and "endsolid". OpenMesh looks for the words it needs and
// reads a garbage token as 0 (or skips it), so the file is held to the grammar here.
void check_stl_ascii(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  std::string line;
  // 0: before "solid"; 1: in a solid; 2: after "facet"; 3..5: after "outer loop" and 0..2
  // vertices; 6: after the third vertex; 7: after "endloop".
  int state = 0;
  static const char* const expected[] = {"solid",        "facet normal x y z or endsolid",
                                         "outer loop",   "vertex x y z",
                                         "vertex x y z", "vertex x y z",
                                         "endloop",      "endfacet"};
  for (std::uint64_t number = 1; std::getline(in, line); ++number) {
    // The keywords in any case (some writers use upper case).
    std::string lower = line;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    std::istringstream ts(lower);
    std::vector<std::string> t;
    for (std::string w; ts >> w;) t.push_back(w);
    if (t.empty()) continue;
    const std::string& key = t[0];
    const auto numbers = [&](std::size_t from) {
      if (t.size() != from + 3) return false;
      for (std::size_t i = from; i < t.size(); ++i)
        if (!finite_number(t[i])) return false;
      return true;
    };
    bool ok = false;
    const int before = state;
    if (state == 0 || state == 1) {
      if (state == 0 && key == "solid")
        ok = true, state = 1;  // a name may follow
      else if (state == 1 && key == "endsolid")
        ok = true, state = 0;
      else if (state == 1 && key == "facet")
        ok = t.size() > 1 && t[1] == "normal" && numbers(2), state = 2;
    } else if (state == 2) {
      ok = key == "outer" && t.size() == 2 && t[1] == "loop", state = 3;
    } else if (state >= 3 && state <= 5) {
      ok = key == "vertex" && numbers(1), ++state;
    } else if (state == 6) {
      ok = key == "endloop" && t.size() == 1, state = 7;
    } else {
      ok = key == "endfacet" && t.size() == 1, state = 1;
    }
    if (!ok)
      throw DataError(file, "",
                      "line " + std::to_string(number) + ": \"" + line.substr(0, 60) +
                          "\" is not a valid ASCII STL line here (expected " + expected[before] +
                          ")");
  }
  if (state != 0) throw DataError(file, "", "the ASCII STL ends inside a solid (no endsolid)");
}

void check_stl_header(const std::filesystem::path& path, std::uint64_t size) {
  std::ifstream in(path, std::ios::binary);
  char head[84] = {};
  in.read(head, sizeof head);
  std::uint32_t n = 0;
  std::memcpy(&n, head + 80, 4);  // little-endian on every machine this builds for
  // OpenMesh reads a file of exactly 84 + 50 n bytes as binary, whatever its first word.
  const bool binary_size = in.gcount() == 84 && size == 84 + 50ull * n;
  const std::size_t lead =
      std::string(head, static_cast<std::size_t>(in.gcount())).find_first_not_of(" \t\r\n");
  if (!binary_size && lead != std::string::npos &&
      std::string(head + lead, std::min<std::size_t>(5, in.gcount() - lead)) == "solid")
    return check_stl_ascii(path);
  if (in.gcount() < 84) return;  // too short to be binary; OpenMesh refuses it
  if (std::string(head, 5) == "solid") return;
  std::memcpy(&n, head + 80, 4);  // little-endian on every machine this builds for
  check_limit(kMeshElementLimit, n, path.string());
  check_fits(50ull * n, size - 84, std::to_string(n) + " triangles", path.string());
}

}  // namespace

// Every line of an OBJ is a statement it knows with well-formed arguments. Every face line
// "f a b c ..." names at least three vertices, each corner starting with its vertex index (v, v/t,
// v//n, v/t/n): Debian's OpenMesh asserts (and aborts the program) on a corner without one such
// as "/71". OpenMesh skips a line it does not know and reads a malformed number as 0, and
// bsembed's fibre reader read neither, so a garbage line is refused here for both.
void detail::check_obj_lines(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  std::string line;
  const auto is_index = [](const std::string& t, std::size_t from, std::size_t to) {
    std::size_t i = from;
    if (i < to && t[i] == '-') ++i;
    if (i == to) return false;
    for (; i < to; ++i)
      if (t[i] < '0' || t[i] > '9') return false;
    return true;
  };
  // Statements with free-form arguments (names, flags): nothing to read wrongly.
  static const std::set<std::string> free_text = {
      "g",      "o",   "s",          "mg",        "usemtl", "mtllib",   "maplib",
      "usemap", "lod", "shadow_obj", "trace_obj", "bevel",  "c_interp", "d_interp"};
  static const std::set<std::string> free_form = {"cstype", "deg",  "bmat", "step", "curv",
                                                  "curv2",  "surf", "parm", "trim", "hole",
                                                  "scrv",   "sp",   "end",  "con"};
  const auto fail = [&](std::uint64_t number, const std::string& why) {
    throw DataError(file, "", "line " + std::to_string(number) + ": " + why);
  };
  for (std::uint64_t number = 1; std::getline(in, line); ++number) {
    std::istringstream ts(line);
    std::vector<std::string> t;
    for (std::string w; ts >> w && w[0] != '#';) t.push_back(w);
    if (t.empty()) continue;
    const std::string& key = t[0];
    const std::size_t args = t.size() - 1;
    if (free_text.count(key)) continue;
    if (free_form.count(key))
      fail(number, "free-form geometry (\"" + key + "\") is not read: only v, f and l are");
    if (key == "v" || key == "vt" || key == "vn" || key == "vp") {
      const std::size_t lo = key == "v" || key == "vn" ? 3 : 1, hi = key == "v" ? 7 : 3;
      if (args < lo || args > (key == "vn" ? 3 : hi))
        fail(number, "\"" + key + "\" takes " + std::to_string(lo) +
                         (key == "vn" ? std::string() : " to " + std::to_string(hi)) +
                         " numbers, this one has " + std::to_string(args));
      for (std::size_t i = 1; i < t.size(); ++i)
        if (!finite_number(t[i]))
          fail(number, "\"" + t[i].substr(0, 40) + "\" is not a finite number");
      continue;
    }
    if (key == "f" || key == "l" || key == "p") {
      for (std::size_t i = 1; i < t.size(); ++i) {
        // The vertex index first; what follows it (texture and normal indices) is OpenMesh's.
        const std::size_t slash = t[i].find('/');
        if (!is_index(t[i], 0, slash == std::string::npos ? t[i].size() : slash) ||
            t[i].find_first_not_of("0123456789/-") != std::string::npos)
          fail(number, std::string(key == "f"   ? "face"
                                   : key == "l" ? "line"
                                                : "point") +
                           " corner \"" + t[i].substr(0, 40) +
                           "\" is not a vertex index (v, v/t, v//n or v/t/n)");
      }
      const std::size_t need = key == "f" ? 3 : key == "l" ? 2 : 1;
      if (args < need)
        fail(number, std::string(key == "f"   ? "a face"
                                 : key == "l" ? "a line"
                                              : "a point") +
                         " needs at least " + std::to_string(need) + " vertices, it has " +
                         std::to_string(args));
      continue;
    }
    fail(number, "\"" + key.substr(0, 40) +
                     "\" is not an OBJ statement (v, vt, vn, f, l, g, o, s, usemtl, mtllib, ...)");
  }
}

namespace {

// NumberOfPoints / NumberOfPolys... of every <Piece>: within the limit, and for uncompressed
// data within what the file can hold (a compressed block can shrink ~1000-fold, so only the limit
// applies there).
void check_vtp_header(const std::filesystem::path& path, std::uint64_t size) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  std::string head(65536, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  const bool compressed = head.find("compressor=") != std::string::npos;
  std::uint64_t points = 0;
  for (const char* attr : {"NumberOfPoints=\"", "NumberOfVerts=\"", "NumberOfLines=\"",
                           "NumberOfStrips=\"", "NumberOfPolys=\""}) {
    for (std::size_t at = head.find(attr); at != std::string::npos; at = head.find(attr, at + 1)) {
      const std::size_t from = at + std::strlen(attr), to = head.find('"', from);
      if (to == std::string::npos) continue;
      const std::string value = head.substr(from, to - from);
      const std::string name(attr + 8, std::strlen(attr) - 10);
      const std::uint64_t n = header_count(value, name.c_str(), file);
      if (attr[8] == 'P' && attr[9] == 'o' && attr[10] == 'i') points += n;
    }
  }
  // Uncompressed, a point is three numbers of at least 2 bytes each (ASCII "0 ").
  if (!compressed) check_fits(6 * points, size, std::to_string(points) + " points", file);
}

void check_mesh_header(const std::filesystem::path& path, const std::string& ext) {
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return;  // the reader reports an unreadable file
  if (ext == ".obj") detail::check_obj_lines(path);
  if (ext == ".off") check_off_header(path, size);
  if (ext == ".ply") check_ply_header(path, size);
  if (ext == ".stl") check_stl_header(path, size);
  if (ext == ".vtp") check_vtp_header(path, size);
}

BoneMesh read_openmesh(const std::filesystem::path& path) {
  PolyMesh mesh;
  RecordingImporter importer(mesh);
  OpenMesh::IO::Options opt;
  // OpenMesh reports the faces it had to duplicate on its error stream; the manifold check below
  // says the same with indices, so its messages are not shown.
  const bool was = ::omerr().is_enabled();
  ::omerr().disable();
  const bool ok = OpenMesh::IO::IOManager().read(path.string(), importer, opt);
  if (was) ::omerr().enable();
  if (!ok) throw DataError(path.string(), "", "OpenMesh cannot read this file as a mesh");
  BoneMesh m;
  // Vertices the importer added for faces it had to duplicate come after the file's own; the
  // recorded faces refer to the file's alone.
  const int n = static_cast<int>(mesh.n_vertices());
  m.vertices.reserve(n);
  for (int i = 0; i < n; ++i) {
    const auto& p = mesh.point(PolyMesh::VertexHandle(i));
    m.vertices.push_back(Point(p[0], p[1], p[2]));
  }
  add_polygons(m, importer.faces, path.string());
  return m;
}

BoneMesh read_vtp(const std::filesystem::path& path) {
  vtkNew<vtkXMLPolyDataReader> reader;
  if (!reader->CanReadFile(path.string().c_str()))
    throw DataError(path.string(), "", "not a VTK XML PolyData file");
  reader->SetFileName(path.string().c_str());
  const bool failed = detail::update_quietly(reader);  // the DataError below says it once
  vtkPolyData* pd = reader->GetOutput();
  if (failed || !pd || !pd->GetPoints())
    throw DataError(path.string(), "", "VTK cannot read this PolyData file");
  BoneMesh m;
  const vtkIdType n = pd->GetNumberOfPoints();
  m.vertices.reserve(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    pd->GetPoint(i, p);
    m.vertices.push_back(Point(p[0], p[1], p[2]));
  }
  std::vector<std::vector<int>> faces;
  vtkNew<vtkIdList> ids;
  vtkCellArray* polys = pd->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(ids);) {
    std::vector<int> f(static_cast<std::size_t>(ids->GetNumberOfIds()));
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) f[k] = static_cast<int>(ids->GetId(k));
    faces.push_back(std::move(f));
  }
  // Strips: triangle k is (k, k + 1, k + 2), every other one flipped to keep the orientation.
  vtkCellArray* strips = pd->GetStrips();
  for (strips->InitTraversal(); strips->GetNextCell(ids);)
    for (vtkIdType k = 0; k + 2 < ids->GetNumberOfIds(); ++k) {
      const int a = static_cast<int>(ids->GetId(k)), b = static_cast<int>(ids->GetId(k + 1)),
                c = static_cast<int>(ids->GetId(k + 2));
      faces.push_back(k % 2 == 0 ? std::vector<int>{a, b, c} : std::vector<int>{b, a, c});
    }
  add_polygons(m, faces, path.string());
  return m;
}

}  // namespace

std::vector<std::string> bone_mesh_extensions() {
  return {".obj", ".off", ".ply", ".stl", ".vtp"};
}

void check_manifold(BoneMesh& m, const std::string& file) {
  // Edge -> the triangles on it.
  std::map<std::pair<int, int>, std::vector<int>> edges;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
      if (a > b) std::swap(a, b);
      edges[{a, b}].push_back(static_cast<int>(t));
    }
  m.boundary_edges = 0;
  for (const auto& [e, tris] : edges) {
    if (tris.size() > 2)
      throw DataError(file, "",
                      "not a manifold surface: the edge between vertices " +
                          std::to_string(e.first) + " and " + std::to_string(e.second) +
                          " (0-based) lies on " + std::to_string(tris.size()) + " triangles");
    if (tris.size() == 1) ++m.boundary_edges;
  }
  // Around each vertex: its triangles, joined when they share an edge through the vertex, must
  // form one connected fan (two cones meeting at a vertex do not).
  std::vector<std::vector<int>> around(m.vertices.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int v : m.triangles[t]) around[v].push_back(static_cast<int>(t));
  for (std::size_t v = 0; v < around.size(); ++v) {
    const auto& tris = around[v];
    if (tris.size() < 2) continue;
    std::vector<int> parent(tris.size());
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&](int i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    std::map<int, int> first_on;  // other vertex of an edge through v -> first triangle index
    for (std::size_t i = 0; i < tris.size(); ++i)
      for (int w : m.triangles[tris[i]]) {
        if (w == static_cast<int>(v)) continue;
        const auto [it, inserted] = first_on.emplace(w, static_cast<int>(i));
        if (!inserted) parent[find(static_cast<int>(i))] = find(it->second);
      }
    int groups = 0;
    for (std::size_t i = 0; i < tris.size(); ++i)
      groups += find(static_cast<int>(i)) == static_cast<int>(i);
    if (groups > 1)
      throw DataError(file, "",
                      "not a manifold surface: " + std::to_string(groups) +
                          " separate fans of triangles meet at vertex " + std::to_string(v) +
                          " (0-based)");
  }
}

BoneMesh read_bone_mesh(const std::filesystem::path& path, double scale) {
  const std::string file = path.string(), ext = lower_extension(path);
  check_input_file(path);
  if (!(scale > 0) || !std::isfinite(scale))
    throw DataError(file, "", "the scale must be a finite number > 0");
  check_mesh_header(path, ext);
  BoneMesh m;
  if (ext == ".vtp") {
    m = read_vtp(path);
  } else if (ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl") {
    m = read_openmesh(path);
  } else {
    throw DataError(file, "",
                    "unknown bone mesh format \"" + ext + "\" (known: .obj .off .ply .stl .vtp)");
  }
  m.name = path.filename().string();
  if (m.triangles.empty()) throw DataError(file, "", "the mesh has no triangles");
  for (Point& p : m.vertices) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw DataError(file, "", "the mesh has a vertex that is not a finite point");
    p *= scale;
  }
  check_manifold(m, file);
  return m;
}

// ---- the AABB tree ----

namespace {
using namespace detail::aabb;
using K = detail::aabb::Kernel;
}  // namespace

struct BoneSet::Impl {
  std::vector<BoneMesh> meshes;
  Triangles triangles;
  std::vector<std::pair<int, int>> owner;  // (mesh, triangle) of each tree triangle
  Tree tree;

  std::pair<int, int> who(Triangles::const_iterator it) const {
    return owner[static_cast<std::size_t>(it - triangles.begin())];
  }
};

BoneSet::BoneSet() : impl_(std::make_unique<Impl>()) {}
BoneSet::BoneSet(std::vector<BoneMesh> meshes) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.meshes = std::move(meshes);
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    const BoneMesh& m = s.meshes[i];
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const auto& tri = m.triangles[t];
      s.triangles.emplace_back(cgal(m.vertices[tri[0]]), cgal(m.vertices[tri[1]]),
                               cgal(m.vertices[tri[2]]));
      s.owner.emplace_back(static_cast<int>(i), static_cast<int>(t));
    }
  }
  if (!s.triangles.empty()) {
    s.tree.insert(s.triangles.cbegin(), s.triangles.cend());
    s.tree.build();
    s.tree.accelerate_distance_queries();
  }
}
BoneSet::BoneSet(BoneSet&&) noexcept = default;
BoneSet& BoneSet::operator=(BoneSet&&) noexcept = default;
BoneSet::~BoneSet() = default;

bool BoneSet::empty() const {
  return impl_->triangles.empty();
}
const std::vector<BoneMesh>& BoneSet::meshes() const {
  return impl_->meshes;
}

SurfacePoint BoneSet::closest(const Point& p) const {
  if (empty()) throw Error("bone set: no triangles to find a closest point on");
  const auto [q, id] = impl_->tree.closest_point_and_primitive(cgal(p));
  SurfacePoint s;
  s.point = ours(q);
  s.distance = glm::length(s.point - p);
  std::tie(s.mesh, s.triangle) = impl_->who(id);
  return s;
}

std::optional<SurfacePoint> BoneSet::intersect(const Ray& ray) const {
  if (empty()) return std::nullopt;
  const K::Ray_3 r(cgal(ray.origin),
                   K::Vector_3(ray.direction.x, ray.direction.y, ray.direction.z));
  const auto hit = impl_->tree.first_intersection(r);
  if (!hit) return std::nullopt;
  SurfacePoint s;
  if (const K::Point_3* p = boost::get<K::Point_3>(&hit->first)) {
    s.point = ours(*p);
  } else if (const K::Segment_3* seg = boost::get<K::Segment_3>(&hit->first)) {
    // The ray runs in the triangle's plane: it first meets the segment's nearer end.
    const Point a = ours(seg->source()), b = ours(seg->target());
    s.point =
        glm::dot(a - ray.origin, ray.direction) <= glm::dot(b - ray.origin, ray.direction) ? a : b;
  } else {
    return std::nullopt;
  }
  s.distance = glm::dot(s.point - ray.origin, ray.direction);
  std::tie(s.mesh, s.triangle) = impl_->who(hit->second);
  return s;
}

Vector BoneSet::normal(const SurfacePoint& s) const {
  const BoneMesh& m = impl_->meshes.at(static_cast<std::size_t>(s.mesh));
  const auto& t = m.triangles.at(static_cast<std::size_t>(s.triangle));
  return glm::normalize(
      glm::cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
}

}  // namespace bsolid::io
