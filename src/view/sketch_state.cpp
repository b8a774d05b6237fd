// bssketch's state (sketch_state.hpp): the curves, their undo history, the profiles text and the
// live fit. No VTK here: the window (sketch.cpp) draws what this holds.
#include "sketch_state.hpp"

#include "io/json_util.hpp"

#include <bsolid/errors.hpp>
#include <bsolid/fold_certificate.hpp>
#include <bsolid/io/atomic_write.hpp>
#include <bsolid/io/fit_input.hpp>

#include <algorithm>
#include <cassert>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <utility>

namespace bsolid::view::detail {

namespace {

Point centroid(const std::vector<Point>& p) {
  Point c(0.0);
  for (const Point& x : p) c += x;
  return c / static_cast<double>(std::max<std::size_t>(p.size(), 1));
}

nlohmann::json points_json(const std::vector<Point>& p) {
  nlohmann::json a = nlohmann::json::array();
  for (const Point& x : p) a.push_back({x.x, x.y, x.z});
  return a;
}

// The points of doc[key] (none when absent).
std::vector<Point> read_points(const nlohmann::json& doc, const char* key,
                               const std::string& file) {
  std::vector<Point> out;
  if (!doc.contains(key)) return out;
  const auto& a = doc[key];
  for (std::size_t i = 0; a.is_array() && i < a.size(); ++i) {
    const auto& p = a[i];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
        !p[2].is_number())
      throw DataError(file, std::string("/") + key + "/" + std::to_string(i),
                      "expected a point [x, y, z]");
    out.push_back(Point(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()));
  }
  return out;
}

}  // namespace

const char* SketchState::part_name(Part p) {
  static const char* const names[] = {"origin", "insertion", "axial", "middle"};
  return names[p];
}

SketchState::SketchState(std::filesystem::path save, bool untangle, Lines say, Lines log)
    : save_path_(std::move(save)),
      untangle_(untangle),
      say_(std::move(say)),
      log_(std::move(log)) {}

void SketchState::say(const std::string& line) const {
  if (say_) say_(line);
}

void SketchState::add_bone_file(const std::filesystem::path& path, double scale) {
  bone_files_.push_back({path, scale});
}

void SketchState::load_profiles(const std::filesystem::path& path) {
  const std::string file = path.string();
  // The inputs' parser: its messages name the byte, and a NUL byte does not end the text.
  const nlohmann::json doc = io::detail::parse_json_file(path);
  const io::detail::Node root{doc, file, ""};
  if (!doc.is_object() || !doc.contains("type") || !doc["type"].is_string() ||
      doc["type"] != "profiles")
    throw DataError(file, "/type", "not a profiles file (\"type\": \"profiles\")");
  if (root.has("units")) units_ = root["units"].string();
  if (root.has("name")) name_ = root["name"].string();
  if (doc.contains("fit")) fit_block_ = doc["fit"];
  curves_[Origin] = read_points(doc, "origin", file);
  curves_[Insertion] = read_points(doc, "insertion", file);
  curves_[Middle] = read_points(doc, "middle", file);
  std::vector<Point> axial = read_points(doc, "axial", file);
  // The ends of the axial curve are the loops' centroids in the sketch: keep the inner points.
  if (axial.size() > 2) curves_[Axial].assign(axial.begin() + 1, axial.end() - 1);
  const auto base = path.parent_path();
  if (doc.contains("bones"))
    for (const auto& b : doc["bones"]) {
      if (b.is_string())
        add_bone_file(base / b.get<std::string>(), 1);
      else if (b.is_object() && b.contains("file") && b["file"].is_string() &&
               (!b.contains("scale") || b["scale"].is_number()))
        add_bone_file(base / b["file"].get<std::string>(), b.value("scale", 1.0));
      else
        throw DataError(file, "/bones", "expected a file name or {\"file\": ..., \"scale\": ...}");
    }
}

void SketchState::snap_loops(const io::BoneSet& bones) {
  for (Part p : {Origin, Insertion}) {
    double moved = 0;
    for (Point& x : curves_[p]) {
      const io::SurfacePoint s = bones.closest(x);
      moved = std::max(moved, s.distance);
      x = s.point;
    }
    if (!curves_[p].empty())
      say(std::string("snapped the loaded ") + part_name(p) +
          " points onto the bones (moved up to " + std::to_string(moved) + " " + units_ + ")");
  }
}

