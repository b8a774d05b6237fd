// The "fibres" input (Sect. 5): fibres digitised layer by layer in serial dissection, one solid per
// architecturally distinct region, fitted through the fibre-set CVSF
// (include/bsolid/fibre_cvsf.hpp).
//
//   { "type": "fibres", "units": "mm", "name": "soleus",
//     "regions": [ { "name": "posterior",
//                    "layers": [ [ [[x, y, z], ...], ... ], ... ],   // superficial to deep
//                    "fit": { "control_points": [nu, nv, nw], "degree": [2, 2, 2] } } ],
//     "fit": { ... } }                                             // optional, for every region
//
// Everything done to the data is said in the report's notes; data that cannot be made into a solid
// is a DataError naming the JSON path, and nothing is fitted.
#include "io/inputs/fit_block.hpp"
#include "io/plugins.hpp"

#include <bsolid/fibre_cvsf.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace bsolid::io::detail {

namespace {

std::string plural(std::size_t n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// "a, b and c" of at most `most` entries, then "...".
std::string listing(const std::vector<std::string>& items, std::size_t most = 8) {
  std::string s;
  for (std::size_t k = 0; k < items.size() && k < most; ++k) {
    if (k > 0) s += (k + 1 == items.size() ? " and " : ", ");
    s += items[k];
  }
  if (items.size() > most) s += ", ...";
  return s;
}

// One fibre read from the file: consecutive repeats dropped.
std::vector<Point> read_fibre(const Node& f, int& dropped) {
  if (!f.value.is_array())
    f.fail(std::string("expected a fibre (an array of points), got ") + f.value.type_name());
  const std::vector<Point> raw = f.points();
  Point lo(INFINITY), hi(-INFINITY);
  for (const Point& p : raw) lo = glm::min(lo, p), hi = glm::max(hi, p);
  // Equal to rounding of the coordinates: a digitiser that rounds repeats points exactly.
  const double tol = raw.empty() ? 0.0 : 1e-12 * (glm::length(hi - lo) + glm::length(hi) + 1e-300);
  std::vector<Point> pts;
  for (const Point& p : raw) {
    if (!pts.empty() && glm::length(p - pts.back()) <= tol) {
      ++dropped;
      continue;
    }
    pts.push_back(p);
  }
  if (pts.size() < 2)
    f.fail("a fibre needs at least two distinct points, this one has " +
           std::to_string(pts.size()));
  return pts;
}

// Material coordinate of CVSF parameter s in direction d: the fit pairs CVSF sample k with u_max_k,
// so between samples the solid's parameter follows the CVSF's piecewise linearly.
double material_coordinate(const std::vector<double>& cvsf, const std::vector<double>& umax,
                           double s) {
  if (cvsf.size() < 2) return umax.empty() ? s : umax[0];
  const auto it = std::upper_bound(cvsf.begin(), cvsf.end(), s);
  const std::size_t k =
      std::clamp<std::size_t>(static_cast<std::size_t>(it - cvsf.begin()), 1, cvsf.size() - 1);
  const double t = (s - cvsf[k - 1]) / (cvsf[k] - cvsf[k - 1]);
  return umax[k - 1] + t * (umax[k] - umax[k - 1]);
}

// Refuses what a fibre set cannot take: bone meshes (they snap profile curves) and settings.
void check_fibres_options(const FitOptions& options, const std::string& file) {
  if (!options.bones.empty())
    throw OptionError(file, "",
                      options.option_name("bones") +
                          " does not apply to a fibres input (it snaps profile curves)");
  if (!options.settings.empty())
    throw DataError(file, "",
                    "unknown setting \"" + options.settings.begin()->first +
                        "\" for a fibres input (it has none)");
}

// A region's name, refused when empty or already used; `seen` maps names to their JSON paths.
std::string region_name(const Node& reg, std::map<std::string, std::string>& seen) {
  if (!reg.value.is_object())
    reg.fail(std::string("expected a region object, got ") + reg.value.type_name());
  const Node name_node = reg["name"];
  const std::string name = name_node.string();
  if (name.empty()) name_node.fail("a region needs a name");
  if (auto it = seen.find(name); it != seen.end())
    name_node.fail("duplicate region name \"" + name + "\" (also at " + it->second + ")");
  seen[name] = name_node.path;
  return name;
}

// What was done to the data on the way in, over all regions, for the notes.
struct Repairs {
  std::vector<std::string> reversed, reordered;
  int duplicates = 0;  // repeated points dropped
};

// A region's layers of fibres, superficial to deep: at least two, with some layer two fibres wide.
std::vector<FibreCvsf::LayerPoints> read_layers(const Node& layers_node, Repairs& repairs) {
  layers_node.array();
  if (layers_node.size() == 0) layers_node.fail("a region without layers");
  if (layers_node.size() == 1)
    layers_node.fail("a region needs at least two layers (one layer is a sheet with no volume)");
  std::vector<FibreCvsf::LayerPoints> layers(layers_node.size());
  bool wide = false;
  for (std::size_t i = 0; i < layers_node.size(); ++i) {
    const Node layer = layers_node[i];
    if (!layer.value.is_array())
      layer.fail(std::string("expected a layer (an array of fibres), got ") +
                 layer.value.type_name());
    if (layer.size() == 0) layer.fail("a layer without fibres");
    wide = wide || layer.size() >= 2;
    for (std::size_t j = 0; j < layer.size(); ++j)
      layers[i].push_back(read_fibre(layer[j], repairs.duplicates));
  }
  if (!wide)
    layers_node.fail(
        "every layer holds a single fibre, so the region has no width (some layer "
        "needs two fibres or more)");
  return layers;
}

// Refuses a layer that lies on the superficial side of the one above it.
void check_no_crossing(const FibreCvsf& cvsf, const Node& layers_node, const std::string& units) {
  const auto& c = cvsf.crossing();
  if (!c) return;
  const int i = c->layer;
  layers_node[static_cast<std::size_t>(i)].fail(
      "layer " + std::to_string(i) + " crosses layer " + std::to_string(i - 1) +
      ": near its fibre " + std::to_string(c->fibre) + " (v " + fixed(c->v, 2) + ", w " +
      fixed(c->w, 2) + ") it lies " + fixed(-c->offset, 3) + " " + units +
      " on the superficial side of layer " + std::to_string(i - 1) + ", more than " +
      fixed(100 * cvsf.options().crossing_tolerance, 0) + "% of the mean layer spacing (" +
      fixed(c->spacing, 3) + " " + units + "); layers run superficial to deep");
}

// Layers that are copies of one another, or fibres that coincide within their layers, span no
// volume: the mean layer spacing (0 when no layer has a width to take a normal from) is measured
// against the region's size.
void check_spans_volume(const FibreCvsf& cvsf, const Node& layers_node, const std::string& units) {
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (int i = 0; i < cvsf.layer_count(); ++i)
    for (int j = 0; j < cvsf.fibre_count(i); ++j)
      for (const auto& q : cvsf.fibre(i, j).points) lo = glm::min(lo, q), hi = glm::max(hi, q);
  const double size = glm::length(hi - lo);
  if (!(cvsf.mean_layer_spacing() > 1e-6 * size))
    layers_node.fail("the layers span no volume: their mean spacing is " +
                     fixed(cvsf.mean_layer_spacing(), 6) + " " + units +
                     " against the region's size " + fixed(size, 3) + " " + units +
                     " (are the layers copies of one another, or do a layer's fibres coincide?)");
}

// The fibres and layers the CVSF turned round to run like the rest, for the notes.
void note_reversals(const FibreCvsf& cvsf, const std::string& name, Repairs& repairs) {
  for (int i = 0; i < cvsf.layer_count(); ++i) {
    const auto& l = cvsf.layer(i);
    if (l.order_reversed) repairs.reordered.push_back(name + " layer " + std::to_string(i));
    for (const auto& f : l.fibres)
      if (f.reversed)
        repairs.reversed.push_back(name + " " + std::to_string(i) + "/" +
                                   std::to_string(f.input_index));
  }
}

// A fibre set's solid has no axis: quadratic in every direction unless the caller or the file
// says otherwise (the axial inputs' default is kAxialDefaultDegrees, fit_block.hpp).
constexpr std::array<int, 3> kFibreDefaultDegrees{2, 2, 2};

// Degrees and counts: the command line, the region's fit block, the file's, then the defaults
// (kFibreDefaultDegrees; counts from the CVSF).
SolidShape region_shape(const Node& reg, const FitBlock& file_fit, const FitOptions& options,
                        const FibreCvsf& cvsf, const std::string& file) {
  FitBlock fit = file_fit;
  read_fit_block(reg, fit);
  const ShapeChoice choice = choose_shape(fit, options, kFibreDefaultDegrees, file);
  const std::array<int, 3> degrees = choice.degrees;
  const std::array<int, 3> counts = choice.counts.value_or(cvsf.default_counts(degrees));
  const ValueOrigin& count_origin = choice.count_origin;
  for (int d = 0; d < 3; ++d)
    if (counts[d] < degrees[d] + 1)
      count_origin.fail(file, d,
                        std::to_string(counts[d]) + " control points in " + direction_name(d) +
                            " cannot carry degree " + std::to_string(degrees[d]) +
                            " (need at least " + std::to_string(degrees[d] + 1) + ")");
  return SolidShape{counts, degrees};
}

// The distances of the digitised points from the solid, over all regions.
struct PointErrors {
  double worst = 0, sum2 = 0;
  std::size_t count = 0;
};

// Each digitised point against the solid at its material coordinates.
void measure_points(const FibreCvsf& cvsf, const BSplineSolid& solid, const SolidShape& solid_shape,
                    CvsfSampling sampling, PointErrors& errors) {
  const TensorFit shape(fit_spec(solid_shape, cvsf.closed()));
  std::array<std::vector<double>, 3> cv, um;
  for (int d = 0; d < 3; ++d) {
    cv[d] = cvsf_parameters(shape, d, sampling);
    um[d] = shape.parameters(d);
  }
  for (int i = 0; i < cvsf.layer_count(); ++i) {
    const double u = material_coordinate(cv[0], um[0], cvsf.layer_parameter(i));
    for (int j = 0; j < cvsf.fibre_count(i); ++j) {
      const double v = material_coordinate(cv[1], um[1], cvsf.fibre_parameter(i, j));
      const auto& f = cvsf.fibre(i, j);
      for (std::size_t k = 0; k < f.points.size(); ++k) {
        const double w = material_coordinate(cv[2], um[2], f.point_fractions[k]);
        const double e = glm::length(solid.evaluate(u, v, w) - f.points[k]);
        errors.worst = std::max(errors.worst, e);
        errors.sum2 += e * e;
        ++errors.count;
      }
    }
  }
}

// One region: its layers read and checked, the fibre-set CVSF, the fit, and its points measured.
BSplineSolid fit_region(const Node& reg, const std::string& name, const FitBlock& file_fit,
                        const FitOptions& options, const std::string& units, Repairs& repairs,
                        PointErrors& errors) {
  const std::string& file = reg.file;
  const Node layers_node = reg["layers"];
  const std::vector<FibreCvsf::LayerPoints> layers = read_layers(layers_node, repairs);
  std::optional<FibreCvsf> cvsf;
  try {
    cvsf.emplace(layers);
  } catch (const DataError&) {
    throw;
  } catch (const Error& e) {
    layers_node.fail(e.what());
  }
  check_no_crossing(*cvsf, layers_node, units);
  check_spans_volume(*cvsf, layers_node, units);
  note_reversals(*cvsf, name, repairs);

  const SolidShape solid_shape = region_shape(reg, file_fit, options, *cvsf, file);
  BSplineSolid solid;
  try {
    solid = fit_solid(*cvsf, solid_shape, options.sampling);
  } catch (const Error& e) {
    layers_node.fail(std::string("the fit failed: ") + e.what());
  }
  measure_points(*cvsf, solid, solid_shape, options.sampling, errors);
  return solid;
}

void add_repair_notes(const Repairs& repairs, std::vector<std::string>& notes) {
  if (!repairs.reversed.empty())
    notes.push_back("reversed " + plural(repairs.reversed.size(), "fibre", "fibres") +
                    " digitised insertion to origin, to run like the rest of their layer "
                    "(region layer/fibre: " +
                    listing(repairs.reversed) + ")");
  if (!repairs.reordered.empty())
    notes.push_back("reversed the side-to-side order of " +
                    plural(repairs.reordered.size(), "layer", "layers") +
                    " whose fibres ran the other way from the layer above (" +
                    listing(repairs.reordered) + ")");
  if (repairs.duplicates > 0)
    notes.push_back("dropped " +
                    plural(static_cast<std::size_t>(repairs.duplicates), "point", "points") +
                    " that repeated the point before them on a fibre");
}

}  // namespace

FitResult fit_fibres_input(const Node& root, const FitOptions& options) {
  const std::string& file = root.file;
  FitReport report;
  if (root.has("units")) report.units = root["units"].string();
  check_fibres_options(options, file);

  FitBlock file_fit;
  read_fit_block(root, file_fit);

  const Node regions = root["regions"];
  regions.array(1);
  std::map<std::string, std::string> seen;  // region name -> JSON path
  FitResult result;
  // Moving control points would change the architecture measured from the fibres (the soleus's
  // marginal region: the boundary moved 14 mm, the mean pennation from 12 to 25 degrees).
  result.untangle_policy.why_not =
      "a fibre set's parameterisation carries its fibres: moving control points would change the "
      "fibre architecture measured from it";
  Repairs repairs;
  PointErrors errors;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const Node reg = regions[r];
    const std::string name = region_name(reg, seen);
    BSplineSolid solid = fit_region(reg, name, file_fit, options, report.units, repairs, errors);
    if (r == 0) result.solid = solid;
    result.regions.push_back({name, std::move(solid)});
  }

  add_repair_notes(repairs, report.notes);
  report.data_distance_what = "fibre points to the solid at their material coordinates";
  report.data_distance_max = errors.worst;
  report.data_distance_rms =
      std::sqrt(errors.sum2 / static_cast<double>(std::max<std::size_t>(errors.count, 1)));
  result.report = std::move(report);
  return result;
}

}  // namespace bsolid::io::detail
