// The exact outputs .bezier.vtu (outputs.hpp, fibre_output.hpp): read back with VTK's XML reader
// and every cell evaluated by VTK's own Bezier cells (vtkBezierHexahedron, vtkBezierCurve) at
// random parametric points, against the B-spline solid at the material point the cell's box maps
// them to.
//
// Tolerance 1e-10 of the model size: both sides are convex combinations of the control points
// (Bernstein and B-spline bases are non-negative and sum to one), so they agree to ~1e-15 of the
// size in exact arithmetic of the extraction; VTK's Bernstein evaluation (binomials times powers)
// loses a few digits more at degree 3. A wrong point order or degree is an O(1) error.
#include <bsolid/architecture.hpp>
#include <bsolid/fit.hpp>
#include <bsolid/io/fibre_output.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/measures.hpp>

#include <gtest/gtest.h>

#include <vtkBezierCurve.h>
#include <vtkBezierHexahedron.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include "test_folder.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using namespace bsolid;

namespace {

fs::path folder() {
  return test::fresh_folder("io_bezier_output");
}

// A bent elliptic tube: degrees (1, 2, 3), v closed, through the whole fitting pipeline.
struct BentTube {
  Axes3 closed() const { return {false, true, false}; }
  Point operator()(double u, double v, double w) const {
    const double t = 2 * std::numbers::pi * v, bend = 0.8 * w;
    const double r = 3 * u * std::cos(t), y = 2 * u * std::sin(t);
    return {(20 + r) * std::cos(bend) - 20, y, (20 + r) * std::sin(bend)};
  }
};

// Degrees (3, 1, 2), u closed, uneven knots with a double knot in w: a thick ring that widens and
// slants as it rises (fold-free).
BSplineSolid wobbly() {
  std::vector<double> b{0, 0.15, 0.4, 0.55, 0.8};
  std::array<KnotVector, 3> kv{periodic_knots(b, 1.0, 3), clamped_uniform_knots(3, 1),
                               clamped_knots({0, 0, 0, 0.3, 0.3, 0.7, 1, 1, 1}, 2)};
  std::vector<Point> q;
  for (int k = 0; k < kv[2].size(); ++k)
    for (int j = 0; j < kv[1].size(); ++j)
      for (int i = 0; i < kv[0].size(); ++i) {
        const double t = 2 * std::numbers::pi * (i % 5) / 5;
        const double rho = 4 + 2 * j + 0.2 * k;  // u around, v outwards, w along
        q.push_back(Point(30 + rho * std::cos(t), rho * std::sin(t) + 0.3 * k * j, 6.0 * k));
      }
  return BSplineSolid(kv, q);
}

// The distinct knots of direction d's domain: the ends of its non-empty spans.
std::vector<double> breaks(const BSplineSolid& s, int d) {
  std::vector<double> out;
  const KnotVector& kv = s.knots(d);
  for (int i = kv.degree; i <= kv.size(); ++i)
    if (out.empty() || kv.knots[i] > out.back()) out.push_back(kv.knots[i]);
  return out;
}

vtkSmartPointer<vtkUnstructuredGrid> read(const fs::path& p) {
  vtkNew<vtkXMLUnstructuredGridReader> r;
  r->SetFileName(p.c_str());
  r->Update();
  return r->GetOutput();
}

std::string head(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string s(400, '\0');
  in.read(s.data(), 400);
  return s.substr(0, static_cast<std::size_t>(in.gcount()));
}

}  // namespace

TEST(BezierOutput, ExtensionPicksTheKind) {
  EXPECT_EQ(io::output_kind("a.vtu"), ".vtu");
  EXPECT_EQ(io::output_kind("soleus.v2.vtu"), ".vtu");
  EXPECT_EQ(io::output_kind("a.bezier.vtu"), ".bezier.vtu");
  EXPECT_EQ(io::output_kind("dir.bezier/A.Bezier.VTU"), ".bezier.vtu");
  // Only an unstructured grid holds Bezier cells: any other ".bezier.*" is refused, not taken as
  // the plain format.
  EXPECT_THROW(io::output_kind("a.bezier.vtp"), Error);
  EXPECT_THROW(io::output_kind("a.bezier.json"), Error);
}

