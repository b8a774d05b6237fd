#include <bsolid/errors.hpp>
#include <bsolid/io/atomic_write.hpp>

#include <random>
#include <string>
#include <system_error>

namespace bsolid::io {

std::filesystem::path temporary_beside(const std::filesystem::path& target) {
  namespace fs = std::filesystem;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(target.string() + ": cannot write: folder " + dir.string() + " does not exist");
  static std::mt19937_64 rng{std::random_device{}()};
  return dir / (target.stem().string() + ".tmp" + std::to_string(rng() % 100000000) +
                target.extension().string());
}

void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& tmp)>& write) {
  namespace fs = std::filesystem;
  const fs::path tmp = temporary_beside(target);
  std::error_code ec;
  try {
    write(tmp);
    fs::rename(tmp, target);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace bsolid::io
