#include <bsolid/errors.hpp>
#include <bsolid/io/atomic_write.hpp>

#include <new>
#include <random>
#include <string>
#include <system_error>

#include <unistd.h>

namespace bsolid::io {

void check_writable(const std::filesystem::path& target) {
  namespace fs = std::filesystem;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(target.string() + ": cannot write: folder " + dir.string() + " does not exist");
  if (fs::is_directory(target, ec)) throw Error(target.string() + ": cannot write: it is a folder");
  // Every output is staged under "NAME.tmpDIGITS.EXT" beside it: a name the folder's file system
  // cannot hold (with those 12 more bytes) would fail only when written, after the work (and
  // after bssketch had opened its log and its recording).
  const long name_max = pathconf(dir.c_str(), _PC_NAME_MAX);
  const std::size_t most = static_cast<std::size_t>(name_max > 12 ? name_max : 255) - 12;
  const std::size_t name = target.filename().string().size();
  if (name > most)
    throw Error(target.string() + ": cannot write: its name is " + std::to_string(name) +
                " bytes, more than the " + std::to_string(most) + " this folder allows (" +
                std::to_string(most + 12) + ", less 12 for the temporary it is written under)");
  const auto perms = fs::status(dir, ec).permissions();
  if (!ec && (perms & (fs::perms::owner_write | fs::perms::group_write |
                       fs::perms::others_write)) == fs::perms::none)
    throw Error(target.string() + ": cannot write: folder " + dir.string() + " is read-only");
}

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
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    throw Error(target.string() + ": cannot write: " + why);
  }
}

void write_all_atomically(
    const std::vector<std::filesystem::path>& targets,
    const std::function<void(std::size_t i, const std::filesystem::path& tmp)>& write) {
  std::vector<std::filesystem::path> tmps;
  std::error_code ec;
  try {
    for (std::size_t i = 0; i < targets.size(); ++i) {
      tmps.push_back(temporary_beside(targets[i]));
      write(i, tmps.back());
    }
  } catch (const std::bad_alloc&) {  // kept as it is: the tools say "out of memory" for it
    for (const auto& t : tmps) std::filesystem::remove(t, ec);
    throw;
  } catch (const std::exception& e) {
    for (const auto& t : tmps) std::filesystem::remove(t, ec);
    std::string what = e.what();
    for (std::size_t i = 0; i < tmps.size(); ++i)
      for (std::size_t at; (at = what.find(tmps[i].string())) != std::string::npos;)
        what.replace(at, tmps[i].string().size(), targets[i].string());
    // The kind survives the renaming: an option that does not apply stays a usage error.
    if (dynamic_cast<const OptionError*>(&e)) throw OptionError("", "", what);
    throw Error(what);
  } catch (...) {
    for (const auto& t : tmps) std::filesystem::remove(t, ec);
    throw;
  }
  // A rename can still fail (the target became a folder, another file system): no temporary of
  // the outputs not yet renamed may stay behind.
  for (std::size_t i = 0; i < targets.size(); ++i) {
    std::filesystem::rename(tmps[i], targets[i], ec);
    if (!ec) continue;
    for (std::size_t j = i; j < tmps.size(); ++j) std::filesystem::remove(tmps[j], ec);
    throw Error(targets[i].string() + ": cannot write: " + ec.message() +
                (i ? " (the outputs before it on the command line were written)" : ""));
  }
}

}  // namespace bsolid::io
