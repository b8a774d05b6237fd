#pragma once
// Shared by the libFuzzer targets: the input goes to a file (the readers take paths, and the
// extension picks the reader), the reader runs, and only bsolid::Error is an expected outcome.
// Anything else escaping (std::bad_alloc, a library's own exception, a signal) is a finding.
#include <bsolid/errors.hpp>

#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace bsolid::fuzz {

/// Writes data to a per-process file with extension `ext` and calls read(path) on it.
inline void run_on_file(const std::uint8_t* data, std::size_t size, const std::string& ext,
                        const std::function<void(const std::filesystem::path&)>& read) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("bsolid-fuzz-" + std::to_string(getpid()) + ext);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    read(path);
  } catch (const bsolid::Error&) {
    // refused with our message: the expected outcome for a broken input
  }
}

}  // namespace bsolid::fuzz
