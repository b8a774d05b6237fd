#pragma once
// The fibre-set CVSF (Sect. 5.2): fibres digitised layer by layer in serial dissection become a map
// from [0,1]^3 into one architecturally distinct region of a muscle, whose w direction follows the
// real fibres:
//
//     layer_i(v, w) = (1 - v^) fibre_{i,j}(w) + v^ fibre_{i,j+1}(w)
//     CVSF(u, v, w)  = (1 - u^) layer_i(v, w) + u^ layer_{i+1}(v, w)
//     j = floor(v (F_i - 1)), v^ = v (F_i - 1) - j,   i = floor(u (L - 1)), u^ = u (L - 1) - i
//
// with L layers (superficial to deep, u) of F_i fibres each (side to side, v). This is the paper's
// bilinear interpolation of four fibres, made well defined when adjacent layers hold different
// fibre counts (each layer is interpolated along v with its own count, then the two are blended)
// and at u = 1 and v = 1 (the last interval is closed: i <= L - 2, j <= F_i - 2). A layer of one
// fibre is that fibre for every v. closed() = {false, false, false}.
//
// - Each fibre is an interpolating B-spline curve through its points (chord length): degree 1 for
//   two points, degree 2 otherwise (the paper: cubics oscillate), traversed by arclength, so that
//   fibre_{i,j}(w) moves evenly along the fibre, w in [0, 1] from origin to insertion.
// - Fibres are oriented origin to insertion: a fibre whose chord (last point minus first) points
//   against its layer's fibre direction is reversed. A layer's direction is the principal axis of
//   its fibres' unit chords (sign-free), signed to agree with the region's, which is the same axis
//   over all fibres signed by the majority of the fibres.
// - Layers run side to side the same way: a layer whose first-to-last fibre direction (between
//   the fibres' midpoints) opposes the previous layer's has its fibre order reversed.
// - The solid must be right-handed (det [x_u x_v x_w] > 0, which bsfit reads as "no fold"): when
//   the layers go deep along -(x_v x x_w), v runs the other way in every layer (the last fibre of
//   each layer at v = 0), which changes nothing but the parameterisation.
// - Layer crossing: between layers i and i + 1 the offset of layer i + 1 from layer i,
//   d = (layer_{i+1} - layer_i) . n, n the unit normal x_v x x_w of the mid-surface between them,
//   is sampled on a grid of (v, w) (4 steps per fibre interval of the layer with more fibres, 16 in
//   w); with the orientation above the deep side is +n. Layer i + 1 crosses layer i where d is
//   below -tolerance x the mean of d over every pair (the mean layer spacing): it lies on the
//   superficial side of layer i by more than that. crossing() reports the worst such sample.
#include <bsolid/arclength.hpp>
#include <bsolid/cvsf.hpp>
#include <bsolid/detail/parallel.hpp>
#include <bsolid/detail/symmetric_eigen3.hpp>
#include <bsolid/interpolate.hpp>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace bsolid {

struct FibreCvsfOptions {
  /// Degree of the curve through a fibre of three or more points (two points: always 1).
  int degree = 2;
  /// A layer crosses the one above where it lies on its superficial side by more than this
  /// fraction of the mean layer spacing (see the file comment).
  double crossing_tolerance = 0.25;
};

/// Where one layer crosses the layer above it (see the file comment).
struct LayerCrossing {
  int layer = 0;         ///< the deeper layer, i + 1 (input index)
  double v = 0, w = 0;   ///< where, in the CVSF's parameters
  int fibre = 0;         ///< input index, in the deeper layer, of the fibre nearest that v
  double offset = 0;     ///< d there (negative: on the superficial side), model units
  double tolerance = 0;  ///< the allowed -d, model units
  double spacing = 0;    ///< the mean layer spacing, model units
};

class FibreCvsf {
 public:
  using FibrePoints = std::vector<Point>;
  using LayerPoints = std::vector<FibrePoints>;

  struct Fibre {
    std::vector<Point> points;  ///< origin to insertion (reversed if it was given the other way)
    bool reversed = false;      ///< it was given insertion to origin
    int input_index = 0;        ///< its index in its layer as given
    ArclengthCurve curve;
    std::vector<double> point_fractions;  ///< w of each of `points` (arclength fraction)
  };
  struct Layer {
    std::vector<Fibre> fibres;    ///< in v order
    bool order_reversed = false;  ///< it was given side to side the other way from the previous
  };

