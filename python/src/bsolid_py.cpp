// bsolid._bsolid: the Python binding (nanobind). numpy in and out; the public API and the
// conversions that are easier in Python (fitting from arrays, pyvista) live in bsolid/__init__.py.
//
// Arrays: points are (N, 3) float64 in model units (e.g. mm), parameters (N, 3) (u, v, w). A
// C-contiguous float64 input is read in place (a Point is three contiguous doubles); anything else
// is converted once by nanobind. Results are numpy arrays that own the C++ result vector (moved
// into a capsule): no copy on the way out.
#include <bsolid/architecture.hpp>
#include <bsolid/bezier.hpp>
#include <bsolid/errors.hpp>
#include <bsolid/fold_certificate.hpp>
#include <bsolid/io/fibre_output.hpp>
#include <bsolid/io/fit_input.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/io/solid_file.hpp>
#include <bsolid/measures.hpp>
#include <bsolid/seeds.hpp>
#include <bsolid/solid.hpp>
#include <bsolid/streamlines.hpp>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/array.h>
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;
using namespace bsolid;

namespace {

static_assert(sizeof(Point) == 3 * sizeof(double), "Point is three contiguous doubles");

using InPoints = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using InVector = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Array = nb::ndarray<nb::numpy, double>;
using ReadOnly = nb::ndarray<nb::numpy, const double>;

// A numpy array owning `v` (moved to the heap), of the given shape and element strides.
template <class T>
Array owned(std::vector<T>&& v, std::vector<std::size_t> shape,
            std::vector<std::int64_t> strides = {}) {
  auto* heap = new std::vector<T>(std::move(v));
  nb::capsule owner(heap, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  double* data = reinterpret_cast<double*>(heap->data());
  return Array(data, shape.size(), shape.data(), owner, strides.empty() ? nullptr : strides.data());
}

Array points_array(std::vector<Point>&& v) {
  const std::size_t n = v.size();
  return owned(std::move(v), {n, 3});
}

// (n0, n1, n2, 3) indexed [i, j, k] over a lattice stored u fastest: a strided view, no copy.
Array lattice_array(std::vector<Point>&& v, std::size_t n0, std::size_t n1, std::size_t n2) {
  const auto s0 = std::int64_t(3), s1 = s0 * std::int64_t(n0), s2 = s1 * std::int64_t(n1);
  return owned(std::move(v), {n0, n1, n2, 3}, {s0, s1, s2, 1});
}

// (n0, n1, n2) indexed [i, j, k] over values stored u fastest.
Array lattice_scalars(std::vector<double>&& v, std::array<int, 3> n) {
  const auto n0 = std::size_t(n[0]), n1 = std::size_t(n[1]), n2 = std::size_t(n[2]);
  return owned(std::move(v), {n0, n1, n2}, {1, std::int64_t(n0), std::int64_t(n0 * n1)});
}

Array scalars_array(std::vector<double>&& v) {
  const std::size_t n = v.size();
  return owned(std::move(v), {n});
}

std::span<const Point> as_points(const InPoints& a) {
  return {reinterpret_cast<const Point*>(a.data()), a.shape(0)};
}

// An (n, 3) array of (u, v, w) viewed as material coordinates, no copy (MaterialCoords is three
// contiguous doubles: types.hpp's static_asserts).
std::span<const MaterialCoords> as_material(const InPoints& a) {
  return {reinterpret_cast<const MaterialCoords*>(a.data()), a.shape(0)};
}

nb::tuple vec3(const Vector& x) {
  return nb::make_tuple(x.x, x.y, x.z);
}

nb::tuple vec3(const MaterialCoords& m) {
  return nb::make_tuple(m.u, m.v, m.w);
}

Array mat3(const glm::dmat3& m) {
  std::vector<double> v(9);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v[3 * r + c] = m[c][r];  // glm is column-major
  return owned(std::move(v), {3, 3});
}

// A solid with the file metadata it came with.
struct Solid {
  BSplineSolid solid;
  std::string units = "mm";
  std::string name;  ///< the solid file's (the muscle's)
  std::string source;
  std::string region;  ///< the region's name in a muscle of several; empty for a single solid
  /// The fold certificate of `solid` (default options) when it came from a fit (the fit's own,
  /// NamedSolid::certificate): certify() and the writers use it instead of certifying again. The
  /// solid never changes once made, so it stays its own.
  std::shared_ptr<const FoldCertificate> certificate{};
};

// Knots, degrees, closed flags and a control lattice (n0, n1, n2, 3) indexed [i, j, k].
Solid make_solid(const std::array<std::vector<double>, 3>& knots, std::array<int, 3> degrees,
                 std::array<bool, 3> closed,
                 nb::ndarray<const double, nb::ndim<4>, nb::device::cpu> control,
                 const std::string& units) {
  std::array<KnotVector, 3> kv;
  for (int d = 0; d < 3; ++d) kv[d] = KnotVector{degrees[d], knots[d], closed[d]};
  if (control.shape(3) != 3)
    throw Error("control_points: the last axis has " + std::to_string(control.shape(3)) +
                " entries, expected 3 (x, y, z)");
  for (int d = 0; d < 3; ++d) {
    validate_knots(kv[d]);
    if (control.shape(d) != static_cast<std::size_t>(kv[d].size()))
      throw Error("control_points: axis " + std::to_string(d) + " has " +
                  std::to_string(control.shape(d)) + " points, the knots of direction " + "uvw"[d] +
                  " need " + std::to_string(kv[d].size()));
  }
  const std::size_t n0 = control.shape(0), n1 = control.shape(1), n2 = control.shape(2);
  std::vector<Point> q(n0 * n1 * n2);
  auto v = control.view();
  for (std::size_t k = 0; k < n2; ++k)
    for (std::size_t j = 0; j < n1; ++j)
      for (std::size_t i = 0; i < n0; ++i) {
        Point& p = q[(k * n1 + j) * n0 + i];
        p = Point(v(i, j, k, 0), v(i, j, k, 1), v(i, j, k, 2));
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
          throw Error("control_points[" + std::to_string(i) + ", " + std::to_string(j) + ", " +
                      std::to_string(k) + "] is not finite");
      }
  return Solid{BSplineSolid(std::move(kv), std::move(q)), units, "", "", ""};
}

nb::dict mass_dict(const MassProperties& m) {
  nb::dict d;
  d["volume"] = m.volume;
  d["mass"] = m.mass;
  d["centroid"] = vec3(m.centroid);
  d["inertia"] = mat3(m.inertia);
  return d;
}

io::Regions regions_of(const std::vector<const Solid*>& solids) {
  io::Regions r;
  for (const Solid* s : solids) r.push_back({s->region, s->solid, {}, s->certificate});
  return r;
}

// FitOptions from keyword arguments already checked by the Python layer.
io::FitOptions fit_options(const nb::dict& o) {
  io::FitOptions f;
  // The library's messages name the keywords that change what they are about.
  f.option_names = {{"untangle", "untangle=False"}, {"allow_folds", "allow_folds=True"}};
  for (auto [key, value] : o) {
    const std::string k = nb::cast<std::string>(key);
    if (value.is_none()) continue;
    if (k == "control")
      f.control = nb::cast<std::array<int, 3>>(value);
    else if (k == "degree")
      f.degree = nb::cast<std::array<int, 3>>(value);
    else if (k == "sample_at_maxima")
      f.sampling = nb::cast<bool>(value) ? CvsfSampling::AtMaxima : CvsfSampling::Uniform;
    else if (k == "untangle")
      f.untangle = nb::cast<bool>(value);
    else if (k == "allow_folds")
      f.allow_folds = nb::cast<bool>(value);
    else if (k == "branches")
      f.branches = nb::cast<bool>(value);
    else if (k == "smoothing" || k == "end_tolerance")
      f.settings[k] = nb::cast<double>(value);
    else if (k == "bones")
      f.bones = nb::cast<std::vector<std::string>>(value);
    else if (k == "label")
      f.label = nb::cast<long long>(value);
    else if (k == "slice_axis")
      f.slice_axis = nb::cast<int>(value);
    else if (k == "axis") {
      const auto a = nb::cast<std::array<double, 3>>(value);
      f.axis = Vector(a[0], a[1], a[2]);
    } else if (k == "slices")
      f.slices = nb::cast<int>(value);
    else
      throw Error("fit: unknown option \"" + k + "\"");
  }
  return f;
}

// A fold certificate as Solid.certify() returns it (and FitResult.certificates).
nb::dict certificate_dict(const FoldCertificate& c, const std::string& units) {
  nb::dict d;
  d["sign"] = to_string(c.sign);
  d["fold_free"] = c.fold_free();
  d["folded"] = c.folded();
  d["lower"] = c.lower, d["upper"] = c.upper;
  d["min_value"] = c.min_value, d["max_value"] = c.max_value;
  d["argmin"] = vec3(c.argmin), d["argmax"] = vec3(c.argmax);
  d["volume"] = c.volume;
  d["folded_volume_fraction"] = c.folded_volume_fraction;
  nb::list collapsed;
  for (const auto& f : c.collapsed) {
    nb::dict e;
    e["direction"] = std::string(1, "uvw"[f.direction]);
    e["end"] = f.end;
    e["along"] = f.along;
    e["spread"] = f.spread;
    collapsed.append(e);
  }
  d["collapsed"] = collapsed;
  nb::list folds;
  for (const auto& f : c.folds) {
    nb::dict e;
    e["span"] = f.span;
    e["range"] = f.range;
    e["point"] = vec3(f.point);
    e["det_j"] = f.det_j;
    e["volume"] = f.volume;
    folds.append(e);
  }
  d["folds"] = folds;
  std::vector<double> signs(c.span_sign.begin(), c.span_sign.end());
  d["span_sign"] = lattice_scalars(std::move(signs), c.spans);
  d["boxes_examined"] = c.boxes_examined;
  d["unresolved_boxes"] = c.unresolved_boxes;
  d["description"] = describe(c, units);
  return d;
}

nb::dict fit_result(io::FitResult&& r) {
  nb::dict out;
  nb::list solids;
  for (auto& reg : r.regions)  // each with the fit's certificate of its final solid
    solids.append(Solid{std::move(reg.solid), r.report.units, r.report.name, r.report.input,
                        reg.name, std::move(reg.certificate)});
  out["solids"] = solids;
  nb::dict rep;
  const io::FitReport& p = r.report;
  rep["input"] = p.input;
  rep["type"] = p.type;
  rep["name"] = p.name;
  rep["units"] = p.units;
  rep["notes"] = p.notes;
  if (p.data_distance_max) {
    rep["data_distance_what"] = p.data_distance_what;
    rep["data_distance_max"] = *p.data_distance_max;
    rep["data_distance_rms"] = *p.data_distance_rms;
  }
  if (p.surface_hausdorff) {
    rep["surface_what"] = p.surface_what;
    rep["surface_hausdorff"] = *p.surface_hausdorff;
    rep["surface_rms"] = *p.surface_rms;
  }
  if (p.source_volume) {
    rep["source_volume"] = *p.source_volume;
    rep["source_volume_what"] = p.source_volume_what;
  }
  if (p.type == "label volume") {  // the only input with a field of view
    rep["cut_by_field_of_view"] = p.cut_by_field_of_view;
    rep["cut_faces"] = p.cut_faces;
  }
  out["report"] = rep;
  nb::list contours;
  for (auto& c : r.contours) contours.append(points_array(std::move(c)));
  out["contours"] = contours;
  return out;
}

// A DataError about `path` (a temporary file the Python layer wrote) told as about `shown`.
template <class F>
auto renaming(const std::filesystem::path& path, const std::string& shown, F&& f) {
  try {
    return f();
  } catch (const DataError& e) {
    if (shown.empty() || e.file() != path.string()) throw;
    throw DataError(shown, e.json_path(), e.reason());
  }
}

// Fibres traced in a muscle, kept whole for the writers.
struct Fibres {
  MuscleFibres fibres;
  std::vector<std::string> region_names;
  std::string units = "mm", name, source, seeds;
};

SeedKind seed_kind(const std::string& s) {
  if (s == "sobol") return SeedKind::Sobol;
  if (s == "random") return SeedKind::Random;
  if (s == "grid") return SeedKind::Grid;
  throw Error("seeds: \"" + s + "\" is not one of sobol, random, grid");
}

Fibres trace(const std::vector<const Solid*>& solids, std::size_t count, const std::string& seeds,
             std::uint64_t seed, int samples, std::optional<std::array<double, 3>> line) {
  if (solids.empty()) throw Error("fibres: no solid given");
  if (count < 1) throw Error("fibres: the count must be at least 1");
  if (samples < 2) throw Error("fibres: samples must be at least 2");
  FibreSampling fs;
  fs.count = count;
  fs.seeds = seed_kind(seeds);
  fs.seed = seed;
  fs.samples = samples;
  if (line) fs.line_of_action = Vector((*line)[0], (*line)[1], (*line)[2]);
  std::vector<const BSplineSolid*> ptrs;
  for (const Solid* s : solids) ptrs.push_back(&s->solid);
  Fibres f;
  {
    nb::gil_scoped_release release;
    f.fibres = sample_muscle_fibres(ptrs, fs);
  }
  for (const Solid* s : solids) f.region_names.push_back(s->region);
  f.name = solids[0]->name;
  f.units = solids[0]->units;
  f.seeds = seeds;
  return f;
}

std::size_t fibre_count(const Fibres& f) {
  std::size_t n = 0;
  for (const auto& r : f.fibres.regions) n += r.fibres.size();
  return n;
}

nb::dict statistics_dict(const Statistics& s, double scale) {
  nb::dict d;
  d["count"] = s.count;
  d["mean"] = s.mean * scale;
  d["sd"] = s.sd * scale;
  d["min"] = s.min * scale;
  d["max"] = s.max * scale;
  return d;
}

nb::dict architecture_dict(const Architecture& a) {
  const double deg = 180 / std::numbers::pi;
  nb::dict d;
  d["fibres"] = a.fibres;
  d["volume"] = a.volume;
  d["fibre_length"] = statistics_dict(a.length, 1);
  d["pennation_deg"] = statistics_dict(a.pennation, deg);
  d["pennation_origin_deg"] = statistics_dict(a.pennation_start, deg);
  d["pennation_insertion_deg"] = statistics_dict(a.pennation_end, deg);
  d["attachment_origin_deg"] = statistics_dict(a.attachment_start, deg);
  d["attachment_insertion_deg"] = statistics_dict(a.attachment_end, deg);
  d["optimal_fibre_length"] =
      a.optimal_fibre_length ? nb::cast(*a.optimal_fibre_length) : nb::none();
  d["pcsa"] = a.pcsa;
  d["max_isometric_force"] = a.max_isometric_force;
  d["pennation_at_optimal"] = a.pennation_at_optimal;
  return d;
}

}  // namespace

NB_MODULE(_bsolid, m) {
  m.doc() =
      "bsolid's C++ core: B-spline solids (Ng-Thow-Hing & Fiume 2002). Use the bsolid package.";
  m.attr("__version__") = BSOLID_PY_VERSION;

  // Error is a ValueError: every bsolid exception is about bad data or parameters.
  static nb::object error = nb::exception<Error>(m, "Error", PyExc_ValueError);
  static nb::object data_error = nb::exception<DataError>(m, "DataError", error.ptr());
  nb::exception<InvalidKnots>(m, "InvalidKnots", error.ptr());
  nb::exception<SingularSystem>(m, "SingularSystem", error.ptr());
  // DataError carries where: .file, .json_path, .reason (registered last: tried first).
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const DataError& e) {
      nb::object exc = data_error(e.what());
      exc.attr("file") = e.file();
      exc.attr("json_path") = e.json_path();
      exc.attr("reason") = e.reason();
      PyErr_SetObject(data_error.ptr(), exc.ptr());
    }
  });

  nb::class_<Solid>(m, "Solid",
                    R"(A B-spline solid x(u, v, w) = sum B_i(u) B_j(v) B_k(w) q_ijk (Eq. 1).

Material coordinates (u, v, w): u from the axis (0) to the surface (1), v around, w along the
muscle from origin (0) to insertion (1). Positions are in `units` (the solid file's, mm by
default).)")
      .def(
          "__init__",
          [](Solid* self, const std::array<std::vector<double>, 3>& knots,
             std::array<int, 3> degrees, std::array<bool, 3> closed,
             nb::ndarray<const double, nb::ndim<4>, nb::device::cpu> control,
             const std::string& units) {
            new (self) Solid(make_solid(knots, degrees, closed, control, units));
          },
          "knots"_a, "degrees"_a, "closed"_a, "control_points"_a, "units"_a = "mm")
      .def_static(
          "load",
          [](const std::filesystem::path& path) {
            io::SolidFile f;
            {
              nb::gil_scoped_release release;
              f = io::read_solid_file(path);
            }
            return Solid{std::move(f.solid), f.units, f.name, f.source, ""};
          },
          "path"_a,
          "Reads a solid file (docs/formats/solid.md). A multi-region file of several regions is "
          "refused (use bsolid.load_regions). Raises DataError naming the file and JSON path.")
      .def(
          "save",
          [](const Solid& s, const std::filesystem::path& path) {
            io::write_solid_file(path, io::SolidFile{s.solid, s.units, s.name, s.source});
          },
          "path"_a, "Writes the solid file (atomically: all or nothing).")
      .def_rw("units", &Solid::units, "Length unit of positions (\"mm\", \"cm\" or \"m\").")
      .def_rw("name", &Solid::name, "The solid's (the muscle's) name; may be empty.")
      .def_rw("region", &Solid::region,
              "The region's name in a muscle of several (load_regions, fitted fibre sets); empty "
              "for a single solid.")
      .def_rw("source", &Solid::source, "What the solid was fitted from; may be empty.")
      .def_prop_ro(
          "degrees",
          [](const Solid& s) {
            return std::array<int, 3>{s.solid.degree(0), s.solid.degree(1), s.solid.degree(2)};
          },
          "Degree per direction (pu, pv, pw).")
      .def_prop_ro(
          "closed",
          [](const Solid& s) {
            return std::array<bool, 3>{s.solid.closed(0), s.solid.closed(1), s.solid.closed(2)};
          },
          "Whether each direction is closed (periodic), (u, v, w).")
      .def_prop_ro(
          "shape",
          [](const Solid& s) {
            return std::array<int, 3>{s.solid.stored_count(0), s.solid.stored_count(1),
                                      s.solid.stored_count(2)};
          },
          "Stored control points per direction (nu, nv, nw): the distinct ones plus, in a closed "
          "direction, its p wrapped copies; the first three axes of control_points. The solid "
          "file's \"counts\".")
      .def_prop_ro(
          "distinct",
          [](const Solid& s) {
            return std::array<int, 3>{s.solid.distinct(0), s.solid.distinct(1),
                                      s.solid.distinct(2)};
          },
          "Distinct control points per direction: shape minus the degree in a closed direction, "
          "shape itself in an open one (what bsfit's --control sets).")
      .def_prop_ro(
          "knots",
          [](const Solid& s) {
            return nb::make_tuple(scalars_array(std::vector<double>(s.solid.knots(0).knots)),
                                  scalars_array(std::vector<double>(s.solid.knots(1).knots)),
                                  scalars_array(std::vector<double>(s.solid.knots(2).knots)));
          },
          "The three knot vectors (copies), each of shape (n_d + p_d + 1,).")
      .def_prop_ro(
          "domain",
          [](const Solid& s) {
            std::array<std::array<double, 2>, 3> d;
            for (int k = 0; k < 3; ++k) d[k] = {s.solid.knots(k).lower(), s.solid.knots(k).upper()};
            return d;
          },
          "Parameter domain per direction ((u0, u1), (v0, v1), (w0, w1)); [0, 1]^3 for fitted "
          "solids.")
      .def_prop_ro(
          "control_points",
          [](nb::handle self) {
            const Solid& s = nb::cast<const Solid&>(self);
            const auto n0 = std::size_t(s.solid.stored_count(0)),
                       n1 = std::size_t(s.solid.stored_count(1)),
                       n2 = std::size_t(s.solid.stored_count(2));
            const std::size_t shape[4] = {n0, n1, n2, 3};
            const std::int64_t strides[4] = {3, std::int64_t(3 * n0), std::int64_t(3 * n0 * n1), 1};
            return ReadOnly(reinterpret_cast<const double*>(s.solid.control_points().data()), 4,
                            shape, self, strides);
          },
          nb::rv_policy::automatic,
          "Control points q_ijk as a read-only view (no copy) of shape (nu, nv, nw, 3) indexed "
          "[i, j, k], in `units`; the memory is stored u fastest (Fortran order over i, j, k). It "
          "stays valid while the solid lives. A closed direction's last p points repeat its "
          "first p. To change them, build a new solid: bsolid.Solid(knots, degrees, closed, q).")
      .def(
          "evaluate",
          [](const Solid& s, InPoints uvw) {
            const auto p = as_material(uvw);
            std::vector<Point> x;
            {
              nb::gil_scoped_release release;
              x = evaluate_points(s.solid, p);
            }
            return points_array(std::move(x));
          },
          "uvw"_a,
          "Positions x(u, v, w) at N material points: uvw (N, 3) -> (N, 3) in `units`. Closed "
          "directions wrap, open ones clamp to the domain. Runs in parallel without the GIL; a "
          "C-contiguous float64 input is read in place and the result is not copied.")
      .def(
          "evaluate_grid",
          [](const Solid& s, std::vector<double> u, std::vector<double> v, std::vector<double> w,
             bool derivatives) -> nb::object {
            const std::size_t a = u.size(), b = v.size(), c = w.size();
            GridSamples g;
            {
              nb::gil_scoped_release release;
              g = evaluate_grid(s.solid, std::move(u), std::move(v), std::move(w), derivatives);
            }
            if (!derivatives) return nb::cast(lattice_array(std::move(g.x), a, b, c));
            nb::dict d;
            d["x"] = lattice_array(std::move(g.x), a, b, c);
            d["xu"] = lattice_array(std::move(g.xu), a, b, c);
            d["xv"] = lattice_array(std::move(g.xv), a, b, c);
            d["xw"] = lattice_array(std::move(g.xw), a, b, c);
            return d;
          },
          "u"_a, "v"_a, "w"_a, "derivatives"_a = false,
          "Positions on the tensor grid u x v x w (1-D parameter arrays of lengths a, b, c) by "
          "sum factorisation: shape (a, b, c, 3) indexed [i, j, k] (a strided view of the result, "
          "u fastest in memory). With derivatives=True a dict of x, xu, xv, xw of that shape.")
      .def(
          "derivatives",
          [](const Solid& s, InPoints uvw) {
            const auto p = as_material(uvw);
            const std::size_t n = p.size();
            std::vector<Point> x(n), xu(n), xv(n), xw(n);
            {
              nb::gil_scoped_release release;
              detail::parallel_for(
                  std::ptrdiff_t(n), 1024, [&](std::ptrdiff_t b, std::ptrdiff_t e) {
                    for (std::ptrdiff_t i = b; i < e; ++i) {
                      const SolidDerivatives d = s.solid.derivatives(p[i].u, p[i].v, p[i].w);
                      x[i] = d.x, xu[i] = d.xu, xv[i] = d.xv, xw[i] = d.xw;
                    }
                  });
            }
            nb::dict d;
            d["x"] = points_array(std::move(x));
            d["xu"] = points_array(std::move(xu));
            d["xv"] = points_array(std::move(xv));
            d["xw"] = points_array(std::move(xw));
            return d;
          },
          "uvw"_a,
          "Position and first partial derivatives at N material points: uvw (N, 3) -> dict of x, "
          "xu, xv, xw, each (N, 3) (`units` per unit parameter).")
      .def(
          "jacobian_determinant",
          [](const Solid& s, InPoints uvw) {
            const auto p = as_material(uvw);
            std::vector<double> J(p.size());
            {
              nb::gil_scoped_release release;
              detail::parallel_for(std::ptrdiff_t(p.size()), 1024,
                                   [&](std::ptrdiff_t b, std::ptrdiff_t e) {
                                     for (std::ptrdiff_t i = b; i < e; ++i)
                                       J[i] = s.solid.jacobian_determinant(p[i].u, p[i].v, p[i].w);
                                   });
            }
            return scalars_array(std::move(J));
          },
          "uvw"_a,
          "det [x_u x_v x_w] at N material points: uvw (N, 3) -> (N,) in units^3; positive where "
          "the solid is not folded.")
      .def(
          "volume",
          [](const Solid& s) {
            nb::gil_scoped_release release;
            return volume(s.solid);
          },
          "Exact volume (Gauss-Legendre per knot-span box) in units^3, signed: negative for a "
          "left-handed parameterisation.")
      .def(
          "mass_properties",
          [](const Solid& s, double density) {
            MassProperties mp;
            {
              nb::gil_scoped_release release;
              mp = mass_properties(s.solid, density);
            }
            return mass_dict(mp);
          },
          "density"_a = 1.0,
          "Exact mass properties: dict of volume (units^3, signed), mass (density * |volume|), "
          "centroid (3-tuple, units) and inertia ((3, 3) about the centroid, mass * units^2). "
          "`density` is mass per units^3 (e.g. 1.056e-3 g/mm^3 for muscle).")
      .def(
          "jacobian_range",
          [](const Solid& s, int per_span) {
            if (per_span < 1) throw Error("jacobian_range: per_span must be at least 1");
            JacobianRange r;
            {
              nb::gil_scoped_release release;
              r = jacobian_range(s.solid, per_span);
            }
            nb::dict d;
            d["min"] = r.min;
            d["max"] = r.max;
            d["argmin"] = vec3(r.argmin);
            return d;
          },
          "per_span"_a = 4,
          "Smallest and largest det J (units^3) at the centres of per_span cells per knot span in "
          "each direction, and the (u, v, w) of the smallest: a fold shows as min <= 0. A sampled "
          "bound, not a certificate.")
      .def(
          "certify",
          [](const Solid& s, double min_size, int max_boxes_per_span) {
            if (!(min_size > 0 && min_size <= 1))
              throw Error("certify: min_size must be in (0, 1]");
            if (max_boxes_per_span < 1) throw Error("certify: max_boxes_per_span must be >= 1");
            FoldCertificateOptions o;
            o.min_size = min_size, o.max_boxes_per_span = max_boxes_per_span;
            const FoldCertificateOptions defaults;
            if (s.certificate && o.min_size == defaults.min_size &&
                o.max_boxes_per_span == defaults.max_boxes_per_span)
              return certificate_dict(*s.certificate, s.units);  // the fit's own
            FoldCertificate c;
            {
              nb::gil_scoped_release release;
              c = certify_jacobian(s.solid, o);
            }
            return certificate_dict(c, s.units);
          },
          "min_size"_a = 1.0 / 4096, "max_boxes_per_span"_a = 4096,
          "The fold certificate (fold_certificate.hpp): det J bounded over the whole solid from "
          "the "
          "Bernstein coefficients of every knot-span box, subdividing until its sign is proven. "
          "A dict: sign ('positive', 'negative', 'folded', 'undetermined'), fold_free, folded, "
          "certified bounds lower <= det J <= upper (units^3), attained min_value/max_value at "
          "argmin/argmax (u, v, w), volume (units^3, signed), folded_volume_fraction, collapsed "
          "faces (direction, end, along, spread), folds (per knot-span box: span, range, point, "
          "det_j, volume), span_sign (spans_u, spans_v, spans_w) of +1, -1, 0 (both), 2 (not "
          "proven), boxes_examined, unresolved_boxes and a one-line description. Runs without the "
          "GIL.")
      .def(
          "bezier",
          [](const Solid& s) {
            BezierSolid b = bezier_solid(s.solid);
            const auto n0 = std::size_t(b.dim(0)), n1 = std::size_t(b.dim(1)),
                       n2 = std::size_t(b.dim(2));  // before the breaks move out
            nb::dict d;
            d["degrees"] = b.degree;
            d["closed"] = b.closed;
            d["breaks"] = nb::make_tuple(scalars_array(std::move(b.breaks[0])),
                                         scalars_array(std::move(b.breaks[1])),
                                         scalars_array(std::move(b.breaks[2])));
            d["points"] = lattice_array(std::move(b.points), n0, n1, n2);
            return d;
          },
          "The solid exactly in Bezier form (knot insertion to full multiplicity): dict of "
          "degrees, "
          "closed, breaks (three arrays of span ends) and points, a lattice (spans_u pu + 1, "
          "spans_v pv + 1, spans_w pw + 1, 3) indexed [i, j, k]: box (eu, ev, ew)'s net is "
          "points[eu pu : eu pu + pu + 1, ev pv : ..., ew pw : ...]; neighbouring boxes share a "
          "face.")
      .def("__repr__", [](const Solid& s) {
        const auto& b = s.solid;
        const std::string label = s.region.empty() ? s.name : s.name + "/" + s.region;
        return "<bsolid.Solid" + (label.empty() ? std::string() : " '" + label + "'") +
               " degrees (" + std::to_string(b.degree(0)) + ", " + std::to_string(b.degree(1)) +
               ", " + std::to_string(b.degree(2)) + ") control points " +
               std::to_string(b.distinct(0)) + " x " + std::to_string(b.distinct(1)) + " x " +
               std::to_string(b.distinct(2)) + " (" + s.units + ")>";
      });

  m.def(
      "_load_regions",
      [](const std::filesystem::path& path) {
        io::SolidsFile f;
        {
          nb::gil_scoped_release release;
          f = io::read_solids(path);
        }
        std::vector<Solid> out;
        for (auto& r : f.regions)
          out.push_back(Solid{std::move(r.solid), f.units, f.name, f.source, r.name});
        return nb::make_tuple(out, f.name, f.units, f.source);
      },
      "path"_a);
  m.def(
      "_save_regions",
      [](const std::filesystem::path& path, const std::vector<const Solid*>& solids,
         const std::string& name, const std::string& units, const std::string& source) {
        io::SolidsFile f;
        f.units = units, f.name = name, f.source = source, f.regions = regions_of(solids);
        io::write_solids(path, f);
      },
      "path"_a, "solids"_a, "name"_a, "units"_a, "source"_a);
  m.def(
      "_write_outputs",
      [](const std::vector<std::filesystem::path>& paths, const std::vector<const Solid*>& solids,
         std::optional<std::array<int, 3>> resolution, const std::string& units,
         const std::string& name, const std::string& source) {
        if (solids.empty()) throw Error("write: no solid given");
        io::check_output_paths(paths, solids.size());
        io::OutputOptions o;
        o.resolution = resolution, o.units = units, o.name = name, o.source = source;
        const io::Regions regions = regions_of(solids);
        nb::gil_scoped_release release;
        io::write_outputs(paths, regions, o);
      },
      "paths"_a, "solids"_a, "resolution"_a, "units"_a, "name"_a, "source"_a);
  m.def("output_extensions", &io::output_extensions,
        "The extensions Solid.write understands, from the library's table of output formats.");
  m.def("input_types", &io::input_types, "The JSON input types bsolid.fit understands.");
  m.def("volume_extensions", &io::volume_extensions);
  m.def("mesh_extensions", &io::mesh_extensions);

  m.def(
      "_fit_file",
      [](const std::filesystem::path& path, const nb::dict& options, const std::string& shown) {
        const io::FitOptions o = fit_options(options);
        io::FitResult r = renaming(path, shown, [&] {
          nb::gil_scoped_release release;
          return io::fit_input_file(path, o);
        });
        if (!shown.empty()) {
          // The temporary file's name stands for the caller's wherever the report says it.
          const std::string tmp = path.filename().string();
          const auto rename = [&](std::string& text) {
            for (std::size_t at = text.find(tmp); at != std::string::npos;
                 at = text.find(tmp, at + shown.size()))
              text.replace(at, tmp.size(), shown);
          };
          r.report.input = shown;
          rename(r.report.name);
          for (auto& n : r.report.notes) rename(n);
          rename(r.report.data_distance_what);
          rename(r.report.surface_what);
          rename(r.report.source_volume_what);
        }
        return fit_result(std::move(r));
      },
      "path"_a, "options"_a, "shown"_a = "");
  m.def(
      "_fit_text",
      [](const std::string& text, const std::filesystem::path& path, const nb::dict& options) {
        const io::FitOptions o = fit_options(options);
        io::FitResult r;
        {
          nb::gil_scoped_release release;
          r = io::fit_input_text(text, path, o);
        }
        return fit_result(std::move(r));
      },
      "text"_a, "path"_a, "options"_a);
  m.def(
      "_write_contours",
      [](const std::filesystem::path& path, const std::vector<InPoints>& contours,
         const std::string& units, const std::string& name, const std::string& source) {
        std::vector<std::vector<Point>> c;
        for (const auto& a : contours) {
          const auto p = as_points(a);
          c.emplace_back(p.begin(), p.end());
        }
        io::write_contours_file(path, c, units, name, source);
      },
      "path"_a, "contours"_a, "units"_a, "name"_a, "source"_a);

  nb::class_<Fibres>(m, "Fibres",
                     R"(Fibres traced in a muscle's solids (Sect. 5.2): each fibre through a
seed (u, v) is exactly the curve w -> x(u, v, w), sampled at `samples` points evenly along its
length.)")
      .def_prop_ro("count", &fibre_count, "Number of fibres, all regions together.")
      .def_prop_ro(
          "points",
          [](const Fibres& f) {
            const std::size_t n = fibre_count(f);
            std::size_t samples = 0;  // every fibre has the same count
            for (const auto& r : f.fibres.regions)
              if (!r.fibres.empty()) samples = r.fibres[0].points.size();
            std::vector<Point> out;
            out.reserve(n * samples);
            for (const auto& r : f.fibres.regions)
              for (const auto& t : r.fibres)
                out.insert(out.end(), t.points.begin(), t.points.end());
            return owned(std::move(out), {n, samples, 3});
          },
          nb::rv_policy::automatic,
          "Sample points (F, S, 3) in `units`, from origin (w = 0) to insertion (w = 1); F fibres "
          "in region order, S samples each (a new array on each access).")
      .def_prop_ro(
          "w",
          [](const Fibres& f) {
            std::vector<double> out;
            std::size_t samples = 0;
            for (const auto& r : f.fibres.regions)
              for (const auto& t : r.fibres)
                out.insert(out.end(), t.w.begin(), t.w.end()), samples = t.w.size();
            const std::size_t n = fibre_count(f);
            return owned(std::move(out), {n, samples});
          },
          nb::rv_policy::automatic, "Material w of each sample point, (F, S).")
      .def_prop_ro(
          "seeds",
          [](const Fibres& f) {
            std::vector<double> out;
            for (const auto& r : f.fibres.regions)
              for (const auto& t : r.fibres) out.push_back(t.u), out.push_back(t.v);
            const std::size_t n = out.size() / 2;
            return owned(std::move(out), {n, 2});
          },
          nb::rv_policy::automatic, "Seed (u, v) of each fibre, (F, 2).")
      .def_prop_ro(
          "region",
          [](const Fibres& f) {
            std::vector<double> out;
            for (std::size_t r = 0; r < f.fibres.regions.size(); ++r)
              out.insert(out.end(), f.fibres.regions[r].fibres.size(), double(r));
            return scalars_array(std::move(out));
          },
          nb::rv_policy::automatic, "Region index of each fibre, (F,) (float64).")
      .def_prop_ro(
          "length",
          [](const Fibres& f) {
            std::vector<double> out;
            for (const auto& r : f.fibres.regions)
              for (const auto& m : r.measures) out.push_back(m.length);
            return scalars_array(std::move(out));
          },
          nb::rv_policy::automatic, "Arclength of each fibre, (F,) in `units`.")
      .def_prop_ro(
          "pennation",
          [](const Fibres& f) {
            std::vector<double> out;
            for (const auto& r : f.fibres.regions)
              for (const auto& m : r.measures)
                out.push_back(m.pennation_start), out.push_back(m.pennation_end);
            const std::size_t n = out.size() / 2;
            return owned(std::move(out), {n, 2});
          },
          nb::rv_policy::automatic,
          "Pennation angle of each fibre's two ends to the line of action, (F, 2) radians "
          "(origin, insertion).")
      .def_prop_ro(
          "attachment",
          [](const Fibres& f) {
            std::vector<double> out;
            for (const auto& r : f.fibres.regions)
              for (const auto& m : r.measures)
                out.push_back(m.attachment_start), out.push_back(m.attachment_end);
            const std::size_t n = out.size() / 2;
            return owned(std::move(out), {n, 2});
          },
          nb::rv_policy::automatic,
          "Angle of each fibre's ends to the faces w = 0 and w = 1, (F, 2) radians.")
      .def_prop_ro(
          "line_of_action", [](const Fibres& f) { return vec3(f.fibres.line_of_action); },
          "Unit line of action, running from origin to insertion on average.")
      .def_prop_ro(
          "principal_axis", [](const Fibres& f) { return f.fibres.principal_axis; },
          "Whether the line of action is the principal long axis (none was given).")
      .def_prop_ro(
          "evenness",
          [](const Fibres& f) {
            nb::list out;
            for (const auto& r : f.fibres.regions) {
              nb::dict d;
              d["count"] = r.evenness.count;
              d["nearest_neighbour_ratio"] = r.evenness.nearest_neighbour_ratio;
              d["min_distance_ratio"] = r.evenness.min_distance_ratio;
              d["centred_discrepancy"] = r.evenness.centred_discrepancy >= 0
                                             ? nb::cast(r.evenness.centred_discrepancy)
                                             : nb::none();
              out.append(d);
            }
            return out;
          },
          "Per region, how evenly its seeds cover the unit square (see seeds.hpp).")
      .def_ro("region_names", &Fibres::region_names)
      .def_rw("units", &Fibres::units)
      .def_rw("name", &Fibres::name)
      .def_rw("source", &Fibres::source)
      .def(
          "_architectures",
          [](const Fibres& f, double specific_tension, std::optional<double> sarcomere) {
            ArchitectureParameters p;
            p.specific_tension = specific_tension;
            p.sarcomere_length = sarcomere;
            nb::list out;
            for (const auto& a : architectures(f.fibres, p)) out.append(architecture_dict(a));
            return out;
          },
          "specific_tension"_a, "sarcomere_length"_a)
      .def(
          "write",
          [](const Fibres& f, const std::vector<std::filesystem::path>& paths) {
            io::check_fibre_output_paths(paths);
            io::FibreOutputOptions o;
            o.units = f.units, o.name = f.name, o.source = f.source;
            o.region_names = f.region_names, o.seeds = f.seeds;
            nb::gil_scoped_release release;
            io::write_fibre_outputs(paths, f.fibres, o);
          },
          "paths"_a,
          "Writes the fibres to every path (.vtp, .obj polylines; .bezier.vtu exact), all or "
          "none.");
  m.def("_trace", &trace, "solids"_a, "count"_a, "seeds"_a, "seed"_a, "samples"_a,
        "line_of_action"_a);
}
