#pragma once
// Private: file-name helpers shared by the readers and writers.
#include <bsolid/errors.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

namespace bsolid::io::detail {

/// The extension in lower case (".VTU" -> ".vtu"), which picks a format.
inline std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

/// The entry of `known` (extensions in lower case, some compound such as ".bezier.vtu") that a file
/// name picks, any case: its last two extensions when they are one of `known`, else its last one.
/// A name whose next-to-last extension starts a compound entry must match one in full, so that
/// "a.bezier.vtp" is refused rather than taken for a ".vtp" ("soleus.v2.vtu" is a ".vtu").
/// "" when none.
inline std::string pick_extension(const std::filesystem::path& p,
                                  const std::vector<std::string>& known) {
  std::string inner = p.stem().extension().string();
  std::transform(inner.begin(), inner.end(), inner.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  const std::string last = lower_extension(p);
  const auto is_known = [&](const std::string& e) {
    return std::find(known.begin(), known.end(), e) != known.end();
  };
  if (!inner.empty() && is_known(inner + last)) return inner + last;
  for (const auto& k : known)
    if (!inner.empty() && k.size() > inner.size() && k.compare(0, inner.size(), inner) == 0 &&
        k[inner.size()] == '.')
      return "";
  return !last.empty() && is_known(last) ? last : "";
}

/// Throws Error: `path`'s extension is none of `known` ("unknown WHAT extension ... (use A, B or
/// C)").
[[noreturn]] inline void unknown_extension(const std::filesystem::path& path,
                                           const std::vector<std::string>& known,
                                           const std::string& what) {
  std::string list;
  for (std::size_t i = 0; i < known.size(); ++i)
    list += (i == 0 ? "" : i + 1 < known.size() ? ", " : " or ") + known[i];
  // An output named by the caller (-o): a usage error, not the data's.
  throw OptionError(
      path.string(), "",
      "unknown " + what + " extension \"" + path.extension().string() + "\" (use " + list + ")");
}

}  // namespace bsolid::io::detail
