// Label volumes: each label fitted by the contour pipeline (inputs/contours.cpp) on its slices.
// The file is read in inputs/label_image.cpp, the label's largest piece and its branches found in
// inputs/label_mask.cpp, the slicing axis chosen in inputs/slicing_axis.cpp and the contour of each
// slice made in inputs/slice_contours.cpp; here the stack is fitted, the notes written and the
// fidelity measured against the label's own surface. Coordinates are physical: index (i, j, k)
// sits at origin + A (i, j, k), A's columns the axes' directions times their spacing.
#include "io/inputs/branches.hpp"
#include "io/inputs/fit_block.hpp"
#include "io/inputs/label_image.hpp"
#include "io/inputs/label_mask.hpp"
#include "io/inputs/slice_contours.hpp"
#include "io/inputs/slicing_axis.hpp"
#include "io/inputs/surface_fidelity.hpp"
#include "io/plugins.hpp"

#include <bsolid/detail/parallel.hpp>
#include <bsolid/io/fit_labels.hpp>

#include <vtkCellArray.h>
#include <vtkDiscreteMarchingCubes.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <utility>

namespace bsolid::io::detail {

namespace {

void check_settings(const FitOptions& options, const std::string& file) {
  for (const auto& [key, value] : options.settings)
    if (key != "smoothing")
      throw DataError(file, "",
                      "unknown setting \"" + key + "\" for a label volume (known: smoothing)");
}

// A label to fit: its image, the axis it is sliced along, and what choosing its piece said.
struct LabelToFit {
  const LabelImage& im;
  const std::filesystem::path& path;
  long long label = 0;
  SlicingAxis axis;
  std::string pieces_warning;  // the label is in several pieces, or empty
};

// One mask of a label: its largest piece, or one branch of it ("branch 2"), in [lo, hi], `kept`
// voxels.
struct MaskToFit {
  std::string branch;
  std::vector<unsigned char> mask;
  std::array<int, 3> lo{}, hi{};
  std::size_t kept = 0;
};

// The contours of a mask's slices, the tips and dropouts left out.
struct MaskSlices {
  SliceContours contours;
  Tips tips;
  std::vector<int> dropouts;
};

// Stage 1: a contour per slice; the tip rule clears the end slices it leaves out from the mask
// and its [lo, hi]. A dropout's voxels stay in the reference volume.
MaskSlices slice_mask(const LabelImage& im, MaskToFit& m, int axis) {
  const auto& dims = im.dims;
  const auto [b, c] = slice_axes(axis);
  MaskSlices s;
  s.contours = slice_contours(m.mask, dims, axis, m.lo[axis], m.hi[axis],
                              glm::length(glm::cross(im.A[b], im.A[c])));
  auto& slices = s.contours.slices;
  s.tips = drop_tips(slices, im.A[b], im.A[c], glm::length(im.A[axis]));
  for (int tip : s.tips.slices)
    for (int y = 0; y < dims[c]; ++y)
      for (int x = 0; x < dims[b]; ++x) {
        int ijk[3];
        ijk[axis] = tip, ijk[b] = x, ijk[c] = y;
        m.mask[mask_index(dims, ijk[0], ijk[1], ijk[2])] = 0;
      }
  if (s.tips.at_end[0]) m.lo[axis] = slices.front().slice;
  if (s.tips.at_end[1]) m.hi[axis] = slices.back().slice;
  s.dropouts = drop_dropouts(slices);
  return s;
}

// Stage 2: the slices' contours in physical coordinates, the end slabs, and the contour pipeline.
// `slice_of` receives each contour's slice (the end slabs' copies repeat their slices).
FitResult fit_slices(const LabelToFit& l, const MaskToFit& m, const MaskSlices& s,
                     std::vector<int>& slice_of, const FitOptions& options) {
  const LabelImage& im = l.im;
  const std::string file = l.path.string();
  const int axis = l.axis.axis;
  const auto [b, c] = slice_axes(axis);
  const std::string what =
      "label " + std::to_string(l.label) + (m.branch.empty() ? "" : " " + m.branch);
  const std::string ax = kAxisName[axis];
  ContourStack stack;
  stack.file = file;
  slice_of.clear();
  for (const SliceContour& sc : s.contours.slices) {
    std::vector<Point> pts;
    pts.reserve(sc.outline.size());
    for (const auto& p : sc.outline) {
      double ijk[3];
      ijk[axis] = sc.slice, ijk[b] = p[0], ijk[c] = p[1];
      pts.push_back(im.physical(ijk[0], ijk[1], ijk[2]));
    }
    stack.contours.push_back(std::move(pts));
    slice_of.push_back(sc.slice);
  }
  // The voxels of the end slices fill their slabs: the solid runs on to the slabs' outer faces,
  // half a slice beyond the end contours, by a copy of each end contour there. Then its volume
  // and the voxel count measure the same thing, also where the field of view cuts the muscle.
  {
    const Vector half = 0.5 * im.A[axis];
    std::vector<Point> first = stack.contours.front(), last = stack.contours.back();
    for (Point& x : first) x -= half;
    for (Point& x : last) x += half;
    stack.contours.insert(stack.contours.begin(), std::move(first));
    stack.contours.push_back(std::move(last));
    slice_of.insert(slice_of.begin(), slice_of.front());
    slice_of.push_back(slice_of.back());
  }
  const double pixel = std::sqrt(glm::length(glm::cross(im.A[b], im.A[c])));
  stack.outline_scale = pixel;
  stack.outline_what = "the in-plane pixel";
  stack.tolerance = 0.5 * pixel;
  stack.tolerance_what = "half the in-plane pixel";
  stack.fail_contour = [&](int i, const std::string& why) {
    throw DataError(file, "", "slice " + ax + " = " + std::to_string(slice_of[i]) + ": " + why);
  };
  stack.fail_stack = [&](const std::string& why) { throw DataError(file, "", what + ": " + why); };
  FitBlock block;
  stack.shape = choose_shape(block, options, kAxialDefaultDegrees, file);
  stack.smoothing = contour_smoothing(options, file);
  return fit_contour_stack(stack, options);
}

// "moved each outline ... 0.412 pixels out on average (0.250 to 0.500)", or nothing.
std::optional<std::string> offsets_note(const std::vector<SliceContour>& slices) {
  if (slices.empty()) return std::nullopt;
  std::vector<double> offsets;
  for (const SliceContour& sc : slices) offsets.push_back(sc.offset);
  const auto [lo_d, hi_d] = std::minmax_element(offsets.begin(), offsets.end());
  double mean = 0;
  for (double d : offsets) mean += d;
  mean /= static_cast<double>(offsets.size());
  return "moved each outline along its normals so that it encloses the pixel centres of "
         "its slice (marching squares cuts the corners): " +
         fixed(mean, 3) + " pixels out on average (" + fixed(*lo_d, 3) + " to " + fixed(*hi_d, 3) +
         ")";
}

// Stage 3: what was read and every piece left out, before the pipeline's own notes; the report's
// type, frame, name, source volume and faces cut by the field of view.
void mask_notes(const LabelToFit& l, const MaskToFit& m, const MaskSlices& s,
                const std::vector<int>& slice_of, FitResult& r) {
  const LabelImage& im = l.im;
  const auto& dims = im.dims;
  const int axis = l.axis.axis;
  const std::string size =
      std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " + std::to_string(dims[2]);
  const std::string what =
      "label " + std::to_string(l.label) + (m.branch.empty() ? "" : " " + m.branch);
  const std::string ax = kAxisName[axis];
  const std::size_t voxels = m.kept - s.tips.voxels;
  const SliceContours& sc = s.contours;
  const double voxel_volume = std::abs(glm::determinant(im.A));
  auto& notes = r.report.notes;
  std::vector<std::string> ours;
  ours.push_back(what + ": " + std::to_string(voxels) + " of " + size + " voxels of " +
                 fixed(glm::length(im.A[0]), 3) + " x " + fixed(glm::length(im.A[1]), 3) + " x " +
                 fixed(glm::length(im.A[2]), 3) + " mm; sliced along " + ax + " (" + l.axis.why +
                 "): " + std::to_string(slice_of.size() - 2) + " contours, slices " +
                 std::to_string(slice_of.front()) + " to " + std::to_string(slice_of.back()) +
                 " (marching squares at 0.5)");
  if (!l.axis.warning.empty()) ours.push_back(l.axis.warning);
  if (!sc.pieces_dropped.empty() || !sc.holes_dropped.empty())
    ours.push_back(
        "WARNING: kept the largest piece of each slice; left out " +
        std::string(sc.pieces_dropped.empty()
                        ? ""
                        : "other pieces on slices " + join_numbers(sc.pieces_dropped)) +
        (!sc.pieces_dropped.empty() && !sc.holes_dropped.empty() ? " and " : "") +
        (sc.holes_dropped.empty() ? "" : "holes on slices " + join_numbers(sc.holes_dropped)) +
        " (" + fixed(sc.dropped_area, 1) + " mm^2 in all)");
  if (auto note = offsets_note(sc.slices)) ours.push_back(std::move(*note));
  ours.push_back("the solid runs half a slice (" + fixed(0.5 * glm::length(im.A[axis]), 3) +
                 " mm) beyond the end contours, to the outer faces of the end slices, as the "
                 "voxels do");
  // A label on a face of the image (any of the six, not only the slicing axis's ends) runs on
  // beyond it: the field of view cut it there.
  const FaceVoxels on_face = face_voxels(m.mask, dims, m.lo, m.hi);
  for (int a = 0; a < 3; ++a)
    for (int end = 0; end < 2; ++end) {
      if (on_face[a][end] == 0) continue;
      r.report.cut_by_field_of_view = true;
      r.report.cut_faces.push_back(face_name(a, end, dims, "="));
      ours.push_back("WARNING: label " + std::to_string(l.label) + " touches the image's face " +
                     face_name(a, end, dims) + " (" + std::to_string(on_face[a][end]) +
                     " voxels on it): the field of view cuts the muscle there; the solid and the "
                     "reference volume are the part in view");
    }
  const auto& tips = s.tips.slices;
  if (!tips.empty())
    ours.push_back("WARNING: left out the tip on slice" +
                   std::string(tips.size() > 1 ? "s " : " ") + join_numbers(tips) + " (" +
                   std::to_string(s.tips.voxels) +
                   " voxels): under a quarter of the next slice's section and off or far to its "
                   "side, it would bend the solid's end sideways and fold it; the reference volume "
                   "is the rest");
  if (!l.pieces_warning.empty()) ours.push_back(l.pieces_warning);
  const auto& dropouts = s.dropouts;
  if (!dropouts.empty())
    ours.push_back("WARNING: left out the contour" + std::string(dropouts.size() > 1 ? "s" : "") +
                   " of slice" + (dropouts.size() > 1 ? "s " : " ") + join_numbers(dropouts) +
                   ": under a tenth of both neighbouring slices' sections (a dropout of the "
                   "segmentation, or a waist thinner than the slices resolve); the solid bridges "
                   "it as it bridges a slice with no voxel, and its voxels stay in the reference "
                   "volume");
  if (!sc.gaps.empty())
    ours.push_back("WARNING: slices " + join_numbers(sc.gaps) + " have no voxel of label " +
                   std::to_string(l.label) + " between slices that have; the solid bridges them");
  if (m.branch.empty()) ours.insert(ours.begin(), im.notes.begin(), im.notes.end());
  notes.insert(notes.begin(), ours.begin(), ours.end());
  r.report.type = "label volume";
  r.report.frame = im.frame;
  r.report.name = l.path.filename().string() + " label " + std::to_string(l.label);
  r.report.source_volume = static_cast<double>(voxels) * voxel_volume;
  r.report.source_volume_what =
      std::to_string(voxels) + " voxels x " + fixed(voxel_volume, 4) + " mm^3";
}

// Stage 4: fidelity against the label's surface (marching cubes on the padded mask).
void mask_fidelity(const LabelImage& im, const MaskToFit& m, FitResult& r) {
  const auto& dims = im.dims;
  const auto& lo = m.lo;
  const auto& hi = m.hi;
  // Only the label's bounding box, padded by one unlabelled voxel so that the surface closes.
  std::array<int, 3> box{};
  for (int a = 0; a < 3; ++a) box[a] = hi[a] - lo[a] + 3;
  vtkNew<vtkImageData> padded;
  padded->SetDimensions(box[0], box[1], box[2]);
  padded->SetOrigin(lo[0] - 1, lo[1] - 1, lo[2] - 1);  // in index units: points map as voxels do
  padded->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* pv = static_cast<unsigned char*>(padded->GetScalarPointer());
  std::fill(pv, pv + static_cast<std::size_t>(box[0]) * box[1] * box[2], 0);
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i)
        pv[(static_cast<std::size_t>(k - lo[2] + 1) * box[1] + j - lo[1] + 1) * box[0] + i - lo[0] +
           1] = m.mask[mask_index(dims, i, j, k)];
  vtkNew<vtkDiscreteMarchingCubes> mc;
  mc->SetInputData(padded);
  mc->SetValue(0, 1);
  mc->ComputeNormalsOff();
  mc->ComputeGradientsOff();
  mc->ComputeScalarsOff();
  mc->Update();
  vtkPolyData* surf = mc->GetOutput();
  std::vector<Point> verts(static_cast<std::size_t>(surf->GetNumberOfPoints()));
  for (vtkIdType n = 0; n < surf->GetNumberOfPoints(); ++n) {
    double p[3];
    surf->GetPoint(n, p);
    verts[n] = im.physical(p[0], p[1], p[2]);
  }
  std::vector<std::array<int, 3>> tris;
  vtkNew<vtkIdList> ids;
  vtkCellArray* polys = surf->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(ids);)
    if (ids->GetNumberOfIds() == 3)
      tris.push_back({static_cast<int>(ids->GetId(0)), static_cast<int>(ids->GetId(1)),
                      static_cast<int>(ids->GetId(2))});
  surface_fidelity(r.solid, verts, tris, r.report);
  r.report.surface_what = "the label's surface (discrete marching cubes)";
}

