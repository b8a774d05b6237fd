// The "profiles" input (Sect. 6, docs/formats/profiles.md): origin, insertion and axial curves
// (and optionally a middle loop) sketched on the bones, fitted through the profile CVSF
// (include/bsolid/profile_cvsf.hpp). With bone meshes, the origin and insertion points are first
// snapped onto the nearest bone surface.
//
//   { "type": "profiles", "units": "mm", "name": "soleus",
//     "origin": [[x, y, z], ...], "insertion": [...], "axial": [...], "middle": [...],
//     "bones": ["tibia.obj", {"file": "foot.vtp", "scale": 1000}],
//     "fit": { "control_points": [nu, nv, nw], "degree": [1, 2, 2], "end_tolerance": 0.5,
//              "middle_at": 0.5, "align": true, "snap": true, "lead": true, "lead_angle": 70 } }
#include "io/inputs/fit_block.hpp"
#include "io/plugins.hpp"

#include <bsolid/contour_cvsf.hpp>
#include <bsolid/inversion.hpp>
#include <bsolid/io/bone_mesh.hpp>
#include <bsolid/profile_cvsf.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace bsolid::io::detail {

namespace {

std::string pct(double f) {
  return fixed(100 * f, 1) + "%";
}

// One loop or curve from the file.
struct ReadCurve {
  std::vector<Point> points;
  bool closing_dropped = false;
};

ReadCurve read_loop(const Node& n, const char* what) {
  ReadCurve r;
  r.points = n.points();
  // A file may close its loop by repeating the first point; the loop is closed anyway.
  if (r.points.size() >= 2) {
    Point lo(INFINITY), hi(-INFINITY);
    for (const Point& p : r.points) lo = glm::min(lo, p), hi = glm::max(hi, p);
    if (glm::length(r.points.back() - r.points.front()) <= 1e-12 * glm::length(hi - lo)) {
      r.points.pop_back();
      r.closing_dropped = true;
    }
  }
  if (r.points.size() < 3)
    n.fail(std::string("the ") + what +
           " loop is closed and needs at least 3 distinct points, got " +
           std::to_string(r.points.size()));
  return r;
}

// +1 for a mesh whose triangles face outwards (positive enclosed volume by the divergence
// theorem), -1 for one that faces inwards: the vertex order alone does not say which side is bone.
double outward_sign(const BoneMesh& m) {
  double volume6 = 0;
  for (const auto& t : m.triangles) {
    const Vector a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    volume6 += glm::dot(a, glm::cross(b, c));
  }
  return volume6 < 0 ? -1.0 : 1.0;
}

// The mean normal of the bone patch under a loop (its snapped points' triangles), away from the
// bone; nullopt where the triangles under the loop face opposite ways (a sharp ridge, or a mesh
// not oriented alike), for then the mean says nothing about which way is out.
std::optional<Vector> patch_normal(const BoneSet& bones, const std::vector<SurfacePoint>& under,
                                   const std::vector<double>& signs) {
  std::vector<Vector> normals;
  Vector sum(0.0);
  for (const SurfacePoint& s : under) {
    normals.push_back(signs[s.mesh] * bones.normal(s));
    sum += normals.back();
  }
  if (!(glm::length(sum) > 0)) return std::nullopt;
  const Vector mean = glm::normalize(sum);
  for (const Vector& n : normals)
    if (!(glm::dot(n, mean) > 0)) return std::nullopt;
  return mean;
}

// A bone named in the file or on the command line.
struct BoneSource {
  std::filesystem::path path;
  double scale = 1;
  std::string json_path;  // "" for FitOptions::bones
};

// ---- reading: the fit block and the command line ----

// What the fit block and the command line choose: the units' scale, the solid's shape, the CVSF's
// options and whether to lead and to snap.
struct ProfileSettings {
  double per_metre = 1;  // metres (an OpenSim model's curves and bones) to the file's units
  ShapeChoice shape;
  ProfileCvsfOptions cvsf;
  bool lead = true, snap = true;
};

ProfileSettings read_settings(const Node& root, const FitOptions& options, FitReport& report) {
  const std::string& file = root.file;
  if (root.has("units")) report.units = root["units"].string();
  ProfileSettings s;
  // Curves and bones given in metres (an OpenSim model's) are converted to the file's units.
  s.per_metre = report.units == "mm" ? 1e3 : report.units == "cm" ? 1e2 : 1.0;
  if ((options.axial_m || !options.bone_meshes_m.empty()) && report.units != "mm" &&
      report.units != "cm" && report.units != "m")
    throw DataError(file, "/units",
                    "units \"" + report.units +
                        "\" cannot take bones or a path from a model in metres (use mm, cm or m)");
  for (const auto& [key, value] : options.settings)
    if (key != "end_tolerance")
      throw DataError(
          file, "", "unknown setting \"" + key + "\" for a profiles input (known: end_tolerance)");

  const bool has_fit = root.has("fit");
  const Node fit = has_fit ? root["fit"] : root;
  if (has_fit && !fit.value.is_object()) fit.fail("expected an object");
  FitBlock block;
  read_fit_block(root, block);
  s.shape = choose_shape(block, options, kAxialDefaultDegrees, file);
  ProfileCvsfOptions& cvsf_options = s.cvsf;
  if (auto it = options.settings.find("end_tolerance"); it != options.settings.end()) {
    if (!(it->second > 0) || !std::isfinite(it->second))
      throw DataError(file, "",
                      options.option_name("end_tolerance") + " must be a finite number > 0");
    cvsf_options.end_tolerance = it->second;
  } else if (has_fit && fit.has("end_tolerance")) {
    cvsf_options.end_tolerance = fit["end_tolerance"].number();
    if (!(cvsf_options.end_tolerance > 0))
      fit["end_tolerance"].fail("the end tolerance must be > 0");
  }
  if (has_fit && fit.has("middle_at")) {
    cvsf_options.middle_at = fit["middle_at"].number();
    if (!(cvsf_options.middle_at > 0 && cvsf_options.middle_at < 1))
      fit["middle_at"].fail("the middle position must lie strictly between 0 and 1");
  }
  if (has_fit && fit.has("align")) cvsf_options.align = fit["align"].boolean();
  s.lead = !(has_fit && fit.has("lead")) || fit["lead"].boolean();
  if (has_fit && fit.has("lead_angle")) {
    cvsf_options.lead_angle = fit["lead_angle"].number();
    if (!(cvsf_options.lead_angle >= 0 && cvsf_options.lead_angle <= 90))
      fit["lead_angle"].fail("the lead angle must lie between 0 and 90 degrees");
  }
  s.snap = !(has_fit && fit.has("snap")) || fit["snap"].boolean();
  return s;
}

// ---- reading: the curves ----

struct ProfileCurves {
  ReadCurve origin, insertion;
  std::optional<ReadCurve> middle;
  std::vector<Point> axial;
};

ProfileCurves read_curves(const Node& root, const FitOptions& options, double per_metre) {
  const std::string& file = root.file;
  ProfileCurves c{read_loop(root["origin"], "origin"),
                  read_loop(root["insertion"], "insertion"),
                  std::nullopt,
                  {}};
  if (root.has("middle")) c.middle = read_loop(root["middle"], "middle");
  std::vector<Point>& axial = c.axial;
  if (options.axial_m) {
    for (const Point& p : *options.axial_m) axial.push_back(per_metre * p);
    if (axial.size() < 2)
      throw DataError(file, "",
                      "the axial curve (" + options.axial_what + ") needs at least 2 points, got " +
                          std::to_string(axial.size()));
  } else {
    const Node axial_node = root["axial"];
    axial = axial_node.points();
    if (axial.size() < 2)
      axial_node.fail("the axial curve is open and needs at least 2 points, got " +
                      std::to_string(axial.size()));
  }
  return c;
}

// ---- reading: the bones ----

std::vector<BoneMesh> read_bones(const Node& root, const FitOptions& options, double per_metre) {
  const std::string& file = root.file;
  std::vector<BoneSource> sources;
  const std::filesystem::path base = std::filesystem::path(file).parent_path();
  if (root.has("bones")) {
    const Node list = root["bones"];
    list.array();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Node b = list[i];
      BoneSource s;
      s.json_path = b.path;
      if (b.value.is_string()) {
        s.path = base / b.string();
      } else if (b.value.is_object()) {
        s.path = base / b["file"].string();
        if (b.has("scale")) {
          s.scale = b["scale"].number();
          if (!(s.scale > 0)) b["scale"].fail("the scale must be > 0");
        }
      } else {
        b.fail("expected a file name or {\"file\": ..., \"scale\": ...}");
      }
      sources.push_back(std::move(s));
    }
  }
  for (const std::string& b : options.bones) sources.push_back({b, 1.0, ""});
  std::vector<BoneMesh> meshes;
  for (const BoneSource& s : sources) {
    try {
      meshes.push_back(read_bone_mesh(s.path, s.scale));
    } catch (const DataError& e) {
      // Name both the bone file and where the profile file (or the command line) named it.
      if (s.json_path.empty())
        throw DataError(e.file(), "", options.option_name("bones") + ": " + e.reason());
      throw DataError(file, s.json_path, e.file() + ": " + e.reason());
    }
  }
  for (BoneMesh m : options.bone_meshes_m) {
    for (Point& p : m.vertices) p *= per_metre;
    meshes.push_back(std::move(m));
  }
  return meshes;
}

