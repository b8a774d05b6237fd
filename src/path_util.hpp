#pragma once
// Private: file-name helpers shared by the readers and writers.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace bsolid::io::detail {

/// The extension in lower case (".VTU" -> ".vtu"), which picks a format.
inline std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

}  // namespace bsolid::io::detail
