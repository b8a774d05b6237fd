// bssim's input and outputs (io/simulation.hpp, docs/formats/simulation.md).
#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/limits.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/io/simulation.hpp>

#include "io/json_util.hpp"
#include "io/path_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace bsolid::io {

namespace {

using detail::Node;

double positive(const Node& n) {
  const double x = n.number();
  if (!(x > 0)) n.fail("expected a positive number, got " + std::to_string(x));
  return x;
}
double non_negative(const Node& n) {
  const double x = n.number();
  if (x < 0) n.fail("expected a number >= 0, got " + std::to_string(x));
  return x;
}

// Metres per unit of the solid's units.
double unit_of(const std::string& units, const std::string& file) {
  const double unit = units == "mm" ? 1e-3 : units == "cm" ? 1e-2 : units == "m" ? 1.0 : 0.0;
  if (unit == 0)
    throw DataError(file, "", "the solid's units \"" + units + "\" are not mm, cm or m");
  return unit;
}

// Duration, time step and frames, within what bssim runs and keeps.
void read_timing(const Node& root, const std::string& file, SimulationInput& in) {
  if (root.has("duration")) in.duration = positive(root["duration"]);
  if (root.has("dt")) in.dt = positive(root["dt"]);
  if (in.dt > in.duration) root["dt"].fail("the time step is longer than the duration");
  if (root.has("frame_every")) in.frame_every = positive(root["frame_every"]);
  // Every step's sample and every frame's lattice are kept until the end (written all or none).
  if (in.duration / in.dt > 1e6)
    (root.has("dt") ? root["dt"] : root)
        .fail("duration / dt is " + std::to_string(std::lround(in.duration / in.dt)) +
              " steps, more than the 1000000 bssim runs (a larger dt)");
  check_limit(kFrameLimit, in.frames(), file, root.has("frame_every") ? "/frame_every" : "");
}

EndCondition read_mode(const Node& n) {
  const std::string m = n.string();
  if (m == "isometric") return EndCondition::Isometric;
  if (m == "free") return EndCondition::Free;
  n.fail("expected \"isometric\" or \"free\", got \"" + m + "\"");
}

// The excitation schedule: one constant, or [time, excitation] pairs at increasing times.
std::vector<std::pair<double, double>> read_schedule(const Node& e) {
  std::vector<std::pair<double, double>> schedule;
  if (e.value.is_number()) {
    const double x = e.number();
    if (x < 0 || x > 1) e.fail("an excitation is in [0, 1]");
    return {{0.0, x}};
  }
  e.array(1);
  for (std::size_t i = 0; i < e.size(); ++i) {
    const Node p = e[i];
    if (!p.value.is_array() || p.size() != 2) p.fail("expected [time, excitation]");
    const double t = p[0].number(), x = p[1].number();
    if (x < 0 || x > 1) p[1].fail("an excitation is in [0, 1]");
    if (!schedule.empty() && t <= schedule.back().first) p[0].fail("times must increase");
    schedule.push_back({t, x});
  }
  return schedule;
}

// The schedule as a function of time: linear between its points, constant before and after.
auto piecewise_linear(std::vector<std::pair<double, double>> sched) {
  return [sched](double t) {
    if (t <= sched.front().first) return sched.front().second;
    for (std::size_t i = 1; i < sched.size(); ++i)
      if (t <= sched[i].first) {
        const auto [t0, e0] = sched[i - 1];
        const auto [t1, e1] = sched[i];
        return e0 + (e1 - e0) * (t - t0) / (t1 - t0);
      }
    return sched.back().second;
  };
}

// A material box [lo, hi] per direction ("u", "v", "w"; a missing one is [0, 1]): the
// excitation's spatial pattern, box_field over the solid (set by the caller, which has it).
std::array<std::array<double, 2>, 3> read_region(const Node& r) {
  if (!r.value.is_object()) r.fail("expected an object {\"u\": [lo, hi], ...}");
  r.only({"u", "v", "w"}, "direction");
  std::array<std::array<double, 2>, 3> region{{{0, 1}, {0, 1}, {0, 1}}};
  const char* names[3] = {"u", "v", "w"};
  for (int d = 0; d < 3; ++d) {
    if (!r.has(names[d])) continue;
    const auto lohi = r[names[d]].fixed<2>([](Node n) { return n.number(); });
    if (!(lohi[0] <= lohi[1])) r[names[d]].fail("expected [lo, hi] with lo <= hi");
    region[d] = lohi;
  }
  return region;
}

void read_material(const Node& m, ContractionMaterial& c) {
  if (!m.value.is_object()) m.fail("expected an object");
  m.only({"density", "max_stress", "stiffness", "viscosity", "bulk_modulus", "tau_act", "tau_deact",
          "v_max", "gamma", "k_pe", "e0", "a_f", "f_len"});
  const auto set = [&](const char* key, double& to, bool allow_zero) {
    if (m.has(key)) to = allow_zero ? non_negative(m[key]) : positive(m[key]);
  };
  set("density", c.density, false);
  set("max_stress", c.max_stress, true);
  set("stiffness", c.stiffness, true);
  set("viscosity", c.viscosity, true);
  // Zero would drop the volume penalty, the one thing that keeps the volume (docs: "kept").
  set("bulk_modulus", c.bulk_modulus, false);
  set("tau_act", c.hill.tau_act, false);
  set("tau_deact", c.hill.tau_deact, false);
  set("v_max", c.hill.v_max, false);
  set("gamma", c.hill.gamma, false);
  set("k_pe", c.hill.k_pe, false);
  set("e0", c.hill.e0, false);
  set("a_f", c.hill.a_f, false);
  set("f_len", c.hill.f_len, false);
  if (c.hill.f_len <= 1) m["f_len"].fail("F_len must exceed 1");
}

}  // namespace