// The contour pipeline on one mask (a label, or one branch of it): a contour per slice along the
// label's axis, the stack fitted, the notes, and the fidelity against the mask's own surface. The
// tip rule may clear end slices of `m`.
FitResult fit_mask(const LabelToFit& l, MaskToFit& m, const FitOptions& options) {
  const MaskSlices s = slice_mask(l.im, m, l.axis.axis);
  std::vector<int> slice_of;
  FitResult r = fit_slices(l, m, s, slice_of, options);
  mask_notes(l, m, s, slice_of, r);
  mask_fidelity(l.im, m, r);
  return r;
}

// Branch k of `br` as a mask of its own.
MaskToFit branch_mask(const Branching& br, const std::array<int, 3>& dims, std::size_t k) {
  const int axis = br.axis;
  const auto [b, c] = slice_axes(axis);
  const int w = br.hi[b] - br.lo[b] + 1;
  MaskToFit m;
  m.branch = "branch " + std::to_string(k + 1);
  m.mask.assign(static_cast<std::size_t>(dims[0]) * dims[1] * dims[2], 0);
  m.lo = dims, m.hi = {-1, -1, -1};
  for (int n : br.branches[k]) {
    const auto& piece = br.pieces[n];
    const auto& at = br.piece_at[piece.slice - br.lo[axis]];
    for (std::size_t p = 0; p < at.size(); ++p) {
      if (at[p] != n) continue;
      int ijk[3];
      ijk[axis] = piece.slice, ijk[b] = br.lo[b] + static_cast<int>(p % w),
      ijk[c] = br.lo[c] + static_cast<int>(p / w);
      m.mask[mask_index(dims, ijk[0], ijk[1], ijk[2])] = 1;
      for (int a = 0; a < 3; ++a)
        m.lo[a] = std::min(m.lo[a], ijk[a]), m.hi[a] = std::max(m.hi[a], ijk[a]);
    }
    m.kept += static_cast<std::size_t>(piece.size);
  }
  return m;
}

