// bsinfo: volume, mass, centroid, bounding box and det J range of a solid file; with
// --architecture, the muscle architecture of its fibres (length, pennation, PCSA, force).
#include "common.hpp"
#include "fold_report.hpp"

#include <bsolid/architecture.hpp>
#include <bsolid/io/osim.hpp>
#include <bsolid/io/solid_file.hpp>
#include <bsolid/measures.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace bsolid;

// Length unit in cm and in m, for densities in g/cm^3, tensions in N/cm^2 and OpenSim's metres.
double cm_per_unit(const std::string& units) {
  if (units == "mm") return 0.1;
  if (units == "cm") return 1.0;
  if (units == "m") return 100.0;
  throw Error("unknown units \"" + units + "\" (bsinfo knows mm, cm, m)");
}

struct Measures {
  MassProperties mass;  // grams
  FoldCertificate J;
  Point lo{INFINITY}, hi{-INFINITY};
};

Measures measure(const BSplineSolid& s, double density_per_unit3) {
  Measures m;
  m.mass = mass_properties(s, density_per_unit3);
  m.J = certify_jacobian(s);
  const auto g =
      evaluate_grid(s, uniform_parameters(s.knots(0), 33), uniform_parameters(s.knots(1), 33),
                    uniform_parameters(s.knots(2), 33));
  for (const auto& x : g.x) m.lo = glm::min(m.lo, x), m.hi = glm::max(m.hi, x);
  return m;
}

nlohmann::json measures_json(const Measures& m) {
  nlohmann::json j;
  j["volume"] = std::abs(m.mass.volume);
  j["mass"] = m.mass.mass;
  j["centroid"] = {m.mass.centroid.x, m.mass.centroid.y, m.mass.centroid.z};
  j["bbox"] = {{m.lo.x, m.lo.y, m.lo.z}, {m.hi.x, m.hi.y, m.hi.z}};
  j.update(tools::fold_json(m.J));
  return j;
}

constexpr double kDeg = 180 / std::numbers::pi;

struct ArchitectureUnits {
  std::string units;
  double metres_per_unit;
  double tension_n_per_cm2;
};

nlohmann::json architecture_json(const Architecture& a, const ArchitectureUnits& u) {
  nlohmann::json j;
  j["fibres"] = a.fibres;
  j["volume"] = a.volume;
  j["fibre_length_mean"] = a.length.mean;
  j["fibre_length_sd"] = a.length.sd;
  j["fibre_length_min"] = a.length.min;
  j["fibre_length_max"] = a.length.max;
  j["pennation_angle_mean_deg"] = a.pennation.mean * kDeg;
  j["pennation_angle_sd_deg"] = a.pennation.sd * kDeg;
  j["pennation_angle_origin_mean_deg"] = a.pennation_start.mean * kDeg;
  j["pennation_angle_insertion_mean_deg"] = a.pennation_end.mean * kDeg;
  j["attachment_angle_origin_mean_deg"] = a.attachment_start.mean * kDeg;
  j["attachment_angle_insertion_mean_deg"] = a.attachment_end.mean * kDeg;
  if (a.optimal_fibre_length) j["optimal_fibre_length"] = *a.optimal_fibre_length;
  j["pcsa"] = a.pcsa;
  j["max_isometric_force"] = a.max_isometric_force;
  const double L = a.optimal_fibre_length.value_or(a.length.mean);
  j["opensim"] = {{"max_isometric_force", a.max_isometric_force},
                  {"optimal_fiber_length", L * u.metres_per_unit},
                  {"pennation_angle_at_optimal", a.pennation_at_optimal}};
  return j;
}

void print_architecture(const Architecture& a, const ArchitectureUnits& u, const char* indent) {
  const char* un = u.units.c_str();
  std::printf("%sfibre length %.5g %s (sd %.3g, %.5g .. %.5g)\n", indent, a.length.mean, un,
              a.length.sd, a.length.min, a.length.max);
  std::printf(
      "%spennation    %.4g deg (sd %.3g; origin %.4g, insertion %.4g) to the line of action\n",
      indent, a.pennation.mean * kDeg, a.pennation.sd * kDeg, a.pennation_start.mean * kDeg,
      a.pennation_end.mean * kDeg);
  std::printf("%sattachment   %.4g deg to the face w = 0 (origin), %.4g deg to w = 1 (insertion)\n",
              indent, a.attachment_start.mean * kDeg, a.attachment_end.mean * kDeg);
  if (a.optimal_fibre_length)
    std::printf("%soptimal L_f  %.5g %s\n", indent, *a.optimal_fibre_length, un);
  std::printf("%sPCSA         %.5g %s^2 (V cos(theta) / L_f%s)\n", indent, a.pcsa, un,
              a.optimal_fibre_length ? ", optimal L_f" : "");
  std::printf("%smax force    %.5g N at %.4g N/cm^2\n", indent, a.max_isometric_force,
              u.tension_n_per_cm2);
  const double L = a.optimal_fibre_length.value_or(a.length.mean);
  std::printf(
      "%sOpenSim      <max_isometric_force>%.6g</max_isometric_force>"
      "<optimal_fiber_length>%.6g</optimal_fiber_length>"
      "<pennation_angle_at_optimal>%.6g</pennation_angle_at_optimal>\n",
      indent, a.max_isometric_force, L * u.metres_per_unit, a.pennation_at_optimal);
}

