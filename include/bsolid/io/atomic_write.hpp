#pragma once
// Implemented in src/io/atomic_write.cpp.
//
// Never leave a partial output: write to a temporary beside the target, then rename over it.
#include <filesystem>
#include <functional>
#include <vector>

namespace bsolid::io {

/// Calls write(tmp) with a temporary path in the target's folder (same extension, so writers that
/// look at it behave), then renames tmp to `target`. On any exception the temporary is removed and
/// the target is left as it was.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& tmp)>& write);

/// Writes several files as one: write(i, tmp_i) for every target first, then all renamed. On any
/// exception every temporary is removed, no target is touched, and the message names the targets
/// (a writer's message names the temporary it was given): rethrown as Error (OptionError when it
/// was one), or as it was when it is not a std::exception or is std::bad_alloc.
void write_all_atomically(
    const std::vector<std::filesystem::path>& targets,
    const std::function<void(std::size_t i, const std::filesystem::path& tmp)>& write);

/// Throws Error naming `target` unless its folder exists and is writable, it is not a folder, and
/// its name (and the temporary's, 12 bytes longer) fits the folder's file system.
void check_writable(const std::filesystem::path& target);

/// A temporary path beside `target` with the same extension (unique per call).
std::filesystem::path temporary_beside(const std::filesystem::path& target);

/// A temporary file that must not outlive the process: while a LiveTemporary holds its path, the
/// handlers of remove_temporaries_on_signals unlink it when SIGINT, SIGTERM or SIGHUP end the
/// process. Register before the file is created; the destructor only forgets the path (removing
/// the file on the ordinary paths is its owner's job). write_atomically and write_all_atomically
/// hold one for every temporary they stage. A path longer than 4095 bytes, or more than 256 live
/// at once, is not covered (the owner still removes it on exceptions).
class LiveTemporary {
 public:
  LiveTemporary() = default;
  explicit LiveTemporary(const std::filesystem::path& path);
  ~LiveTemporary();
  LiveTemporary(LiveTemporary&& other) noexcept;
  LiveTemporary& operator=(LiveTemporary&& other) noexcept;
  LiveTemporary(const LiveTemporary&) = delete;
  LiveTemporary& operator=(const LiveTemporary&) = delete;

 private:
  int slot_ = -1;
};

/// Installs handlers for SIGINT, SIGTERM and SIGHUP (each unless it is ignored, as nohup and
/// background shells ask) that unlink every live temporary, say so on stderr as "TOOL: stopped by
/// SIGNAL: ..." and end the process with _exit(128 + signal): async-signal-safe, no output is
/// renamed into place after that. The tools call it once (tools/common.cpp, run_tool); a library
/// user (the Python module) keeps its own handlers.
void remove_temporaries_on_signals(const char* tool);

/// How many temporaries are live now (for tests).
std::size_t live_temporaries();

}  // namespace bsolid::io