// Where branch k meets other branches, its end face goes onto the slab boundary's plane, so that
// neighbours meet on one plane: the largest move into `snapped`, `unsnapped` when an end is not a
// clamped layer.
void snap_branch_ends(BSplineSolid& solid, const LabelImage& im, const Branching& br, std::size_t k,
                      double& snapped, bool& unsnapped) {
  const int axis = br.axis;
  const auto [b, c] = slice_axes(axis);
  const auto& run = br.branches[k];
  const auto [from, into] = br.neighbours(k);
  const Vector n = glm::normalize(glm::cross(im.A[b], im.A[c]));
  for (int end = 0; end < 2; ++end) {
    if ((end == 0 ? from : into).empty()) continue;
    double ijk[3] = {0, 0, 0};
    ijk[axis] = end == 0 ? br.pieces[run.front()].slice - 0.5 : br.pieces[run.back()].slice + 0.5;
    const auto moved = snap_junction(solid, im.physical(ijk[0], ijk[1], ijk[2]), n).moved;
    if (moved)
      snapped = std::max(snapped, *moved);
    else
      unsnapped = true;
  }
}

// The notes of a branched label before its branches' own: how it branches, the junctions, the
// pieces that form no branch, and the label's warnings.
std::vector<std::string> branching_notes(const LabelToFit& l, const Branching& br, double snapped,
                                         bool unsnapped) {
  std::vector<std::string> notes = l.im.notes;
  std::size_t dropped = 0;
  std::vector<int> dropped_slices;
  for (const auto& piece : br.pieces)
    if (!piece.kept) {
      dropped += static_cast<std::size_t>(piece.size);
      if (dropped_slices.empty() || dropped_slices.back() != piece.slice)
        dropped_slices.push_back(piece.slice);
    }
  notes.push_back(
      "label " + std::to_string(l.label) + " branches: its slices hold several pieces, " +
      "tracked from slice to slice by overlap into " + std::to_string(br.branches.size()) +
      " branches, each a solid (" + br.layout("slices") +
      "); where branches meet they share the slab boundary between their slices, so "
      "the solids' union counts every voxel once");
  notes.push_back(unsnapped
                      ? std::string("WARNING: an end face where branches meet is not a "
                                    "clamped layer; it lies near, not on, the slab boundary")
                      : "where branches meet, each one's end layer of control points was "
                        "moved onto the plane of the slab boundary (at most " +
                            fixed(snapped, 4) + " mm), so their end faces lie in that one plane");
  if (dropped)
    notes.push_back("WARNING: left out " + std::to_string(dropped) +
                    " voxels in pieces on slices " + join_numbers(dropped_slices) +
                    " that form no branch (fewer than " + std::to_string(kBranchMinSlices) +
                    " slices, under " + fixed(100 * kBranchMinFraction, 0) +
                    "% of the label's voxels, or under 9 pixels a slice); the reference volume is "
                    "the rest");
  if (!l.axis.warning.empty()) notes.push_back(l.axis.warning);
  if (!l.pieces_warning.empty()) notes.push_back(l.pieces_warning);
  return notes;
}

