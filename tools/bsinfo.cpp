// bsinfo: volume, mass, centroid, bounding box and det J range of a solid file.
#include "common.hpp"

#include <bsolid/io/solid_file.hpp>
#include <bsolid/measures.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>

namespace {

// cm^3 per model unit^3, for densities given in g/cm^3.
double cubic_cm_per_unit3(const std::string& units) {
  if (units == "mm") return 1e-3;
  if (units == "cm") return 1.0;
  if (units == "m") return 1e6;
  throw bsolid::Error("unknown units \"" + units + "\" (bsinfo knows mm, cm, m)");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace bsolid;
  CLI::App app{"bsinfo: measures of a B-spline solid file: volume, mass, centroid, bounding box,\n"
               "det J range (fold detection). Example: bsinfo soleus.json --json"};
  std::string input;
  double density = 1.056;
  bool as_json = false;
  app.add_option("solid", input, "solid file (.json, format \"bsolid\")")->required()->check(CLI::ExistingFile);
  app.add_option("--density", density, "density in g/cm^3 (default 1.056, skeletal muscle)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--json", as_json, "print one JSON object instead of text");
  app.set_version_flag("--version", std::string("bsinfo ") + BSOLID_VERSION);
  CLI11_PARSE(app, argc, argv);

  return tools::run_tool("bsinfo", [&] {
    const io::SolidFile f = io::read_solid_file(input);
    const BSplineSolid& s = f.solid;
    const double unit3 = cubic_cm_per_unit3(f.units);
    const MassProperties m = mass_properties(s, density * unit3);  // grams
    const JacobianRange J = jacobian_range(s);
    Point lo(INFINITY), hi(-INFINITY);
    const auto g = evaluate_grid(s, uniform_parameters(s.knots(0), 33), uniform_parameters(s.knots(1), 33),
                                 uniform_parameters(s.knots(2), 33));
    for (const auto& x : g.x) lo = glm::min(lo, x), hi = glm::max(hi, x);
    const double V = std::abs(m.volume);
    if (as_json) {
      nlohmann::json j;
      j["units"] = f.units;
      j["volume"] = V;
      j["mass"] = m.mass;
      j["mass_units"] = "g";
      j["density"] = density;
      j["centroid"] = {m.centroid.x, m.centroid.y, m.centroid.z};
      j["bbox"] = {{lo.x, lo.y, lo.z}, {hi.x, hi.y, hi.z}};
      j["detJ_min"] = J.min;
      j["detJ_max"] = J.max;
      j["control_points"] = {s.distinct(0), s.distinct(1), s.distinct(2)};
      j["degree"] = {s.degree(0), s.degree(1), s.degree(2)};
      std::printf("%s\n", j.dump(2).c_str());
      return 0;
    }
    const char* u = f.units.c_str();
    std::printf("solid       %s%s%s\n", input.c_str(), f.name.empty() ? "" : " ", f.name.c_str());
    std::printf("control     %d x %d x %d distinct, degree %d, %d, %d\n", s.distinct(0), s.distinct(1),
                s.distinct(2), s.degree(0), s.degree(1), s.degree(2));
    std::printf("volume      %.6g %s^3 (%.6g cm^3)\n", V, u, V * unit3);
    std::printf("mass        %.6g g at %.4g g/cm^3\n", m.mass, density);
    std::printf("centroid    %.6g %.6g %.6g %s\n", m.centroid.x, m.centroid.y, m.centroid.z, u);
    std::printf("bbox        %.6g %.6g %.6g .. %.6g %.6g %.6g %s\n", lo.x, lo.y, lo.z, hi.x, hi.y,
                hi.z, u);
    std::printf("det J       %.4g .. %.4g%s\n", J.min, J.max,
                J.min > 0 ? " (no fold)" : "  WARNING: folded (det J <= 0 inside)");
    return 0;
  });
}
