#include <bsolid/errors.hpp>
#include <bsolid/io/atomic_write.hpp>

#include <atomic>
#include <csignal>
#include <cstring>
#include <new>
#include <random>
#include <string>
#include <system_error>

#include <unistd.h>

namespace bsolid::io {

namespace {

// The registry of live temporaries, read by the signal handler: fixed storage (no allocation, no
// lock), each slot's state an always-lock-free atomic. A slot is claimed (kFree -> kFilling), its
// path copied, then published (kLive); the handler unlinks only published paths.
constexpr int kSlots = 256;
constexpr std::size_t kPathBytes = 4096;
constexpr int kFree = 0, kFilling = 1, kLive = 2;
static_assert(std::atomic<int>::is_always_lock_free);

struct Slot {
  std::atomic<int> state{kFree};
  char path[kPathBytes];
};
Slot g_slots[kSlots];
char g_tool[64] = "bsolid";
bool g_stderr_terminal = false;  // decided when the handlers are installed (isatty is not
                                 // async-signal-safe)

void write_stderr(const char* text) {
  std::size_t left = std::strlen(text);
  while (left > 0) {
    const ssize_t n = ::write(STDERR_FILENO, text, left);
    if (n <= 0) return;
    text += n;
    left -= static_cast<std::size_t>(n);
  }
}

extern "C" void remove_temporaries_and_exit(int sig) {
  for (Slot& s : g_slots)
    if (s.state.load(std::memory_order_acquire) == kLive) ::unlink(s.path);
  const char* name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
  if (g_stderr_terminal) write_stderr("\r\033[K");  // over a progress line, if one is shown
  write_stderr(g_tool);
  write_stderr(": stopped by ");
  write_stderr(name);
  write_stderr(": its temporary files removed, outputs not yet written left as they were\n");
  ::_exit(128 + sig);
}

}  // namespace

LiveTemporary::LiveTemporary(const std::filesystem::path& path) {
  std::error_code ec;
  const std::string full = std::filesystem::absolute(path, ec).string();
  if (ec || full.size() >= kPathBytes) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (!g_slots[i].state.compare_exchange_strong(expected, kFilling, std::memory_order_acq_rel))
      continue;
    std::memcpy(g_slots[i].path, full.c_str(), full.size() + 1);
    g_slots[i].state.store(kLive, std::memory_order_release);
    slot_ = i;
    return;
  }
}

LiveTemporary::~LiveTemporary() {
  if (slot_ >= 0) g_slots[slot_].state.store(kFree, std::memory_order_release);
}

LiveTemporary::LiveTemporary(LiveTemporary&& other) noexcept : slot_(other.slot_) {
  other.slot_ = -1;
}

LiveTemporary& LiveTemporary::operator=(LiveTemporary&& other) noexcept {
  if (this != &other) {
    if (slot_ >= 0) g_slots[slot_].state.store(kFree, std::memory_order_release);
    slot_ = other.slot_;
    other.slot_ = -1;
  }
  return *this;
}

void remove_temporaries_on_signals(const char* tool) {
  std::strncpy(g_tool, tool, sizeof g_tool - 1);
  g_stderr_terminal = isatty(STDERR_FILENO) != 0;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction act {};
    act.sa_handler = remove_temporaries_and_exit;
    sigemptyset(&act.sa_mask);
    // The other signals wait while one removes the files (each ends the process anyway).
    sigaddset(&act.sa_mask, SIGINT);
    sigaddset(&act.sa_mask, SIGTERM);
    sigaddset(&act.sa_mask, SIGHUP);
    sigaction(sig, &act, nullptr);
  }
}

std::size_t live_temporaries() {
  std::size_t n = 0;
  for (const Slot& s : g_slots) n += s.state.load(std::memory_order_acquire) == kLive;
  return n;
}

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
  const LiveTemporary live(tmp);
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
  std::vector<LiveTemporary> live;
  live.reserve(targets.size());
  std::error_code ec;
  try {
    for (std::size_t i = 0; i < targets.size(); ++i) {
      tmps.push_back(temporary_beside(targets[i]));
      live.emplace_back(tmps.back());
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
