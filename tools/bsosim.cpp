// bsosim: what an OpenSim model (.osim) holds, and its bodies and muscle paths posed in ground.
#include <bsolid/errors.hpp>
#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/osim.hpp>
#include <bsolid/io/personalise.hpp>
#include <bsolid/io/solid_file.hpp>
#include <bsolid/nesting.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common.hpp"

namespace {

using namespace bsolid;
constexpr double kDeg = 180 / std::numbers::pi;

// The command line, as parsed (add_options says what each means).
struct Options {
  std::string input;
  std::vector<std::string> given, muscles, moment_arms;
  int sweep = 0;
  bool as_json = false;
  std::string solid_file, solid_frame, bodies_text, new_name, type = "Millard2012EquilibriumMuscle",
                                                              into, path_from, placed_file;
  std::string fit_file, map_file;
  int sections = 11;
  double split = 1, tension = 60;
  std::optional<double> sarcomere;
  std::size_t fibres = 200;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("model", o.input, "OpenSim model (.osim)")->required();
  app.add_option("--coordinate", o.given,
                 "NAME=VALUE, degrees for a rotational coordinate, metres otherwise; repeatable");
  app.add_option("--muscle", o.muscles, "print this muscle's path in ground; repeatable");
  app.add_option("--moment-arm", o.moment_arms,
                 "with --muscle: the moment arm -dL/dq about this coordinate; repeatable");
  app.add_option("--sweep", o.sweep,
                 "with --moment-arm: also at N evenly spaced values over the coordinate's range")
      ->check(CLI::Range(2, 10000));
  app.add_flag("--json", o.as_json, "print one JSON object instead of text");
  auto* solid_opt = app.add_option(
      "--solid", o.solid_file,
      "a muscle solid (bsolid .json): its centroid curve becomes a new muscle's path");
  auto* personalise_opt =
      app.add_option("--personalise", o.fit_file,
                     "a subject's fit (the report of bsfit SEG --labels all --json): set each "
                     "mapped muscle's max_isometric_force from its label's volume, PCSA = V "
                     "cos(pennation) / optimal_fiber_length x --specific-tension")
          ->check(tools::check_path)
          ->excludes(solid_opt);
  app.add_option("--map", o.map_file,
                 "with --personalise: the muscle map, CSV label,muscle (data/maps/)")
      ->check(tools::check_path)
      ->needs(personalise_opt);
  personalise_opt->needs("--map");
  auto* bodies_opt =
      app.add_option("--bodies", o.bodies_text, "with --solid: ORIGIN,INSERTION bodies");
  app.add_option("--solid-frame", o.solid_frame,
                 "with --solid: the body whose frame, at the pose of "
                 "--coordinate, holds the solid's coordinates (default: the "
                 "origin body); with --placed, the frame it is written in "
                 "(default: ground)");
  auto* sections_opt = app.add_option("--sections", o.sections,
                                      "with --solid: cross-sections on the path (default 11)")
                           ->check(CLI::Range(2, 1000));
  auto* split_opt = app.add_option("--split", o.split,
                                   "with --solid: sections at w >= SPLIT move with the insertion "
                                   "body (default 1: the insertion section only)")
                        ->check(CLI::Range(0.0, 1.0));
  auto* path_from_opt = app.add_option(
      "--path-from", o.path_from,
      "with --solid: the new muscle's path is a copy of this muscle's (for a fibre-set solid, "
      "whose w cross-sections are not transverse), instead of the solid's centroid curve");
  path_from_opt->excludes(bodies_opt, sections_opt, split_opt);
  app.add_option("--placed", o.placed_file,
                 "with --path-from: also write the solid moved onto that path at the pose of "
                 "--coordinate (its line of action along the path, its origin end at the path's "
                 "first point), in ground, in the solid's units")
      ->needs(path_from_opt);
  app.add_option("--name", o.new_name, "with --solid: the new muscle's name (default: the file's)");
  app.add_option("--muscle-type", o.type,
                 "with --solid: Millard2012EquilibriumMuscle (default) or "
                 "Thelen2003Muscle")
      ->check(CLI::IsMember({"Millard2012EquilibriumMuscle", "Thelen2003Muscle"}));
  app.add_option("--specific-tension", o.tension,
                 "with --solid or --personalise: N/cm^2 for the maximum isometric force (default "
                 "60)")
      ->check(tools::check_positive);
  app.add_option("--sarcomere-length", o.sarcomere,
                 "with --solid: measured sarcomere length in um, normalising the fibre length "
                 "to 2.7 um (optimal fibre length)")
      ->check(tools::check_positive);
  app.add_option("--fibres", o.fibres, "with --solid: fibres sampled for the architecture (200)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--into", o.into,
                 "with --solid: write a copy of the model with the new muscle (in place of a "
                 "force of the same name) to this .osim; with --personalise, with the new "
                 "forces");
}

nlohmann::json transform_json(const io::RigidTransform& x) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r)
    rows.push_back({x.rotation[0][r], x.rotation[1][r], x.rotation[2][r]});  // GLM: [col][row]
  return {{"rotation", rows}, {"translation", {x.translation.x, x.translation.y, x.translation.z}}};
}

