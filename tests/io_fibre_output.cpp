// fibre_output.hpp: traced fibres written as .vtp polylines (read back with VTK's reader and
// compared with the fibres themselves) and as .obj polylines (parsed back), and the usual
// guarantees: unknown extensions refused, no partial output.
#include <bsolid/architecture.hpp>
#include <bsolid/io/fibre_output.hpp>

#include <gtest/gtest.h>

#include "test_folder.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>
#include "text_field.hpp"

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace bsolid;

namespace {

constexpr double kDeg = 180 / std::numbers::pi;

fs::path folder() {
  return test::fresh_folder("io_fibre_output");
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

// Two sheared blocks of curved fibres (degree 2 in w), as two regions.
BSplineSolid block(double shift, double bend) {
  std::array<KnotVector, 3> kv{clamped_uniform_knots(2, 1), clamped_uniform_knots(2, 1),
                               clamped_uniform_knots(3, 2)};
  std::vector<Point> q;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i)
        q.push_back(Point(shift + 3.0 * i + 10.0 * k + (k == 1 ? bend : 0.0), 8.0 * j, 20.0 * k));
  return BSplineSolid(kv, q);
}

struct Fixture {
  BSplineSolid a = block(0, 4), b = block(40, -3);
  MuscleFibres m;
  io::FibreOutputOptions o;
  Fixture() {
    FibreSampling s;
    s.count = 37;
    s.samples = 9;
    m = sample_muscle_fibres({&a, &b}, s);
    o.units = "mm";
    o.name = "blocks";
    o.source = "io_fibre_output test";
    o.region_names = {"left", "right side"};
    o.seeds = "sobol";
  }
};

}  // namespace

TEST(FibreOutput, PolylinesReadBackWithVtk) {
  const Fixture fx;
  const fs::path dir = folder(), path = dir / "fibres.vtp";
  io::write_fibre_outputs({path}, fx.m, fx.o);
  EXPECT_EQ(listing(dir), std::vector<std::string>{"fibres.vtp"});
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* p = reader->GetOutput();
  ASSERT_EQ(p->GetNumberOfLines(), 37);
  EXPECT_EQ(p->GetNumberOfPolys(), 0);
  vtkCellData* cd = p->GetCellData();
  vtkDataArray *length = cd->GetArray("Length"), *pen = cd->GetArray("PennationAngle"),
               *att = cd->GetArray("AttachmentAngle"), *region = cd->GetArray("Region"),
               *seed = cd->GetArray("Seed");
  ASSERT_TRUE(length && pen && att && region && seed);
  EXPECT_EQ(pen->GetNumberOfComponents(), 2);
  EXPECT_EQ(seed->GetNumberOfComponents(), 2);
  vtkDataArray* material = p->GetPointData()->GetArray("MaterialCoordinates");
  ASSERT_NE(material, nullptr);
  vtkNew<vtkIdList> ids;
  vtkIdType cell = 0;
  for (std::size_t r = 0; r < 2; ++r)
    for (std::size_t i = 0; i < fx.m.regions[r].fibres.size(); ++i, ++cell) {
      const TracedFibre& f = fx.m.regions[r].fibres[i];
      const FibreMeasures& me = fx.m.regions[r].measures[i];
      // Float64 in binary XML: bit for bit.
      EXPECT_EQ(length->GetTuple1(cell), f.length);
      EXPECT_EQ(pen->GetComponent(cell, 0), me.pennation_start * kDeg);
      EXPECT_EQ(pen->GetComponent(cell, 1), me.pennation_end * kDeg);
      EXPECT_EQ(att->GetComponent(cell, 1), me.attachment_end * kDeg);
      EXPECT_EQ(region->GetTuple1(cell), static_cast<double>(r));
      EXPECT_EQ(seed->GetComponent(cell, 0), f.u);
      EXPECT_EQ(seed->GetComponent(cell, 1), f.v);
      p->GetCellPoints(cell, ids);
      ASSERT_EQ(ids->GetNumberOfIds(), 9);
      for (vtkIdType k = 0; k < 9; ++k) {
        double x[3];
        p->GetPoint(ids->GetId(k), x);
        for (int c = 0; c < 3; ++c) EXPECT_EQ(x[c], f.points[k][c]);
        EXPECT_EQ(material->GetComponent(ids->GetId(k), 2), f.w[k]);
      }
    }
  const auto names = text_field(p, "RegionNames");
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names[1], "right side");
  vtkDataArray* axis = p->GetFieldData()->GetArray("LineOfAction");
  ASSERT_NE(axis, nullptr);
  EXPECT_EQ(axis->GetComponent(0, 2), fx.m.line_of_action.z);
}

TEST(FibreOutput, ObjPolylinesByRegion) {
  const Fixture fx;
  const fs::path dir = folder(), path = dir / "fibres.obj";
  io::write_fibre_outputs({path}, fx.m, fx.o);
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> groups;
  std::size_t vertices = 0, lines = 0;
  bool consecutive = true;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) ++vertices;
    if (line.rfind("g ", 0) == 0) groups.push_back(line.substr(2));
    if (line.rfind("l ", 0) == 0) {
      // Each line joins the 9 vertices just written, in order.
      std::istringstream s(line.substr(2));
      std::size_t id, expect = vertices - 8, n = 0;
      while (s >> id) consecutive = consecutive && id == expect++, ++n;
      consecutive = consecutive && n == 9;
      ++lines;
    }
  }
  EXPECT_EQ(lines, 37u);
  EXPECT_EQ(vertices, 37u * 9);
  EXPECT_TRUE(consecutive);
  EXPECT_EQ(groups, (std::vector<std::string>{"left", "right_side"}));  // one name, no spaces
}

// The table of fibre formats is what the check knows: its extensions, and the refusal naming them.
TEST(FibreOutput, TheTableOfFormatsIsWhatTheCheckKnows) {
  EXPECT_EQ(io::fibre_output_extensions(),
            (std::vector<std::string>{".vtp", ".obj", ".bezier.vtu"}));
  const fs::path dir = folder();
  EXPECT_NO_THROW(
      io::check_fibre_output_paths({dir / "a.VTP", dir / "a.obj", dir / "A.Bezier.vtu"}));
  for (const char* bad : {"a.vtu", "a.bezier.vtp", "a"}) {
    try {
      io::check_fibre_output_paths({bad});
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), std::string(bad) + ": unknown fibre output extension \"" +
                                           fs::path(bad).extension().string() +
                                           "\" (use .vtp, .obj or .bezier.vtu)");
    }
  }
}

TEST(FibreOutput, RefusalsLeaveNothing) {
  const Fixture fx;
  const fs::path dir = folder();
  EXPECT_THROW(io::write_fibre_outputs({dir / "ok.vtp", dir / "fibres.vtu"}, fx.m, fx.o), Error);
  EXPECT_THROW(io::write_fibre_outputs({dir / "no" / "such.vtp"}, fx.m, fx.o), Error);
  // The target's name fits but its temporary's cannot: the writers' own open fails.
  const std::string stem(250, 'f');
  for (const char* ext : {".vtp", ".obj"}) {
    try {
      io::write_fibre_outputs({dir / "first.vtp", dir / (stem + ext)}, fx.m, fx.o);
      ADD_FAILURE() << ext;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(stem), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(listing(dir).empty());
}
