#pragma once
// Private, shared by the input plug-ins: the "fit" block of an input file ({"control_points":
// [nu, nv, nw], "degree": [pu, pv, pw]}) and the command line's --control / --degree over it, with
// errors that point at whichever of the two a bad value came from.
#include "io/plugins.hpp"

#include <bsolid/io/limits.hpp>

#include <algorithm>
#include <array>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace bsolid::io::detail {

/// "1, 4, 9" of the first `most` numbers, ", ..." after them: the slices or contours a note names.
inline std::string join_numbers(const std::vector<int>& v, std::size_t most = 12) {
  std::string s;
  for (std::size_t k = 0; k < v.size() && k < most; ++k)
    s += (k ? ", " : "") + std::to_string(v[k]);
  if (v.size() > most) s += ", ...";
  return s;
}

/// Where a value came from: a JSON path in the file, or a command-line option.
struct ValueOrigin {
  std::string path;    ///< JSON path, or "" for the command line
  std::string option;  ///< what the caller calls the option (FitOptions::option_name)
  [[noreturn]] void fail(const std::string& file, int d, const std::string& why) const {
    if (path.empty()) throw DataError(file, "", option + ": " + why);
    throw DataError(file, path + "/" + std::to_string(d), why);
  }
};

inline std::array<int, 3> read_triple(const Node& n) {
  return n.fixed<3>([](Node x) { return x.integer(); });
}

/// Counts and degrees a file asks for, and where each was written.
struct FitBlock {
  std::optional<std::array<int, 3>> counts, degrees;
  ValueOrigin count_origin, degree_origin;
};

/// Reads owner's "fit" object, if any, over `b` (so a region's block can override the file's).
inline void read_fit_block(const Node& owner, FitBlock& b) {
  if (!owner.has("fit")) return;
  const Node fit = owner["fit"];
  if (!fit.value.is_object()) fit.fail("expected an object");
  if (fit.has("control_points")) {
    b.counts = read_triple(fit["control_points"]);
    b.count_origin = {fit["control_points"].path, ""};
  }
  if (fit.has("degree")) {
    b.degrees = read_triple(fit["degree"]);
    b.degree_origin = {fit["degree"].path, ""};
  }
}

/// Fails on a key of owner's "fit" object other than control_points, degree and `extra`: a
/// misspelt "smothing" would otherwise be ignored while the user believes it applied.
inline void check_fit_keys(const Node& owner, const std::vector<std::string>& extra) {
  if (!owner.has("fit") || !owner["fit"].value.is_object()) return;
  const Node fit = owner["fit"];
  std::string known = "control_points, degree";
  for (const auto& k : extra) known += ", " + k;
  for (const auto& [key, value] : fit.value.items())
    if (key != "control_points" && key != "degree" &&
        std::find(extra.begin(), extra.end(), key) == extra.end())
      fit[key].fail("unknown key \"" + key + "\" in the fit block (known: " + known + ")");
}

/// The shape to fit: the command line over the file's block over the defaults. Degrees are
/// checked here; counts (absent: the plug-in chooses) are the plug-in's to check against its data.
struct ShapeChoice {
  std::array<int, 3> degrees;
  ValueOrigin degree_origin;
  std::optional<std::array<int, 3>> counts;
  ValueOrigin count_origin;
};

/// The degrees (u, v, w) of the fits whose u runs from an axis out to the boundary (contours, label
/// volumes, meshes, profiles) when neither the caller nor the file gives them: linear across,
/// quadratic around and along. One place for the four plug-ins; a fibre set's solid is another
/// shape (its own default, in fibres.cpp).
inline constexpr std::array<int, 3> kAxialDefaultDegrees{1, 2, 2};

inline ShapeChoice choose_shape(const FitBlock& block, const FitOptions& options,
                                const std::array<int, 3>& default_degrees,
                                const std::string& file) {
  ShapeChoice s{default_degrees, {}, block.counts, block.count_origin};
  if (options.degree) {
    s.degrees = *options.degree;
    s.degree_origin = {"", options.option_name("degree")};
  } else if (block.degrees) {
    s.degrees = *block.degrees;
    s.degree_origin = block.degree_origin;
  }
  for (int d = 0; d < 3; ++d)
    if (s.degrees[d] < 1 || s.degrees[d] > kMaxDegree)
      s.degree_origin.fail(file, d,
                           std::string("degree ") + std::to_string(s.degrees[d]) + " in " +
                               direction_name(d) + " is out of range (1 to " +
                               std::to_string(kMaxDegree) + ")");
  if (options.control) {
    s.counts = *options.control;
    s.count_origin = {"", options.option_name("control")};
  }
  // Before the plug-in samples its CVSF at that many points.
  if (s.counts) {
    const std::uint64_t n = saturating_product({(*s.counts)[0], (*s.counts)[1], (*s.counts)[2]});
    if (n > limit_value(kControlPointLimit)) {
      try {
        check_limit(kControlPointLimit, n, file, s.count_origin.path);
      } catch (const DataError& e) {
        if (!s.count_origin.path.empty()) throw;
        throw DataError(file, "", s.count_origin.option + ": " + e.reason());
      }
    }
  }
  return s;
}

/// Throws a DataError about one contour (or the whole stack), located as its source can: a JSON
/// path for a contours file, a slice or plane for a volume or mesh. Must not return.
using ContourFail = std::function<void(const std::string& why)>;

/// A stack of closed contours, bottom to top, from any source, with what the fit needs to know.
struct ContourStack {
  std::string file;  ///< for messages
  std::string units = "mm";
  std::vector<std::vector<Point>> contours;
  ShapeChoice shape;       ///< degrees checked; counts (if any) checked against the data here
  double smoothing = 2.0;  ///< ContourCvsfOptions::smoothing
  /// The outlines' own resolution (the in-plane pixel, a mesh's mean edge; 0 = each contour's
  /// median edge) and the default geometric tolerance (RMS distance of the contour points from the
  /// boundary; 0 = half the median edge of all contours), each with what it is, for the notes.
  double outline_scale = 0;
  std::string outline_what;
  double tolerance = 0;
  std::string tolerance_what;
  std::function<void(int i, const std::string& why)> fail_contour;  ///< must throw
  std::function<void(const std::string& why)> fail_stack;           ///< must throw
};

/// The contour pipeline (Sect. 4) on in-memory contours: repairs (said in notes), validation,
/// the contour CVSF, Stages 3-4, and the fidelity of the contour points; FitResult::contours
/// holds the contours as fitted (repeated points dropped).
FitResult fit_contour_stack(const ContourStack& stack, const FitOptions& options);

/// --smoothing if given (checked), else the contour CVSF's default.
double contour_smoothing(const FitOptions& options, const std::string& file);

/// x with `digits` decimals, for notes.
inline std::string fixed(double x, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << x;
  return s.str();
}

}  // namespace bsolid::io::detail