double metres_per_unit(const std::string& units) {
  if (units == "mm") return 1e-3;
  if (units == "cm") return 1e-2;
  if (units == "m") return 1.0;
  throw Error("unknown units \"" + units + "\" (bsosim knows mm, cm, m)");
}

// --- --personalise -----------------------------------------------------------------------------

void print_personalisation_json(const io::OsimModel& model, const io::Personalisation& p,
                                const Options& o) {
  nlohmann::json j;
  j["model"] = model.name();
  j["model_file"] = model.file().string();
  j["fit"] = o.fit_file;
  j["map"] = o.map_file;
  j["written"] = o.into;
  j["specific_tension_n_per_cm2"] = o.tension;
  j["muscles"] = nlohmann::json::array();
  for (const auto& c : p.changed)
    j["muscles"].push_back({{"muscle", c.muscle},
                            {"label", c.label},
                            {"label_volume_cm3", c.label_volume * 1e6},
                            {"share", c.share},
                            {"volume_cm3", c.volume * 1e6},
                            {"optimal_fiber_length", c.optimal_fiber_length},
                            {"pennation_angle_at_optimal", c.pennation_angle_at_optimal},
                            {"pcsa_cm2", c.pcsa * 1e4},
                            {"old_max_isometric_force", c.old_force},
                            {"max_isometric_force", c.new_force},
                            {"ratio", c.old_force > 0 ? nlohmann::json(c.new_force / c.old_force)
                                                      : nlohmann::json(nullptr)},
                            {"cut_by_field_of_view", c.cut_by_field_of_view}});
  j["unchanged"] = nlohmann::json::array();
  for (const auto& u : p.unchanged)
    j["unchanged"].push_back({{"muscle", u.muscle}, {"why", u.why}});
  j["unused_labels"] = nlohmann::json::array();
  for (const auto& u : p.unused_labels)
    j["unused_labels"].push_back({{"label", u.label}, {"why", u.why}});
  j["notes"] = p.notes;
  std::printf("%s\n", j.dump(1).c_str());
}

