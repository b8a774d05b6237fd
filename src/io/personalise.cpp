// Personalised OpenSim models: muscle maps, the labels of a bsfit --labels report, the forces
// and the model copy with them (include/bsolid/io/personalise.hpp).
#include <bsolid/errors.hpp>
#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/limits.hpp>
#include <bsolid/io/personalise.hpp>

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "io/json_util.hpp"

namespace bsolid::io {

namespace {

using tinyxml2::XMLElement;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> tokens(const std::string& normalised) {
  std::vector<std::string> out;
  std::string t;
  std::istringstream in(normalised);
  while (std::getline(in, t, '_'))
    if (!t.empty()) out.push_back(t);
  return out;
}

// Splits one CSV line into fields: double-quoted fields may hold commas ("" is a quote).
// Returns false for an unterminated quote.
bool split_csv(const std::string& line, std::vector<std::string>& fields) {
  fields.clear();
  std::string f;
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        f += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        f += c;
      }
    } else if (c == '"' && f.find_first_not_of(" \t") == std::string::npos && !was_quoted) {
      f.clear();
      quoted = was_quoted = true;
    } else if (c == ',') {
      fields.push_back(f);
      f.clear();
      was_quoted = false;
    } else {
      f += c;
    }
  }
  if (quoted) return false;
  fields.push_back(f);
  for (auto& s : fields) {
    const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
    s = a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
  }
  return true;
}

std::string muscle_with_side(const std::string& muscle, char side) {
  return side ? muscle + "_" + side : muscle;
}

double metres_per_unit(const std::string& units, const detail::Node& where) {
  if (units == "mm") return 1e-3;
  if (units == "cm") return 1e-2;
  if (units == "m") return 1.0;
  where.fail("unknown units \"" + units + "\" (known: mm, cm, m)");
}

std::string name_of(const XMLElement* e) {
  const char* n = e->Attribute("name");
  return n ? n : "";
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

std::string normalise_label_name(const std::string& name) {
  std::string out;
  bool gap = false;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      if (gap && !out.empty()) out += '_';
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      gap = false;
    } else {
      gap = true;
    }
  }
  return out;
}

LabelSide label_side(const std::string& name) {
  auto t = tokens(normalise_label_name(name));
  LabelSide out;
  for (std::size_t i = 0; i < t.size() && !out.side; ++i)
    if (t[i] == "left" || t[i] == "right") {
      out.side = t[i][0];
      t.erase(t.begin() + static_cast<std::ptrdiff_t>(i));
    }
  if (!out.side && t.size() > 1) {
    for (std::size_t i : {t.size() - 1, std::size_t{0}})
      if (t[i] == "l" || t[i] == "r") {
        out.side = t[i][0];
        t.erase(t.begin() + static_cast<std::ptrdiff_t>(i));
        break;
      }
  }
  for (const auto& s : t) out.base += (out.base.empty() ? "" : "_") + s;
  return out;
}

MuscleMap read_muscle_map(const std::filesystem::path& path) {
  check_input_file(path);
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw DataError(file, "", "cannot open the muscle map");
  MuscleMap map{file, {}};
  std::string line;
  int n = 0;
  bool header = false;
  std::map<std::string, int> muscle_line;  // muscle -> the line that maps it
  std::set<std::pair<std::string, std::string>> rows;
  std::vector<std::string> f;
  const auto fail = [&](const std::string& why) -> void {
    throw DataError(file, "line " + std::to_string(n), why);
  };
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 BOM
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    if (!split_csv(line, f)) fail("a quoted field is not closed");
    if (!header) {
      if (f.size() != 2 || lower(f[0]) != "label" || lower(f[1]) != "muscle")
        fail("expected the header \"label,muscle\" before the rows, got \"" + line + "\"");
      header = true;
      continue;
    }
    if (f.size() != 2)
      fail("expected 2 fields (label,muscle), got " + std::to_string(f.size()) + ": \"" + line +
           "\"");
    if (f[0].empty()) fail("the label name is empty");
    if (f[1].empty()) fail("the muscle name is empty (label \"" + f[0] + "\")");
    if (f[1].find_first_of(" \t,\"") != std::string::npos)
      fail("\"" + f[1] + "\" is not a model muscle name (no spaces, commas or quotes)");
    const LabelSide s = label_side(f[0]);
    if (s.base.empty()) fail("the label name \"" + f[0] + "\" has no letters or digits");
    // A label that names its side is matched as written, its muscle taken as written too.
    MuscleMapRow row{s.side ? normalise_label_name(f[0]) : s.base, f[1], n};
    if (!rows.insert({row.label, row.muscle}).second)
      fail("the row " + row.label + "," + row.muscle + " is there twice");
    const auto [it, fresh] = muscle_line.emplace(row.muscle, n);
    if (!fresh)
      fail("muscle " + row.muscle + " is already mapped from another label on line " +
           std::to_string(it->second) + " (each muscle takes its volume from one label)");
    map.rows.push_back(std::move(row));
  }
  if (!header) throw DataError(file, "", "no header \"label,muscle\": not a muscle map");
  if (map.rows.empty()) throw DataError(file, "", "the muscle map has no rows");
  return map;
}