// ---- snapping: origin and insertion points onto the nearest bone surface ----

void snap_loop(const BoneSet& bones, ReadCurve& c, const char* what,
               std::vector<SurfacePoint>& under, const char* u, std::vector<std::string>& notes) {
  std::vector<std::string> moved;
  double largest = 0;
  int largest_at = 0;
  std::string onto;
  for (std::size_t j = 0; j < c.points.size(); ++j) {
    const SurfacePoint s = bones.closest(c.points[j]);
    moved.push_back(fixed(s.distance, 2));
    if (s.distance >= largest)
      largest = s.distance, largest_at = static_cast<int>(j), onto = bones.meshes()[s.mesh].name;
    c.points[j] = s.point;
    under.push_back(s);
  }
  std::string list;
  for (std::size_t j = 0; j < moved.size(); ++j) list += (j ? ", " : "") + moved[j];
  notes.push_back(std::string("snapped the ") + what + " points to the bones: moved " + list + " " +
                  u + " (largest " + fixed(largest, 2) + " " + u + ", point " +
                  std::to_string(largest_at) + ", onto " + onto + ")");
}

// The bone's surface points nearest a loop's points (the patch under it).
std::vector<SurfacePoint> under_loop(const BoneSet& bones, const ReadCurve& c) {
  std::vector<SurfacePoint> under;
  for (const Point& x : c.points) under.push_back(bones.closest(x));
  return under;
}