void SketchState::push() {
  undo_.push_back(curves_);
  redo_.clear();
}

void SketchState::set_mode(Part p) {
  mode_ = p;
  say(std::string("mode ") + part_name(mode_));
}

void SketchState::add(const Point& p) {
  push();
  curves_[mode_].push_back(p);
  refit();
}

void SketchState::move(int index, const Point& p) {
  assert(index >= 0 && static_cast<std::size_t>(index) < curves_[mode_].size());
  if (!drag_pushed_) push(), drag_pushed_ = true;
  curves_[mode_][index] = p;
}

bool SketchState::end_move() {
  const bool moved = drag_pushed_;
  if (moved) refit();
  drag_pushed_ = false;
  return moved;
}

void SketchState::remove(int index) {
  assert(!curves_[mode_].empty());
  if (index < 0) index = static_cast<int>(curves_[mode_].size()) - 1;
  push();
  curves_[mode_].erase(curves_[mode_].begin() + index);
  say(std::string("deleted ") + part_name(mode_) + " point " + std::to_string(index));
  refit();
}

void SketchState::clear() {
  assert(!curves_[mode_].empty());
  push();
  curves_[mode_].clear();
  say(std::string("cleared the ") + part_name(mode_) + " curve");
  refit();
}

bool SketchState::undo() {
  if (undo_.empty()) return false;
  redo_.push_back(curves_);
  curves_ = undo_.back();
  undo_.pop_back();
  say("undo");
  refit();
  return true;
}

bool SketchState::redo() {
  if (redo_.empty()) return false;
  undo_.push_back(curves_);
  curves_ = redo_.back();
  redo_.pop_back();
  say("redo");
  refit();
  return true;
}

SketchState::KeyEffect SketchState::key(const std::string& sym, bool ctrl,
                                        const std::function<int()>& point_under_cursor) {
  const std::string k =
      sym.size() == 1 ? std::string(1, static_cast<char>(std::tolower(sym[0]))) : sym;
  if (k == "o" || k == "i" || k == "a" || k == "m") {
    set_mode(k == "o" ? Origin : k == "i" ? Insertion : k == "a" ? Axial : Middle);
  } else if ((k == "u" || (ctrl && k == "z")) && !undo_.empty()) {
    undo();
  } else if ((k == "r" || (ctrl && k == "y")) && !redo_.empty()) {
    redo();
  } else if ((k == "x" || k == "Delete" || k == "BackSpace") && !curves_[mode_].empty()) {
    remove(point_under_cursor ? point_under_cursor() : -1);
  } else if (k == "n" && !curves_[mode_].empty()) {
    clear();
  } else if (k == "s") {
    save_reporting_errors();
  } else if (k == "l" || k == "f") {
    (k == "l" ? show_lattice_ : show_fibres_) ^= true;
  } else if (k == "c") {
    return KeyEffect::Camera;
  } else if (k == "h") {
    say("keys: o i a m modes; click adds; drag moves; x delete; n clear; u/r undo/redo; s save; "
        "l lattice; f fibres; c camera; q quit");
  } else if (k == "q" || k == "Escape") {
    return KeyEffect::Quit;
  } else {
    return KeyEffect::None;
  }
  return KeyEffect::Redraw;
}

