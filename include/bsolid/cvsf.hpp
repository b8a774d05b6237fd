#pragma once
// The continuous volume sampling function (CVSF, Sect. 3.1): a map from [0,1]^3 to space built from
// a muscle's raw data, which the fit samples to get as many spatial points as the solid has control
// points. Each data source (contours, fibres, profiles) provides one.
#include <bsolid/types.hpp>

#include <concepts>
#include <vector>

namespace bsolid {

/// A CVSF: `f(u, v, w)` returns the spatial point for parameters in [0,1]^3 (u radial or across
/// layers, v around or across fibres, w along the muscle), and `f.closed()` says which directions
/// wrap around (a closed direction has f(.., 0, ..) == f(.., 1, ..)).
template <class F>
concept Cvsf = requires(const F& f, double u, double v, double w) {
  { f(u, v, w) } -> std::convertible_to<Point>;
  { f.closed() } -> std::convertible_to<Axes3>;
};

/// A CVSF that can also sample a tensor grid at once (u fastest), e.g. to build each profile curve
/// once per v instead of once per point. fit_solid uses it when present.
template <class F>
concept GridCvsf = Cvsf<F> && requires(const F& f, const std::vector<double>& t) {
  { f.sample_grid(t, t, t) } -> std::convertible_to<std::vector<Point>>;
};

/// Samples f on the grid us x vs x ws, u fastest: through sample_grid when f has it.
template <Cvsf F>
std::vector<Point> sample_cvsf(const F& f, const std::vector<double>& us,
                               const std::vector<double>& vs, const std::vector<double>& ws) {
  if constexpr (GridCvsf<F>) {
    return f.sample_grid(us, vs, ws);
  } else {
    std::vector<Point> out;
    out.reserve(us.size() * vs.size() * ws.size());
    for (double w : ws)
      for (double v : vs)
        for (double u : us) out.push_back(f(u, v, w));
    return out;
  }
}

}  // namespace bsolid
