#pragma once
// Implemented in src/io/label_table.cpp.
//
// A label table: what each label of a segmentation is called, and its colour (bsfit --labels
// --label-names; docs/formats/volumes.md). Four forms, told apart by the extension and then the
// lines themselves:
//   3D Slicer colour table (.ctbl, .txt):  index name r g b a          (0-255, '#' comments)
//   ITK-SNAP label description (.txt):     index r g b a vis mesh "name"   (a in [0, 1])
//   CSV (.csv):                            index,name[,r,g,b]           (an optional header line)
//   JSON (.json):                          {"86": "autochthon_left", "87": {"name": "...",
//                                           "color": [r, g, b]}}        (0-255)
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace bsolid::io {

struct LabelInfo {
  std::string name;                            ///< not empty
  std::optional<std::array<double, 3>> color;  ///< sRGB in [0, 1], when the table gives one
};

/// Label value -> what it is. Label 0 (the background) may be in a table; callers skip it.
using LabelTable = std::map<long long, LabelInfo>;

/// Reads a label table of any of the four forms. Throws DataError naming the file and the line
/// (text forms) or JSON path (JSON) of an entry that is not one: a missing or non-integer index, a
/// colour component outside 0-255, an index given twice, no entry at all.
LabelTable read_label_table(const std::filesystem::path& path);

/// Whether `name` matches the shell-style `pattern` ('*' any run, '?' one character), ignoring
/// case: the --skip-labels test ("*vessel*", "vertebra_*").
bool name_matches(const std::string& name, const std::string& pattern);

}  // namespace bsolid::io