std::vector<FittedLabel> read_fitted_labels(const std::filesystem::path& path) {
  check_input_file(path);
  const std::string file = path.string();
  const detail::json j = detail::parse_json_file(path);
  const detail::Node root{j, file, ""};
  if (!root.has("labels") || !root.has("units"))
    root.fail("expected the report of bsfit --labels ... --json (keys \"labels\" and \"units\")");
  const double m = metres_per_unit(root["units"].string(), root["units"]);
  const detail::Node labels = root["labels"];
  labels.array();
  std::vector<FittedLabel> out;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const detail::Node e = labels[i];
    FittedLabel l;
    if (!e["label"].value.is_number_integer()) e["label"].fail("expected an integer label");
    l.label = e["label"].value.get<long long>();
    l.name = e["name"].string();
    l.status = e["status"].string();
    if (e.has("why")) l.why = e["why"].string();
    if (l.status == "fitted") {
      l.volume = e["volume"].number() * m * m * m;
      if (!(l.volume > 0)) e["volume"].fail("a fitted label's volume must be positive");
      if (e.has("cut_by_field_of_view"))
        l.cut_by_field_of_view = e["cut_by_field_of_view"].boolean();
    }
    out.push_back(std::move(l));
  }
  return out;
}

std::map<std::string, double> Personalisation::forces() const {
  std::map<std::string, double> out;
  for (const auto& c : changed) out[c.muscle] = c.new_force;
  return out;
}

