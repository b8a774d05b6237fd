#pragma once
// The fold certificate as the tools report it: one text line and a JSON object, the same in every
// tool that states whether a solid folds (bsfit, bsinfo, bsdeform, bssim).
#include <bsolid/fold_certificate.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace bsolid::tools {

/// "det J certified in [lo, hi] mm^3: positive ..., no fold (proven)" or the fold with its place.
std::string fold_line(const FoldCertificate& c, const std::string& units);

/// detJ_certified_min/max, detJ_min/max (attained), sign, fold_free, collapsed faces and, for a
/// fold, fold: {boxes: [{span, u, v, w, point, detJ, volume}], worst_point, worst_detJ,
/// folded_volume_fraction} (at most `max_boxes` boxes listed, most folded first).
nlohmann::json fold_json(const FoldCertificate& c, std::size_t max_boxes = 50);

/// The certificates of a muscle's regions as one: bounds over all, folded if any region folds,
/// fold-free only if every region is (of one orientation), the folded fraction by |volume|.
FoldCertificate combine_certificates(const std::vector<FoldCertificate>& regions);

}  // namespace bsolid::tools