// A branched label: each branch fitted as a label of its own, the regions "branch 1", ...
FitResult fit_branches(const LabelToFit& l, const Branching& br, const FitOptions& options) {
  const LabelImage& im = l.im;
  // A branch's own notes leave the label's warnings to the label's.
  LabelToFit branch = l;
  branch.axis.warning.clear();
  branch.pieces_warning.clear();
  FitResult all;
  std::size_t total = 0;
  std::vector<std::string> branch_notes;
  double snapped = 0;
  bool unsnapped = false;
  for (std::size_t k = 0; k < br.branches.size(); ++k) {
    MaskToFit m = branch_mask(br, im.dims, k);
    FitResult r = fit_mask(branch, m, options);
    const std::string own = "label " + std::to_string(l.label) + " " + m.branch + ": ";
    for (const auto& note : r.report.notes)
      branch_notes.push_back(note.rfind(own, 0) == 0 ? note : m.branch + ": " + note);
    total += static_cast<std::size_t>(
        std::llround(*r.report.source_volume / std::abs(glm::determinant(im.A))));
    merge_branch_report(all.report, r.report, k == 0);
    all.untangle_policy = r.untangle_policy;  // each branch is a contour stack
    snap_branch_ends(r.solid, im, br, k, snapped, unsnapped);
    all.regions.push_back({m.branch, std::move(r.solid)});
  }
  std::vector<std::string> notes = branching_notes(l, br, snapped, unsnapped);
  notes.insert(notes.end(), branch_notes.begin(), branch_notes.end());
  const double voxel_volume = std::abs(glm::determinant(im.A));
  all.report.notes = std::move(notes);
  all.report.type = "label volume";
  all.report.frame = im.frame;
  all.report.name = l.path.filename().string() + " label " + std::to_string(l.label);
  all.report.source_volume = static_cast<double>(total) * voxel_volume;
  all.report.source_volume_what = std::to_string(total) + " voxels in " +
                                  std::to_string(br.branches.size()) + " branches x " +
                                  fixed(voxel_volume, 4) + " mm^3";
  if (all.report.data_distance_max) all.report.data_distance_what += " (largest over the branches)";
  all.report.surface_what =
      "each branch's own voxels' surface (discrete marching cubes; largest over the branches)";
  all.solid = all.regions.front().solid;
  return all;
}