namespace {

using MusclesByName = std::map<std::string, const OsimMuscle*>;

// Every row names a muscle of the model, as written or with a side.
void check_map_muscles(const MuscleMap& map, const MusclesByName& muscles,
                       const std::string& model_file) {
  for (const auto& r : map.rows)
    if (!muscles.count(r.muscle) && !muscles.count(r.muscle + "_r") &&
        !muscles.count(r.muscle + "_l"))
      throw DataError(map.file, "line " + std::to_string(r.line),
                      "muscle " + r.muscle + " (nor " + r.muscle + "_r, " + r.muscle +
                          "_l) is not a muscle of " + model_file);
}

// The model muscles a label gives volume to, and the names the map gives it that the model lacks.
struct LabelTargets {
  bool in_map = false;  // a row of the map matches the label
  std::vector<const OsimMuscle*> found;
  std::vector<std::string> absent;
};

// A row matched by the label's whole name keeps its muscle as written; one matched without the
// side gets the side's suffix.
LabelTargets label_targets(const FittedLabel& l, const MuscleMap& map,
                           const MusclesByName& muscles) {
  const LabelSide s = label_side(l.name);
  const std::string whole = normalise_label_name(l.name);
  LabelTargets out;
  for (const auto& r : map.rows) {
    if (r.label != whole && !(s.side && r.label == s.base)) continue;
    out.in_map = true;
    const std::string name = r.label == whole ? r.muscle : muscle_with_side(r.muscle, s.side);
    const auto it = muscles.find(name);
    if (it == muscles.end())
      out.absent.push_back(name);
    else
      out.found.push_back(it->second);
  }
  return out;
}

// The muscles' original forces, once each has what its PCSA needs: a positive optimal fibre
// length and a pennation below 90 degrees.
std::vector<double> original_forces(const std::vector<const OsimMuscle*>& targets,
                                    const std::string& model_file) {
  std::vector<double> old;
  for (const auto* m : targets) {
    if (!(std::isfinite(m->optimal_fiber_length) && m->optimal_fiber_length > 0))
      throw DataError(model_file, "ForceSet/" + m->type + "[" + m->name + "]",
                      "muscle " + m->name + " has no positive optimal_fiber_length");
    const double alpha =
        std::isfinite(m->pennation_angle_at_optimal) ? m->pennation_angle_at_optimal : 0.0;
    if (!(std::abs(alpha) < std::numbers::pi / 2))
      throw DataError(model_file, "ForceSet/" + m->type + "[" + m->name + "]",
                      "muscle " + m->name + ": pennation_angle_at_optimal " + number_text(alpha) +
                          " rad is not below 90 degrees");
    old.push_back(m->max_isometric_force);
  }
  return old;
}

// Each muscle's share of the label's volume: a label over several muscles is split by their
// original forces, which must then be usable as weights.
std::vector<double> label_shares(const FittedLabel& l,
                                 const std::vector<const OsimMuscle*>& targets,
                                 const std::vector<double>& old, const std::string& model_file) {
  std::vector<double> shares{1.0};
  if (targets.size() > 1) {
    shares = volume_shares(old);
    if (shares.empty() ||
        std::any_of(old.begin(), old.end(), [](double f) { return !std::isfinite(f) || f < 0; })) {
      std::string list;
      for (std::size_t i = 0; i < targets.size(); ++i)
        list += (i ? ", " : "") + targets[i]->name + " " +
                (std::isfinite(old[i]) ? number_text(old[i]) + " N" : "none");
      throw DataError(model_file, "ForceSet",
                      "label " + l.name + " is split over " + std::to_string(targets.size()) +
                          " muscles by their max_isometric_force, but theirs (" + list +
                          ") are not non-negative numbers with a positive sum");
    }
  }
  return shares;
}

PersonalisedMuscle personalised_muscle(const OsimMuscle& m, const FittedLabel& l, double share,
                                       double specific_tension) {
  PersonalisedMuscle p;
  p.muscle = m.name;
  p.label = l.name;
  p.label_volume = l.volume;
  p.share = share;
  p.volume = l.volume * share;
  p.optimal_fiber_length = m.optimal_fiber_length;
  p.pennation_angle_at_optimal =
      std::isfinite(m.pennation_angle_at_optimal) ? m.pennation_angle_at_optimal : 0.0;
  p.pcsa = pcsa(p.volume, p.pennation_angle_at_optimal, p.optimal_fiber_length);
  p.old_force = m.max_isometric_force;
  p.new_force = max_isometric_force(p.pcsa, specific_tension);
  p.cut_by_field_of_view = l.cut_by_field_of_view;
  return p;
}

// One label of the fit: its muscles' new forces into out.changed, or why it gave none.
// why_unchanged takes, for the muscles of a label that was not fitted, the label's status.
void personalise_label(const FittedLabel& l, const MuscleMap& map, const MusclesByName& muscles,
                       const std::string& model_file, Personalisation& out,
                       std::map<std::string, std::string>& why_unchanged) {
  const LabelTargets t = label_targets(l, map, muscles);
  if (!t.in_map) {
    out.unused_labels.push_back({l.name, "not in the map " + map.file});
    return;
  }
  if (l.status != "fitted") {
    for (const auto* m : t.found)
      why_unchanged[m->name] =
          "its label " + l.name + " was " + l.status + (l.why.empty() ? "" : ": " + l.why);
    out.unused_labels.push_back({l.name, l.status + (l.why.empty() ? "" : ": " + l.why)});
    return;
  }
  if (!t.absent.empty()) {
    std::string list;
    for (const auto& a : t.absent) list += (list.empty() ? "" : ", ") + a;
    out.notes.push_back("label " + l.name + ": the model has no " + list);
  }
  if (t.found.empty()) {
    out.unused_labels.push_back({l.name, "the model has none of its muscles"});
    return;
  }
  const std::vector<double> old = original_forces(t.found, model_file);
  const std::vector<double> shares = label_shares(l, t.found, old, model_file);
  for (std::size_t i = 0; i < t.found.size(); ++i)
    out.changed.push_back(personalised_muscle(*t.found[i], l, shares[i], out.specific_tension));
  if (l.cut_by_field_of_view)
    out.notes.push_back("label " + l.name +
                        " is cut by the field of view: its volume, and so the force of its "
                        "muscles, is only the part in view");
}

// Every muscle of the model whose force was not set, in model order, and why.
std::vector<UnchangedMuscle> unchanged_muscles(
    const OsimModel& model, const MuscleMap& map, const std::vector<PersonalisedMuscle>& changed,
    const std::map<std::string, std::string>& why_unchanged) {
  std::set<std::string> set;
  for (const auto& c : changed) set.insert(c.muscle);
  std::set<std::string> in_map;
  for (const auto& r : map.rows)
    for (const std::string& name : {r.muscle, r.muscle + "_r", r.muscle + "_l"})
      in_map.insert(name);
  std::vector<UnchangedMuscle> out;
  for (const auto& m : model.muscles()) {
    if (set.count(m.name)) continue;
    const auto w = why_unchanged.find(m.name);
    out.push_back({m.name, w != why_unchanged.end() ? w->second
                           : in_map.count(m.name)   ? "mapped, but its label is not in the fit"
                                                    : "no label in the map"});
  }
  return out;
}

}  // namespace