void print_personalisation(const io::OsimModel& model, const io::Personalisation& p,
                           const Options& o) {
  std::printf("model        %s (%s)\n", model.name().c_str(), model.file().string().c_str());
  std::printf("personalised %zu of %zu muscles from %s by %s, %.4g N/cm^2\n", p.changed.size(),
              model.muscles().size(), o.fit_file.c_str(), o.map_file.c_str(), o.tension);
  std::printf("  %-14s %-28s %9s %6s %8s %7s %9s %10s %10s\n", "muscle", "label", "V cm^3", "share",
              "L_opt m", "alpha", "PCSA cm^2", "old F N", "new F N");
  for (const auto& c : p.changed)
    std::printf("  %-14s %-28s %9.4g %6.3f %8.4g %7.4g %9.4g %10.6g %10.6g%s\n", c.muscle.c_str(),
                c.label.c_str(), c.volume * 1e6, c.share, c.optimal_fiber_length,
                c.pennation_angle_at_optimal, c.pcsa * 1e4, c.old_force, c.new_force,
                c.cut_by_field_of_view ? "  (label cut by the field of view)" : "");
  // The muscles left as they were, grouped by why ("no label in the map" first).
  std::vector<std::pair<std::string, std::vector<std::string>>> groups{{"no label in the map", {}}};
  for (const auto& u : p.unchanged) {
    auto g =
        std::find_if(groups.begin(), groups.end(), [&](const auto& x) { return x.first == u.why; });
    if (g == groups.end()) g = groups.insert(groups.end(), {u.why, {}});
    g->second.push_back(u.muscle);
  }
  for (const auto& [why, names] : groups)
    std::printf("unchanged    %zu muscles, %s: %s\n", names.size(), why.c_str(),
                tools::join(names, " ").c_str());
  for (const auto& u : p.unused_labels)
    std::printf("unused label %s: %s\n", u.label.c_str(), u.why.c_str());
  for (const auto& n : p.notes) std::printf("note         %s\n", n.c_str());
  if (!o.into.empty()) std::printf("written      %s\n", o.into.c_str());
}

// The mapped muscles' forces from a subject's volumes, into a copy of the model (--into).
int personalise(const io::OsimModel& model, const Options& o) {
  if (!o.given.empty() || !o.muscles.empty() || !o.bodies_text.empty() || !o.path_from.empty())
    throw std::invalid_argument(
        "--personalise takes only --map, --into, --specific-tension and --json");
  const io::MuscleMap map = io::read_muscle_map(o.map_file);
  const std::vector<io::FittedLabel> labels = io::read_fitted_labels(o.fit_file);
  if (!o.into.empty()) io::check_writable(o.into);
  const io::Personalisation p = io::personalise(model, map, labels, o.tension);
  if (!o.into.empty()) io::write_osim_forces(model, p.forces(), o.into);
  if (o.as_json)
    print_personalisation_json(model, p, o);
  else
    print_personalisation(model, p, o);
  return 0;
}

// --- --solid -----------------------------------------------------------------------------------

// A muscle made of a solid (--solid), with what the report says of it.
struct NewMuscle {
  io::SolidMuscle made;
  double metres = 1;                            // per unit of the solid
  std::string solid_units;                      // the solid file's
  std::optional<io::SolidPlacement> placement;  // with --placed
};

// How muscle_from_solid makes the muscle: on --bodies (the solid in --solid-frame, default the
// origin body) or on a copy of --path-from's path; checks that the bodies and muscles named exist.
io::SolidMuscleOptions solid_muscle_options(const io::OsimModel& model, const Options& o) {
  io::SolidMuscleOptions m;
  if (o.path_from.empty()) {
    const auto comma = o.bodies_text.find(',');
    if (comma == std::string::npos || o.bodies_text.find(',', comma + 1) != std::string::npos)
      throw std::invalid_argument(
          "--solid needs --bodies ORIGIN,INSERTION (or --path-from MUSCLE)");
    m.bodies = {o.bodies_text.substr(0, comma), o.bodies_text.substr(comma + 1)};
    for (const auto& b : m.bodies) model.body(b);
    m.frame = o.solid_frame.empty() ? m.bodies[0] : o.solid_frame;
    model.body(m.frame);
  } else {
    model.muscle(o.path_from);
    if (!o.solid_frame.empty()) model.body(o.solid_frame);
    if (!o.solid_frame.empty() && o.placed_file.empty())
      throw std::invalid_argument("with --path-from, --solid-frame is the frame of --placed");
    m.path_from = o.path_from;
  }
  m.name = o.new_name.empty() ? std::filesystem::path(o.solid_file).stem().string() : o.new_name;
  m.sections = o.sections;
  m.split = o.split;
  m.type = o.type;
  m.specific_tension = o.tension;
  m.sarcomere_length = o.sarcomere;
  m.fibres = o.fibres;
  return m;
}