// --moment-arm: the line of action through the cross-sections' centroids, its parts moving with
// the two bodies of an OpenSim model, and OpenSim's moment arm -dL/dq about each coordinate.
nlohmann::json moment_arms(const io::SolidsFile& f, const std::string& model_file,
                           const std::string& bodies, const std::string& frame,
                           const std::vector<std::string>& given,
                           const std::vector<std::string>& coordinates, int sweep) {
  const io::OsimModel model = io::read_osim(model_file);
  io::OsimCoordinates set;
  for (const auto& g : given) set.insert(io::parse_coordinate_value(model, g));
  const io::OsimCoordinates q = model.values(set);
  const auto comma = bodies.find(',');
  if (comma == std::string::npos || bodies.find(',', comma + 1) != std::string::npos)
    throw std::invalid_argument("--moment-arm needs --bodies ORIGIN,INSERTION");
  io::SolidMuscleOptions o;
  o.bodies = {bodies.substr(0, comma), bodies.substr(comma + 1)};
  o.frame = frame;
  o.metres_per_unit = cm_per_unit(f.units) / 100;
  o.name = "line_of_action";
  const io::OsimModel with = model.with_muscle(io::centroid_path(model, q, f.regions, o));
  nlohmann::json j = {{"model", model_file},
                      {"bodies", bodies},
                      {"sections", o.sections},
                      {"length", with.path_length(o.name, q)},
                      {"units", "m"}};
  for (const auto& c : coordinates) {
    j["moment_arm"][c] = with.moment_arm(o.name, c, q);
    if (sweep < 2) continue;
    const io::OsimCoordinate& co = model.coordinate(c);
    nlohmann::json rows = nlohmann::json::array();
    for (int k = 0; k < sweep; ++k) {
      io::OsimCoordinates qk = q;
      qk[c] = co.range[0] + (co.range[1] - co.range[0]) * k / (sweep - 1);
      rows.push_back({qk[c], with.moment_arm(o.name, c, qk)});
    }
    j["sweep"][c] = rows;  // [value (rad or m), moment arm (m)]
  }
  return j;
}

// The command line as CLI11 fills it.
struct Arguments {
  std::string input, seeds = "sobol", line;
  double density = 1.056, tension = 60;
  std::optional<double> sarcomere;
  std::size_t fibres = 200;
  std::uint64_t seed = 0;
  bool as_json = false, arch = false, quiet = false;
  std::string osim, osim_bodies, solid_frame;
  std::vector<std::string> osim_coordinates, moment_arm;
  int sweep = 0;
};