  /// `layers` superficial to deep; each holds its fibres side to side, each fibre its points (at
  /// least two, consecutive points distinct: the io plug-in checks files and names the JSON path;
  /// here bad data throws Error).
  explicit FibreCvsf(const std::vector<LayerPoints>& layers, const FibreCvsfOptions& options = {})
      : options_(options) {
    const int L = static_cast<int>(layers.size());
    if (L < 2)
      throw Error("fibre CVSF: " + std::to_string(L) +
                  " layer(s): a region needs at least two layers to have a thickness");
    if (options.degree < 1 || options.degree > 3)
      throw Error("fibre CVSF: fibre degree must be 1, 2 or 3");
    layers_.resize(L);
    bool wide = false;
    for (int i = 0; i < L; ++i) {
      if (layers[i].empty())
        throw Error("fibre CVSF: layer " + std::to_string(i) + " has no fibres");
      wide = wide || layers[i].size() >= 2;
      for (std::size_t j = 0; j < layers[i].size(); ++j) {
        if (layers[i][j].size() < 2)
          throw Error("fibre CVSF: layer " + std::to_string(i) + ", fibre " + std::to_string(j) +
                      " has fewer than two points");
        Fibre f;
        f.points = layers[i][j];
        f.input_index = static_cast<int>(j);
        layers_[i].fibres.push_back(std::move(f));
      }
    }
    if (!wide)
      throw Error("fibre CVSF: every layer has a single fibre, so the region has no width");
    orient_fibres();
    for (auto& layer : layers_)
      for (auto& f : layer.fibres) build_curve(f);
    order_layers();
    check_layers();
  }

  Axes3 closed() const { return {false, false, false}; }

  Point operator()(double u, double v, double w) const {
    const int L = static_cast<int>(layers_.size());
    const double a = std::clamp(u, 0.0, 1.0) * (L - 1);
    const int i = std::min(static_cast<int>(a), L - 2);
    const double t = a - i;
    const Point p0 = layer_point(i, v, w);
    return t == 0 ? p0 : (1 - t) * p0 + t * layer_point(i + 1, v, w);
  }

  /// The grid us x vs x ws, u fastest, evaluating each fibre once per w.
  std::vector<Point> sample_grid(const std::vector<double>& us, const std::vector<double>& vs,
                                 const std::vector<double>& ws) const {
    const std::size_t nu = us.size(), nv = vs.size(), nw = ws.size();
    // at[i][j][k]: fibre (i, j) at ws[k].
    std::vector<std::vector<std::vector<Point>>> at(layers_.size());
    std::vector<std::pair<std::size_t, std::size_t>> all;
    for (std::size_t i = 0; i < layers_.size(); ++i) {
      at[i].resize(layers_[i].fibres.size(), std::vector<Point>(nw));
      for (std::size_t j = 0; j < layers_[i].fibres.size(); ++j) all.emplace_back(i, j);
    }
    detail::parallel_for(static_cast<std::ptrdiff_t>(all.size()), 1,
                         [&](std::ptrdiff_t b, std::ptrdiff_t e) {
                           for (std::ptrdiff_t n = b; n < e; ++n) {
                             const auto [i, j] = all[n];
                             const ArclengthCurve& c = layers_[i].fibres[j].curve;
                             for (std::size_t k = 0; k < nw; ++k)
                               at[i][j][k] = c.at_fraction(std::clamp(ws[k], 0.0, 1.0));
                           }
                         });
    const auto layer_at = [&](int i, double v, std::size_t k) {
      const auto [j, t] = fibre_interval(i, v);
      const Point& p = at[i][j][k];
      return t == 0 ? p : (1 - t) * p + t * at[i][j + 1][k];
    };
    const int L = static_cast<int>(layers_.size());
    std::vector<Point> out(nu * nv * nw);
    for (std::size_t k = 0; k < nw; ++k)
      for (std::size_t jv = 0; jv < nv; ++jv)
        for (std::size_t iu = 0; iu < nu; ++iu) {
          const double a = std::clamp(us[iu], 0.0, 1.0) * (L - 1);
          const int i = std::min(static_cast<int>(a), L - 2);
          const double t = a - i;
          const Point p0 = layer_at(i, vs[jv], k);
          out[(k * nv + jv) * nu + iu] =
              t == 0 ? p0 : (1 - t) * p0 + t * layer_at(i + 1, vs[jv], k);
        }
    return out;
  }

  /// layer_i(v, w): layer i (superficial to deep) interpolated along v with its own fibre count.
  Point layer_point(int i, double v, double w) const {
    const auto [j, t] = fibre_interval(i, v);
    const auto& fs = layers_[i].fibres;
    const double ww = std::clamp(w, 0.0, 1.0);
    const Point p = fs[j].curve.at_fraction(ww);
    return t == 0 ? p : (1 - t) * p + t * fs[j + 1].curve.at_fraction(ww);
  }