// --placed: the solid moved onto --path-from's path at the pose `q`, written in --solid-frame
// (default ground).
io::SolidPlacement write_placed(const io::OsimModel& model, const io::OsimCoordinates& q,
                                const io::SolidsFile& f, const NewMuscle& m, const Options& o) {
  io::SolidPlacement placement = io::place_on_path(model, q, f.regions, o.path_from, m.metres,
                                                   m.made.line_of_action, m.made.centroid);
  io::SolidsFile moved = f;
  io::RigidTransform to_frame = placement.transform;  // ground, in the solid's units
  if (!o.solid_frame.empty()) {
    io::RigidTransform frame = model.pose(q).at(o.solid_frame);
    frame.translation /= m.metres;
    to_frame = frame.inverse() * to_frame;
  }
  for (auto& r : moved.regions)
    r.solid = affine_image(r.solid, to_frame.rotation, to_frame.translation);
  moved.source = o.solid_file + ", placed on " + o.path_from + "'s path in " + model.name() + " (" +
                 (o.solid_frame.empty() ? std::string("ground") : o.solid_frame) + " frame)";
  io::write_solids(o.placed_file, moved);
  return placement;
}

// The muscle made of --solid at the pose `q`; writes --placed and --into.
NewMuscle add_solid_muscle(const io::OsimModel& model, const io::OsimCoordinates& q,
                           const Options& o) {
  io::SolidMuscleOptions options = solid_muscle_options(model, o);
  if (!o.into.empty()) io::check_writable(o.into);
  if (!o.placed_file.empty()) io::check_writable(o.placed_file);
  const io::SolidsFile f = io::read_solids(o.solid_file);
  io::require_volume(f, o.solid_file, "a muscle's architecture");
  NewMuscle m;
  options.metres_per_unit = m.metres = metres_per_unit(f.units);
  m.solid_units = f.units;
  m.made = io::muscle_from_solid(model, q, f.regions, options);
  for (const auto& note : m.made.notes) std::fprintf(stderr, "bsosim: note: %s\n", note.c_str());
  if (!o.placed_file.empty()) m.placement = write_placed(model, q, f, m, o);
  if (!o.into.empty()) io::write_osim_with_muscle(model, m.made.muscle, o.into);
  return m;
}

// --- the report: the model posed, its muscles' paths and moment arms ----------------------------

using BodyPoses = std::map<std::string, io::RigidTransform>;  // OsimModel::pose

nlohmann::json new_muscle_json(const NewMuscle& n, const Options& o) {
  const Architecture& a = n.made.architecture;
  const auto& m = n.made.muscle;
  const double metres = n.metres;
  return {{"name", m.name},
          {"type", m.type},
          {"max_isometric_force", m.max_isometric_force},
          {"optimal_fiber_length", m.optimal_fiber_length},
          {"pennation_angle_at_optimal", m.pennation_angle_at_optimal},
          {"tendon_slack_length", m.tendon_slack_length},
          {"max_contraction_velocity", m.max_contraction_velocity},
          {"ignore_tendon_compliance", m.ignore_tendon_compliance},
          {"reference_length", n.made.reference_length},
          {"pcsa_cm2", a.pcsa * metres * metres * 1e4},
          {"specific_tension_n_per_cm2", o.tension},
          {"mean_fibre_length", a.length.mean * metres},
          {"mean_pennation", a.pennation.mean},
          {"volume_cm3", a.volume * std::pow(metres * 100, 3)},
          {"section_w", n.made.section_w},
          {"path_from", o.path_from},
          {"written", o.into}};
}

nlohmann::json placement_json(const io::SolidPlacement& pl, const Options& o) {
  return {{"file", o.placed_file},
          {"transform", transform_json(pl.transform)},
          {"line_of_action", {pl.line_of_action.x, pl.line_of_action.y, pl.line_of_action.z}},
          {"path_direction", {pl.path_direction.x, pl.path_direction.y, pl.path_direction.z}},
          {"path_span", pl.path_span},
          {"solid_extent", pl.solid_extent}};
}

