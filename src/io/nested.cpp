// Nested files (io/nested.hpp, docs/formats/nested.md): reading models to embed, the nested file
// itself, and writing a model re-evaluated in a changed envelope.
#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/bone_mesh.hpp>
#include <bsolid/io/limits.hpp>
#include <bsolid/io/nested.hpp>
#include <bsolid/io/outputs.hpp>

#include "io/json_util.hpp"
#include "io/obj_check.hpp"
#include "io/path_util.hpp"
#include "io/plugins.hpp"
#include "io/vtk_util.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace bsolid::io {

namespace {

using detail::json;
using detail::Node;

const char* kind_name(EmbeddedKind k) {
  return k == EmbeddedKind::Solid ? "solid" : k == EmbeddedKind::Mesh ? "mesh" : "fibres";
}

EmbeddedModel read_vtp(const std::filesystem::path& path) {
  const std::string file = path.string();
  check_input_file(path);
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  // Quietly: VTK's own report of a broken file came before the tool's message (the CLI fuzzer).
  const bool failed = detail::update_quietly(reader);
  vtkPolyData* poly = reader->GetOutput();
  if (failed || !poly || reader->GetErrorCode() != 0 || poly->GetNumberOfPoints() == 0)
    throw DataError(file, "", "cannot read it as VTK XML PolyData with points");
  detail::check_cell_ids(poly, file);
  EmbeddedModel m;
  if (poly->GetPoints()->GetDataType() == VTK_FLOAT) m.precision = 1;  // marks: single precision
  m.source = path.filename().string();
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double x[3];
    poly->GetPoint(i, x);
    m.points.push_back(Point(x[0], x[1], x[2]));
  }
  const vtkIdType* ids = nullptr;
  vtkIdType n = 0;
  if (poly->GetNumberOfLines() > 0) {
    m.kind = EmbeddedKind::Fibres;
    vtkCellArray* lines = poly->GetLines();
    for (lines->InitTraversal(); lines->GetNextCell(n, ids);)
      m.polylines.emplace_back(ids, ids + n);
  } else if (poly->GetNumberOfPolys() > 0) {
    m.kind = EmbeddedKind::Mesh;
    vtkCellArray* polys = poly->GetPolys();
    for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
      for (vtkIdType k = 2; k < n; ++k)  // fan
        m.triangles.push_back(
            {static_cast<int>(ids[0]), static_cast<int>(ids[k - 1]), static_cast<int>(ids[k])});
  } else {
    throw DataError(file, "", "no polylines and no polygons to embed");
  }
  return m;
}

// An .obj of "l" lines only: fibres (bsfibres' .obj output).
bool obj_has_lines_only(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  bool lines = false;
  while (std::getline(in, line)) {
    if (line.rfind("f ", 0) == 0) return false;
    lines = lines || line.rfind("l ", 0) == 0;
  }
  return lines;
}

EmbeddedModel read_obj_lines(const std::filesystem::path& path) {
  // Every line well formed first (a garbage line or token was skipped without a word).
  detail::check_obj_lines(path);
  std::ifstream in(path);
  EmbeddedModel m;
  m.kind = EmbeddedKind::Fibres;
  m.source = path.filename().string();
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream ss(line);
    std::string key;
    ss >> key;
    if (key == "v") {
      Point p;
      ss >> p.x >> p.y >> p.z;
      m.points.push_back(p);
    } else if (key == "l") {
      std::vector<int> ids;
      for (std::string t; ss >> t && t[0] != '#';) {
        const std::string index = t.substr(0, t.find('/'));
        const long long i = index.size() > 18 ? -1 : std::stoll(index);
        if (i < 1 || i > static_cast<long long>(m.points.size()))
          throw DataError(
              path.string(), "",
              "line " + std::to_string(number) + ": vertex " + index + " does not exist (yet)");
        ids.push_back(static_cast<int>(i - 1));
      }
      m.polylines.push_back(std::move(ids));
    }
  }
  return m;
}

json point_array(const std::vector<Point>& pts) {
  json a = json::array();
  for (const Point& p : pts) a.push_back({p.x, p.y, p.z});
  return a;
}

json point_array(const std::vector<MaterialCoords>& material) {
  json a = json::array();
  for (const MaterialCoords& m : material) a.push_back({m.u, m.v, m.w});
  return a;
}

