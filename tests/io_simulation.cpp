// bssim's library side (io/simulation.hpp) and the Activation export: a .vtu written with
// activation_point_field is read back with VTK's own reader and its Activation array equals the
// field at each point's MaterialCoordinates; a simulation file's values and defaults are read, its
// schedule is piecewise linear, and bad values are DataErrors naming the JSON path.
#include <bsolid/io/outputs.hpp>
#include <bsolid/io/simulation.hpp>
#include <bsolid/knots.hpp>

#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <filesystem>
#include <fstream>

namespace {

using namespace bsolid;

BSplineSolid box() {
  std::array<KnotVector, 3> kv = {clamped_uniform_knots(3, 2), periodic_uniform_knots(6, 2),
                                  clamped_uniform_knots(5, 2)};
  std::vector<Point> q;
  for (int k = 0; k < kv[2].size(); ++k)
    for (int j = 0; j < kv[1].size(); ++j)
      for (int i = 0; i < kv[0].size(); ++i) q.push_back(Point(i + 0.1 * (j % 6), j % 6, 3.0 * k));
  return BSplineSolid(kv, q);
}

std::filesystem::path tmp(const std::string& name) {
  std::filesystem::create_directories(BSOLID_TEST_TMP);
  return std::filesystem::path(BSOLID_TEST_TMP) / name;
}

TEST(IoSimulation, ActivationPointDataIsTheField) {
  const BSplineSolid s = box();
  const ScalarField f = box_field(s, {0, 0, 0}, {1, 0.5, 0.6}, 0.8);
  io::OutputOptions o;
  o.point_fields = {io::activation_point_field({f})};
  const auto path = tmp("activation.vtu");
  io::write_output(path, s, o);
  vtkNew<vtkXMLUnstructuredGridReader> r;
  r->SetFileName(path.c_str());
  r->Update();
  vtkDataArray* a = r->GetOutput()->GetPointData()->GetArray("Activation");
  vtkDataArray* m = r->GetOutput()->GetPointData()->GetArray("MaterialCoordinates");
  ASSERT_TRUE(a && m);
  ASSERT_EQ(a->GetNumberOfTuples(), m->GetNumberOfTuples());
  double lo = 1, hi = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) {
    const double* u = m->GetTuple3(i);
    // Bit-identical: the writer evaluates the same field at the same material point.
    EXPECT_EQ(a->GetTuple1(i), f(u[0], u[1], u[2]));
    lo = std::min(lo, a->GetTuple1(i)), hi = std::max(hi, a->GetTuple1(i));
  }
  EXPECT_NEAR(lo, 0.0, 1e-15);  // outside the box
  EXPECT_NEAR(hi, 0.8, 1e-15);  // inside it
}

void write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

TEST(IoSimulation, ReadsValuesDefaultsAndSchedule) {
  const auto p = tmp("sim.json");
  write(p, R"({"type": "simulation", "duration": 0.05, "mode": "free", "load": 2,
               "excitation": [[0, 0], [0.01, 1], [0.03, 1], [0.04, 0.5]],
               "material": {"tau_act": 0.012, "bulk_modulus": 2e9}})");
  const io::SimulationInput in = io::read_simulation(p, "cm");
  EXPECT_EQ(in.duration, 0.05);
  EXPECT_EQ(in.dt, 1e-3);  // the default
  EXPECT_EQ(in.setup.unit, 1e-2);
  EXPECT_EQ(in.setup.ends, EndCondition::Free);
  EXPECT_EQ(in.setup.load, 2.0);
  EXPECT_EQ(in.setup.material.hill.tau_act, 0.012);
  EXPECT_EQ(in.setup.material.hill.tau_deact, 0.050);  // the default
  EXPECT_EQ(in.setup.material.bulk_modulus, 2e9);
  EXPECT_NEAR(in.setup.excitation(0.005), 0.5, 1e-15);
  EXPECT_NEAR(in.setup.excitation(0.035), 0.75, 1e-15);
  EXPECT_EQ(in.setup.excitation(1.0), 0.5);  // held after the last point
}

TEST(IoSimulation, BadFilesNameThePath) {
  const auto expect = [](const std::string& text, const std::string& where, const char* units) {
    const auto p = tmp("bad.json");
    write(p, text);
    try {
      io::read_simulation(p, units);
      ADD_FAILURE() << "accepted " << text;
    } catch (const DataError& e) {
      EXPECT_EQ(e.json_path(), where) << e.what();
      EXPECT_EQ(e.file(), p.string());
    }
  };
  expect(R"({"type": "grid"})", "/type", "mm");
  expect(R"({"type": "simulation", "excitation": 1.5})", "/excitation", "mm");
  expect(R"({"type": "simulation", "excitation": [[0, 0], [-1, 1]]})", "/excitation/1/0", "mm");
  expect(R"({"type": "simulation", "material": {"density": -1}})", "/material/density", "mm");
  expect(R"({"type": "simulation", "material": {"f_len": 0.9}})", "/material/f_len", "mm");
  expect(R"({"type": "simulation"})", "", "furlong");
  // Runs that would keep more samples or frames than memory allows are refused up front.
  expect(R"({"type": "simulation", "duration": 1, "dt": 1e-9})", "/dt", "mm");
  expect(R"({"type": "simulation", "duration": 2000, "dt": 0.001})", "/dt", "mm");
  expect(R"({"type": "simulation", "duration": 1, "dt": 1e-5, "frame_every": 1e-5})",
         "/frame_every", "mm");
}

}  // namespace