void SketchState::refit() {
  solid_.reset();
  if (curves_[Origin].size() < 3 || curves_[Insertion].size() < 3) {
    fit_message_ = "solid: needs 3 origin and 3 insertion points";
  } else {
    try {
      const auto t0 = std::chrono::steady_clock::now();
      io::FitOptions how;
      how.allow_folds = true;  // drawn so that the user sees the fold; never written (run_sketch)
      how.untangle = untangle_;
      const io::FitResult r = io::fit_input_text(profiles_text(false), save_path_, how);
      solid_ = r.regions;
      char buf[200];
      std::snprintf(buf, sizeof buf, "solid: %d x %d x %d control points, fitted in %.2f s",
                    r.solid.distinct(0), r.solid.distinct(1), r.solid.distinct(2),
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      fit_message_ = buf;
      certify(r);
    } catch (const Error& e) {
      fit_message_ = std::string("solid: ") + e.what();
    }
  }
  if (!solid_) fold_free_ = false, certificate_.clear(), fold_at_.reset();
  if (log_) log_(fit_message_);
}

// The certificate line of a live fit (its one region) and the place of its worst fold.
void SketchState::certify(const io::FitResult& r) {
  const io::NamedSolid& region = r.regions.front();
  assert(region.certificate);
  const FoldCertificate& c = *region.certificate;
  std::string line = describe(c, units_);
  if (!r.untangling.empty() && r.untangling.front().moved()) {
    char moved[64];
    std::snprintf(moved, sizeof moved, "%.3g", r.untangling.front().boundary_max);
    line =
        "untangled (the boundary moved at most " + std::string(moved) + " " + units_ + "); " + line;
  }
  if (!r.untangling.empty() && r.untangling.front().status == io::Untangling::Status::Failed)
    line = "untangling tried (" + std::to_string(r.untangling.front().rounds) +
           " rounds) and could not prove it fold-free; " + line;
  fold_free_ = c.fold_free();
  certificate_ = line;
  fold_at_.reset();
  if (c.folded()) {
    const MaterialCoords& m = c.folds.front().point;
    fold_at_ = region.solid.evaluate(m.u, m.v, m.w);
    line += "; marked in yellow; not saved as a solid (bsfit refuses it too)";
  }
  fit_message_ += "\n" + line;
}

std::string SketchState::profiles_text(bool as_saved) const {
  nlohmann::json j;
  j["type"] = "profiles";
  j["units"] = units_;
  if (!name_.empty()) j["name"] = name_;
  j["origin"] = points_json(curves_[Origin]);
  j["insertion"] = points_json(curves_[Insertion]);
  std::vector<Point> axial;
  axial.push_back(centroid(curves_[Origin]));
  axial.insert(axial.end(), curves_[Axial].begin(), curves_[Axial].end());
  axial.push_back(centroid(curves_[Insertion]));
  j["axial"] = points_json(axial);
  if (curves_[Middle].size() >= 3) j["middle"] = points_json(curves_[Middle]);
  {
    // Relative to the saved file's folder, as the profiles format reads them. The live fit reads
    // them too, for the bone's normal under each loop (bsfit's leads), but does not snap to them.
    const auto folder = std::filesystem::absolute(save_path_).parent_path();
    nlohmann::json bones = nlohmann::json::array();
    for (const auto& b : bone_files_) {
      std::error_code ec;
      auto rel = std::filesystem::relative(std::filesystem::absolute(b.path), folder, ec);
      const std::string f =
          ec || rel.empty() ? std::filesystem::absolute(b.path).string() : rel.string();
      if (b.scale == 1)
        bones.push_back(f);
      else
        bones.push_back({{"file", f}, {"scale", b.scale}});
    }
    j["bones"] = bones;
  }
  nlohmann::json fit = fit_block_.is_object() ? fit_block_ : nlohmann::json::object();
  // The live fit needs no snapping (the points are on the bones); a saved file keeps the user's.
  if (!as_saved) fit["snap"] = false;
  if (!fit.empty()) j["fit"] = fit;
  return j.dump(1);
}

void SketchState::save() {
  const std::string text = profiles_text(true);
  io::write_atomically(save_path_, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    out << text << "\n";
    if (!out.flush()) throw Error(tmp.string() + ": cannot write the profiles");
  });
  ++saves_;
  save_error_.clear();
  say("saved " + save_path_.string());
}

// A failed save does not end the session: it is counted, said, and the last one's reason kept.
void SketchState::save_reporting_errors() {
  try {
    save();
  } catch (const Error& e) {
    ++failed_saves_;
    save_error_ = e.what();
    say(std::string("cannot save: ") + e.what());
  }
}

void SketchState::report(SketchSummary& s) const {
  s.saves = saves_;
  s.failed_saves = failed_saves_;
  s.save_error = save_error_;
  s.solid_fitted = solid_.has_value();
  s.fold_free = fold_free_;
  s.certificate = certificate_;
}

}  // namespace bsolid::view::detail