TEST(BezierOutput, VtkEvaluatesEveryCellAsTheSolid) {
  const fs::path dir = folder();
  const BSplineSolid tube = fit_solid(BentTube{}, SolidShape{{2, 8, 6}, {1, 2, 3}});
  const BSplineSolid other = wobbly();
  // The tube's mirror image: left-handed, which the writer orients by running r against u.
  std::vector<Point> q = tube.control_points();
  for (auto& x : q) x.y = -x.y;
  const BSplineSolid mirrored(tube.knot_vectors(), q);
  const io::Regions regions{{"tube", tube}, {"wobbly", other}, {"mirrored", mirrored}};
  const fs::path out = dir / "muscle.bezier.vtu";
  io::write_outputs({out}, regions);
  // Declared XML version 2.2 (the higher-order hexahedron numbering of VTK 9), Float64 points.
  EXPECT_NE(head(out).find("version=\"2.2\""), std::string::npos) << head(out);
  const auto grid = read(out);
  ASSERT_TRUE(grid);
  EXPECT_EQ(grid->GetPoints()->GetDataType(), VTK_DOUBLE);
  vtkDataArray* degrees = grid->GetCellData()->GetHigherOrderDegrees();
  ASSERT_NE(degrees, nullptr);  // the attribute, not just an array of that name
  EXPECT_STREQ(degrees->GetName(), "HigherOrderDegrees");
  vtkDataArray* region = grid->GetCellData()->GetArray("Region");
  vtkDataArray* material = grid->GetPointData()->GetArray("MaterialCoordinates");
  ASSERT_NE(region, nullptr);
  ASSERT_NE(material, nullptr);

  // Cells are the boxes of region 0, then region 1, u fastest; points are shared between boxes.
  vtkIdType expected_cells = 0, expected_points = 0;
  for (const auto& r : regions) {
    vtkIdType cells = 1, points = 1;
    for (int d = 0; d < 3; ++d) {
      const vtkIdType spans = static_cast<vtkIdType>(breaks(r.solid, d).size()) - 1;
      cells *= spans;
      points *= spans * r.solid.degree(d) + 1;
    }
    expected_cells += cells, expected_points += points;
  }
  ASSERT_EQ(grid->GetNumberOfCells(), expected_cells);
  EXPECT_EQ(grid->GetNumberOfPoints(), expected_points);

  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> unit(0, 1);
  vtkNew<vtkBezierHexahedron> hex;
  vtkNew<vtkGenericCell> generic;
  vtkIdType c = 0;
  double worst = 0, worst_generic = 0, worst_material = 0;
  int negative = 0;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const BSplineSolid& s = regions[r].solid;
    const double size = s.model_size();
    const std::vector<double> bu = breaks(s, 0), bv = breaks(s, 1), bw = breaks(s, 2);
    const bool left = volume(s) < 0;
    for (std::size_t ew = 0; ew + 1 < bw.size(); ++ew)
      for (std::size_t ev = 0; ev + 1 < bv.size(); ++ev)
        for (std::size_t eu = 0; eu + 1 < bu.size(); ++eu, ++c) {
          ASSERT_EQ(grid->GetCellType(c), VTK_BEZIER_HEXAHEDRON);
          EXPECT_EQ(region->GetTuple1(c), static_cast<double>(r));
          for (int d = 0; d < 3; ++d) EXPECT_EQ(degrees->GetComponent(c, d), s.degree(d));
          // VTK's cell built by hand, its order from the cell data as a reader's consumer does.
          vtkNew<vtkIdList> ids;
          grid->GetCellPoints(c, ids);
          const vtkIdType n = ids->GetNumberOfIds();
          ASSERT_EQ(n, (s.degree(0) + 1) * (s.degree(1) + 1) * (s.degree(2) + 1));
          hex->Points->SetNumberOfPoints(n);
          hex->PointIds->SetNumberOfIds(n);
          for (vtkIdType i = 0; i < n; ++i) {
            hex->Points->SetPoint(i, grid->GetPoint(ids->GetId(i)));
            hex->PointIds->SetId(i, i);
          }
          hex->SetOrderFromCellData(grid->GetCellData(), n, c);
          grid->GetCell(c, generic);  // the path a filter (and ParaView) takes
          std::vector<double> weights(n), gweights(n);
          for (int trial = 0; trial < 6; ++trial) {
            const double pc[3] = {unit(rng), unit(rng), unit(rng)};
            const double u = bu[eu] + (left ? 1 - pc[0] : pc[0]) * (bu[eu + 1] - bu[eu]);
            const double v = bv[ev] + pc[1] * (bv[ev + 1] - bv[ev]);
            const double w = bw[ew] + pc[2] * (bw[ew + 1] - bw[ew]);
            const Point ref = s.evaluate(u, v, w);
            int sub = 0;
            double x[3], g[3];
            hex->EvaluateLocation(sub, pc, x, weights.data());
            generic->EvaluateLocation(sub, pc, g, gweights.data());
            worst = std::max(worst, glm::length(Point(x[0], x[1], x[2]) - ref) / size);
            worst_generic =
                std::max(worst_generic, glm::length(Point(g[0], g[1], g[2]) - ref) / size);
            // MaterialCoordinates interpolate to (u, v, w) exactly (linear precision).
            Point m(0.0);
            for (vtkIdType i = 0; i < n; ++i) {
              const double* t = material->GetTuple3(ids->GetId(i));
              m += weights[i] * Point(t[0], t[1], t[2]);
            }
            worst_material = std::max(worst_material, glm::length(m - Point(u, v, w)));
            // Every cell positive: det of VTK's dx/d(r, s, t) by central differences.
            Point dx[3];
            for (int d = 0; d < 3; ++d) {
              double lo[3] = {pc[0], pc[1], pc[2]}, hi[3] = {pc[0], pc[1], pc[2]}, xl[3], xh[3];
              lo[d] -= 1e-6, hi[d] += 1e-6;
              hex->EvaluateLocation(sub, lo, xl, weights.data());
              hex->EvaluateLocation(sub, hi, xh, weights.data());
              dx[d] = Point(xh[0] - xl[0], xh[1] - xl[1], xh[2] - xl[2]);
            }
            if (glm::dot(dx[0], glm::cross(dx[1], dx[2])) <= 0) ++negative;
          }
        }
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_LT(worst_generic, 1e-10);
  EXPECT_LT(worst_material, 1e-12);  // parameters of size 1
  EXPECT_EQ(negative, 0);
  std::printf("max |VTK - solid| / size: %.3g by hand, %.3g through GetCell; material %.3g\n",
              worst, worst_generic, worst_material);
}