// The label's mask in the image (only the label's bounding box is visited: with tens of labels at
// fine voxels, a pass over the whole image per label would cost more than the fits), with its
// extent.
MaskToFit label_mask(const LabelImage& im, long long label, const LabelStats& stats) {
  const auto& dims = im.dims;
  MaskToFit m;
  m.mask.resize(static_cast<std::size_t>(dims[0]) * dims[1] * dims[2]);
  m.lo = dims, m.hi = {-1, -1, -1};
  for (int k = stats.lo[2]; k <= stats.hi[2]; ++k)
    for (int j = stats.lo[1]; j <= stats.hi[1]; ++j)
      for (int i = stats.lo[0]; i <= stats.hi[0]; ++i) {
        if (static_cast<long long>(im.value(im.index(i, j, k))) != label) continue;
        m.mask[mask_index(dims, i, j, k)] = 1;
        const int ijk[3] = {i, j, k};
        for (int a = 0; a < 3; ++a)
          m.lo[a] = std::min(m.lo[a], ijk[a]), m.hi[a] = std::max(m.hi[a], ijk[a]);
      }
  return m;
}

FitResult fit_label(const LabelImage& im, const std::filesystem::path& path, long long label,
                    const LabelStats& stats, const FitOptions& options) {
  const std::string file = path.string();
  // ---- the mask, its extent, the slicing axis ----
  MaskToFit m = label_mask(im, label, stats);
  // Only the largest 26-connected piece becomes the solid: a stray fragment (TotalSegmentator's
  // label 88 ends in two voxels 17 mm to the side of the next slice's section) would bend the
  // whole solid sideways and fold it.
  const LargestPiece piece = keep_largest_piece(m.mask, im.dims, m.lo, m.hi);
  m.kept = piece.kept;
  if (options.slice_axis && (*options.slice_axis < 0 || *options.slice_axis > 2))
    throw DataError(file, "", options.option_name("slice_axis") + " must be i, j or k (0, 1 or 2)");
  for (int a = 0; a < 3; ++a)
    if (m.hi[a] == m.lo[a])
      throw DataError(file, "",
                      "label " + std::to_string(label) + " lies in a single slice along " +
                          kAxisName[a] + ": no solid to fit");
  LabelToFit l{im, path, label,
               slicing_axis(im.A, im.dims, m.mask, m.lo, m.hi, piece.kept, label, options), ""};
  if (piece.pieces > 1)
    l.pieces_warning = "WARNING: label " + std::to_string(label) + " is in " +
                       std::to_string(piece.pieces) + " pieces (26-connected); kept the largest (" +
                       std::to_string(piece.kept) + " voxels) and left out " +
                       std::to_string(stats.voxels - piece.kept) +
                       " voxels; the reference volume is the piece kept";
  if (!options.branches) return fit_mask(l, m, options);
  const Branching br = find_branches(m.mask, im.dims, m.lo, m.hi, l.axis.axis, piece.kept);
  if (br.branches.size() <= 1) return fit_mask(l, m, options);
  return fit_branches(l, br, options);
}

}  // namespace

