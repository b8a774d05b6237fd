#pragma once
// Private: branching muscles (issue 17). A label volume's or a mesh's sections are pieces, slice
// by slice; pieces of neighbouring slices that overlap are linked. A branch is a run of pieces, one
// per slice, each linked only to the next and that one only to it; where two merge into one, or
// one splits, one branch ends and the others begin, and each branch becomes a solid. Shared by
// inputs/label_mask.cpp (a label's branches), inputs/volume.cpp and inputs/mesh.cpp.
#include <bsolid/io/fit_input.hpp>
#include <bsolid/solid.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace bsolid::io::detail {

// A branch of fewer than this many slices, or under this fraction of the whole (voxels, or the
// mesh's volume), is a stray piece rather than a head of the muscle: it is left out with a
// WARNING, as the largest-piece rule did.
inline constexpr int kBranchMinSlices = 3;
inline constexpr double kBranchMinFraction = 0.03;

struct PieceGraph {
  struct Piece {
    int slice = 0;                  // slice (image index, or plane number) along the axis
    double size = 0;                // voxels, or area x spacing
    std::vector<int> below, above;  // linked pieces of the neighbouring slices
    bool kept = true;
  };
  std::vector<Piece> pieces;               // in slice order
  std::vector<std::vector<int>> branches;  // piece indices, slice ascending

  std::vector<int> kept_of(const std::vector<int>& ids) const {
    std::vector<int> out;
    for (int i : ids)
      if (pieces[i].kept) out.push_back(i);
    return out;
  }
  void link(int below, int above) {
    auto& up = pieces[below].above;
    if (std::find(up.begin(), up.end(), above) != up.end()) return;
    up.push_back(above);
    pieces[above].below.push_back(below);
  }

  // The branches of the kept pieces.
  void link_branches() {
    branches.clear();
    std::vector<int> branch_of(pieces.size(), -1);
    for (std::size_t n = 0; n < pieces.size(); ++n) {
      if (!pieces[n].kept) continue;
      const auto below = kept_of(pieces[n].below);
      if (below.size() == 1 && kept_of(pieces[below[0]].above).size() == 1) {
        branch_of[n] = branch_of[below[0]];
        branches[branch_of[n]].push_back(static_cast<int>(n));
        continue;
      }
      branch_of[n] = static_cast<int>(branches.size());
      branches.push_back({static_cast<int>(n)});
    }
  }

  // Leaves stray pieces out (see kBranchMinSlices) until every branch but the largest is a real
  // one, then links the branches of what is left; `whole` is the total size, and a branch's
  // pieces must also average `least_piece` (a label's: 9 pixels, a 3 x 3 section; a few pixels
  // carry no outline worth a solid). A stray branch at a
  // loose end (nothing below or nothing above it) goes first, all such at once; a short one that
  // joins others at both ends may be what connects them (a slice where a stray piece split the
  // run), so only the smallest of those goes in a round, and the run is linked again.
  void prune(double whole, double least_piece = 0) {
    const double least = kBranchMinFraction * whole;
    for (;;) {
      link_branches();
      if (branches.size() <= 1) return;
      std::vector<double> size(branches.size(), 0);
      for (std::size_t k = 0; k < branches.size(); ++k)
        for (int n : branches[k]) size[k] += pieces[n].size;
      const std::size_t largest =
          static_cast<std::size_t>(std::max_element(size.begin(), size.end()) - size.begin());
      std::vector<std::size_t> loose;
      std::size_t smallest_joined = branches.size();
      for (std::size_t k = 0; k < branches.size(); ++k) {
        if (k == largest) continue;
        const double n = static_cast<double>(branches[k].size());
        if (n >= kBranchMinSlices && size[k] >= least && size[k] >= least_piece * n) continue;
        const auto [from, into] = neighbours(k);
        if (from.empty() || into.empty())
          loose.push_back(k);
        else if (smallest_joined == branches.size() || size[k] < size[smallest_joined])
          smallest_joined = k;
      }
      if (loose.empty() && smallest_joined < branches.size()) loose.push_back(smallest_joined);
      if (loose.empty()) return;
      for (std::size_t k : loose)
        for (int n : branches[k]) pieces[n].kept = false;
    }
  }

  // The branches that branch k comes from (below its first piece) and goes into (above its last).
  std::pair<std::vector<int>, std::vector<int>> neighbours(std::size_t k) const {
    std::vector<int> branch_of(pieces.size(), -1);
    for (std::size_t b = 0; b < branches.size(); ++b)
      for (int n : branches[b]) branch_of[n] = static_cast<int>(b);
    std::vector<int> from, into;
    for (int d : kept_of(pieces[branches[k].front()].below))
      if (std::find(from.begin(), from.end(), branch_of[d]) == from.end())
        from.push_back(branch_of[d]);
    for (int u : kept_of(pieces[branches[k].back()].above))
      if (std::find(into.begin(), into.end(), branch_of[u]) == into.end())
        into.push_back(branch_of[u]);
    return {from, into};
  }