TEST(BezierOutput, VtkEvaluatesEveryFibreAsTheSolid) {
  const fs::path dir = folder();
  const BSplineSolid tube = fit_solid(BentTube{}, SolidShape{{2, 8, 6}, {1, 2, 3}});
  const BSplineSolid other = wobbly();
  FibreSampling fs_;
  fs_.count = 40;
  const MuscleFibres m = sample_muscle_fibres({&tube, &other}, fs_);
  const fs::path out = dir / "fibres.bezier.vtu";
  io::FibreOutputOptions o;
  o.region_names = {"tube", "wobbly"};
  io::write_fibre_outputs({out}, m, o);
  // (VTK declares version 2.2 only for files with higher-order hexahedra, whose numbering changed
  // in 2.2; a curve's never did.)
  const auto grid = read(out);
  ASSERT_TRUE(grid);
  vtkDataArray* fibre = grid->GetCellData()->GetArray("Fibre");
  vtkDataArray* region = grid->GetCellData()->GetArray("Region");
  vtkDataArray* seed = grid->GetCellData()->GetArray("Seed");
  ASSERT_TRUE(fibre && region && seed);
  const BSplineSolid* solids[2] = {&tube, &other};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  vtkNew<vtkBezierCurve> curve;
  vtkIdType c = 0;
  int f_index = 0;
  double worst = 0;
  for (std::size_t r = 0; r < 2; ++r) {
    const BSplineSolid& s = *solids[r];
    const std::vector<double> bw = breaks(s, 2);
    for (const TracedFibre& f : m.regions[r].fibres) {
      for (std::size_t e = 0; e + 1 < bw.size(); ++e, ++c) {
        ASSERT_LT(c, grid->GetNumberOfCells());
        ASSERT_EQ(grid->GetCellType(c), VTK_BEZIER_CURVE);
        EXPECT_EQ(fibre->GetTuple1(c), f_index);
        EXPECT_EQ(region->GetTuple1(c), static_cast<double>(r));
        EXPECT_EQ(seed->GetComponent(c, 0), f.u);
        EXPECT_EQ(seed->GetComponent(c, 1), f.v);
        vtkNew<vtkIdList> ids;
        grid->GetCellPoints(c, ids);
        const vtkIdType n = ids->GetNumberOfIds();
        ASSERT_EQ(n, s.degree(2) + 1);
        curve->Points->SetNumberOfPoints(n);
        curve->PointIds->SetNumberOfIds(n);
        for (vtkIdType i = 0; i < n; ++i) {
          curve->Points->SetPoint(i, grid->GetPoint(ids->GetId(i)));
          curve->PointIds->SetId(i, i);
        }
        curve->Initialize();
        std::vector<double> weights(n);
        for (int trial = 0; trial < 5; ++trial) {
          const double pc[3] = {unit(rng), 0, 0};
          const double w = bw[e] + pc[0] * (bw[e + 1] - bw[e]);
          int sub = 0;
          double x[3];
          curve->EvaluateLocation(sub, pc, x, weights.data());
          worst = std::max(worst, glm::length(Point(x[0], x[1], x[2]) - s.evaluate(f.u, f.v, w)) /
                                      s.model_size());
        }
      }
      ++f_index;
    }
  }
  EXPECT_EQ(c, grid->GetNumberOfCells());
  EXPECT_LT(worst, 1e-10);
  std::printf("fibres: max |VTK - solid| / size %.3g\n", worst);
}

