// An OsimModel's parts by name, and coordinate values as the tools take them.
#include "io/osim/model.hpp"

#include <bsolid/errors.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <numbers>

namespace bsolid::io {

const std::string& OsimModel::name() const {
  return impl_->name;
}
const std::filesystem::path& OsimModel::file() const {
  return impl_->file;
}
const std::vector<OsimBody>& OsimModel::bodies() const {
  return impl_->bodies;
}
const std::vector<OsimJoint>& OsimModel::joints() const {
  return impl_->joints;
}
const std::vector<OsimCoordinate>& OsimModel::coordinates() const {
  return impl_->coordinates;
}
const std::vector<OsimMuscle>& OsimModel::muscles() const {
  return impl_->muscles;
}

const OsimBody& OsimModel::body(const std::string& n) const {
  for (const auto& b : impl_->bodies)
    if (b.name == n) return b;
  throw Error(impl_->file.string() + ": no body named '" + n + "'");
}
const OsimMuscle& OsimModel::muscle(const std::string& n) const {
  return impl_->muscle(n);
}
const OsimCoordinate& OsimModel::coordinate(const std::string& n) const {
  for (const auto& c : impl_->coordinates)
    if (c.name == n) return c;
  throw Error(impl_->file.string() + ": no coordinate named '" + n + "'");
}

std::pair<std::string, double> parse_coordinate_value(const OsimModel& model,
                                                      const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw OptionError("", "", "coordinate value '" + text + "': expected NAME=VALUE");
  const std::string name = text.substr(0, eq), value = text.substr(eq + 1);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || errno == ERANGE || !std::isfinite(v))
    throw OptionError("", "", "coordinate value '" + text + "': '" + value + "' is not a number");
  const OsimCoordinate& c = model.coordinate(name);  // throws for an unknown name
  return {name, c.rotational ? v * std::numbers::pi / 180 : v};
}

}  // namespace bsolid::io
