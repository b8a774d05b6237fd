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
  }
}

}  // namespace bsolid::io::detail