TEST(BezierOutput, BadPathsWriteNothing) {
  const fs::path dir = folder();
  const BSplineSolid s = wobbly();
  EXPECT_THROW(io::write_outputs({dir / "ok.bezier.vtu", dir / "bad.bezier.vtp"}, s), Error);
  EXPECT_THROW(io::write_outputs({dir / "ok.bezier.vtu", dir / "missing" / "x.vtu"}, s), Error);
  EXPECT_TRUE(fs::is_empty(dir));
  try {
    io::write_output(dir / "bad.bezier.vtp", s);
    ADD_FAILURE() << "a .bezier.vtp was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(".bezier.vtu"), std::string::npos) << e.what();
  }
}

// A caller staging its own files (bsfit --save-contours) writes each output into a temporary whose
// name keeps only the last extension: write_output_to takes the format from the target's name.
TEST(BezierOutput, WriteOutputToTakesTheFormatFromTheTarget) {
  const fs::path dir = folder();
  const io::Regions regions{{"", wobbly()}};
  const fs::path tmp = dir / "m.bezier.tmp42.vtu";
  io::write_output_to(tmp, dir / "m.bezier.vtu", regions);
  EXPECT_NE(head(tmp).find("version=\"2.2\""), std::string::npos) << head(tmp);
  const auto grid = read(tmp);
  ASSERT_TRUE(grid);
  EXPECT_EQ(grid->GetCellType(0), VTK_BEZIER_HEXAHEDRON);
  // The target's limits hold: a .vts takes one region, whatever the temporary is called.
  try {
    io::write_output_to(dir / "l.tmp1.vts", dir / "l.vts", {{"a", wobbly()}, {"b", wobbly()}});
    ADD_FAILURE() << "a .vts of two regions was written";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("l.vts: a .vts holds one control lattice"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "l.tmp1.vts"));
}