FitResult fit_volume_input(const std::filesystem::path& path, const FitOptions& options) {
  const std::string file = path.string();
  check_settings(options, file);
  const LabelImage im = read_image(path);
  require_3d(im, file);
  const auto stats = label_stats(im, file);
  long long label = 0;
  if (options.label) {
    label = *options.label;
    if (label == 0)
      throw DataError(file, "", options.option_name("label") + " 0 is the background");
    if (!stats.count(label))
      throw DataError(file, "",
                      "label " + std::to_string(label) +
                          " is not in the volume (labels present: " + labels_present(stats) + ")");
  } else if (stats.size() == 1) {
    label = stats.begin()->first;
  } else {
    throw DataError(file, "",
                    "the volume holds several labels; choose one with " +
                        options.option_name("label") +
                        // Only a caller that offers several at once (bsfit --labels) says so.
                        (options.option_names.count("labels")
                             ? " (or fit them all with " + options.option_name("labels") + ")"
                             : std::string()) +
                        ": " + labels_present(stats));
  }
  return fit_label(im, path, label, stats.at(label), options);
}

namespace {

// The labels a selection chooses (every label present when it names none), each once, none 0.
std::vector<long long> chosen_labels(const LabelSelection& selection,
                                     const std::map<long long, LabelStats>& stats,
                                     const FitOptions& options, const std::string& file) {
  std::vector<long long> chosen = selection.labels;
  if (chosen.empty())
    for (const auto& [l, st] : stats) chosen.push_back(l);
  std::map<long long, std::size_t> seen;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    const long long l = chosen[i];
    if (l == 0)
      throw DataError(file, "", options.option_name("labels") + ": label 0 is the background");
    if (const auto it = seen.find(l); it != seen.end())
      throw DataError(file, "",
                      options.option_name("labels") + ": label " + std::to_string(l) +
                          " is chosen twice (entries " + std::to_string(it->second + 1) + " and " +
                          std::to_string(i + 1) + ")");
    seen[l] = i;
  }
  return chosen;
}

