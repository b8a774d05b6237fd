// Slice contours (slice_contours.hpp): marching squares, the largest loop of each slice, the
// pixel-area match, tips and dropouts.
#include "io/inputs/slice_contours.hpp"

#include "io/inputs/label_mask.hpp"

#include <bsolid/section_map.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <unordered_map>
#include <utility>

namespace bsolid::io::detail {

std::vector<Loop> marching_squares(const std::vector<unsigned char>& mask, int nb, int nc) {
  const int W = nb + 2, H = nc + 2;  // padded by one unset pixel on every side
  const auto at = [&](int b, int c) -> bool {
    b -= 1, c -= 1;
    return b >= 0 && c >= 0 && b < nb && c < nc && mask[static_cast<std::size_t>(c) * nb + b];
  };
  // Edge ids: 2 (c W + b) for the edge from (b, c) to (b + 1, c), + 1 for (b, c) to (b, c + 1).
  const auto hid = [&](int b, int c) { return 2 * (static_cast<long>(c) * W + b); };
  const auto vid = [&](int b, int c) { return 2 * (static_cast<long>(c) * W + b) + 1; };
  const auto mid = [&](long id) -> std::array<double, 2> {
    const long cell = id / 2;
    const double b = static_cast<double>(cell % W) - 1, c = static_cast<double>(cell / W) - 1;
    return id % 2 == 0 ? std::array<double, 2>{b + 0.5, c} : std::array<double, 2>{b, c + 0.5};
  };
  std::unordered_map<long, long> next;  // segment start edge -> end edge
  for (int c = 0; c + 1 < H; ++c)
    for (int b = 0; b + 1 < W; ++b) {
      // Corners counter-clockwise and the edge after each: (b,c) -e0- (b+1,c) -e1- (b+1,c+1)
      // -e2- (b,c+1) -e3- back.
      const bool s[4] = {at(b, c), at(b + 1, c), at(b + 1, c + 1), at(b, c + 1)};
      const long e[4] = {hid(b, c), vid(b + 1, c), hid(b, c + 1), vid(b, c)};
      const int n = s[0] + s[1] + s[2] + s[3];
      if (n == 0 || n == 4) continue;
      if (n == 2 && s[0] == s[2]) {
        // Saddle: a segment around each set corner q, from the edge after q to the edge before.
        for (int q = 0; q < 4; ++q)
          if (s[q]) next[e[q]] = e[(q + 3) % 4];
        continue;
      }
      // One crossing: it leaves the set run going counter-clockwise. Enter on the edge where
      // the corners go unset -> set, leave where they go set -> unset.
      long in = -1, out = -1;
      for (int q = 0; q < 4; ++q) {
        const bool a = s[q], z = s[(q + 1) % 4];
        if (!a && z) in = e[q];
        if (a && !z) out = e[q];
      }
      next[out] = in;
    }
  std::vector<Loop> loops;
  while (!next.empty()) {
    const long start = next.begin()->first;
    Loop L;
    long id = start;
    do {
      L.points.push_back(mid(id));
      const auto it = next.find(id);
      id = it->second;
      next.erase(it);
    } while (id != start && next.count(id));
    // A start that does not depend on the traversal: the highest point (largest c), the
    // rightmost of those (largest b). The contour pipeline puts v = 0 on the first contour's first
    // point, so this also fixes the solid's parameterisation.
    const auto first = std::max_element(
        L.points.begin(), L.points.end(),
        [](const auto& p, const auto& q) { return p[1] < q[1] || (p[1] == q[1] && p[0] < q[0]); });
    std::rotate(L.points.begin(), first, L.points.end());
    const std::size_t m = L.points.size();
    for (std::size_t j = 0; j < m; ++j) {
      const auto& p = L.points[j];
      const auto& q = L.points[(j + 1) % m];
      L.area += 0.5 * (p[0] * q[1] - q[0] * p[1]);
    }
    loops.push_back(std::move(L));
  }
  return loops;
}

// Marching squares at 0.5 joins the midpoints between set and unset pixel centres, so its outline
// cuts every convex corner: it encloses less than the pixels do (2% less on TotalSegmentator's
// label 89, sections of about 30 pixels at 3 mm). Every pixel centre inside the outline is the
// label's (or a hole's, which the solid fills too), so that count is the slice's area as the voxels
// measure it. The outline is moved along its vertex normals by the one distance (in pixels) that
// makes its area that count; returns the distance (0 when the count is already met or a move of
// more than half a pixel would be needed, which a marching-squares outline never needs).
double match_pixel_area(Loop& loop) {
  auto& P = loop.points;
  const std::size_t n = P.size();
  if (n < 3) return 0;
  double ymin = INFINITY, ymax = -INFINITY;
  for (const auto& p : P) ymin = std::min(ymin, p[1]), ymax = std::max(ymax, p[1]);
  long long inside = 0;
  std::vector<double> xs;
  for (long long y = static_cast<long long>(std::ceil(ymin)); y <= ymax; ++y) {
    xs.clear();
    for (std::size_t k = 0; k < n; ++k) {
      const auto &a = P[k], &b = P[(k + 1) % n];
      // Half-open in y: a vertex on the row counts once. Marching-squares vertices sit at
      // half-integers along one axis, so a row never runs along an edge.
      if ((a[1] <= y) != (b[1] <= y))
        xs.push_back(a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2)
      inside += static_cast<long long>(std::floor(xs[k + 1])) -
                static_cast<long long>(std::ceil(xs[k])) + 1;
  }
  const double target = static_cast<double>(inside);
  std::vector<std::array<double, 2>> normal(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto &a = P[(k + n - 1) % n], &b = P[k], &c = P[(k + 1) % n];
    double nx = 0, ny = 0;
    const auto add_edge = [&](const std::array<double, 2>& from, const std::array<double, 2>& to) {
      const double dx = to[0] - from[0], dy = to[1] - from[1], l = std::hypot(dx, dy);
      if (l > 0) nx += dy / l, ny -= dx / l;  // outward for a counter-clockwise outline
    };
    add_edge(a, b);
    add_edge(b, c);
    const double l = std::hypot(nx, ny);
    normal[k] = l > 0 ? std::array<double, 2>{nx / l, ny / l} : std::array<double, 2>{0, 0};
  }
  const auto moved = [&](double d) {
    std::vector<std::array<double, 2>> Q(n);
    for (std::size_t k = 0; k < n; ++k)
      Q[k] = {P[k][0] + d * normal[k][0], P[k][1] + d * normal[k][1]};
    return Q;
  };
  double d = 0;
  for (int it = 0; it < 6; ++it) {
    const auto Q = moved(d);
    double L = 0;  // dA/dd: the perimeter
    for (std::size_t k = 0; k < n; ++k) L += bsolid::detail::section::dist(Q[k], Q[(k + 1) % n]);
    const double A = bsolid::detail::section::signed_area(Q);
    if (!(L > 0)) return 0;
    const double step = (target - A) / L;
    d += step;
    if (std::abs(step) < 1e-9) break;
  }
  if (!(std::abs(d) <= 0.5)) return 0;
  P = moved(d);
  loop.area = bsolid::detail::section::signed_area(P);
  return d;
}

SliceContours slice_contours(const std::vector<unsigned char>& mask, const std::array<int, 3>& dims,
                             int axis, int from, int to, double pixel_area) {
  const auto [b, c] = slice_axes(axis);
  const int nb = dims[b], nc = dims[c];
  SliceContours out;
  std::vector<unsigned char> sl(static_cast<std::size_t>(nb) * nc);
  for (int s = from; s <= to; ++s) {
    bool any = false;
    for (int y = 0; y < nc; ++y)
      for (int x = 0; x < nb; ++x) {
        int ijk[3];
        ijk[axis] = s, ijk[b] = x, ijk[c] = y;
        const unsigned char v = mask[mask_index(dims, ijk[0], ijk[1], ijk[2])];
        sl[static_cast<std::size_t>(y) * nb + x] = v;
        any = any || v;
      }
    if (!any) {
      out.gaps.push_back(s);
      continue;
    }
    std::vector<Loop> loops = marching_squares(sl, nb, nc);
    const auto best = std::max_element(
        loops.begin(), loops.end(), [](const Loop& p, const Loop& q) { return p.area < q.area; });
    int pieces = 0, holes = 0;
    for (const Loop& L : loops) {
      if (&L == &*best) continue;
      (L.area > 0 ? pieces : holes) += 1;
      out.dropped_area += std::abs(L.area) * pixel_area;
    }
    if (pieces) out.pieces_dropped.push_back(s);
    if (holes) out.holes_dropped.push_back(s);
    SliceContour sc;
    sc.slice = s;
    sc.offset = match_pixel_area(*best);
    sc.outline = std::move(best->points);
    sc.voxels = std::count(sl.begin(), sl.end(), 1);
    out.slices.push_back(std::move(sc));
  }
  return out;
}

Tips drop_tips(std::vector<SliceContour>& slices, const Vector& step_b, const Vector& step_c,
               double spacing) {
  namespace section = bsolid::detail::section;
  Tips tips;
  for (int end = 0; end < 2 && slices.size() > 3; ++end) {
    const std::size_t e = end ? slices.size() - 1 : 0, next = end ? e - 1 : 1;
    const auto tip = section::area_centroid(slices[e].outline);
    const auto next_section = section::area_centroid(slices[next].outline);
    if (!(tip.area > 0) || !(next_section.area > 0)) continue;
    const bool inside = section::contains(slices[next].outline, tip.centroid);
    // Off the next section, or so far to its side that the axis would lean past 60 degrees.
    const double shift = glm::length((tip.centroid[0] - next_section.centroid[0]) * step_b +
                                     (tip.centroid[1] - next_section.centroid[1]) * step_c);
    const bool aside = !inside || shift > std::sqrt(3.0) * spacing;
    if (tip.area >= 0.25 * next_section.area || !aside) continue;
    tips.slices.push_back(slices[e].slice);
    tips.voxels += slices[e].voxels;
    tips.at_end[end] = true;
    slices.erase(slices.begin() + static_cast<std::ptrdiff_t>(e));
  }
  return tips;
}

std::vector<int> drop_dropouts(std::vector<SliceContour>& slices) {
  std::vector<int> dropouts;
  for (std::size_t e = 1; e + 1 < slices.size(); ++e) {
    const auto at = [&](std::size_t k) {
      return std::abs(bsolid::detail::section::area_centroid(slices[k].outline).area);
    };
    const double here = at(e);
    if (!(here < 0.1 * at(e - 1) && here < 0.1 * at(e + 1))) continue;
    dropouts.push_back(slices[e].slice);
    slices.erase(slices.begin() + static_cast<std::ptrdiff_t>(e));
    --e;
  }
  return dropouts;
}

}  // namespace bsolid::io::detail