// Snaps the origin and insertion loops when asked and there are bones, and then (for the leads)
// gives the CVSF the bone's normal under each, snapped or not (bssketch's live fit does not snap
// its picks again, and must get bsfit's leads); returns whether they were snapped.
bool snap_to_bones(const BoneSet& bones, ProfileCurves& curves, ProfileSettings& settings,
                   const char* u, std::vector<std::string>& notes) {
  const bool snapped = settings.snap && !bones.empty();
  std::vector<SurfacePoint> under_origin, under_insertion;
  if (snapped) {
    snap_loop(bones, curves.origin, "origin", under_origin, u, notes);
    snap_loop(bones, curves.insertion, "insertion", under_insertion, u, notes);
  } else if (!bones.empty()) {
    notes.push_back("bones read but not snapped to (fit.snap is false)");
    if (settings.lead) {
      under_origin = under_loop(bones, curves.origin);
      under_insertion = under_loop(bones, curves.insertion);
    }
  }
  if (settings.lead && !bones.empty()) {
    std::vector<double> signs;
    for (const BoneMesh& m : bones.meshes()) signs.push_back(outward_sign(m));
    settings.cvsf.origin_normal = patch_normal(bones, under_origin, signs);
    settings.cvsf.insertion_normal = patch_normal(bones, under_insertion, signs);
  }
  return snapped;
}

// ---- the CVSF ----

