#include <bsolid/errors.hpp>
#include <bsolid/io/limits.hpp>

#include <cstdlib>
#include <filesystem>
#include <limits>

namespace bsolid::io {

std::uint64_t limit_value(const Limit& limit) {
  const char* text = std::getenv(limit.variable);
  if (!text) return limit.fallback;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (*text < '0' || *text > '9' || *end != '\0' || v == 0 ||
      v == std::numeric_limits<unsigned long long>::max())
    throw Error(std::string(limit.variable) + "=\"" + text +
                "\" is not a positive whole number (it sets the cap on " + limit.what + ")");
  return v;
}

void check_limit(const Limit& limit, std::uint64_t n, const std::string& file,
                 const std::string& json_path) {
  const std::uint64_t cap = limit_value(limit);
  if (n <= cap) return;
  const std::string count =
      n == std::numeric_limits<std::uint64_t>::max() ? "more than 2^64" : std::to_string(n);
  throw DataError(file, json_path,
                  count + " " + limit.what + " exceed the limit of " + std::to_string(cap) +
                      " (set " + limit.variable + " to raise it)");
}

void check_input_file(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  const std::string file = path.string();
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  const char* kind = nullptr;
  switch (st.type()) {
    case fs::file_type::regular:
      break;
    case fs::file_type::not_found:
      throw DataError(file, "", "no such file");
    case fs::file_type::none:
      throw DataError(file, "", "cannot be examined (" + ec.message() + ")");
    case fs::file_type::directory:
      kind = "a directory";
      break;
    case fs::file_type::fifo:
      kind = "a FIFO or pipe";
      break;
    case fs::file_type::character:
      kind = "a character device";
      break;
    case fs::file_type::block:
      kind = "a block device";
      break;
    case fs::file_type::socket:
      kind = "a socket";
      break;
    default:
      kind = "of a kind that cannot be told";
      break;
  }
  if (kind)
    throw DataError(
        file, "",
        std::string("not a regular file (") + kind + "): an input must be a file of known length");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw DataError(file, "", "cannot tell the file's size (" + ec.message() + ")");
  check_limit(kInputBytesLimit, size, file);
}

std::uint64_t saturating_product(const std::array<std::int64_t, 3>& factors) {
  std::uint64_t p = 1;
  for (std::int64_t f : factors) {
    if (f <= 0) return 0;
    const auto u = static_cast<std::uint64_t>(f);
    if (p > std::numeric_limits<std::uint64_t>::max() / u)
      return std::numeric_limits<std::uint64_t>::max();
    p *= u;
  }
  return p;
}

}  // namespace bsolid::io
