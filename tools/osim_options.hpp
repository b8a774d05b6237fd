#pragma once
// The --osim MODEL --bodies A,B --coordinate NAME=VALUE options bsfit and bssketch share: bones of
// an OpenSim model posed in ground. Kept out of common.hpp so that the other tools do not pay for
// io/osim.hpp.
#include <bsolid/io/osim.hpp>

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace bsolid::tools {

struct OsimBonesOptions {
  std::string model, bodies;
  std::vector<std::string> coordinates;
  CLI::Option* option = nullptr;  ///< --osim, for the tool's own options that need it

  /// Adds --osim (described by `what`), --bodies and --coordinate to `app`.
  void add(CLI::App& app, const std::string& what);
  /// The model read and its coordinates parsed; nothing when --osim was not given.
  std::optional<io::OsimModel> read(io::OsimCoordinates& values) const;
};

}  // namespace bsolid::tools