  int layer_count() const { return static_cast<int>(layers_.size()); }
  int fibre_count(int i) const { return static_cast<int>(layers_[i].fibres.size()); }
  const Layer& layer(int i) const { return layers_[i]; }
  /// Fibre j of layer i in v order (see Fibre::input_index for its place in the input).
  const Fibre& fibre(int i, int j) const { return layers_[i].fibres[j]; }
  const FibreCvsfOptions& options() const { return options_; }

  /// u of layer i: i / (L - 1).
  double layer_parameter(int i) const { return static_cast<double>(i) / (layer_count() - 1); }
  /// v of fibre j (v order) of layer i: j / (F_i - 1), 0 for a layer of one fibre.
  double fibre_parameter(int i, int j) const {
    const int F = fibre_count(i);
    return F > 1 ? static_cast<double>(j) / (F - 1) : 0.0;
  }
  /// v order index of the fibre given at `input_index` in layer i.
  int fibre_by_input(int i, int input_index) const {
    const auto& fs = layers_[i].fibres;
    for (int j = 0; j < static_cast<int>(fs.size()); ++j)
      if (fs[j].input_index == input_index) return j;
    return -1;
  }

  /// Fibres given insertion to origin, and layers given side to side the other way.
  int reversed_fibres() const {
    int n = 0;
    for (const auto& l : layers_)
      for (const auto& f : l.fibres) n += f.reversed ? 1 : 0;
    return n;
  }
  /// v runs from each layer's last input fibre to its first (to make the solid right-handed).
  bool v_flipped() const { return v_flipped_; }

  /// The mean layer spacing (mean offset d, see the file comment), model units.
  double mean_layer_spacing() const { return spacing_; }
  /// The worst crossing of a layer over the one above, if any.
  const std::optional<LayerCrossing>& crossing() const { return crossing_; }

  /// Control counts from the data for degrees (pu, pv, pw): a control layer per fibre layer in u
  /// and one per fibre of the widest layer in v (the CVSF is linear between them, so more adds
  /// nothing the data has), and in w the most points on a fibre, clamped to [pw + 1, 16]: the
  /// digitised points are the finest feature along a fibre.
  std::array<int, 3> default_counts(const std::array<int, 3>& degrees = {2, 2, 2}) const {
    int most_fibres = 0, most_points = 0;
    for (const auto& l : layers_) {
      most_fibres = std::max(most_fibres, static_cast<int>(l.fibres.size()));
      for (const auto& f : l.fibres)
        most_points = std::max(most_points, static_cast<int>(f.points.size()));
    }
    return {std::max(layer_count(), degrees[0] + 1), std::max(most_fibres, degrees[1] + 1),
            std::clamp(most_points, degrees[2] + 1, std::max(16, degrees[2] + 1))};
  }

 private:
  // Fibre interval of v in layer i: (j, t) with v (F_i - 1) = j + t, j <= F_i - 2.
  std::pair<int, double> fibre_interval(int i, double v) const {
    const int F = static_cast<int>(layers_[i].fibres.size());
    if (F == 1) return {0, 0.0};
    const double b = std::clamp(v, 0.0, 1.0) * (F - 1);
    const int j = std::min(static_cast<int>(b), F - 2);
    return {j, b - j};
  }

  // The principal axis of the unit chords of `fibres` (sign-free), and how many point along it.
  static Vector chord_axis(const std::vector<const Fibre*>& fibres, int* along = nullptr) {
    glm::dmat3 M(0.0);
    for (const Fibre* f : fibres) {
      const Vector c = f->points.back() - f->points.front();
      const double n = glm::length(c);
      if (!(n > 0)) continue;
      const Vector e(c.x / n, c.y / n, c.z / n);
      M += glm::outerProduct(e, e);
    }
    glm::dvec3 moments;
    glm::dmat3 axes;
    detail::symmetric_eigen3(M, moments, axes);
    Vector axis = axes[2];
    if (along) {
      int votes = 0;
      for (const Fibre* f : fibres) {
        const double d = glm::dot(f->points.back() - f->points.front(), axis);
        votes += d > 0 ? 1 : d < 0 ? -1 : 0;
      }
      *along = votes;
    }
    return axis;
  }

