#include "osim_options.hpp"

#include "common.hpp"

namespace bsolid::tools {

void OsimBonesOptions::add(CLI::App& app, const std::string& what) {
  option = app.add_option("--osim", model, what)->check(CLI::ExistingPath);
  app.add_option("--bodies", bodies, "with --osim: the bodies whose meshes to use, A,B,...")
      ->needs(option);
  app.add_option("--coordinate", coordinates,
                 "with --osim: NAME=VALUE, degrees for a rotational coordinate, metres otherwise; "
                 "repeatable")
      ->needs(option)
      ->allow_extra_args(false);
}

std::optional<io::OsimModel> OsimBonesOptions::read(io::OsimCoordinates& values) const {
  if (model.empty()) return std::nullopt;
  io::OsimModel m = io::read_osim(model);
  for (const auto& c : coordinates) values.insert(io::parse_coordinate_value(m, c));
  return m;
}

}  // namespace bsolid::tools
