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

/// The extension that picks a format, in lower case: the last one, or the last two for a name of
/// the exact Bezier kind ("soleus.bezier.vtu" -> ".bezier.vtu", against ".vtu" for a sampled mesh).
inline std::string lower_format_extension(const std::filesystem::path& p) {
  std::string inner = p.stem().extension().string();
  std::transform(inner.begin(), inner.end(), inner.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return inner == ".bezier" ? inner + lower_extension(p) : lower_extension(p);
}

}  // namespace bsolid::io::detail