void add_options(CLI::App& app, Arguments& a) {
  app.add_option("solid", a.input, "solid file (.json, format \"bsolid\")")
      ->required()
      ->check(CLI::ExistingPath);
  // Upper bounds well above any tissue (bone ~2 g/cm^3) keep the mass and force finite.
  app.add_option("--density", a.density,
                 "density in g/cm^3 (default 1.056, skeletal muscle; at most 100)")
      ->check(tools::check_positive_at_most(100));
  app.add_flag("--json", a.as_json, "print one JSON object instead of text");
  // The measures are bsinfo's output: -q silences only the progress line (tools/common.hpp).
  app.add_flag("-q,--quiet", a.quiet,
               "no progress line on the terminal (the measures are printed)");
  app.add_flag("--architecture", a.arch,
               "measure fibre length, pennation, PCSA and force on fibres traced in the solid");
  app.add_option("--fibres", a.fibres,
                 "architecture: fibres to trace in the whole muscle (default 200)")
      ->check(CLI::Range(std::size_t(1), std::size_t(1000000)));
  app.add_option("--seeds", a.seeds, "architecture: seed points sobol (default), random or grid")
      ->check(CLI::IsMember({"sobol", "random", "grid"}));
  app.add_option("--seed", a.seed, "architecture: random generator seed; for sobol a digital shift")
      ->check(tools::check_whole_non_negative);
  app.add_option("--line-of-action", a.line,
                 "architecture: direction X,Y,Z of the line of action (default: the principal "
                 "long axis of inertia)");
  app.add_option("--specific-tension", a.tension,
                 "architecture: specific tension in N/cm^2 (default 60; at most 1000)")
      ->check(tools::check_positive_at_most(1000));
  app.add_option("--sarcomere-length", a.sarcomere,
                 "architecture: measured sarcomere length in um; normalises fibre length to "
                 "2.7 um (optimal fibre length)")
      ->check(tools::check_positive);
  app.add_option("--moment-arm", a.moment_arm,
                 "moment arm -dL/dq (m) about this coordinate of --osim of the line of action "
                 "through the cross-sections' centroids; repeatable");
  app.add_option("--osim", a.osim, "moment arm: the OpenSim model (.osim)")
      ->check(CLI::ExistingPath);
  app.add_option("--bodies", a.osim_bodies,
                 "moment arm: ORIGIN,INSERTION bodies (the insertion section moves with the "
                 "insertion body, the others with the origin body)");
  app.add_option("--solid-frame", a.solid_frame,
                 "moment arm: the body whose frame holds the solid (default: the origin body)");
  app.add_option("--coordinate", a.osim_coordinates,
                 "moment arm: NAME=VALUE (degrees or metres) of the pose the solid is in; "
                 "repeatable");
  app.add_option("--sweep", a.sweep, "moment arm: also at N values over the coordinate's range")
      ->check(CLI::Range(2, 10000));
  app.set_version_flag("--version", std::string("bsinfo ") + BSOLID_VERSION);
}

// The measures of every region and of the muscle whole.
struct MuscleMeasures {
  std::vector<Measures> parts;
  Measures whole;
  bool single = true;  ///< one unnamed region: no per-region lines
};

MuscleMeasures measure_muscle(const io::SolidsFile& f, double density_per_unit3) {
  MuscleMeasures m;
  for (const auto& r : f.regions) m.parts.push_back(measure(r.solid, density_per_unit3));
  m.single = f.regions.size() == 1 && f.regions[0].name.empty();
  m.whole = m.parts[0];
  if (m.parts.size() > 1) {
    std::vector<MassProperties> mp;
    for (const auto& p : m.parts) {
      mp.push_back(p.mass);
      m.whole.lo = glm::min(m.whole.lo, p.lo), m.whole.hi = glm::max(m.whole.hi, p.hi);
    }
    m.whole.mass = combine_mass_properties(mp);
    std::vector<FoldCertificate> certs;
    for (const auto& p : m.parts) certs.push_back(p.J);
    m.whole.J = tools::combine_certificates(certs);
  }
  return m;
}

// --architecture: fibres traced in every region and the architecture of each (the last entry the
// whole muscle's).
struct MuscleArchitecture {
  MuscleFibres sampled;
  std::vector<Architecture> archs;
};

MuscleArchitecture trace_architecture(const io::SolidsFile& f, const Arguments& a, double cm) {
  io::require_volume(f, a.input, "the architecture");
  FibreSampling fs;
  fs.count = a.fibres;
  fs.seeds = a.seeds == "sobol"    ? SeedKind::Sobol
             : a.seeds == "random" ? SeedKind::Random
                                   : SeedKind::Grid;
  fs.seed = a.seed;
  fs.samples = 16;  // the measures use the exact curves; the samples are only for display
  if (!a.line.empty()) fs.line_of_action = tools::parse_direction(a.line);
  fs.separate_muscles = f.separate_muscles;
  std::vector<const BSplineSolid*> solids;
  for (const auto& r : f.regions) solids.push_back(&r.solid);
  MuscleArchitecture m{sample_muscle_fibres(solids, fs), {}};
  ArchitectureParameters ap;
  ap.specific_tension = a.tension * cm * cm;  // N per unit^2
  ap.sarcomere_length = a.sarcomere;
  m.archs = architectures(m.sampled, ap);
  return m;
}

// --moment-arm with the options it needs; nothing without it.
std::optional<nlohmann::json> line_of_action(const io::SolidsFile& f, const Arguments& a) {
  if (!a.moment_arm.empty()) {
    if (a.osim.empty()) throw std::invalid_argument("--moment-arm needs --osim MODEL and --bodies");
    return moment_arms(f, a.osim, a.osim_bodies, a.solid_frame, a.osim_coordinates, a.moment_arm,
                       a.sweep);
  }
  if (!a.osim.empty() || !a.osim_bodies.empty())
    throw std::invalid_argument("--osim and --bodies go with --moment-arm");
  return std::nullopt;
}