SimulationInput read_simulation(const std::filesystem::path& path, const std::string& units) {
  const std::string file = path.string();
  const auto doc = detail::parse_json_file(path);
  const Node root{doc, file, ""};
  if (!root.value.is_object()) root.fail("expected a JSON object");
  if (root["type"].string() != "simulation")
    root["type"].fail("expected \"simulation\" (this is not a simulation file)");
  root.only({"type", "duration", "dt", "frame_every", "mode", "excitation", "region",
             "optimal_fibre_length", "max_isometric_force", "material", "load",
             "insertion_velocity"});
  SimulationInput in;
  in.file = file;
  ContractionSetup& s = in.setup;
  s.unit = unit_of(units, file);
  read_timing(root, file, in);
  if (root.has("mode")) s.ends = read_mode(root["mode"]);
  in.schedule = root.has("excitation") ? read_schedule(root["excitation"])
                                       : std::vector<std::pair<double, double>>{{0.0, 1.0}};
  s.excitation = piecewise_linear(in.schedule);
  if (root.has("region") && !root["region"].value.is_null())
    in.region = read_region(root["region"]);
  if (root.has("load")) s.load = root["load"].number();
  if (root.has("insertion_velocity")) s.insertion_velocity = root["insertion_velocity"].number();
  if (root.has("optimal_fibre_length"))
    s.optimal_fibre_length = non_negative(root["optimal_fibre_length"]);
  if (root.has("max_isometric_force"))
    s.max_isometric_force = non_negative(root["max_isometric_force"]);
  if (root.has("material")) read_material(root["material"], s.material);
  return in;
}

namespace {
// A file name as an XML attribute value: "r&d_0000.vtu" must be written r&amp;d_0000.vtu.
std::string xml_attribute(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}
}  // namespace

void check_simulation_cost(const SimulationInput& in, const BSplineSolid& solid) {
  const auto r = output_resolution(solid, OutputOptions{});
  const std::uint64_t points = saturating_product({r[0], r[1], r[2]});
  const std::uint64_t frames = in.frames();
  constexpr std::uint64_t most = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t total = points > most / frames ? most : points * frames;
  check_limit(kFramePointLimit, total, in.file);
}

std::vector<std::filesystem::path> frame_paths(const std::filesystem::path& pvd,
                                               std::size_t count) {
  std::vector<std::filesystem::path> out;
  for (std::size_t i = 0; i < count; ++i) {
    char tail[32];
    std::snprintf(tail, sizeof tail, "_%04zu.vtu", i);
    out.push_back(pvd.parent_path() / (pvd.stem().string() + tail));
  }
  return out;
}

void write_simulation(
    const std::filesystem::path& pvd, const std::filesystem::path& csv, std::size_t count,
    const std::function<const Contraction&(std::size_t k)>& frame,
    const std::vector<SimulationSample>& samples, const std::string& units, const std::string& name,
    const std::function<std::shared_ptr<const FoldCertificate>(std::size_t k)>& certificate) {
  if (detail::lower_extension(pvd) != ".pvd") throw Error(pvd.string() + ": expected a .pvd");
  const auto vtus = frame_paths(pvd, count);
  std::vector<double> times;
  std::vector<std::filesystem::path> targets = vtus;
  targets.push_back(pvd);
  targets.push_back(csv);
  for (const auto& t : targets) check_writable(t);
  write_all_atomically(targets, [&](std::size_t i, const std::filesystem::path& tmp) {
    if (i < count) {
      const Contraction& c = frame(i);
      times.push_back(c.time());
      OutputOptions o;
      o.units = units;
      o.name = name;
      o.source = "bssim, t = " + std::to_string(c.time()) + " s";
      // Contraction's *_at take (u, v, w) as a Point (contraction/fibres.hpp keeps them so).
      using M = MaterialCoords;
      o.point_fields = {
          {"Activation", [&c](std::size_t, const M& m) { return c.activation_at(m); }},
          {"FibreStretch", [&c](std::size_t, const M& m) { return c.stretch_at(m); }},
          {"FibreForce", [&c](std::size_t, const M& m) { return c.fibre_force_at(m); }}};
      // tmp has the .vtu extension (write_all_atomically keeps it): it picks the mesh.
      Regions frame_solid{{"", c.solid()}};
      if (certificate) frame_solid[0].certificate = certificate(i);
      write_outputs({tmp}, frame_solid, o);
      return;
    }
    std::ofstream out(tmp);
    out.precision(10);
    if (i == count) {
      out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
             "  <Collection>\n";
      for (std::size_t f = 0; f < count; ++f)
        out << "    <DataSet timestep=\"" << times[f] << "\" file=\""
            << xml_attribute(vtus[f].filename().string()) << "\"/>\n";
      out << "  </Collection>\n</VTKFile>\n";
    } else {
      out << "time_s,activation,length_" << units << ",tendon_force_N,fibre_force_N,volume_"
          << units << "3\n";
      for (const auto& s : samples)
        out << s.time << "," << s.activation << "," << s.length << "," << s.tendon_force << ","
            << s.fibre_force << "," << s.volume << "\n";
    }
    if (!out.flush()) throw Error(targets[i].string() + ": cannot write it");
  });
}

}  // namespace bsolid::io