// Each chosen label's outcome before any fit: its name (the table's, else "label N"; a name two
// labels share gets the label number after it), colour and voxels, skipped when its name matches
// a --skip-labels pattern, refused when the volume does not hold it. Returns the outcomes to fit.
std::vector<std::size_t> label_outcomes(const std::vector<long long>& chosen,
                                        const LabelSelection& selection,
                                        const std::map<long long, LabelStats>& stats,
                                        std::vector<LabelOutcome>& outcomes) {
  std::map<std::string, int> uses;
  for (long long l : chosen) {
    const auto it = selection.table.find(l);
    ++uses[it != selection.table.end() ? it->second.name : "label " + std::to_string(l)];
  }
  outcomes.resize(chosen.size());
  std::vector<std::size_t> to_fit;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    LabelOutcome& o = outcomes[i];
    o.label = chosen[i];
    const auto it = selection.table.find(o.label);
    o.name = it != selection.table.end() ? it->second.name : "label " + std::to_string(o.label);
    if (it != selection.table.end()) o.color = it->second.color;
    if (uses[o.name] > 1) o.name += " (label " + std::to_string(o.label) + ")";
    const auto st = stats.find(o.label);
    o.voxels = st != stats.end() ? st->second.voxels : 0;
    const auto skip = std::find_if(selection.skip.begin(), selection.skip.end(),
                                   [&](const std::string& p) { return name_matches(o.name, p); });
    if (skip != selection.skip.end()) {
      o.status = LabelStatus::Skipped;
      o.why = "its name matches \"" + *skip + "\"";
    } else if (st == stats.end()) {
      o.status = LabelStatus::Refused;
      o.why = "not in the volume";
    } else {
      to_fit.push_back(i);
    }
  }
  return to_fit;
}

}  // namespace