// One muscle at the pose `q`: its parameters, its path in ground, and its moment arms about
// --moment-arm's coordinates (with --sweep, over each coordinate's range).
nlohmann::json muscle_json(const io::OsimModel& model, const std::string& name,
                           const io::OsimCoordinates& q, const Options& o) {
  const io::OsimMuscle& m = model.muscle(name);
  const auto posed = model.path_in_ground(name, q);
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t i = 0; i < posed.size(); ++i)
    points.push_back({{"name", m.path[i].name},
                      {"type", m.path[i].type},
                      {"body", m.path[i].body},
                      {"active", posed[i].active},
                      {"ground", {posed[i].position.x, posed[i].position.y, posed[i].position.z}}});
  nlohmann::json j = {{"type", m.type},
                      {"length", model.path_length(name, q)},
                      {"wrap_objects", m.wrap_objects},
                      {"max_isometric_force", m.max_isometric_force},
                      {"optimal_fiber_length", m.optimal_fiber_length},
                      {"tendon_slack_length", m.tendon_slack_length},
                      {"pennation_angle_at_optimal", m.pennation_angle_at_optimal},
                      {"path", points}};
  for (const auto& c : o.moment_arms) {
    j["moment_arm"][c] = model.moment_arm(name, c, q);
    try {
      j["geometric_moment_arm"][c] = model.geometric_moment_arm(name, c, q);
    } catch (const Error& e) {
      j["geometric_moment_arm"][c] = e.what();  // why there is none
    }
    if (o.sweep >= 2) {
      const auto& co = model.coordinate(c);
      nlohmann::json s = nlohmann::json::array();
      for (int k = 0; k < o.sweep; ++k) {
        io::OsimCoordinates qk = q;
        qk[c] = co.range[0] + (co.range[1] - co.range[0]) * k / (o.sweep - 1);
        s.push_back({qk[c], model.moment_arm(name, c, qk), model.path_length(name, qk)});
      }
      j["sweep"][c] = s;  // [value, moment arm, length] rows
    }
  }
  return j;
}

// Everything the report says, text or --json: the bodies posed in ground, the new muscle, the
// --muscle paths.
nlohmann::json report_json(const io::OsimModel& model, const io::OsimCoordinates& q,
                           const BodyPoses& pose, const std::optional<NewMuscle>& made,
                           const Options& o) {
  nlohmann::json out;
  out["model"] = model.name();
  if (made) {
    out["new_muscle"] = new_muscle_json(*made, o);
    if (made->placement) out["placed"] = placement_json(*made->placement, o);
  }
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
  for (const auto& name : o.muscles) out["muscles"][name] = muscle_json(model, name, q, o);
  return out;
}

void print_new_muscle(const NewMuscle& n, const nlohmann::json& j, const Options& o) {
  const io::OsimMuscle& m = n.made.muscle;
  std::printf(
      "new muscle   %s (%s) from %s: %zu path points %s\n"
      "  max_isometric_force %.6g N (PCSA %.4g cm^2 x %.4g N/cm^2)\n"
      "  optimal_fiber_length %.6g m, pennation_angle_at_optimal %.6g rad (%.4g deg)\n"
      "  tendon_slack_length %.6g m (path %.6g m at the reference pose - L_opt cos(pennation))"
      "\n",
      m.name.c_str(), m.type.c_str(), o.solid_file.c_str(), m.path.size(),
      (o.path_from.empty() ? "on " + o.bodies_text : "copied from " + o.path_from).c_str(),
      j["max_isometric_force"].get<double>(), j["pcsa_cm2"].get<double>(), o.tension,
      j["optimal_fiber_length"].get<double>(), j["pennation_angle_at_optimal"].get<double>(),
      j["pennation_angle_at_optimal"].get<double>() * kDeg, j["tendon_slack_length"].get<double>(),
      n.made.reference_length);
  if (m.ignore_tendon_compliance)
    std::printf("  rigid tendon (ignore_tendon_compliance): shorter than the fibres\n");
  if (!o.into.empty()) std::printf("  written into a copy of the model: %s\n", o.into.c_str());
  if (n.placement)
    std::printf("  solid placed on the path (%.4g of %.4g %s along it): %s\n",
                n.placement->solid_extent, n.placement->path_span, n.solid_units.c_str(),
                o.placed_file.c_str());
}

