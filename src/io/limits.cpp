#include <bsolid/errors.hpp>
#include <bsolid/io/limits.hpp>

#include <cstdlib>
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