LabelsFit fit_volume_labels(const std::filesystem::path& path, const LabelSelection& selection,
                            const FitOptions& options, const LabelProgress& progress) {
  const std::string file = path.string();
  assert(!options.label && "fit_labels takes the labels from the selection");
  check_settings(options, file);
  const LabelImage im = read_image(path);
  require_3d(im, file);
  const auto stats = label_stats(im, file);
  LabelsFit out;
  out.input = file;
  out.notes = im.notes;
  out.frame = im.frame;
  out.labels_present = stats.size();
  const std::vector<long long> chosen = chosen_labels(selection, stats, options, file);
  const std::vector<std::size_t> to_fit = label_outcomes(chosen, selection, stats, out.outcomes);
  // Several labels at a time; each catches its own refusal so that the others go on. A misused
  // option is not a label's refusal: it is kept and thrown once all have run (a usage error).
  std::mutex report;
  std::size_t done = 0;
  std::optional<OptionError> misuse;
  bsolid::detail::parallel_for(
      static_cast<std::ptrdiff_t>(to_fit.size()), 1, [&](std::ptrdiff_t b, std::ptrdiff_t e) {
        for (std::ptrdiff_t n = b; n < e; ++n) {
          LabelOutcome& o = out.outcomes[to_fit[static_cast<std::size_t>(n)]];
          try {
            FitResult r = fit_label(im, path, o.label, stats.at(o.label), options);
            if (r.regions.empty()) r.regions.push_back({"", r.solid});
            r.report.input = file;
            r = finished(std::move(r), options);
            o.cut_by_field_of_view = r.report.cut_by_field_of_view;
            o.cut_faces = r.report.cut_faces;
            o.fit = std::move(r);
            o.status = LabelStatus::Fitted;
          } catch (const OptionError& err) {
            const std::lock_guard<std::mutex> lock(report);
            if (!misuse) misuse = err;
            continue;
          } catch (const DataError& err) {
            o.status = LabelStatus::Refused;
            o.why = err.reason();
          } catch (const Error& err) {
            o.status = LabelStatus::Refused;
            o.why = err.what();
          }
          if (progress) {
            const std::lock_guard<std::mutex> lock(report);
            progress(++done, to_fit.size(), o);
          }
        }
      });
  if (misuse) throw *misuse;
  return out;
}

}  // namespace bsolid::io::detail
