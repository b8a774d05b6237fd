#pragma once
// Implemented in src/io/untangle.cpp.
//
// Untangling: the last stage of a fit whose fold certificate finds a fold. Control points move as
// little as possible so that det J is positive (of the solid's orientation) everywhere off a
// collapsed face, and the certificate proves it. Anchors: high-order mesh untangling (Toulorge,
// Geuzaine, Remacle, Lambrechts, J. Comput. Phys. 2013) and B-spline volume parameterisation by
// optimisation (Xu, Mourrain, Duvigneau, Galligo 2013).
//
// The solve (Ceres, in src/io/untangle.cpp): least squares of the control points' displacements
// (scaled by the model's size) plus a penalty max(0, tau_k - s det J(x_k)) / tau_k at sample points
// x_k in and around the folded knot-span boxes, tau_k a small fraction of the mean |det J| of the
// sample's box (smaller towards a collapsed face). Each round adds samples where the certificate
// still finds a fold; a round that leaves the folds worse is undone (the next starts from the
// least folded state, with the new places watched), until the certificate proves none, two rounds
// in a row fail, or the rounds or the work run out. Points of a collapsed face move together, so
// the face stays collapsed; a closed direction's wrapped copies move with their originals.
#include <bsolid/fold_certificate.hpp>
#include <bsolid/solid.hpp>

namespace bsolid::io {

struct UntangleOptions {
  /// det J is pushed to at least this fraction of the mean |det J| at the samples.
  double target_fraction = 0.05;
  /// Rounds of (solve, certify) before giving up.
  int rounds = 8;
  /// The work of all rounds together, in the 3 x 3 block products of Ceres' normal equations J^T J
  /// (each Levenberg-Marquardt iteration, each sample in the problem: the square of the number of
  /// control point groups its det J depends on), the solve's dominant cost: bounded on any input,
  /// and the same on every machine (a clock would make fits differ from run to run). Counted in
  /// samples, a degree-2 label's sample (about 640 products) was charged as a profile's (about
  /// 240), and a large label that still folds ran 20-28 s before it was refused. The default is
  /// about 10 s on the 2-core reference machine when untangling fails on such a label
  /// (TotalSegmentator's vertebrae); the successful untanglings of the shared real cases, the
  /// synthetic hard shapes, 80 picked profiles (bench/profile_picks.py) and the test suite use at
  /// most 4.6e8.
  double work = 7e8;
  /// Samples per direction in each folded knot-span box (and its neighbours).
  int samples = 5;
  /// The two ends of a collapsed axis u = 0 stay where they are: a profile solid's attachment
  /// points (its axial curve's ends, an OpenSim path's first and last points).
  bool keep_axis_ends = false;
};

struct UntangleResult {
  BSplineSolid solid;  ///< the untangled solid (the input when nothing was folded)
  FoldCertificate before, after;
  bool changed = false;  ///< any control point moved
  int rounds = 0;
  /// Movement of the boundary (every open face off a collapsed one, sampled densely at the same
  /// material coordinates before and after), model units.
  double boundary_max = 0, boundary_rms = 0;
  double control_max = 0;  ///< largest control point displacement, model units
};

/// Untangles `solid` (see the file comment). `before` may pass the certificate already computed.
UntangleResult untangle(const BSplineSolid& solid, const UntangleOptions& options = {},
                        const FoldCertificate* before = nullptr);

}  // namespace bsolid::io