// Everything bsinfo found, for the two reports.
struct Findings {
  const io::SolidsFile& file;
  double cm;  ///< the file's length unit in cm
  const MuscleMeasures& measures;
  const std::optional<MuscleArchitecture>& architecture;
  const std::optional<nlohmann::json>& arms;
};

// The report as one JSON object (--json).
nlohmann::json info_json(const Arguments& a, const Findings& found) {
  const io::SolidsFile& f = found.file;
  const MuscleMeasures& m = found.measures;
  nlohmann::json j = measures_json(m.whole);
  if (found.arms) j["line_of_action"] = *found.arms;
  j["units"] = f.units;
  j["mass_units"] = "g";
  j["density"] = a.density;
  if (!f.name.empty()) j["name"] = f.name;
  if (f.regions.size() == 1) {
    const BSplineSolid& s = f.regions[0].solid;
    j["control_points"] = {s.distinct(0), s.distinct(1), s.distinct(2)};
    j["degree"] = {s.degree(0), s.degree(1), s.degree(2)};
  }
  if (!m.single) {
    j["regions"] = nlohmann::json::array();
    for (std::size_t r = 0; r < f.regions.size(); ++r) {
      nlohmann::json rj = measures_json(m.parts[r]);
      const BSplineSolid& s = f.regions[r].solid;
      rj["name"] = f.regions[r].name;
      rj["control_points"] = {s.distinct(0), s.distinct(1), s.distinct(2)};
      rj["degree"] = {s.degree(0), s.degree(1), s.degree(2)};
      j["regions"].push_back(rj);
    }
  }
  if (found.architecture) {
    const ArchitectureUnits au{f.units, found.cm / 100, a.tension};
    const auto& [sampled, archs] = *found.architecture;
    // Muscles of their own (bsfit --labels) have no whole muscle's architecture.
    nlohmann::json arch =
        f.separate_muscles ? nlohmann::json::object() : architecture_json(archs.back(), au);
    const Vector& l = sampled.line_of_action;
    if (f.separate_muscles)
      arch["separate_muscles"] = true;
    else
      arch["line_of_action"] = {l.x, l.y, l.z};
    arch["line_of_action_from"] = sampled.principal_axis ? "principal long axis" : "given";
    arch["seeds"] = a.seeds;
    arch["specific_tension"] = a.tension;
    arch["units"] = {
        {"length", f.units}, {"area", f.units + "^2"},       {"volume", f.units + "^3"},
        {"force", "N"},      {"specific_tension", "N/cm^2"}, {"opensim", "N, m, rad"}};
    if (!m.single) {
      arch["regions"] = nlohmann::json::array();
      for (std::size_t r = 0; r < f.regions.size(); ++r) {
        nlohmann::json rj = architecture_json(archs[r], au);
        rj["name"] = f.regions[r].name;
        const Vector& lr = sampled.region_line_of_action[r];
        rj["line_of_action"] = {lr.x, lr.y, lr.z};
        arch["regions"].push_back(rj);
      }
    }
    j["architecture"] = arch;
  }
  return j;
}

