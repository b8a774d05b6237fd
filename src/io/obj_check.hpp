#pragma once
// Private: the line-by-line check of an OBJ file (implemented in src/io/bone_mesh.cpp), shared by
// the mesh reader and the fibres reader of bsembed (src/io/nested.cpp).
#include <filesystem>

namespace bsolid::io::detail {

/// Throws DataError(file, "", "line N: ...") at the first line that is not an OBJ statement, a
/// "v" that is not 3 to 7 finite numbers ("vn" 3, "vt" and "vp" 1 to 3), a corner of "f", "l" or
/// "p" that is not a vertex index, or a face of fewer than 3 corners (a line of fewer than 2).
void check_obj_lines(const std::filesystem::path& path);

}  // namespace bsolid::io::detail
