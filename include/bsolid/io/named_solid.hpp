#pragma once
// A muscle of several architecturally distinct regions is several solids (Sect. 5.1: the soleus
// has posterior, marginal and anterior regions), each with its region's name. Inputs, outputs and
// the solid file carry them as a list; a single-solid muscle is a list of one unnamed entry.
#include <bsolid/solid.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace bsolid::io {

struct NamedSolid {
  std::string name;  ///< the region's name; empty for the one solid of a single-region input
  BSplineSolid solid;
  /// The region's colour for pictures, sRGB in [0, 1] (a label table's colour, bsfit --labels);
  /// none: the viewer's own. ({} keeps NamedSolid{name, solid} free of
  /// -Wmissing-field-initializers.)
  std::optional<std::array<double, 3>> color{};
};

using Regions = std::vector<NamedSolid>;

}  // namespace bsolid::io