ProfileCvsf build_cvsf(const Node& root, const FitOptions& options, const ProfileCurves& curves,
                       const ProfileSettings& settings, bool snapped) {
  const std::string& file = root.file;
  const std::optional<ReadCurve>& middle = curves.middle;
  try {
    return ProfileCvsf(curves.origin.points, curves.insertion.points, curves.axial,
                       middle ? std::optional<std::vector<Point>>(middle->points) : std::nullopt,
                       settings.cvsf);
  } catch (const ProfileError& e) {
    if (e.part() == ProfilePart::Axial && options.axial_m)
      throw DataError(file, "",
                      "the axial curve (" + options.axial_what + "): " + e.reason() +
                          (e.point() >= 0 ? " (its point " + std::to_string(e.point()) + ")" : ""));
    std::string path = std::string("/") + profile_part_name(e.part());
    if (e.point() >= 0) path += "/" + std::to_string(e.point());
    const bool moved =
        snapped && (e.part() == ProfilePart::Origin || e.part() == ProfilePart::Insertion ||
                    e.part() == ProfilePart::Axial);
    throw DataError(file, path, e.reason() + (moved ? " (after snapping to the bones)" : ""));
  } catch (const DataError&) {
    throw;
  } catch (const Error& e) {
    root.fail(e.what());
  }
}

// ---- the fit ----

// The solid through the CVSF, its control points the shape's or (`chosen`) the data's.
FitResult fit_profile_solid(const Node& root, const FitOptions& options, const ProfileCvsf& cvsf,
                            const ShapeChoice& shape, std::array<int, 3>& counts, bool& chosen) {
  const std::string& file = root.file;
  const std::array<int, 3> degrees = shape.degrees;
  chosen = !shape.counts;
  counts = shape.counts ? *shape.counts : cvsf.default_counts(degrees);
  for (int d = 0; d < 3; ++d) {
    const int c = counts[d], p = degrees[d];
    if (c < p + 1)
      shape.count_origin.fail(file, d,
                              std::to_string(c) + " control points in " + direction_name(d) +
                                  " cannot carry degree " + std::to_string(p) + " (need at least " +
                                  std::to_string(p + 1) + ")");
  }
  FitResult result;
  // Untangled with the attachment points kept: on gait2392's soleus, where the loops lie on curved
  // bone, untangling moved the boundary at most 1.21 mm and the path's points not at all.
  result.untangle_policy.allowed = true;
  result.untangle_policy.keep_axis_ends = true;
  try {
    result.solid = fit_solid(cvsf, SolidShape{counts, degrees}, options.sampling);
  } catch (const DataError&) {
    throw;
  } catch (const Error& e) {
    root.fail(std::string("fitting the solid: ") + e.what());
  }
  return result;
}

// ---- notes: how each loop was turned, lined up and led into ----

void loop_notes(const ProfileCvsf::Loop& l, const char* what, bool aligned, double lead_angle,
                const char* u, std::vector<std::string>& notes) {
  if (l.reversed)
    notes.push_back(std::string("reversed the ") + what +
                    " loop to run counter-clockwise about the axial curve (a right-handed solid)");
  if (aligned && std::abs(l.shift) > 0.5 / static_cast<double>(l.points.size()))
    notes.push_back(std::string("moved v = 0 of the ") + what + " loop by " +
                    pct(std::abs(l.shift)) + " of its perimeter (" +
                    fixed(std::abs(l.shift) * l.curve.length(), 2) + " " + u +
                    ") to line up with the origin loop in the local frames (removes twist)");
  const auto degrees = [](double c) {
    return fixed(std::acos(std::clamp(c, -1.0, 1.0)) * 180 / std::numbers::pi, 0);
  };
  if (l.lead > 0)
    notes.push_back(std::string("the ") + what + " loop is at " + degrees(l.cos_plain) +
                    " degrees to the axial curve's normal plane (over " + fixed(lead_angle, 0) +
                    "): the axial curve leaves it along the bone's normal, a lead of " +
                    fixed(l.lead, 2) + " " + u + " (now at " + degrees(l.cos_tangent) +
                    " degrees; fit.lead false turns leads off)");
  // A loop seen nearly edge-on from the axial curve gives a flat end section.
  else if (l.cos_tangent < 0.26)
    notes.push_back(std::string("the ") + what + " loop is at " + degrees(l.cos_tangent) +
                    " degrees to the axial curve's normal plane: its section is nearly flat");
}