  void orient_fibres() {
    std::vector<const Fibre*> all;
    for (const auto& l : layers_)
      for (const auto& f : l.fibres) all.push_back(&f);
    int votes = 0;
    Vector region = chord_axis(all, &votes);
    if (votes < 0) region = -region;
    for (auto& l : layers_) {
      std::vector<const Fibre*> mine;
      for (const auto& f : l.fibres) mine.push_back(&f);
      Vector axis = chord_axis(mine);
      if (glm::dot(axis, region) < 0) axis = -axis;
      for (auto& f : l.fibres)
        if (glm::dot(f.points.back() - f.points.front(), axis) < 0) {
          std::reverse(f.points.begin(), f.points.end());
          f.reversed = true;
        }
    }
  }

  void build_curve(Fibre& f) const {
    const int p = f.points.size() == 2
                      ? 1
                      : std::min<int>(options_.degree, static_cast<int>(f.points.size()) - 1);
    const std::vector<double> s =
        detail::curve_parameters(f.points, false, Parameterization::ChordLength);
    f.curve = ArclengthCurve(interpolate_curve(f.points, p, false));
    f.point_fractions.resize(s.size());
    for (std::size_t k = 0; k < s.size(); ++k)
      f.point_fractions[k] = f.curve.arclength_at(s[k]) / f.curve.length();
    f.point_fractions.front() = 0.0, f.point_fractions.back() = 1.0;
  }

  // Side to side the same way in every layer.
  void order_layers() {
    Vector previous(0.0);
    for (auto& l : layers_) {
      if (l.fibres.size() < 2) continue;
      const Vector across =
          l.fibres.back().curve.at_fraction(0.5) - l.fibres.front().curve.at_fraction(0.5);
      if (glm::dot(across, previous) < 0) {
        std::reverse(l.fibres.begin(), l.fibres.end());
        l.order_reversed = true;
        previous = -across;
      } else {
        previous = across;
      }
    }
  }

  // Offsets between adjacent layers: orientation (v flip) and crossing.
  void check_layers() {
    struct Sample {
      int layer;
      double v, w, d;
    };
    std::vector<Sample> samples;
    const int L = layer_count();
    constexpr int kW = 17;
    for (int i = 0; i + 1 < L; ++i) {
      const int F = std::max(fibre_count(i), fibre_count(i + 1));
      const int nv = 4 * std::max(F - 1, 1) + 1;
      const auto mid = [&](double v, double w) {
        return 0.5 * (layer_point(i, v, w) + layer_point(i + 1, v, w));
      };
      for (int b = 0; b < kW; ++b)
        for (int a = 0; a < nv; ++a) {
          const double v = static_cast<double>(a) / (nv - 1), w = static_cast<double>(b) / (kW - 1);
          const double h = 1e-4;
          const double v0 = std::max(v - h, 0.0), v1 = std::min(v + h, 1.0);
          const double w0 = std::max(w - h, 0.0), w1 = std::min(w + h, 1.0);
          const Vector xv = (mid(v1, w) - mid(v0, w)) / (v1 - v0);
          const Vector xw = (mid(v, w1) - mid(v, w0)) / (w1 - w0);
          const Vector n = glm::cross(xv, xw);
          const double len = glm::length(n);
          if (!(len > 0)) continue;
          samples.push_back(
              {i + 1, v, w, glm::dot(layer_point(i + 1, v, w) - layer_point(i, v, w), n / len)});
        }
    }
    double sum = 0;
    for (const auto& s : samples) sum += s.d;
    if (sum < 0) {
      // Left-handed: run v the other way in every layer (the offsets change sign with the normal).
      v_flipped_ = true;
      for (auto& l : layers_) std::reverse(l.fibres.begin(), l.fibres.end());
      for (auto& s : samples) s.d = -s.d, s.v = 1 - s.v;
      sum = -sum;
    }
    spacing_ = samples.empty() ? 0.0 : sum / static_cast<double>(samples.size());
    const double tol = options_.crossing_tolerance * spacing_;
    for (const auto& s : samples) {
      if (!(s.d < -tol) || (crossing_ && s.d >= crossing_->offset)) continue;
      LayerCrossing c;
      c.layer = s.layer, c.v = s.v, c.w = s.w, c.offset = s.d, c.tolerance = tol,
      c.spacing = spacing_;
      const int F = fibre_count(s.layer);
      c.fibre = layers_[s.layer].fibres[std::lround(s.v * (F - 1))].input_index;
      crossing_ = c;
    }
  }

  FibreCvsfOptions options_;
  std::vector<Layer> layers_;
  bool v_flipped_ = false;
  double spacing_ = 0;
  std::optional<LayerCrossing> crossing_;
};

}  // namespace bsolid
