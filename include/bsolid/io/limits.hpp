#pragma once
// Implemented in src/io/limits.cpp.
//
// Documented caps on what one input may ask for, checked before anything that size is allocated,
// so a hostile or mistaken header ends in a message rather than std::bad_alloc or a swapping
// machine. Each cap can be raised through its environment variable (README.md, "Limits").
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

namespace bsolid::io {

struct Limit {
  const char* what;        ///< "control points", for messages
  const char* variable;    ///< environment variable that raises (or lowers) it
  std::uint64_t fallback;  ///< the cap when the variable is not set
};

/// 256^3: the largest lattice the benchmarks fit (bench/), ~400 MB of control points.
inline constexpr Limit kControlPointLimit{"control points", "BSOLID_MAX_CONTROL_POINTS",
                                          16'777'216};
/// 2^30 voxels (1 GiB of 8-bit labels): a whole-body CT segmentation is ~10^8.
inline constexpr Limit kVoxelLimit{"voxels", "BSOLID_MAX_VOXELS", 1'073'741'824};
/// Vertices or faces of one surface mesh; 10^8 faces is several GB in VTK's structures.
inline constexpr Limit kMeshElementLimit{"mesh vertices or faces", "BSOLID_MAX_MESH_ELEMENTS",
                                         100'000'000};

/// Frames one bssim run writes, each a .vtu file: a frame costs ~4 ms (VTK's writer, its
/// compression, the frame's fold certificate) on the 2-core machine of README's table, so the
/// default run stays under 10 s.
inline constexpr Limit kFrameLimit{"frames", "BSOLID_MAX_FRAMES", 2'000};
/// Mesh points over all the frames of a bssim run (frames times each frame's volume-mesh points):
/// the writing that dominates a run on a finer lattice.
inline constexpr Limit kFramePointLimit{"mesh points over all frames", "BSOLID_MAX_FRAME_POINTS",
                                        20'000'000};

/// Bytes of one input file: a JSON or text file is read whole into memory, and no input the other
/// caps allow comes near it (2^30 voxels of 8-byte values, a 256^3 solid's ~1.2 GB of JSON).
inline constexpr Limit kInputBytesLimit{"bytes in one input file", "BSOLID_MAX_INPUT_BYTES",
                                        17'179'869'184};

/// The cap in force: the environment variable when it holds a positive whole number, else
/// `fallback`. A variable that is set but not a positive whole number is an Error (not ignored).
std::uint64_t limit_value(const Limit& limit);

/// Throws DataError(file, json_path, ...) naming the count, the cap and the variable that raises
/// it when n exceeds the cap.
void check_limit(const Limit& limit, std::uint64_t n, const std::string& file,
                 const std::string& json_path = "");

/// Every reader's first step: throws DataError(path, "", ...) unless `path` (links followed) is a
/// regular file within kInputBytesLimit: "no such file", "not a regular file (a FIFO or pipe)",
/// "(a directory)", "(a character device)", ... A pipe or /dev/zero is refused before any byte is
/// read, as its length is unbounded.
void check_input_file(const std::filesystem::path& path);

/// a * b * c, or UINT64_MAX when the product does not fit (any factor <= 0 gives 0): a count
/// product to compare against a limit without wrapping round to something small.
std::uint64_t saturating_product(const std::array<std::int64_t, 3>& factors);

}  // namespace bsolid::io
