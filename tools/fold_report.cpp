#include "fold_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bsolid::tools {

namespace {
const char* kNames = "uvw";
}  // namespace

std::string fold_line(const FoldCertificate& c, const std::string& units) {
  return describe(c, units);
}

nlohmann::json fold_json(const FoldCertificate& c, std::size_t max_boxes) {
  nlohmann::json j;
  j["detJ_certified_min"] = c.lower;
  j["detJ_certified_max"] = c.upper;
  j["detJ_min"] = c.min_value;
  j["detJ_max"] = c.max_value;
  j["detJ_argmin"] = {c.argmin.u, c.argmin.v, c.argmin.w};
  j["sign"] = to_string(c.sign);
  j["fold_free"] = c.fold_free();
  j["folded"] = !c.fold_free();
  j["collapsed"] = nlohmann::json::array();
  for (const auto& f : c.collapsed) {
    std::string along;
    for (int d = 0; d < 3; ++d)
      if (f.along[d]) along += kNames[d];
    j["collapsed"].push_back({{"face", std::string(1, kNames[f.direction]) + (f.end ? "=1" : "=0")},
                              {"along", along},
                              {"spread", f.spread}});
  }
  if (c.folded()) {
    nlohmann::json fold;
    fold["folded_volume_fraction"] = c.folded_volume_fraction;
    const FoldBox& w = c.folds.front();
    fold["worst_point"] = {w.point.u, w.point.v, w.point.w};
    fold["worst_detJ"] = w.det_j;
    fold["box_count"] = c.folds.size();
    fold["boxes"] = nlohmann::json::array();
    for (std::size_t i = 0; i < c.folds.size() && i < max_boxes; ++i) {
      const FoldBox& b = c.folds[i];
      fold["boxes"].push_back({{"span", {b.span[0], b.span[1], b.span[2]}},
                               {"u", {b.range[0][0], b.range[0][1]}},
                               {"v", {b.range[1][0], b.range[1][1]}},
                               {"w", {b.range[2][0], b.range[2][1]}},
                               {"point", {b.point.u, b.point.v, b.point.w}},
                               {"detJ", b.det_j},
                               {"volume", b.volume}});
    }
    j["fold"] = fold;
  }
  return j;
}

FoldCertificate combine_certificates(const std::vector<FoldCertificate>& regions) {
  FoldCertificate all;
  all.lower = INFINITY, all.upper = -INFINITY;
  all.min_value = INFINITY, all.max_value = -INFINITY;
  bool folded = false, unproven = false, negative = true;
  double abs_total = 0, folded_part = 0;
  for (const FoldCertificate& c : regions) {
    all.lower = std::min(all.lower, c.lower), all.upper = std::max(all.upper, c.upper);
    if (c.min_value < all.min_value) all.min_value = c.min_value, all.argmin = c.argmin;
    if (c.max_value > all.max_value) all.max_value = c.max_value, all.argmax = c.argmax;
    folded |= c.folded();
    unproven |= c.sign == JacobianSign::Undetermined;
    negative &= c.sign == JacobianSign::Negative;
    const double a = std::abs(c.volume) / std::max(1 - 2 * c.folded_volume_fraction, 1e-300);
    abs_total += a;
    folded_part += a * c.folded_volume_fraction;
    all.volume += std::abs(c.volume);
    all.folds.insert(all.folds.end(), c.folds.begin(), c.folds.end());
    all.boxes_examined += c.boxes_examined;
    all.unresolved_boxes += c.unresolved_boxes;
    // The same face of several regions (u = 0 of each contour solid) is one line of the summary.
    for (const auto& f : c.collapsed) {
      const auto same =
          std::find_if(all.collapsed.begin(), all.collapsed.end(), [&](const auto& g) {
            return g.direction == f.direction && g.end == f.end && g.along == f.along;
          });
      if (same == all.collapsed.end())
        all.collapsed.push_back(f);
      else
        same->spread = std::max(same->spread, f.spread);
    }
  }
  std::sort(all.folds.begin(), all.folds.end(),
            [](const FoldBox& a, const FoldBox& b) { return a.det_j < b.det_j; });
  all.sign = folded     ? JacobianSign::Folded
             : unproven ? JacobianSign::Undetermined
             : negative ? JacobianSign::Negative
                        : JacobianSign::Positive;  // regions of either hand, none folded
  all.folded_volume_fraction = abs_total > 0 ? folded_part / abs_total : 0;
  return all;
}

}  // namespace bsolid::tools
