#include <bsolid/errors.hpp>
#include <bsolid/io/atomic_write.hpp>

#include <random>
#include <string>
#include <system_error>

namespace bsolid::io {

void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& tmp)>& write) {
  namespace fs = std::filesystem;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(target.string() + ": cannot write: folder " + dir.string() + " does not exist");
  std::random_device rd;
  const fs::path tmp = dir / (target.stem().string() + ".tmp" + std::to_string(rd() % 1000000) +
                              target.extension().string());
  try {
    write(tmp);
    fs::rename(tmp, target);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace bsolid::io
