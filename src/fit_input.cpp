#include <bsolid/io/fit_input.hpp>

#include "plugins.hpp"

#include <functional>
#include <utility>

namespace bsolid::io {

namespace {
using Plugin = std::function<FitResult(const detail::Node&, const FitOptions&)>;
const std::vector<std::pair<std::string, Plugin>>& plugins() {
  static const std::vector<std::pair<std::string, Plugin>> table = {
      {"grid", detail::fit_grid_input},
      {"contours", detail::fit_contours_input},
      {"fibres", detail::fit_fibres_input},
      {"profiles", detail::fit_profiles_input},
  };
  return table;
}

FitResult fit_json(const detail::json& doc, const std::filesystem::path& path,
                   const FitOptions& options) {
  const std::string file = path.string();
  const detail::Node root{doc, file, ""};
  if (!doc.is_object()) root.fail("expected a JSON object with a \"type\"");
  if (!root.has("type")) {
    std::string known;
    for (const auto& n : input_types()) known += (known.empty() ? "" : ", ") + n;
    root.fail("missing key \"type\" (one of: " + known + ")");
  }
  const std::string type = root["type"].string();
  for (const auto& [name, plugin] : plugins()) {
    if (name != type) continue;
    // Say so rather than ignore it: only profiles snap to bones.
    if (!options.bones.empty() && type != "profiles")
      root["type"].fail("--bone applies to a profiles input, not to \"" + type + "\"");
    FitResult r = plugin(root, options);
    if (r.regions.empty()) r.regions.push_back({"", r.solid});
    r.report.input = file;
    r.report.type = type;
    if (root.has("name") && doc["name"].is_string()) r.report.name = doc["name"].get<std::string>();
    if (root.has("units")) r.report.units = root["units"].string();
    return r;
  }
  std::string known;
  for (const auto& n : input_types()) known += (known.empty() ? "" : ", ") + n;
  root["type"].fail("unknown input type \"" + type + "\" (this build knows: " + known + ")");
}

}  // namespace

std::vector<std::string> input_types() {
  std::vector<std::string> names;
  for (const auto& [name, plugin] : plugins()) names.push_back(name);
  return names;
}

FitResult fit_input_file(const std::filesystem::path& path, const FitOptions& options) {
  return fit_json(detail::parse_json_file(path), path, options);
}

FitResult fit_input_text(const std::string& text, const std::filesystem::path& path,
                         const FitOptions& options) {
  return fit_json(detail::parse_json_text(text, path), path, options);
}

}  // namespace bsolid::io