  // "branch 1 slices 3 to 18, into branches 2 and 3; ..." with `unit` ("slices", "planes").
  std::string layout(const std::string& unit) const {
    const auto names = [](const std::vector<int>& ks) {
      std::string s;
      for (std::size_t i = 0; i < ks.size(); ++i)
        s += (i == 0 ? "" : i + 1 == ks.size() ? " and " : ", ") + std::to_string(ks[i] + 1);
      return (ks.size() > 1 ? "branches " : "branch ") + s;
    };
    std::string text;
    for (std::size_t k = 0; k < branches.size(); ++k) {
      const auto [from, into] = neighbours(k);
      text += (k ? "; " : "") + std::string("branch ") + std::to_string(k + 1) + " " + unit + " " +
              std::to_string(pieces[branches[k].front()].slice) + " to " +
              std::to_string(pieces[branches[k].back()].slice) +
              (from.empty() ? "" : ", from " + names(from)) +
              (into.empty() ? "" : ", into " + names(into));
    }
    return text;
  }
};

// Moves the end layer of control points at w = `end` (0 or 1) of `solid` onto the plane through
// `at` with unit normal `n`; returns the largest move. With clamped w knots the end face is that
// layer's surface, so it then lies in the plane exactly (to rounding). Nothing for unclamped w.
inline std::optional<double> snap_end_face(BSplineSolid& solid, int end, const Point& at,
                                           const Vector& n) {
  const KnotVector& kw = solid.knots(2);
  const int p = kw.degree;
  const auto& t = kw.knots;
  const bool clamped = end == 0 ? t[0] == t[p] : t[t.size() - 1] == t[t.size() - 1 - p];
  if (solid.closed(2) || !clamped) return std::nullopt;
  const int k = end == 0 ? 0 : solid.stored_count(2) - 1;
  double most = 0;
  for (int j = 0; j < solid.distinct(1); ++j)
    for (int i = 0; i < solid.distinct(0); ++i) {
      const Point q = solid.control_point(i, j, k);
      const double d = glm::dot(q - at, n);
      most = std::max(most, std::abs(d));
      solid.set_control_point(i, j, k, q - d * n);
    }
  return most;
}

// Where a branch meets others: the end of `solid` nearer the plane through `at` (unit normal `n`)
// is snapped onto it. Returns that end (0: w = 0, 1: w = 1) and the largest move (none when that
// end is not a clamped layer). The nearer end, rather than an assumed direction of the stack.
struct JunctionSnap {
  int end = 0;
  std::optional<double> moved;
};
inline JunctionSnap snap_junction(BSplineSolid& solid, const Point& at, const Vector& n) {
  const auto distance = [&](int k) {
    double d = 0;
    for (int j = 0; j < solid.distinct(1); ++j)
      for (int i = 0; i < solid.distinct(0); ++i)
        d += std::abs(glm::dot(solid.control_point(i, j, k) - at, n));
    return d;
  };
  const int end = distance(0) <= distance(solid.stored_count(2) - 1) ? 0 : 1;
  return {end, snap_end_face(solid, end, at, n)};
}

// A branch's figures into the union's report: the largest distances over the branches, the
// first branch's description of them, and whether the field of view cuts any.
inline void merge_branch_report(FitReport& all, const FitReport& branch, bool first) {
  const auto worse = [](std::optional<double>& to, const std::optional<double>& x) {
    if (x && (!to || *x > *to)) to = x;
  };
  worse(all.surface_hausdorff, branch.surface_hausdorff);
  worse(all.surface_rms, branch.surface_rms);
  worse(all.data_distance_max, branch.data_distance_max);
  worse(all.data_distance_rms, branch.data_distance_rms);
  if (first) all.data_distance_what = branch.data_distance_what;
  all.cut_by_field_of_view = all.cut_by_field_of_view || branch.cut_by_field_of_view;
  // The union of the branches' faces, kept in their i = 0, i = max, ... order.
  for (const auto& face : branch.cut_faces)
    if (std::find(all.cut_faces.begin(), all.cut_faces.end(), face) == all.cut_faces.end())
      all.cut_faces.push_back(face);
  std::sort(all.cut_faces.begin(), all.cut_faces.end(),
            [](const std::string& a, const std::string& b) {
              // "i=0" before "i=N", axis by axis: the axis letter, then 0 before any other index.
              if (a[0] != b[0]) return a[0] < b[0];
              return a.substr(2) == "0" && b.substr(2) != "0";
            });
}

}  // namespace bsolid::io::detail