vtkSmartPointer<vtkPoints> vtk_points(const std::vector<Point>& x) {
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  for (const Point& p : x) pts->InsertNextPoint(p.x, p.y, p.z);
  return pts;
}

void write_poly_vtp(const std::filesystem::path& path, const NestedFile& f,
                    const std::vector<Point>& x) {
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(vtk_points(x));
  vtkNew<vtkCellArray> cells;
  if (f.inner.kind == EmbeddedKind::Mesh) {
    for (const auto& t : f.inner.triangles) {
      const vtkIdType ids[3] = {t[0], t[1], t[2]};
      cells->InsertNextCell(3, ids);
    }
    poly->SetPolys(cells);
  } else {
    for (const auto& l : f.inner.polylines) {
      std::vector<vtkIdType> ids(l.begin(), l.end());
      cells->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    }
    poly->SetLines(cells);
  }
  vtkNew<vtkDoubleArray> mc;
  mc->SetName("MaterialCoordinates");
  mc->SetNumberOfComponents(3);
  for (const MaterialCoords& m : f.embedding.material) mc->InsertNextTuple3(m.u, m.v, m.w);
  poly->GetPointData()->AddArray(mc);
  vtkNew<detail::XmlWriter<vtkXMLPolyDataWriter>> w;
  // In memory first, then to the file: a failed file write is then ours to report.
  const std::string* text = detail::write_xml_to_memory(w.Get(), poly);
  if (!text) throw Error(path.string() + ": cannot write the deformed model");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text->data(), static_cast<std::streamsize>(text->size()));
  out.close();
  if (!out) throw Error(path.string() + ": cannot write the deformed model (disk full?)");
}

void write_poly_obj(const std::filesystem::path& path, const NestedFile& f,
                    const std::vector<Point>& x) {
  std::ofstream out(path);
  out.precision(17);
  out << "# deformed " << kind_name(f.inner.kind) << " " << f.inner.source << " (bsdeform)\n";
  for (const Point& p : x) out << "v " << p.x << " " << p.y << " " << p.z << "\n";
  for (const auto& t : f.inner.triangles)
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  for (const auto& l : f.inner.polylines) {
    out << "l";
    for (int i : l) out << " " << i + 1;
    out << "\n";
  }
  if (!out.flush()) throw Error(path.string() + ": cannot write the deformed model");
}

// Fibre files are read here, not by read_bone_mesh (which checks its vertices): a NaN point would
// be "embedded" with an infinite residual and written to the nested file as null.
EmbeddedModel finite_points(EmbeddedModel m, const std::filesystem::path& path) {
  for (std::size_t i = 0; i < m.points.size(); ++i)
    if (!std::isfinite(m.points[i].x) || !std::isfinite(m.points[i].y) ||
        !std::isfinite(m.points[i].z))
      throw DataError(path.string(), "", "point " + std::to_string(i) + " is not a finite point");
  return m;
}

}  // namespace