Personalisation personalise(const OsimModel& model, const MuscleMap& map,
                            const std::vector<FittedLabel>& labels, double specific_tension) {
  if (!(specific_tension > 0) || !std::isfinite(specific_tension))
    throw Error("the specific tension must be a positive number of N/cm^2");
  const std::string model_file = model.file().string();
  MusclesByName muscles;
  for (const auto& m : model.muscles()) muscles[m.name] = &m;
  check_map_muscles(map, muscles, model_file);
  Personalisation out;
  out.specific_tension = specific_tension;
  std::map<std::string, std::string> why_unchanged;  // muscle -> why, for mapped muscles
  for (const auto& l : labels) personalise_label(l, map, muscles, model_file, out, why_unchanged);
  out.unchanged = unchanged_muscles(model, map, out.changed, why_unchanged);
  return out;
}

void write_osim_forces(const OsimModel& model, const std::map<std::string, double>& forces,
                       const std::filesystem::path& out) {
  for (const auto& [name, f] : forces) {
    model.muscle(name);  // throws for an unknown name
    if (!std::isfinite(f) || f < 0)
      throw Error(name + ": max_isometric_force " + number_text(f) + " is not a force");
  }
  const std::string file = model.file().string();
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS)
    throw DataError(file, "", std::string("not readable XML: ") + doc.ErrorStr());
  XMLElement* root = doc.RootElement();
  XMLElement* m = root ? root->FirstChildElement("Model") : nullptr;
  XMLElement* set = m ? m->FirstChildElement("ForceSet") : nullptr;
  XMLElement* objects = set ? set->FirstChildElement("objects") : nullptr;
  if (!objects) throw DataError(file, "ForceSet", "no ForceSet/objects (the file changed?)");
  std::set<std::string> done;
  for (XMLElement* e = objects->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const auto it = forces.find(name_of(e));
    if (it == forces.end() || !e->FirstChildElement("GeometryPath")) continue;
    XMLElement* f = e->FirstChildElement("max_isometric_force");
    if (!f) {
      f = doc.NewElement("max_isometric_force");
      e->InsertFirstChild(f);
    }
    f->SetText(number_text(it->second).c_str());
    done.insert(it->first);
  }
  for (const auto& [name, f] : forces)
    if (!done.count(name))
      throw DataError(file, "ForceSet", "muscle " + name + " is not in the file (it changed?)");
  write_atomically(out, [&](const std::filesystem::path& tmp) {
    if (doc.SaveFile(tmp.string().c_str()) != tinyxml2::XML_SUCCESS)
      throw Error(out.string() + ": cannot write: " + doc.ErrorStr());
  });
}

}  // namespace bsolid::io
