#pragma once
// Implemented in src/io/simulation.cpp.
//
// bssim's files (docs/formats/simulation.md): the simulation input (activation schedule, duration,
// time step, ends, material constants), and the outputs: a .pvd time series of .vtu frames with
// point data Activation, FibreStretch and FibreForce, and a CSV of time, activation, length, force
// and volume.
#include <bsolid/contraction.hpp>
#include <bsolid/io/named_solid.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace bsolid::io {

struct SimulationInput {
  ContractionSetup setup;     ///< excitation: the piecewise-linear schedule below
  double duration = 0.2;      ///< s
  double dt = 1e-3;           ///< s
  double frame_every = 0.01;  ///< s between .vtu frames
  std::vector<std::pair<double, double>> schedule;  ///< (t, excitation), piecewise linear
  std::string file;
  /// The "region" box in material coordinates ([lo, hi] for u, v, w), if any: apply it with
  /// apply_region once the solid is known.
  std::optional<std::array<std::array<double, 2>, 3>> region;

  /// Time steps of the run.
  long steps() const { return std::lround(duration / dt); }
  /// Steps between two frames.
  long steps_per_frame() const { return std::max(1L, std::lround(frame_every / dt)); }
  /// Frames written: at step 0, every steps_per_frame() steps, and at the last step.
  std::size_t frames() const {
    const long n = steps(), every = steps_per_frame();
    return 1 + static_cast<std::size_t>(n / every) + (n % every != 0 ? 1 : 0);
  }
};

/// Sets setup.pattern to box_field(solid, region) when the input has a region.
inline void apply_region(SimulationInput& in, const BSplineSolid& solid) {
  if (!in.region) return;
  const auto& r = *in.region;
  in.setup.pattern = box_field(solid, MaterialCoords(r[0][0], r[1][0], r[2][0]),
                               MaterialCoords(r[0][1], r[1][1], r[2][1]));
}

/// Reads a simulation file; `units` are the solid's (mm, cm, m), which set setup.unit. Throws
/// DataError naming the file and JSON path, also for more steps than bssim runs or more frames
/// than kFrameLimit.
SimulationInput read_simulation(const std::filesystem::path& path, const std::string& units);

/// One row of the CSV.
struct SimulationSample {
  double time, activation, length, tendon_force, fibre_force, volume;
};

/// Runs the simulation and writes it at once, so that only the current state is held in memory:
/// frame(k), called for k = 0 .. count - 1 in order, brings the simulation to frame k and returns
/// its state; `samples` (filled as it runs) is read after the last frame. Writes the .pvd, its
/// frames beside it (STEM_NNNN.vtu), and the CSV, all or none: if frame(k) throws (a diverged run),
/// nothing is written. `certificate`, when given, returns frame k's fold certificate (called
/// after frame(k)): a caller that certifies every frame (bssim reports them) passes it on to the
/// frame's FoldSign instead of having the writer certify the frame again.
void write_simulation(
    const std::filesystem::path& pvd, const std::filesystem::path& csv, std::size_t count,
    const std::function<const Contraction&(std::size_t k)>& frame,
    const std::vector<SimulationSample>& samples, const std::string& units, const std::string& name,
    const std::function<std::shared_ptr<const FoldCertificate>(std::size_t k)>& certificate = {});

/// The run's cost checked before it starts, once the solid is known: throws DataError(sim file)
/// when the frames times the points of each frame's mesh pass kFramePointLimit.
void check_simulation_cost(const SimulationInput& in, const BSplineSolid& solid);

/// The frame file names write_simulation uses for `count` frames.
std::vector<std::filesystem::path> frame_paths(const std::filesystem::path& pvd, std::size_t count);

}  // namespace bsolid::io