// The report as text.
void print_info(const Arguments& a, const Findings& found) {
  const io::SolidsFile& f = found.file;
  const MuscleMeasures& m = found.measures;
  const char* u = f.units.c_str();
  const double V = std::abs(m.whole.mass.volume);
  std::printf("solid       %s%s%s\n", a.input.c_str(), f.name.empty() ? "" : " ", f.name.c_str());
  if (f.regions.size() == 1) {
    const BSplineSolid& s = f.regions[0].solid;
    std::printf("control     %d x %d x %d distinct, degree %d, %d, %d\n", s.distinct(0),
                s.distinct(1), s.distinct(2), s.degree(0), s.degree(1), s.degree(2));
  } else {
    std::printf("regions     %zu %s\n", f.regions.size(),
                f.separate_muscles ? "muscles of their own (all of them below, then each)"
                                   : "(whole muscle below, then each region)");
  }
  std::printf("volume      %.6g %s^3 (%.6g cm^3)\n", V, u, V * (found.cm * found.cm * found.cm));
  std::printf("mass        %.6g g at %.4g g/cm^3\n", m.whole.mass.mass, a.density);
  std::printf("centroid    %.6g %.6g %.6g %s\n", m.whole.mass.centroid.x, m.whole.mass.centroid.y,
              m.whole.mass.centroid.z, u);
  std::printf("bbox        %.6g %.6g %.6g .. %.6g %.6g %.6g %s\n", m.whole.lo.x, m.whole.lo.y,
              m.whole.lo.z, m.whole.hi.x, m.whole.hi.y, m.whole.hi.z, u);
  std::printf("det J       %s%s\n",
              m.single ? "" : "all regions: ", tools::fold_line(m.whole.J, f.units).c_str());
  if (!m.single)
    for (std::size_t r = 0; r < f.regions.size(); ++r) {
      const BSplineSolid& s = f.regions[r].solid;
      std::printf(
          "region      %s: control %d x %d x %d, degree %d, %d, %d, volume %.6g %s^3, "
          "mass %.6g g\n              %s\n",
          f.regions[r].name.c_str(), s.distinct(0), s.distinct(1), s.distinct(2), s.degree(0),
          s.degree(1), s.degree(2), std::abs(m.parts[r].mass.volume), u, m.parts[r].mass.mass,
          tools::fold_line(m.parts[r].J, f.units).c_str());
    }
  if (found.architecture) {
    const ArchitectureUnits au{f.units, found.cm / 100, a.tension};
    const auto& [sampled, archs] = *found.architecture;
    const Vector& l = sampled.line_of_action;
    const char* from = sampled.principal_axis ? "principal long axis" : "given";
    if (f.separate_muscles) {
      std::printf(
          "architecture %zu fibres (%s seeds); each muscle against its own line of action\n",
          archs.back().fibres, a.seeds.c_str());
    } else {
      std::printf("architecture %zu fibres (%s seeds); line of action %.4g %.4g %.4g (%s)\n",
                  archs.back().fibres, a.seeds.c_str(), l.x, l.y, l.z, from);
      print_architecture(archs.back(), au, "");
    }
    if (!m.single)
      for (std::size_t r = 0; r < f.regions.size(); ++r) {
        std::printf("region      %s: %zu fibres", f.regions[r].name.c_str(), archs[r].fibres);
        const Vector& lr = sampled.region_line_of_action[r];
        if (f.separate_muscles)
          std::printf("; line of action %.4g %.4g %.4g (%s)", lr.x, lr.y, lr.z, from);
        std::printf("\n");
        print_architecture(archs[r], au, "  ");
      }
  }
  if (const auto& arms = found.arms) {
    std::printf("line of action %d cross-section centroids on %s (%s): %.6g m long\n",
                (*arms)["sections"].get<int>(), a.osim_bodies.c_str(), a.osim.c_str(),
                (*arms)["length"].get<double>());
    for (const auto& c : a.moment_arm) {
      std::printf("moment arm  about %s: %.6g m (-dL/dq)\n", c.c_str(),
                  (*arms)["moment_arm"][c].get<double>());
      if (arms->contains("sweep"))
        for (const auto& row : (*arms)["sweep"][c])
          std::printf("            at %.6g: %.6g m\n", row[0].get<double>(), row[1].get<double>());
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bsinfo: measures of a B-spline solid file: volume, mass, centroid, bounding box,\n"
      "det J range (fold detection); with --architecture, fibre length, pennation angle,\n"
      "PCSA and maximum isometric force. Example: bsinfo soleus.json --architecture --json"};
  Arguments a;
  add_options(app, a);
  if (const auto code = tools::parse_command_line(app, argc, argv, "bsinfo")) return *code;

  return tools::run_tool("bsinfo", [&] {
    tools::progress("bsinfo: reading " + a.input);
    const io::SolidsFile f = io::read_solids(a.input);
    const double cm = cm_per_unit(f.units);
    // A 100^3 lattice takes half a minute to measure and certify: the terminal shows where it is.
    tools::progress("bsinfo: measuring and certifying " + std::to_string(f.regions.size()) +
                    " region(s)");
    const MuscleMeasures measures = measure_muscle(f, a.density * (cm * cm * cm));
    std::optional<MuscleArchitecture> architecture;
    if (a.arch) {
      tools::progress("bsinfo: tracing fibres");
      architecture = trace_architecture(f, a, cm);
    }
    const std::optional<nlohmann::json> arms = line_of_action(f, a);
    tools::progress_done();
    const Findings found{f, cm, measures, architecture, arms};
    if (a.as_json)
      std::printf("%s\n", info_json(a, found).dump(2).c_str());
    else
      print_info(a, found);
    return 0;
  });
}