void print_bodies(const io::OsimModel& model, const BodyPoses& pose) {
  int conditional = 0, moving = 0, wrapped = 0;
  for (const auto& m : model.muscles()) {
    wrapped += m.wrap_objects > 0;
    for (const auto& p : m.path) {
      conditional += p.type == "ConditionalPathPoint";
      moving += p.type == "MovingPathPoint";
    }
  }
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
    std::printf("  %-12s at %9.5f %9.5f %9.5f m, %zu mesh(es)%s\n", b.name.c_str(), x.translation.x,
                x.translation.y, x.translation.z, b.meshes.size(),
                missing ? (", " + std::to_string(missing) + " not found").c_str() : "");
  }
}

void print_muscle(const std::string& name, const nlohmann::json& j, const Options& o) {
  std::printf("%s: %s, length %.6f m, %zu path points\n", name.c_str(),
              j["type"].get<std::string>().c_str(), j["length"].get<double>(), j["path"].size());
  for (const auto& p : j["path"])
    std::printf("  %-16s %-20s on %-10s %s at %9.5f %9.5f %9.5f\n",
                p["name"].get<std::string>().c_str(), p["type"].get<std::string>().c_str(),
                p["body"].get<std::string>().c_str(),
                p["active"].get<bool>() ? "active  " : "inactive", p["ground"][0].get<double>(),
                p["ground"][1].get<double>(), p["ground"][2].get<double>());
  for (const auto& c : o.moment_arms) {
    const auto& g = j["geometric_moment_arm"][c];
    const std::string geometric = g.is_number()
                                      ? "geometric " + std::to_string(g.get<double>()) + " m"
                                      : g.get<std::string>();
    std::printf("  moment arm about %s: %.6f m (-dL/dq); %s\n", c.c_str(),
                j["moment_arm"][c].get<double>(), geometric.c_str());
  }
}

// The model posed at --coordinate (with the muscle of --solid added first), as text or --json.
int report(io::OsimModel model, const Options& o) {
  io::OsimCoordinates set;
  for (const auto& g : o.given) set.insert(io::parse_coordinate_value(model, g));
  const io::OsimCoordinates q = model.values(set);
  if (o.solid_file.empty() && (!o.bodies_text.empty() || !o.into.empty() || !o.path_from.empty()))
    throw std::invalid_argument("--bodies, --path-from and --into need a --solid");
  // Checked before --into writes anything: a refused command line leaves no file.
  if (!o.moment_arms.empty() && o.muscles.empty())
    throw std::invalid_argument("--moment-arm needs a --muscle");
  for (const auto& c : o.moment_arms) model.coordinate(c);
  std::optional<NewMuscle> made;
  if (!o.solid_file.empty()) {
    made = add_solid_muscle(model, q, o);
    model = model.with_muscle(made->made.muscle);
  }
  for (const auto& m : o.muscles) model.muscle(m);
  const BodyPoses pose = model.pose(q);
  const nlohmann::json out = report_json(model, q, pose, made, o);
  if (o.as_json) {
    std::printf("%s\n", out.dump(1).c_str());
    return 0;
  }
  std::printf("model        %s (%s)\n", model.name().c_str(), o.input.c_str());
  if (made) print_new_muscle(*made, out["new_muscle"], o);
  print_bodies(model, pose);
  for (const auto& name : o.muscles) print_muscle(name, out["muscles"][name], o);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bsosim: an OpenSim model's bodies, joints, coordinates and muscle paths, posed in ground\n"
      "at its default coordinates or at given values. Example: bsosim gait2392.osim\n"
      "--coordinate ankle_angle_r=10 --muscle soleus_r --moment-arm ankle_angle_r --json"};
  Options o;
  add_options(app, o);
  app.set_version_flag("--version", std::string("bsosim ") + BSOLID_VERSION);
  if (const auto code = tools::parse_command_line(app, argc, argv, "bsosim")) return *code;

  return tools::run_tool("bsosim", [&] {
    io::OsimModel model = io::read_osim(o.input);
    return o.fit_file.empty() ? report(std::move(model), o) : personalise(model, o);
  });
}
