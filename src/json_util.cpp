#include "json_util.hpp"

#include <fstream>
#include <sstream>

namespace bsolid::io::detail {

json parse_json_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path.string(), "", "cannot open the file for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return json::parse(ss.str());
  } catch (const json::parse_error& e) {
    throw DataError(path.string(), "", std::string("not valid JSON (byte ") + std::to_string(e.byte) +
                                           "): " + e.what());
  } catch (const json::exception& e) {
    // e.g. a number too large for a double (1e999): JSON has no infinity.
    throw DataError(path.string(), "", std::string("not readable JSON: ") + e.what());
  }
}

}  // namespace bsolid::io::detail