namespace {
// Two float ulps (2^-23 relative each) at the largest coordinate magnitude of `m`.
EmbeddedModel single_precision(EmbeddedModel m) {
  double largest = 0;
  for (const Point& p : m.points)
    largest = std::max({largest, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  m.precision = 2 * std::ldexp(largest, -23);
  return m;
}
}  // namespace

EmbeddedModel read_embeddable(const std::filesystem::path& path) {
  const std::string ext = detail::lower_extension(path);
  check_input_file(path);
  if (ext == ".json") {
    EmbeddedModel m;
    m.kind = EmbeddedKind::Solid;
    m.solids = read_solids(path);
    m.source = path.filename().string();
    for (const auto& r : m.solids.regions)
      m.points.insert(m.points.end(), r.solid.control_points().begin(),
                      r.solid.control_points().end());
    return m;
  }
  if (ext == ".vtp") {
    EmbeddedModel m = finite_points(read_vtp(path), path);
    return m.precision > 0 ? single_precision(std::move(m)) : m;
  }
  if (ext == ".obj" && obj_has_lines_only(path))
    return single_precision(finite_points(read_obj_lines(path), path));
  if (ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl") {
    BoneMesh mesh = read_bone_mesh(path);
    EmbeddedModel m;
    m.kind = EmbeddedKind::Mesh;
    m.points = std::move(mesh.vertices);
    m.triangles = std::move(mesh.triangles);
    m.source = path.filename().string();
    return single_precision(std::move(m));
  }
  throw DataError(
      path.string(), "",
      "unknown model extension \"" + ext +
          "\" (embeddable: .json solid, .obj .off .ply .stl .vtp mesh, .vtp .obj fibres)");
}

void write_nested(const std::filesystem::path& path, const NestedFile& f) {
  json j;
  j["format"] = "bsolid-nested";
  j["version"] = 1;
  j["units"] = f.units;
  j["kind"] = kind_name(f.inner.kind);
  j["inner_source"] = f.inner.source;
  j["outer_source"] = f.outer_source;
  j["outer"] = {
      {"degree", f.outer_degree}, {"control", f.outer_control}, {"periodic", f.outer_periodic}};
  if (f.inner.kind == EmbeddedKind::Solid)
    j["inner"] = json::parse(solids_file_text(f.inner.solids));
  j["points"] = point_array(f.inner.points);
  j["material_coordinates"] = point_array(f.embedding.material);
  j["residuals"] = f.embedding.residual;
  j["outside"] = f.embedding.outside;
  j["tolerance"] = f.embedding.tolerance;
  if (f.inner.kind == EmbeddedKind::Mesh) {
    json t = json::array();
    for (const auto& tri : f.inner.triangles) t.push_back(tri);
    j["triangles"] = t;
  }
  if (f.inner.kind == EmbeddedKind::Fibres) j["polylines"] = f.inner.polylines;
  const std::string text = j.dump(1) + "\n";
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    out << text;
    if (!out.flush()) throw Error(path.string() + ": cannot write the nested file");
  });
}

NestedFile read_nested(const std::filesystem::path& path) {
  const std::string file = path.string();
  const json doc = detail::parse_json_file(path);
  const Node root{doc, file, ""};
  if (!root.value.is_object()) root.fail("expected a JSON object");
  if (root["format"].string() != "bsolid-nested")
    root["format"].fail("expected \"bsolid-nested\" (this is not a nested file)");
  if (root["version"].integer() != 1)
    root["version"].fail("unsupported version (this build reads 1)");
  NestedFile f;
  if (root.has("units")) f.units = root["units"].string();
  if (root.has("outer_source")) f.outer_source = root["outer_source"].string();
  if (root.has("inner_source")) f.inner.source = root["inner_source"].string();
  const std::string kind = root["kind"].string();
  if (kind == "solid")
    f.inner.kind = EmbeddedKind::Solid;
  else if (kind == "mesh")
    f.inner.kind = EmbeddedKind::Mesh;
  else if (kind == "fibres")
    f.inner.kind = EmbeddedKind::Fibres;
  else
    root["kind"].fail("expected \"solid\", \"mesh\" or \"fibres\", got \"" + kind + "\"");
  const Node outer = root["outer"];
  f.outer_degree = outer["degree"].fixed<3>([](Node n) { return n.integer(); });
  f.outer_control = outer["control"].fixed<3>([](Node n) { return n.integer(); });
  f.outer_periodic = outer["periodic"].fixed<3>([](Node n) { return n.boolean(); });
  f.inner.points = root["points"].points(1);
  for (const Point& m : root["material_coordinates"].points(1))
    f.embedding.material.emplace_back(m);  // three numbers each, read as a point
  const std::size_t n = f.inner.points.size();
  if (f.embedding.material.size() != n)
    root["material_coordinates"].fail("expected " + std::to_string(n) +
                                      " entries, one per point, got " +
                                      std::to_string(f.embedding.material.size()));
  // Material coordinates are parameters of the envelope: outside [0, 1] they would be evaluated
  // off its knot vectors (bsembed writes them inside; a hand-edited file may not).
  for (std::size_t i = 0; i < n; ++i) {
    const MaterialCoords& m = f.embedding.material[i];
    for (int d = 0; d < 3; ++d)
      if (!(m[d] >= 0.0 && m[d] <= 1.0))
        root["material_coordinates"][i][static_cast<std::size_t>(d)].fail(
            "a material coordinate must lie in [0, 1]");
  }
  f.embedding.residual.assign(n, 0.0);
  if (root.has("residuals")) {
    // Optional, but one per point when given, as every per-point array is.
    const Node r = root["residuals"];
    if (r.array().size() != n)
      r.fail("expected " + std::to_string(n) + " entries, one per point, got " +
             std::to_string(r.size()));
    for (std::size_t i = 0; i < n; ++i) f.embedding.residual[i] = r[i].number();
  }
  if (root.has("outside")) {
    const Node o = root["outside"];
    o.array();
    for (std::size_t i = 0; i < o.size(); ++i) {
      const int k = o[i].integer();
      if (k < 0 || static_cast<std::size_t>(k) >= n) o[i].fail("not a point index");
      f.embedding.outside.push_back(static_cast<std::size_t>(k));
    }
  }
  if (root.has("tolerance")) f.embedding.tolerance = root["tolerance"].number();
  const auto index = [&](const Node& v) {
    const int k = v.integer();
    if (k < 0 || static_cast<std::size_t>(k) >= n)
      v.fail("point index " + std::to_string(k) + " out of range (" + std::to_string(n) +
             " points)");
    return k;
  };
  if (f.inner.kind == EmbeddedKind::Solid) {
    f.inner.solids = detail::read_solids_node(root["inner"]);
    std::size_t total = 0;
    for (const auto& r : f.inner.solids.regions) total += r.solid.control_points().size();
    if (total != n)
      root["points"].fail("expected " + std::to_string(total) +
                          " points, the inner solid's control points, got " + std::to_string(n));
  } else if (f.inner.kind == EmbeddedKind::Mesh) {
    const Node t = root["triangles"];
    t.array(1);
    for (std::size_t i = 0; i < t.size(); ++i) f.inner.triangles.push_back(t[i].fixed<3>(index));
  } else {
    const Node l = root["polylines"];
    l.array(1);
    for (std::size_t i = 0; i < l.size(); ++i) {
      l[i].array(2);
      std::vector<int> ids;
      for (std::size_t k = 0; k < l[i].size(); ++k) ids.push_back(index(l[i][k]));
      f.inner.polylines.push_back(std::move(ids));
    }
  }
  return f;
}

