#pragma once
// Never leave a partial output: write to a temporary beside the target, then rename over it.
#include <filesystem>
#include <functional>

namespace bsolid::io {

/// Calls write(tmp) with a temporary path in the target's folder (same extension, so writers that
/// look at it behave), then renames tmp to `target`. On any exception the temporary is removed and
/// the target is left as it was.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& tmp)>& write);

/// A temporary path beside `target` with the same extension (unique per call).
std::filesystem::path temporary_beside(const std::filesystem::path& target);

}  // namespace bsolid::io
