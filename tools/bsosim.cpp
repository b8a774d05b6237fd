// bsosim: what an OpenSim model (.osim) holds, and its bodies and muscle paths posed in ground.
#include <bsolid/errors.hpp>
#include <bsolid/io/osim.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "common.hpp"

namespace {

using namespace bsolid;
constexpr double kDeg = 180 / std::numbers::pi;

// "NAME=VALUE", VALUE in degrees for a rotational coordinate and metres otherwise (as OpenSim's
// GUI shows them); returned in radians or metres.
std::pair<std::string, double> parse_coordinate(const io::OsimModel& model,
                                                const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error("--coordinate '" + text + "': expected NAME=VALUE");
  const std::string name = text.substr(0, eq), value = text.substr(eq + 1);
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(v))
    throw Error("--coordinate '" + text + "': '" + value + "' is not a number");
  const io::OsimCoordinate& c = model.coordinate(name);  // throws for an unknown name
  return {name, c.rotational ? v / kDeg : v};
}

nlohmann::json transform_json(const io::RigidTransform& x) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r)
    rows.push_back({x.rotation[0][r], x.rotation[1][r], x.rotation[2][r]});  // GLM: [col][row]
  return {{"rotation", rows}, {"translation", {x.translation.x, x.translation.y, x.translation.z}}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bsosim: an OpenSim model's bodies, joints, coordinates and muscle paths, posed in ground\n"
      "at its default coordinates or at given values. Example: bsosim gait2392.osim\n"
      "--coordinate ankle_angle_r=10 --muscle soleus_r --moment-arm ankle_angle_r --json"};
  std::string input;
  std::vector<std::string> given, muscles, moment_arms;
  int sweep = 0;
  bool as_json = false;
  app.add_option("model", input, "OpenSim model (.osim)")->required();
  app.add_option("--coordinate", given,
                 "NAME=VALUE, degrees for a rotational coordinate, metres otherwise; repeatable");
  app.add_option("--muscle", muscles, "print this muscle's path in ground; repeatable");
  app.add_option("--moment-arm", moment_arms,
                 "with --muscle: the moment arm -dL/dq about this coordinate; repeatable");
  app.add_option("--sweep", sweep,
                 "with --moment-arm: also at N evenly spaced values over the coordinate's range")
      ->check(CLI::Range(2, 10000));
  app.add_flag("--json", as_json, "print one JSON object instead of text");
  CLI11_PARSE(app, argc, argv);

  return tools::run_tool("bsosim", [&] {
    const io::OsimModel model = io::read_osim(input);
    io::OsimCoordinates set;
    for (const auto& g : given) set.insert(parse_coordinate(model, g));
    const io::OsimCoordinates q = model.values(set);
    if (!moment_arms.empty() && muscles.empty()) throw Error("--moment-arm needs a --muscle");
    for (const auto& c : moment_arms) model.coordinate(c);
    for (const auto& m : muscles) model.muscle(m);
    const auto pose = model.pose(q);

    nlohmann::json out;
    out["model"] = model.name();
    out["coordinates"] = q;
    for (const auto& b : model.bodies()) {
      nlohmann::json meshes = nlohmann::json::array();
      for (const auto& m : b.meshes)
        meshes.push_back({{"file", m.file},
                          {"found", m.found.string()},
                          {"scale", {m.scale.x, m.scale.y, m.scale.z}}});
      out["bodies"][b.name] = transform_json(pose.at(b.name));
      out["bodies"][b.name]["meshes"] = meshes;
    }
    for (const auto& name : muscles) {
      const io::OsimMuscle& m = model.muscle(name);
      const auto posed = model.path_in_ground(name, q);
      nlohmann::json points = nlohmann::json::array();
      for (std::size_t i = 0; i < posed.size(); ++i)
        points.push_back(
            {{"name", m.path[i].name},
             {"type", m.path[i].type},
             {"body", m.path[i].body},
             {"active", posed[i].active},
             {"ground", {posed[i].position.x, posed[i].position.y, posed[i].position.z}}});
      nlohmann::json& j = out["muscles"][name];
      j = {{"type", m.type},
           {"length", model.path_length(name, q)},
           {"wrap_objects", m.wrap_objects},
           {"max_isometric_force", m.max_isometric_force},
           {"optimal_fiber_length", m.optimal_fiber_length},
           {"tendon_slack_length", m.tendon_slack_length},
           {"pennation_angle_at_optimal", m.pennation_angle_at_optimal},
           {"path", points}};
      for (const auto& c : moment_arms) {
        j["moment_arm"][c] = model.moment_arm(name, c, q);
        if (sweep >= 2) {
          const auto& co = model.coordinate(c);
          nlohmann::json s = nlohmann::json::array();
          for (int k = 0; k < sweep; ++k) {
            io::OsimCoordinates qk = q;
            qk[c] = co.range[0] + (co.range[1] - co.range[0]) * k / (sweep - 1);
            s.push_back({qk[c], model.moment_arm(name, c, qk), model.path_length(name, qk)});
          }
          j["sweep"][c] = s;  // [value, moment arm, length] rows
        }
      }
    }
    if (as_json) {
      std::printf("%s\n", out.dump(1).c_str());
      return 0;
    }

    int conditional = 0, moving = 0, wrapped = 0;
    for (const auto& m : model.muscles()) {
      wrapped += m.wrap_objects > 0;
      for (const auto& p : m.path) {
        conditional += p.type == "ConditionalPathPoint";
        moving += p.type == "MovingPathPoint";
      }
    }
    std::printf("model        %s (%s)\n", model.name().c_str(), input.c_str());
    std::printf("bodies       %zu (ground included), joints %zu, coordinates %zu\n",
                model.bodies().size(), model.joints().size(), model.coordinates().size());
    std::printf(
        "muscles      %zu: %d conditional and %d moving path points; %d with wrap objects "
        "(wrapping is not evaluated)\n",
        model.muscles().size(), conditional, moving, wrapped);
    for (const auto& b : model.bodies()) {
      const auto& x = pose.at(b.name);
      int missing = 0;
      for (const auto& m : b.meshes) missing += m.found.empty();
      std::printf("  %-12s at %9.5f %9.5f %9.5f m, %zu mesh(es)%s\n", b.name.c_str(),
                  x.translation.x, x.translation.y, x.translation.z, b.meshes.size(),
                  missing ? (", " + std::to_string(missing) + " not found").c_str() : "");
    }
    for (const auto& name : muscles) {
      const auto& j = out["muscles"][name];
      std::printf("%s: %s, length %.6f m, %zu path points\n", name.c_str(),
                  j["type"].get<std::string>().c_str(), j["length"].get<double>(),
                  j["path"].size());
      for (const auto& p : j["path"])
        std::printf("  %-16s %-20s on %-10s %s at %9.5f %9.5f %9.5f\n",
                    p["name"].get<std::string>().c_str(), p["type"].get<std::string>().c_str(),
                    p["body"].get<std::string>().c_str(),
                    p["active"].get<bool>() ? "active  " : "inactive", p["ground"][0].get<double>(),
                    p["ground"][1].get<double>(), p["ground"][2].get<double>());
      for (const auto& c : moment_arms)
        std::printf("  moment arm about %s: %.6f m\n", c.c_str(), j["moment_arm"][c].get<double>());
    }
    return 0;
  });
}