void check_outer(const NestedFile& f, const BSplineSolid& outer, const std::string& file) {
  for (int d = 0; d < 3; ++d)
    if (outer.degree(d) != f.outer_degree[d] || outer.distinct(d) != f.outer_control[d] ||
        outer.closed(d) != f.outer_periodic[d])
      throw DataError(file, "",
                      "the envelope's lattice differs from the one the model was embedded in (" +
                          std::string(d == 0   ? "u"
                                      : d == 1 ? "v"
                                               : "w") +
                          ": degree, control point count or periodicity); embed it again");
}

std::vector<std::string> deformed_extensions(EmbeddedKind kind) {
  if (kind == EmbeddedKind::Solid) return output_extensions();
  return {".obj", ".vtp"};
}

void write_deformed(const std::vector<std::filesystem::path>& paths, const NestedFile& f,
                    const BSplineSolid& outer) {
  const auto allowed = deformed_extensions(f.inner.kind);
  for (const auto& p : paths) {
    const std::string e = detail::lower_extension(p);
    if (std::find(allowed.begin(), allowed.end(), e) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : " ") + a;
      throw OptionError(
          p.string(), "",  // the output chosen does not apply to this model
          std::string("the deformed ") + kind_name(f.inner.kind) + " can be written as " + list);
    }
    check_writable(p);
  }
  const std::vector<Point> x = deform_points(outer, f.embedding.material);
  if (f.inner.kind == EmbeddedKind::Solid) {
    Regions regions;
    std::size_t at = 0;
    for (const auto& r : f.inner.solids.regions) {
      const std::size_t n = r.solid.control_points().size();
      std::vector<Point> q(x.begin() + static_cast<std::ptrdiff_t>(at),
                           x.begin() + static_cast<std::ptrdiff_t>(at + n));
      at += n;
      regions.push_back({r.name, BSplineSolid(r.solid.knot_vectors(), std::move(q))});
    }
    OutputOptions o;
    o.units = f.units;
    o.name = f.inner.solids.name;
    o.source = f.inner.source + " deformed by bsdeform";
    write_outputs(paths, regions, o);
    return;
  }
  write_all_atomically(paths, [&](std::size_t i, const std::filesystem::path& tmp) {
    if (detail::lower_extension(paths[i]) == ".vtp")
      write_poly_vtp(tmp, f, x);
    else
      write_poly_obj(tmp, f, x);
  });
}

}  // namespace bsolid::io