void orientation_notes(const ProfileCvsf& cvsf, const ProfileCvsfOptions& cvsf_options,
                       const char* u, std::vector<std::string>& notes) {
  const double lead_angle = cvsf_options.lead_angle;
  loop_notes(cvsf.origin_loop(), "origin", false, lead_angle, u, notes);
  loop_notes(cvsf.insertion_loop(), "insertion", cvsf_options.align, lead_angle, u, notes);
  if (cvsf.middle_given())
    loop_notes(cvsf.middle_loop(), "middle", cvsf_options.align, lead_angle, u, notes);
  else
    notes.push_back("middle loop generated at w = " + fixed(cvsf_options.middle_at, 2) +
                    " from the average of the origin's and insertion's local coordinates");
  notes.push_back("the axial curve starts " + fixed(cvsf.origin_loop().end_distance, 2) +
                  " and ends " + fixed(cvsf.insertion_loop().end_distance, 2) +
                  " equivalent radii from the loops' centroids (allowed: " +
                  fixed(cvsf_options.end_tolerance, 2) + ")");
}

// ---- fidelity: the loop points (as snapped) to the solid's boundary at their sections ----

void loop_fidelity(const ProfileCvsf& cvsf, const BSplineSolid& solid, double middle_at,
                   bool snapped, FitReport& report) {
  double worst = 0, sum2 = 0;
  std::size_t count = 0;
  const auto measure = [&](int which, const ProfileCvsf::Loop& l, double w) {
    const std::vector<double> vs = cvsf.point_parameters(which);
    for (std::size_t j = 0; j < vs.size(); ++j) {
      const BoundaryPoint bp = closest_boundary_point(solid, l.points[j], vs[j], w);
      worst = std::max(worst, bp.distance);
      sum2 += bp.distance * bp.distance;
      ++count;
    }
  };
  measure(0, cvsf.origin_loop(), 0.0);
  measure(1, cvsf.insertion_loop(), 1.0);
  if (cvsf.middle_given()) measure(2, cvsf.middle_loop(), middle_at);
  report.data_distance_what =
      std::string("loop points to the boundary") + (snapped ? " (as snapped)" : "");
  report.data_distance_max = worst;
  report.data_distance_rms = std::sqrt(sum2 / static_cast<double>(std::max<std::size_t>(count, 1)));
}

}  // namespace

FitResult fit_profiles_input(const Node& root, const FitOptions& options) {
  FitReport report;
  ProfileSettings settings = read_settings(root, options, report);
  const char* u = report.units.c_str();
  ProfileCurves curves = read_curves(root, options, settings.per_metre);
  std::vector<BoneMesh> meshes = read_bones(root, options, settings.per_metre);
  if (options.axial_m)
    report.notes.push_back("the axial curve is " + options.axial_what + " (" +
                           std::to_string(options.axial_m->size()) + " points)" +
                           (root.has("axial") ? ", in place of the file's" : ""));
  const BoneSet bones(std::move(meshes));

  auto& notes = report.notes;
  if (curves.origin.closing_dropped || curves.insertion.closing_dropped ||
      (curves.middle && curves.middle->closing_dropped))
    notes.push_back(
        "dropped the closing point that repeats the first (the loops are closed anyway)");

  const bool snapped = snap_to_bones(bones, curves, settings, u, notes);
  const ProfileCvsf cvsf = build_cvsf(root, options, curves, settings, snapped);
  std::array<int, 3> counts{};
  bool chosen = false;
  FitResult result = fit_profile_solid(root, options, cvsf, settings.shape, counts, chosen);

  orientation_notes(cvsf, settings.cvsf, u, notes);
  if (chosen)
    notes.push_back("control points " + std::to_string(counts[0]) + " x " +
                    std::to_string(counts[1]) + " x " + std::to_string(counts[2]) +
                    " chosen from the data (v from the loops' point counts, w from the axial "
                    "curve's); override with " +
                    options.option_name("control") + " or fit.control_points");

  loop_fidelity(cvsf, result.solid, settings.cvsf.middle_at, snapped, report);
  result.report = std::move(report);
  return result;
}

}  // namespace bsolid::io::detail
