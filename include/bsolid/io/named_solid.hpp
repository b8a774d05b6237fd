#pragma once
// Implemented in this header (plain data).
//
// A muscle of several architecturally distinct regions is several solids (Sect. 5.1: the soleus
// has posterior, marginal and anterior regions), each with its region's name. Inputs, outputs and
// the solid file carry them as a list; a single-solid muscle is a list of one unnamed entry.
#include <bsolid/solid.hpp>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace bsolid {
struct FoldCertificate;  // fold_certificate.hpp
}  // namespace bsolid

namespace bsolid::io {

struct NamedSolid {
  std::string name;  ///< the region's name; empty for the one solid of a single-region input
  BSplineSolid solid;
  /// The region's colour for pictures, sRGB in [0, 1] (a label table's colour, bsfit --labels);
  /// none: the viewer's own. ({} keeps NamedSolid{name, solid} free of
  /// -Wmissing-field-initializers.)
  std::optional<std::array<double, 3>> color{};
  /// The fold certificate of `solid` (fold_certificate.hpp) when whoever made the solid has it: a
  /// fit carries the one of its final solid (after untangling, io/fit_input.hpp), and the outputs
  /// and reports use it rather than certifying the solid again (the writers certify a region that
  /// has none, once for all outputs). Empty for a solid read from a file. Shared and immutable, so
  /// copies of a region are cheap; whoever changes `solid` must reset it.
  std::shared_ptr<const FoldCertificate> certificate{};
};

using Regions = std::vector<NamedSolid>;

}  // namespace bsolid::io
