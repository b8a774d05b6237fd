// Label volumes (segmentations from 3D Slicer, ITK-SNAP, ...): .nrrd .nii .nii.gz .mha .mhd .vti
// through VTK's readers, the label's contour on every slice by marching squares at 0.5 of its
// binary mask (our own, so that its vertices are exactly the edge midpoints), the largest piece
// per slice, then the contour pipeline (inputs/contours.cpp). Coordinates are physical: index
// (i, j, k) sits at origin + A (i, j, k), A's columns the axes' directions times their spacing.
#include "io/inputs/branches.hpp"
#include "io/inputs/fit_block.hpp"
#include "io/path_util.hpp"
#include "io/plugins.hpp"
#include "io/vtk_util.hpp"

#include <bsolid/detail/parallel.hpp>
#include <bsolid/detail/symmetric_eigen3.hpp>
#include <bsolid/io/fit_labels.hpp>
#include <bsolid/section_map.hpp>

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDiscreteMarchingCubes.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkMetaImageReader.h>
#include <vtkNIFTIImageHeader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkNrrdReader.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLImageDataReader.h>

#include <bsolid/io/limits.hpp>

#include <zlib.h>

#include <algorithm>
#include <cassert>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>
#include <unordered_map>

namespace bsolid::io::detail {

namespace {

const char* const kAxisName[3] = {"i", "j", "k"};

// The voxels and where they are.
struct LabelImage {
  std::array<int, 3> dims{};
  Point origin{0.0};
  glm::dmat3 A{1.0};  // column a: the step of index a, in physical units
  vtkSmartPointer<vtkDataArray> scalars;
  int components = 1;   // > 1 only where a reader split a short first axis into components
  bool flip_j = false;  // the reader stored rows bottom-up (vtkNrrdReader for LAS spaces)
  double to_mm = 1;     // NIfTI in metres or microns
  std::string frame;    // "LPS" or "RAS" when the file says (FitReport::frame)
  std::vector<std::string> notes;  // what reading the file did
  std::size_t index(int i, int j, int k) const {
    if (flip_j) j = dims[1] - 1 - j;
    return (static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i;
  }
  Point physical(double i, double j, double k) const { return origin + A * Vector(i, j, k); }
  double value(std::size_t n) const {
    return scalars->GetComponent(static_cast<vtkIdType>(n / components),
                                 static_cast<int>(n % components));
  }
};

// Runs a VTK reader, turning the errors it reports into a DataError.
void run_reader(vtkAlgorithm* reader, const std::string& file) {
  if (update_quietly(reader)) throw DataError(file, "", "VTK cannot read this file as an image");
}

// "key: value" (NRRD) or "key = value" (MetaImage) header lines up to the data.
std::map<std::string, std::string> header_fields(const std::string& file, const std::string& sep,
                                                 const std::string& last_key) {
  std::ifstream in(file, std::ios::binary);
  std::map<std::string, std::string> f;
  std::string line;
  for (int n = 0; n < 1000 && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() && sep == ": ") break;  // NRRD: a blank line ends the header
    // A header is text: vtkNrrdReader loops forever on a header line holding a NUL byte (found by
    // fuzz_volume), so no control byte reaches VTK's readers.
    for (unsigned char c : line)
      if (c < 0x20 && c != '\t') {
        char code[8];
        std::snprintf(code, sizeof code, "0x%02x", c);
        throw DataError(file, "",
                        "line " + std::to_string(n + 1) + " of the header holds a control byte (" +
                            code + "): not a text header");
      }
    const auto at = line.find(sep);
    if (at == std::string::npos) continue;
    std::string key = line.substr(0, at), value = line.substr(at + sep.size());
    while (!key.empty() && key.back() == ' ') key.pop_back();
    f[key] = value;
    if (key == last_key) break;
  }
  return f;
}

std::vector<double> numbers_in(const std::string& text) {
  std::string t = text;
  for (char& c : t)
    if (c == '(' || c == ')' || c == ',') c = ' ';
  std::istringstream s(t);
  std::vector<double> v;
  for (double x; s >> x;) v.push_back(x);
  return v;
}

// ---- header and data checks made before a VTK reader runs (issue 15: the readers trust a
// header's sizes, read "nan" spacing as 1, and fill a truncated compressed stream with zeros) ----

// Every number in `text` ("(1,0,0) (0,1,0)", "1 1 7"): a token that is not a finite number is an
// error naming `key`, not the end of the list (a "nan" spacing was read as no spacing, then 1).
std::vector<double> strict_numbers(const std::string& text, const std::string& file,
                                   const std::string& key) {
  std::string t = text;
  for (char& c : t)
    if (c == '(' || c == ')' || c == ',') c = ' ';
  std::istringstream s(t);
  std::vector<double> v;
  for (std::string token; s >> token;) {
    char* end = nullptr;
    const double x = std::strtod(token.c_str(), &end);
    if (*end != '\0' || !std::isfinite(x))
      throw DataError(file, "", "\"" + key + "\": \"" + token + "\" is not a finite number");
    v.push_back(x);
  }
  return v;
}

// A spacing field: `count` finite numbers, each > 0 (a zero or negative step is no voxel size;
// VTK's readers take it as given and NIfTI's as 1).
void check_spacing(const std::vector<double>& v, std::size_t count, const std::string& file,
                   const std::string& key) {
  if (v.size() != count)
    throw DataError(file, "", "\"" + key + "\" must give " + std::to_string(count) + " numbers");
  for (std::size_t a = 0; a < count; ++a)
    if (!(v[a] > 0 && std::isfinite(v[a]))) {
      char value[32];
      std::snprintf(value, sizeof value, "%g", v[a]);
      throw DataError(file, "",
                      "\"" + key + "\": the spacing along " + kAxisName[a] + " is " + value +
                          ", not a finite number > 0");
    }
}

// Voxels of `dims` against the voxel limit (the product saturates instead of wrapping).
void check_voxels(const std::vector<double>& dims, const std::string& file) {
  std::array<std::int64_t, 3> n{};
  for (int a = 0; a < 3; ++a)
    n[a] = dims[a] < 9e18 ? static_cast<std::int64_t>(dims[a]) : INT64_MAX;
  check_limit(kVoxelLimit, saturating_product(n), file);
}

// Bytes a gzip (or zlib, `gzip` false) stream of `in` from `at` inflates to. The stream is read
// to its end so that zlib checks its checksum (adler-32, or gzip's CRC-32 and length), stopping
// early only when it inflates to far more than `enough`. Throws when the stream is corrupt, fails
// its checksum, or the file ends inside it: zlib's readers in VTK take the bytes that did inflate
// and leave the rest of the voxels 0.
std::uint64_t inflated_length(const std::filesystem::path& path, std::uint64_t at,
                              std::uint64_t enough, bool gzip) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(at));
  z_stream z{};
  // 15 + 32: zlib or gzip header, detected; 15: zlib only.
  if (inflateInit2(&z, gzip ? 15 + 32 : 15) != Z_OK) throw Error(file + ": zlib failed to start");
  std::vector<unsigned char> src(1 << 16), dst(1 << 18);
  // Past this the data is more than the sizes need; what follows is not read by VTK either.
  const std::uint64_t far_more = enough + 4 * dst.size();
  std::uint64_t out = 0;
  int rc = Z_OK;
  bool file_ended = false;
  while (out <= far_more && rc != Z_STREAM_END) {
    if (z.avail_in == 0) {
      in.read(reinterpret_cast<char*>(src.data()), static_cast<std::streamsize>(src.size()));
      z.avail_in = static_cast<uInt>(in.gcount());
      z.next_in = src.data();
      if (z.avail_in == 0) {
        file_ended = true;
        break;
      }
    }
    z.avail_out = static_cast<uInt>(dst.size());
    z.next_out = dst.data();
    rc = inflate(&z, Z_NO_FLUSH);
    out += dst.size() - z.avail_out;
    if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR) {
      inflateEnd(&z);
      throw DataError(file, "",
                      std::string("the compressed data is corrupt (zlib: ") +
                          (z.msg ? z.msg : "error " + std::to_string(rc)) + ")");
    }
  }
  inflateEnd(&z);
  if (file_ended && out >= enough)
    throw DataError(file, "",
                    "the compressed data ends before its checksum (truncated?): " +
                        std::to_string(out) + " bytes inflated");
  return out;
}

void check_inflated(const std::filesystem::path& path, std::uint64_t at, double need, bool gzip) {
  const auto got = inflated_length(path, at, static_cast<std::uint64_t>(need), gzip);
  if (static_cast<double>(got) < need)
    throw DataError(path.string(), "",
                    "the compressed data inflates to " + std::to_string(got) +
                        " bytes, its sizes need " + std::to_string(static_cast<long long>(need)) +
                        " (truncated?)");
}

// Where a NRRD's (or MetaImage's) attached data starts: after the blank line (NRRD) or the
// ElementDataFile line (MetaImage).
std::uint64_t data_start(const std::string& file, bool nrrd) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  while (std::getline(in, line)) {
    if (nrrd ? (line.empty() || line == "\r") : line.rfind("ElementDataFile", 0) == 0) break;
  }
  const auto at = in.tellg();
  return at < 0 ? std::filesystem::file_size(file) : static_cast<std::uint64_t>(at);
}

// An ASCII-encoded NRRD's voxels, read here: vtkNrrdReader takes its text for raw bytes.
vtkSmartPointer<vtkImageData> read_ascii_nrrd(const std::string& file,
                                              const std::vector<double>& sizes) {
  std::ifstream in(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(data_start(file, true)));
  const auto count = static_cast<vtkIdType>(sizes[0] * sizes[1] * sizes[2]);
  vtkNew<vtkDoubleArray> values;
  values->SetNumberOfTuples(count);
  std::string token;
  for (vtkIdType n = 0; n < count; ++n) {
    if (!(in >> token))
      throw DataError(file, "",
                      "the ASCII data has " + std::to_string(n) + " values, its sizes need " +
                          std::to_string(count));
    char* end = nullptr;
    const double x = std::strtod(token.c_str(), &end);
    if (*end != '\0' || !std::isfinite(x))
      throw DataError(
          file, "",
          "value " + std::to_string(n) + " of the ASCII data, \"" + token + "\", is not a number");
    values->SetValue(n, x);
  }
  if (in >> token)
    throw DataError(
        file, "",
        "the ASCII data holds more values than its sizes (" + std::to_string(count) + ")");
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(static_cast<int>(sizes[0]), static_cast<int>(sizes[1]),
                       static_cast<int>(sizes[2]));
  image->GetPointData()->SetScalars(values);
  return image;
}

// NIfTI-1 (348-byte) and NIfTI-2 (540-byte) headers: dim[0] in 1..7 and dims 1..3 >= 1 before
// vtkNIFTIImageReader runs (dim[3] = 0 crashes it), and the voxels within the limit.
void check_nifti_header(const std::filesystem::path& path) {
  const std::string file = path.string();
  unsigned char h[540] = {};
  int got = 0;
  if (gzFile g = gzopen(file.c_str(), "rb")) {  // reads plain files too
    got = gzread(g, h, sizeof h);
    gzclose(g);
  }
  const auto i32 = [&](int at, bool swap) {
    std::uint32_t v;
    std::memcpy(&v, h + at, 4);
    if (swap) v = __builtin_bswap32(v);
    return static_cast<std::int32_t>(v);
  };
  int version = 0;
  bool swap = false;
  for (bool s : {false, true}) {
    if (got >= 348 && i32(0, s) == 348) version = 1, swap = s;
    if (got >= 540 && i32(0, s) == 540) version = 2, swap = s;
  }
  if (version == 0) throw DataError(file, "", "not a NIfTI file (sizeof_hdr is not 348 or 540)");
  std::int64_t dim[8];
  for (int a = 0; a < 8; ++a) {
    if (version == 1) {
      std::uint16_t v;
      std::memcpy(&v, h + 40 + 2 * a, 2);
      if (swap) v = __builtin_bswap16(v);
      dim[a] = static_cast<std::int16_t>(v);
    } else {
      std::uint64_t v;
      std::memcpy(&v, h + 16 + 8 * a, 8);
      if (swap) v = __builtin_bswap64(v);
      dim[a] = static_cast<std::int64_t>(v);
    }
  }
  if (dim[0] < 3 || dim[0] > 7)
    throw DataError(file, "",
                    "dim[0] is " + std::to_string(dim[0]) + ": a label volume has 3 dimensions");
  for (int a = 1; a <= 3; ++a)
    if (dim[a] < 1)
      throw DataError(file, "",
                      "dim[" + std::to_string(a) + "] is " + std::to_string(dim[a]) +
                          ": every axis needs at least one voxel");
  check_limit(kVoxelLimit, saturating_product({dim[1], dim[2], dim[3]}), file);
  // pixdim and the qform and sform numbers: VTK's reader passes NaN through to the geometry, and
  // NIfTI's own rule reads a pixdim <= 0 as 1.
  const auto real = [&](int at) {
    if (version == 1) {
      std::uint32_t v;
      std::memcpy(&v, h + at, 4);
      if (swap) v = __builtin_bswap32(v);
      float f;
      std::memcpy(&f, &v, 4);
      return static_cast<double>(f);
    }
    std::uint64_t v;
    std::memcpy(&v, h + at, 8);
    if (swap) v = __builtin_bswap64(v);
    double d;
    std::memcpy(&d, &v, 8);
    return d;
  };
  const int size = version == 1 ? 4 : 8;
  std::vector<double> pixdim(3);
  for (int a = 0; a < 3; ++a) pixdim[a] = real((version == 1 ? 76 : 104) + size * (a + 1));
  check_spacing(pixdim, 3, file, "pixdim[1..3]");
  // quatern_b .. qoffset_z when qform_code > 0, srow_x, srow_y, srow_z when sform_code > 0.
  const char* const names[] = {"quatern_b", "quatern_c", "quatern_d", "qoffset_x", "qoffset_y",
                               "qoffset_z", "srow_x",    "srow_y",    "srow_z"};
  const auto code = [&](int at) {
    if (version == 2) return i32(at, swap);
    std::uint16_t v;
    std::memcpy(&v, h + at, 2);
    if (swap) v = __builtin_bswap16(v);
    return static_cast<std::int32_t>(static_cast<std::int16_t>(v));
  };
  const bool qform = code(version == 1 ? 252 : 344) > 0, sform = code(version == 1 ? 254 : 348) > 0;
  const int first = version == 1 ? 256 : 352;
  for (int n = 0; n < 18; ++n)
    if ((n < 6 ? qform : sform) && !std::isfinite(real(first + size * n)))
      throw DataError(file, "",
                      std::string("\"") + names[n < 6 ? n : 6 + (n - 6) / 4] +
                          "\" holds a number that is not finite");
}

// A VTI's WholeExtent within the voxel limit before vtkXMLImageDataReader allocates for it.
void check_vti_header(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  std::string head(65536, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  // The geometry of <ImageData>: vtkXMLImageDataReader reads "nan 1 1" as no Spacing (then 1 1 1).
  if (const std::size_t tag = head.find("<ImageData"); tag != std::string::npos) {
    const std::string attrs = head.substr(tag, head.find('>', tag) - tag);
    for (const char* name : {"Spacing", "Origin", "Direction"}) {
      const std::string k = std::string(" ") + name + "=\"";
      const std::size_t from = attrs.find(k);
      if (from == std::string::npos) continue;
      const std::size_t to = attrs.find('"', from + k.size());
      const std::vector<double> v =
          strict_numbers(attrs.substr(from + k.size(), to - from - k.size()), file, name);
      if (name[0] == 'S') check_spacing(v, 3, file, name);
      if (v.size() != (name[0] == 'D' ? 9u : 3u))
        throw DataError(
            file, "",
            std::string("\"") + name + "\" must give " + (name[0] == 'D' ? "9" : "3") + " numbers");
    }
  }
  const std::string key = "WholeExtent=\"";
  const std::size_t at = head.find(key);
  if (at == std::string::npos) return;  // the reader says what is missing
  const std::size_t end = head.find('"', at + key.size());
  if (end == std::string::npos) return;
  const std::vector<double> e =
      strict_numbers(head.substr(at + key.size(), end - at - key.size()), file, "WholeExtent");
  if (e.size() != 6) throw DataError(file, "", "\"WholeExtent\" must give six whole numbers");
  std::vector<double> dims(3);
  for (int a = 0; a < 3; ++a) {
    dims[a] = e[2 * a + 1] - e[2 * a] + 1;
    if (!(dims[a] >= 1) || e[2 * a] != std::floor(e[2 * a]) || dims[a] != std::floor(dims[a]))
      throw DataError(file, "", "\"WholeExtent\" must give six whole numbers, lo <= hi");
  }
  check_voxels(dims, file);
}

// A raw NRRD with its data in the same file must hold sizes x bytes per voxel after the header:
// vtkNrrdReader reads a shorter file without a word.
void check_raw_nrrd_length(const std::string& file, const std::map<std::string, std::string>& h,
                           const std::vector<double>& sizes) {
  const std::string& encoding = h.at("encoding");
  const bool gzip = encoding == "gzip" || encoding == "gz";
  if ((encoding != "raw" && !gzip) || h.count("data file") || h.count("datafile")) return;
  const std::string& t = h.at("type");
  const std::map<std::string, int> bytes = {
      {"uchar", 1},    {"uint8", 1},   {"uint8_t", 1},  {"unsigned char", 1}, {"signed char", 1},
      {"int8", 1},     {"int8_t", 1},  {"short", 2},    {"ushort", 2},        {"int16", 2},
      {"uint16", 2},   {"int16_t", 2}, {"uint16_t", 2}, {"int", 4},           {"uint", 4},
      {"int32", 4},    {"uint32", 4},  {"int32_t", 4},  {"uint32_t", 4},      {"float", 4},
      {"longlong", 8}, {"int64", 8},   {"uint64", 8},   {"int64_t", 8},       {"uint64_t", 8},
      {"double", 8}};
  const auto b = bytes.find(t);
  if (b == bytes.end()) return;  // VTK's reader judges the rest
  if (gzip) {
    check_inflated(file, data_start(file, true), sizes[0] * sizes[1] * sizes[2] * b->second, true);
    return;
  }
  std::ifstream in(file, std::ios::binary);
  std::string line;
  while (std::getline(in, line) && !(line.empty() || line == "\r")) {
  }
  const auto start = in.tellg();
  in.seekg(0, std::ios::end);
  const double have = in && start >= 0 ? static_cast<double>(in.tellg() - start) : 0;
  const double need = sizes[0] * sizes[1] * sizes[2] * b->second;
  if (have < need)
    throw DataError(file, "",
                    "the raw data is " + std::to_string(static_cast<long long>(have)) +
                        " bytes, its sizes need " + std::to_string(static_cast<long long>(need)));
}

// MetaIO reads a short or missing data file with only a message on the console (and leaves the
// rest of the voxels uninitialised): the header and the data's length are checked first.
void check_metaimage_header(const std::filesystem::path& path,
                            const std::map<std::string, std::string>& h) {
  const std::string file = path.string();
  const auto get = [&](const char* key) {
    const auto it = h.find(key);
    return it == h.end() ? std::string() : it->second;
  };
  const std::vector<double> n = numbers_in(get("DimSize"));
  if (numbers_in(get("NDims")) != std::vector<double>{3} || n.size() != 3)
    throw DataError(file, "", "a label volume is a 3-D MetaImage (NDims = 3, three DimSize)");
  for (double x : n)
    if (!(x >= 1 && x < 1e9) || x != std::floor(x))
      throw DataError(file, "", "DimSize must be three positive whole numbers");
  check_voxels(n, file);
  for (const char* key : {"ElementSpacing", "ElementSize", "Offset", "Origin", "Position"}) {
    const auto it = h.find(key);
    if (it == h.end()) continue;
    const std::vector<double> v = strict_numbers(it->second, file, key);
    if (v.size() != 3) throw DataError(file, "", std::string(key) + " must give three numbers");
    if (key[0] == 'E') check_spacing(v, 3, file, key);
  }
  for (const char* key : {"TransformMatrix", "Rotation", "Orientation"})
    if (const auto it = h.find(key);
        it != h.end() && strict_numbers(it->second, file, key).size() != 9)
      throw DataError(file, "", std::string(key) + " must give nine numbers");
  const std::string type = get("ElementType"), where = get("ElementDataFile");
  if (type.empty() || where.empty())
    throw DataError(file, "", "the MetaImage header has no ElementType or no ElementDataFile");
  const std::string compressed = get("CompressedData");
  const bool zlib = compressed == "True" || compressed == "true";
  if (where == "LIST" || where.find('%') != std::string::npos || (zlib && where != "LOCAL"))
    return;  // VTK's reader judges these
  const std::map<std::string, int> bytes = {
      {"MET_CHAR", 1},      {"MET_UCHAR", 1},     {"MET_SHORT", 2}, {"MET_USHORT", 2},
      {"MET_INT", 4},       {"MET_UINT", 4},      {"MET_FLOAT", 4}, {"MET_DOUBLE", 8},
      {"MET_LONG_LONG", 8}, {"MET_ULONG_LONG", 8}};
  const auto b = bytes.find(type);
  const std::string channels = get("ElementNumberOfChannels");
  if (b == bytes.end() || (!channels.empty() && channels != "1")) return;
  if (zlib) {
    check_inflated(path, data_start(file, false), n[0] * n[1] * n[2] * b->second, false);
    return;
  }
  double have = 0;
  if (where == "LOCAL") {
    std::ifstream in(path, std::ios::binary);
    std::string line;
    while (std::getline(in, line) && line.rfind("ElementDataFile", 0) != 0) {
    }
    const auto start = in.tellg();
    in.seekg(0, std::ios::end);
    have = in && start >= 0 ? static_cast<double>(in.tellg() - start) : 0;
  } else {
    const std::filesystem::path raw = path.parent_path() / where;
    if (!std::filesystem::exists(raw))
      throw DataError(file, "", "its data file " + raw.string() + " does not exist");
    check_input_file(raw);
    have = static_cast<double>(std::filesystem::file_size(raw));
  }
  const double need = n[0] * n[1] * n[2] * b->second;
  if (have < need)
    throw DataError(file, "",
                    "the data is " + std::to_string(static_cast<long long>(have)) +
                        " bytes, DimSize needs " + std::to_string(static_cast<long long>(need)));
}

LabelImage read_image(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  const std::string ext = lower_extension(path);
  check_input_file(path);
  LabelImage im;
  vtkImageData* data = nullptr;
  vtkSmartPointer<vtkAlgorithm> keep;
  glm::dmat4 world(1.0);  // applied after origin + direction * spacing (NIfTI's qform / sform)
  std::optional<glm::dmat3> directions;  // unit axis directions, when VTK's reader drops them
  struct Geometry {
    std::array<int, 3> dims{};
    glm::dmat3 A{1.0};
    Point origin{0.0};
  };
  std::optional<Geometry> nrrd;               // all of it from a NRRD header
  vtkSmartPointer<vtkImageData> ascii_image;  // an ASCII NRRD's voxels, read here
  if (ext == ".nrrd" || ext == ".nhdr") {
    auto r = vtkSmartPointer<vtkNrrdReader>::New();
    if (!r->CanReadFile(file.c_str())) throw DataError(file, "", "not a NRRD file");
    // vtkNrrdReader keeps only the lengths of "space directions", and takes a first axis of 9 or
    // fewer samples for vector components; the geometry is read from the header here. It is
    // checked before VTK reads the data: vtkNrrdReader crashes on a header without sizes.
    const auto h = header_fields(file, ": ", "");
    const auto dim = h.find("dimension"), sizes = h.find("sizes");
    if (dim == h.end() || sizes == h.end() || numbers_in(dim->second) != std::vector<double>{3} ||
        strict_numbers(sizes->second, file, "sizes").size() != 3)
      throw DataError(file, "", "a label volume is a 3-D NRRD (dimension: 3, three sizes)");
    const std::vector<double> n = strict_numbers(sizes->second, file, "sizes");
    for (double x : n)
      if (!(x >= 1 && x < 1e9) || x != std::floor(x))
        throw DataError(file, "", "\"sizes\" must be three positive whole numbers");
    check_voxels(n, file);
    if (h.find("type") == h.end() || h.find("encoding") == h.end())
      throw DataError(file, "", "the NRRD header has no \"type\" or no \"encoding\"");
    check_raw_nrrd_length(file, h, n);
    const std::string encoding = h.at("encoding");
    if ((encoding == "ascii" || encoding == "text" || encoding == "txt") && !h.count("data file") &&
        !h.count("datafile")) {
      ascii_image = read_ascii_nrrd(file, n);
      data = ascii_image;
    } else {
      r->SetFileName(file.c_str());
      run_reader(r, file);
      data = r->GetOutput(), keep = r;
    }
    nrrd.emplace();
    for (int a = 0; a < 3; ++a) nrrd->dims[a] = static_cast<int>(n[a]);
    if (auto it = h.find("space directions"); it != h.end()) {
      const std::vector<double> v = strict_numbers(it->second, file, "space directions");
      if (v.size() != 9)
        throw DataError(file, "", "\"space directions\" must give three vectors of three numbers");
      for (int a = 0; a < 3; ++a) {
        nrrd->A[a] = Vector(v[3 * a], v[3 * a + 1], v[3 * a + 2]);
        if (!(glm::length(nrrd->A[a]) > 0))
          throw DataError(file, "",
                          std::string("\"space directions\": the vector of axis ") + kAxisName[a] +
                              " is zero (a spacing > 0 is its length)");
      }
    } else if (auto sp = h.find("spacings"); sp != h.end()) {
      const std::vector<double> v = strict_numbers(sp->second, file, "spacings");
      check_spacing(v, 3, file, "spacings");
      for (int a = 0; a < 3; ++a) nrrd->A[a][a] = v[a];
    }
    if (auto it = h.find("space origin"); it != h.end()) {
      const std::vector<double> v = strict_numbers(it->second, file, "space origin");
      if (v.size() != 3) throw DataError(file, "", "\"space origin\" must give three numbers");
      nrrd->origin = Point(v[0], v[1], v[2]);
    }
    if (auto it = h.find("space"); it != h.end()) {
      im.flip_j = it->second == "left-anterior-superior" || it->second == "LAS" ||
                  it->second == "3D-left-handed";
      if (it->second == "left-posterior-superior" || it->second == "LPS") im.frame = "LPS";
      if (it->second == "right-anterior-superior" || it->second == "RAS") im.frame = "RAS";
    }
  } else if (ext == ".nii" || name.ends_with(".nii.gz")) {
    auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();
    im.frame = "RAS";  // NIfTI's world coordinates (qform, sform) are RAS
    if (!r->CanReadFile(file.c_str())) {
      // A gzip stream that is corrupt or fails its CRC reads as no header at all: say why.
      if (ext != ".nii") (void)inflated_length(path, 0, std::uint64_t{1} << 32, true);
      throw DataError(file, "", "not a NIfTI file");
    }
    check_nifti_header(path);
    r->SetFileName(file.c_str());
    run_reader(r, file);
    data = r->GetOutput(), keep = r;
    vtkNIFTIImageHeader* h = r->GetNIFTIHeader();
    // As MetaIO, the NIfTI reader reads a short file without a word (uninitialised voxels).
    if (h) {
      double need = static_cast<double>(h->GetVoxOffset());
      double voxels = 1;
      for (int a = 1; a <= std::max<vtkTypeInt64>(1, std::min<vtkTypeInt64>(h->GetDim(0), 7)); ++a)
        voxels *= static_cast<double>(std::max<vtkTypeInt64>(1, h->GetDim(a)));
      need += voxels * h->GetBitPix() / 8;
      // .nii.gz: the whole file is one gzip stream, cut short or not.
      if (ext != ".nii") check_inflated(path, 0, need, true);
      const double have =
          ext != ".nii" ? need : static_cast<double>(std::filesystem::file_size(path));
      if (have < need)
        throw DataError(file, "",
                        "the file is " + std::to_string(static_cast<long long>(have)) +
                            " bytes, its header needs " +
                            std::to_string(static_cast<long long>(need)));
    }
    vtkMatrix4x4* m = h && h->GetSFormCode() > 0   ? r->GetSFormMatrix()
                      : h && h->GetQFormCode() > 0 ? r->GetQFormMatrix()
                                                   : nullptr;
    if (m)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) world[b][a] = m->GetElement(a, b);
    if (h) {
      const int units = h->GetXYZTUnits() & vtkNIFTIImageHeader::UnitsSpace;
      if (units == vtkNIFTIImageHeader::UnitsMeter) im.to_mm = 1000;
      if (units == vtkNIFTIImageHeader::UnitsMicron) im.to_mm = 1e-3;
      if (im.to_mm != 1)
        im.notes.push_back(std::string("coordinates converted from ") +
                           (im.to_mm > 1 ? "metres" : "microns") + " (xyzt_units) to mm");
      const double slope = h->GetSclSlope(), inter = h->GetSclInter();
      if (slope != 0 && (slope != 1 || inter != 0))
        im.notes.push_back("scl_slope " + std::to_string(slope) + " and scl_inter " +
                           std::to_string(inter) +
                           " are not applied: labels are the values as stored");
    }
  } else if (ext == ".mha" || ext == ".mhd") {
    auto r = vtkSmartPointer<vtkMetaImageReader>::New();
    im.frame = "LPS";  // MetaImage's physical space is ITK's, LPS
    if (!r->CanReadFile(file.c_str())) throw DataError(file, "", "not a MetaImage file");
    const auto h = header_fields(file, " = ", "ElementDataFile");
    check_metaimage_header(path, h);
    r->SetFileName(file.c_str());
    run_reader(r, file);
    data = r->GetOutput(), keep = r;
    // vtkMetaImageReader ignores the orientation; its rows are the axes' directions.
    for (const char* key : {"TransformMatrix", "Rotation", "Orientation"})
      if (auto it = h.find(key); it != h.end()) {
        const std::vector<double> v = numbers_in(it->second);
        if (v.size() != 9) continue;
        glm::dmat3 D;
        for (int a = 0; a < 3; ++a) D[a] = Vector(v[3 * a], v[3 * a + 1], v[3 * a + 2]);
        directions = D;
        break;
      }
  } else if (ext == ".vti") {
    auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
    if (!r->CanReadFile(file.c_str())) throw DataError(file, "", "not a VTK XML ImageData file");
    check_vti_header(path);
    r->SetFileName(file.c_str());
    run_reader(r, file);
    data = r->GetOutput(), keep = r;
  } else {
    throw DataError(file, "", "unknown label volume format \"" + ext + "\"");
  }
  if (!data || !data->GetPointData() || !data->GetPointData()->GetScalars())
    throw DataError(file, "", "the image has no voxel values");
  vtkDataArray* s = data->GetPointData()->GetScalars();
  im.scalars = s;
  im.components = s->GetNumberOfComponents();
  if (nrrd) {
    im.dims = nrrd->dims, im.A = nrrd->A, im.origin = nrrd->origin;
    if (static_cast<std::size_t>(s->GetNumberOfTuples()) * im.components !=
        static_cast<std::size_t>(im.dims[0]) * im.dims[1] * im.dims[2])
      throw DataError(file, "", "the image's voxel count does not match its sizes");
  } else {
    if (im.components != 1)
      throw DataError(
          file, "",
          "a label volume has one value per voxel, this one has " + std::to_string(im.components));
    int ext6[6];
    data->GetExtent(ext6);
    for (int a = 0; a < 3; ++a) im.dims[a] = ext6[2 * a + 1] - ext6[2 * a] + 1;
    if (static_cast<std::size_t>(s->GetNumberOfTuples()) !=
        static_cast<std::size_t>(im.dims[0]) * im.dims[1] * im.dims[2])
      throw DataError(file, "", "the image's voxel count does not match its size");
    double sp[3], o[3];
    data->GetSpacing(sp);
    data->GetOrigin(o);
    glm::dmat3 D(1.0);
    if (directions) {
      D = *directions;
    } else {
      const vtkMatrix3x3* m = data->GetDirectionMatrix();
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) D[b][a] = m->GetElement(a, b);
    }
    for (int a = 0; a < 3; ++a) {
      if (!(std::abs(sp[a]) > 0) || !std::isfinite(sp[a]))
        throw DataError(file, "", std::string("the spacing along ") + kAxisName[a] + " is zero");
      im.A[a] = D[a] * sp[a];
    }
    // An extent that does not start at 0 shifts the first voxel.
    const Point first = Point(o[0], o[1], o[2]) + im.A * Vector(ext6[0], ext6[2], ext6[4]);
    const glm::dmat3 R(world);
    im.A = R * im.A;
    im.origin = R * first + Vector(world[3]);
    im.A *= im.to_mm, im.origin *= im.to_mm;
  }
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(glm::length(im.A[a])) || !std::isfinite(glm::length(im.origin)))
      throw DataError(file, "", "the image's geometry is not finite");
  if (std::abs(glm::determinant(im.A)) == 0)
    throw DataError(file, "", "the image's axes are not independent (zero voxel volume)");
  return im;
}

// One closed loop of a slice's mask, in the slice's index coordinates (b, c).
struct Loop {
  std::vector<std::array<double, 2>> points;
  double area = 0;  // > 0 counter-clockwise: an outer boundary; < 0 a hole
};

// Marching squares at 0.5 on a binary mask of nb x nc pixels (b fastest): every loop, each
// running with the mask on its left. Saddle cells keep their two set corners apart (the mask is
// 4-connected), as scikit-image's find_contours does by default.
std::vector<Loop> marching_squares(const std::vector<unsigned char>& mask, int nb, int nc) {
  const int W = nb + 2, H = nc + 2;  // padded by one unset pixel on every side
  const auto at = [&](int b, int c) -> bool {
    b -= 1, c -= 1;
    return b >= 0 && c >= 0 && b < nb && c < nc && mask[static_cast<std::size_t>(c) * nb + b];
  };
  // Edge ids: 2 (c W + b) for the edge from (b, c) to (b + 1, c), + 1 for (b, c) to (b, c + 1).
  const auto hid = [&](int b, int c) { return 2 * (static_cast<long>(c) * W + b); };
  const auto vid = [&](int b, int c) { return 2 * (static_cast<long>(c) * W + b) + 1; };
  const auto mid = [&](long id) -> std::array<double, 2> {
    const long cell = id / 2;
    const double b = static_cast<double>(cell % W) - 1, c = static_cast<double>(cell / W) - 1;
    return id % 2 == 0 ? std::array<double, 2>{b + 0.5, c} : std::array<double, 2>{b, c + 0.5};
  };
  std::unordered_map<long, long> next;  // segment start edge -> end edge
  for (int c = 0; c + 1 < H; ++c)
    for (int b = 0; b + 1 < W; ++b) {
      // Corners counter-clockwise and the edge after each: (b,c) -e0- (b+1,c) -e1- (b+1,c+1)
      // -e2- (b,c+1) -e3- back.
      const bool s[4] = {at(b, c), at(b + 1, c), at(b + 1, c + 1), at(b, c + 1)};
      const long e[4] = {hid(b, c), vid(b + 1, c), hid(b, c + 1), vid(b, c)};
      const int n = s[0] + s[1] + s[2] + s[3];
      if (n == 0 || n == 4) continue;
      if (n == 2 && s[0] == s[2]) {
        // Saddle: a segment around each set corner q, from the edge after q to the edge before.
        for (int q = 0; q < 4; ++q)
          if (s[q]) next[e[q]] = e[(q + 3) % 4];
        continue;
      }
      // One crossing: it leaves the set run going counter-clockwise. Enter on the edge where
      // the corners go unset -> set, leave where they go set -> unset.
      long in = -1, out = -1;
      for (int q = 0; q < 4; ++q) {
        const bool a = s[q], z = s[(q + 1) % 4];
        if (!a && z) in = e[q];
        if (a && !z) out = e[q];
      }
      next[out] = in;
    }
  std::vector<Loop> loops;
  while (!next.empty()) {
    const long start = next.begin()->first;
    Loop L;
    long id = start;
    do {
      L.points.push_back(mid(id));
      const auto it = next.find(id);
      id = it->second;
      next.erase(it);
    } while (id != start && next.count(id));
    // A start that does not depend on the traversal: the highest point (largest c), the
    // rightmost of those (largest b). The contour pipeline puts v = 0 on the first contour's first
    // point, so this also fixes the solid's parameterisation.
    const auto first = std::max_element(
        L.points.begin(), L.points.end(),
        [](const auto& p, const auto& q) { return p[1] < q[1] || (p[1] == q[1] && p[0] < q[0]); });
    std::rotate(L.points.begin(), first, L.points.end());
    const std::size_t m = L.points.size();
    for (std::size_t j = 0; j < m; ++j) {
      const auto& p = L.points[j];
      const auto& q = L.points[(j + 1) % m];
      L.area += 0.5 * (p[0] * q[1] - q[0] * p[1]);
    }
    loops.push_back(std::move(L));
  }
  return loops;
}

struct LargestPiece {
  std::size_t kept = 0;  ///< voxels of the largest piece
  int pieces = 0;
};

// Keeps only the largest 26-connected piece of `mask` (1 = the label) and shrinks [lo, hi] to it.
LargestPiece keep_largest_piece(std::vector<unsigned char>& mask, const std::array<int, 3>& dims,
                                std::array<int, 3>& lo, std::array<int, 3>& hi) {
  const auto at = [&](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i;
  };
  // Flood from `seed`, setting every voxel of its piece from `from` to `to`; returns its size.
  std::vector<std::array<int, 3>> stack;
  const auto flood = [&](std::array<int, 3> seed, unsigned char from, unsigned char to) {
    std::size_t size = 0;
    stack.assign(1, seed);
    mask[at(seed[0], seed[1], seed[2])] = to;
    while (!stack.empty()) {
      const auto [i, j, k] = stack.back();
      stack.pop_back();
      ++size;
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int x = i + di, y = j + dj, z = k + dk;
            if (x < lo[0] || y < lo[1] || z < lo[2] || x > hi[0] || y > hi[1] || z > hi[2])
              continue;
            unsigned char& v = mask[at(x, y, z)];
            if (v != from) continue;
            v = to;
            stack.push_back({x, y, z});
          }
    }
    return size;
  };
  LargestPiece r;
  std::array<int, 3> best{};
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i)
        if (mask[at(i, j, k)] == 1) {
          const std::size_t size = flood({i, j, k}, 1, 2);
          ++r.pieces;
          if (size > r.kept) r.kept = size, best = {i, j, k};
        }
  if (r.pieces == 0) return r;
  flood(best, 2, 3);
  std::array<int, 3> nlo{dims}, nhi{-1, -1, -1};
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        unsigned char& v = mask[at(i, j, k)];
        v = v == 3;
        if (!v) continue;
        const int ijk[3] = {i, j, k};
        for (int a = 0; a < 3; ++a)
          nlo[a] = std::min(nlo[a], ijk[a]), nhi[a] = std::max(nhi[a], ijk[a]);
      }
  lo = nlo, hi = nhi;
  return r;
}

// Marching squares at 0.5 joins the midpoints between set and unset pixel centres, so its outline
// cuts every convex corner: it encloses less than the pixels do (2% less on TotalSegmentator's
// label 89, sections of about 30 pixels at 3 mm). Every pixel centre inside the outline is the
// label's (or a hole's, which the solid fills too), so that count is the slice's area as the voxels
// measure it. The outline is moved along its vertex normals by the one distance (in pixels) that
// makes its area that count; returns the distance (0 when the count is already met or a move of
// more than half a pixel would be needed, which a marching-squares outline never needs).
double match_pixel_area(Loop& loop) {
  auto& P = loop.points;
  const std::size_t n = P.size();
  if (n < 3) return 0;
  double ymin = INFINITY, ymax = -INFINITY;
  for (const auto& p : P) ymin = std::min(ymin, p[1]), ymax = std::max(ymax, p[1]);
  long long inside = 0;
  std::vector<double> xs;
  for (long long y = static_cast<long long>(std::ceil(ymin)); y <= ymax; ++y) {
    xs.clear();
    for (std::size_t k = 0; k < n; ++k) {
      const auto &a = P[k], &b = P[(k + 1) % n];
      // Half-open in y: a vertex on the row counts once. Marching-squares vertices sit at
      // half-integers along one axis, so a row never runs along an edge.
      if ((a[1] <= y) != (b[1] <= y))
        xs.push_back(a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2)
      inside += static_cast<long long>(std::floor(xs[k + 1])) -
                static_cast<long long>(std::ceil(xs[k])) + 1;
  }
  const double target = static_cast<double>(inside);
  std::vector<std::array<double, 2>> normal(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto &a = P[(k + n - 1) % n], &b = P[k], &c = P[(k + 1) % n];
    double nx = 0, ny = 0;
    const auto add_edge = [&](const std::array<double, 2>& from, const std::array<double, 2>& to) {
      const double dx = to[0] - from[0], dy = to[1] - from[1], l = std::hypot(dx, dy);
      if (l > 0) nx += dy / l, ny -= dx / l;  // outward for a counter-clockwise outline
    };
    add_edge(a, b);
    add_edge(b, c);
    const double l = std::hypot(nx, ny);
    normal[k] = l > 0 ? std::array<double, 2>{nx / l, ny / l} : std::array<double, 2>{0, 0};
  }
  const auto moved = [&](double d) {
    std::vector<std::array<double, 2>> Q(n);
    for (std::size_t k = 0; k < n; ++k)
      Q[k] = {P[k][0] + d * normal[k][0], P[k][1] + d * normal[k][1]};
    return Q;
  };
  double d = 0;
  for (int it = 0; it < 6; ++it) {
    const auto Q = moved(d);
    double L = 0;  // dA/dd: the perimeter
    for (std::size_t k = 0; k < n; ++k) L += bsolid::detail::section::dist(Q[k], Q[(k + 1) % n]);
    const double A = bsolid::detail::section::signed_area(Q);
    if (!(L > 0)) return 0;
    const double step = (target - A) / L;
    d += step;
    if (std::abs(step) < 1e-9) break;
  }
  if (!(std::abs(d) <= 0.5)) return 0;
  P = moved(d);
  loop.area = bsolid::detail::section::signed_area(P);
  return d;
}

// Each nonzero label's voxel count and index bounding box.
struct LabelStats {
  std::size_t voxels = 0;
  std::array<int, 3> lo{INT_MAX, INT_MAX, INT_MAX}, hi{-1, -1, -1};
};

// The volume's labels, with a DataError for a voxel that holds no whole number or for no label.
std::map<long long, LabelStats> label_stats(const LabelImage& im, const std::string& file) {
  const auto& dims = im.dims;
  std::map<long long, LabelStats> stats;
  long long last = 0;
  LabelStats* at = nullptr;  // the last label's entry: runs of one label need no map look-up
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const std::size_t n = im.index(i, j, k);
        const double x = im.value(n);
        if (x == 0) continue;  // most of a segmentation
        if (!(std::abs(x) < 9e15) || x != std::floor(x))
          throw DataError(file, "",
                          "voxel " + std::to_string(n) + " holds " + std::to_string(x) +
                              ": a label volume holds whole numbers");
        const auto l = static_cast<long long>(x);
        if (!at || l != last) at = &stats[l], last = l;
        ++at->voxels;
        const int ijk[3] = {i, j, k};
        for (int a = 0; a < 3; ++a)
          at->lo[a] = std::min(at->lo[a], ijk[a]), at->hi[a] = std::max(at->hi[a], ijk[a]);
      }
  if (stats.empty()) throw DataError(file, "", "the volume has no labelled voxel (all are 0)");
  return stats;
}

std::string labels_present(const std::map<long long, LabelStats>& stats) {
  std::string present;
  for (const auto& [l, st] : stats)
    present += (present.empty() ? "" : ", ") + std::to_string(l) + " (" +
               std::to_string(st.voxels) + " voxels)";
  return present;
}

// The image must be 3-D for any label.
void require_3d(const LabelImage& im, const std::string& file) {
  const auto& dims = im.dims;
  for (int a = 0; a < 3; ++a)
    if (dims[a] < 2)
      throw DataError(file, "",
                      "the volume has one slice along " + std::string(kAxisName[a]) + " (" +
                          std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " +
                          std::to_string(dims[2]) + " voxels): a solid needs a 3-D label");
}

void check_settings(const FitOptions& options, const std::string& file) {
  for (const auto& [key, value] : options.settings)
    if (key != "smoothing")
      throw DataError(file, "",
                      "unknown setting \"" + key + "\" for a label volume (known: smoothing)");
}

// The voxels of `mask` on each face of the image: [axis][0] on index 0, [axis][1] on the last
// index. Only the faces the bounding box [lo, hi] reaches can hold any, so only those are visited.
using FaceVoxels = std::array<std::array<std::size_t, 2>, 3>;
FaceVoxels face_voxels(const std::vector<unsigned char>& mask, const std::array<int, 3>& dims,
                       const std::array<int, 3>& lo, const std::array<int, 3>& hi) {
  FaceVoxels n{};
  for (int a = 0; a < 3; ++a)
    for (int end = 0; end < 2; ++end) {
      const int plane = end == 0 ? 0 : dims[a] - 1;
      if (plane != (end == 0 ? lo[a] : hi[a])) continue;
      const int b = a == 0 ? 1 : 0, c = a == 2 ? 1 : 2;
      for (int y = lo[c]; y <= hi[c]; ++y)
        for (int x = lo[b]; x <= hi[b]; ++x) {
          int ijk[3];
          ijk[a] = plane, ijk[b] = x, ijk[c] = y;
          n[a][end] +=
              mask[(static_cast<std::size_t>(ijk[2]) * dims[1] + ijk[1]) * dims[0] + ijk[0]];
        }
    }
  return n;
}

// "k = 25" in notes, "k=25" in the outputs.
std::string face_name(int axis, int end, const std::array<int, 3>& dims, const char* eq = " = ") {
  return kAxisName[axis] + std::string(eq) + std::to_string(end == 0 ? 0 : dims[axis] - 1);
}

// One label of the image, fitted: the contour pipeline on its slices, with the notes and the
// fidelity against its voxels' surface.
// The contour pipeline on one mask (a label, or one branch of it): a contour per slice along
// `axis`, the stack fitted, the notes, and the fidelity against the mask's own surface. `kept` is
// the mask's voxel count; the tip rule may clear end slices of `mask`.
FitResult fit_mask(const LabelImage& im, const std::filesystem::path& path, long long label,
                   const std::string& branch, std::vector<unsigned char>& mask,
                   std::array<int, 3> lo, std::array<int, 3> hi, std::size_t kept, int axis,
                   const std::string& axis_why, const std::string& axis_warning,
                   const std::string& pieces_warning, const FitOptions& options) {
  const std::string file = path.string();
  const auto& dims = im.dims;
  const std::string size =
      std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " + std::to_string(dims[2]);
  const std::string what = "label " + std::to_string(label) + (branch.empty() ? "" : " " + branch);
  const int b = axis == 0 ? 1 : 0, c = axis == 2 ? 1 : 2;  // the slice's own axes, in order
  const int nb = dims[b], nc = dims[c];

  // ---- a contour per slice ----
  ContourStack stack;
  stack.file = file;
  std::vector<int> slice_of, gaps, pieces_dropped, holes_dropped;
  double dropped_area = 0;
  std::vector<double> offsets;  // match_pixel_area's move of each slice's outline, pixels
  std::vector<std::vector<std::array<double, 2>>> outlines;  // each slice's, in pixels
  std::vector<std::size_t> slice_voxels;
  const double pixel_area = glm::length(glm::cross(im.A[b], im.A[c]));
  std::vector<unsigned char> sl(static_cast<std::size_t>(nb) * nc);
  for (int s = lo[axis]; s <= hi[axis]; ++s) {
    bool any = false;
    for (int y = 0; y < nc; ++y)
      for (int x = 0; x < nb; ++x) {
        int ijk[3];
        ijk[axis] = s, ijk[b] = x, ijk[c] = y;
        const unsigned char v =
            mask[(static_cast<std::size_t>(ijk[2]) * dims[1] + ijk[1]) * dims[0] + ijk[0]];
        sl[static_cast<std::size_t>(y) * nb + x] = v;
        any = any || v;
      }
    if (!any) {
      gaps.push_back(s);
      continue;
    }
    std::vector<Loop> loops = marching_squares(sl, nb, nc);
    const auto best = std::max_element(
        loops.begin(), loops.end(), [](const Loop& p, const Loop& q) { return p.area < q.area; });
    int pieces = 0, holes = 0;
    for (const Loop& L : loops) {
      if (&L == &*best) continue;
      (L.area > 0 ? pieces : holes) += 1;
      dropped_area += std::abs(L.area) * pixel_area;
    }
    if (pieces) pieces_dropped.push_back(s);
    if (holes) holes_dropped.push_back(s);
    offsets.push_back(match_pixel_area(*best));
    std::vector<Point> pts;
    pts.reserve(best->points.size());
    for (const auto& p : best->points) {
      double ijk[3];
      ijk[axis] = s, ijk[b] = p[0], ijk[c] = p[1];
      pts.push_back(im.physical(ijk[0], ijk[1], ijk[2]));
    }
    stack.contours.push_back(std::move(pts));
    slice_of.push_back(s);
    outlines.push_back(best->points);
    slice_voxels.push_back(std::count(sl.begin(), sl.end(), 1));
  }
  // A tip: an end slice whose section is under a quarter of the next one's and whose centroid lies
  // outside it or far to its side (TotalSegmentator's label 88 ends in one voxel 17 mm to the side
  // of the next slice's centroid, at the edge of its section). Following it bends the end of the
  // solid sideways by more than the slice spacing, which folds it; it is left out and said so.
  std::vector<int> tips;
  std::size_t tip_voxels = 0;
  for (int end = 0; end < 2 && stack.contours.size() > 3; ++end) {
    const std::size_t e = end ? stack.contours.size() - 1 : 0, next = end ? e - 1 : 1;
    const auto tip = bsolid::detail::section::area_centroid(outlines[e]);
    const auto next_section = bsolid::detail::section::area_centroid(outlines[next]);
    if (!(tip.area > 0) || !(next_section.area > 0)) continue;
    const bool inside = bsolid::detail::section::contains(outlines[next], tip.centroid);
    // Off the next section, or so far to its side that the axis would lean past 60 degrees.
    const double shift = glm::length((tip.centroid[0] - next_section.centroid[0]) * im.A[b] +
                                     (tip.centroid[1] - next_section.centroid[1]) * im.A[c]);
    const bool aside = !inside || shift > std::sqrt(3.0) * glm::length(im.A[axis]);
    if (tip.area >= 0.25 * next_section.area || !aside) continue;
    tips.push_back(slice_of[e]);
    tip_voxels += slice_voxels[e];
    for (int y = 0; y < nc; ++y)
      for (int x = 0; x < nb; ++x) {
        int ijk[3];
        ijk[axis] = slice_of[e], ijk[b] = x, ijk[c] = y;
        mask[(static_cast<std::size_t>(ijk[2]) * dims[1] + ijk[1]) * dims[0] + ijk[0]] = 0;
      }
    (end ? hi : lo)[axis] = slice_of[next];
    stack.contours.erase(stack.contours.begin() + static_cast<std::ptrdiff_t>(e));
    slice_of.erase(slice_of.begin() + static_cast<std::ptrdiff_t>(e));
    outlines.erase(outlines.begin() + static_cast<std::ptrdiff_t>(e));
    offsets.erase(offsets.begin() + static_cast<std::ptrdiff_t>(e));
    slice_voxels.erase(slice_voxels.begin() + static_cast<std::ptrdiff_t>(e));
  }
  // A dropout: a slice inside the stack whose section is under a tenth of both neighbours' (the
  // lumbar quadratus lumborum has a slice of 2 voxels between sections of 190 and 160). A solid
  // through it pinches to a waist, loses volume and folds; it is left out and bridged, as a slice
  // with no voxel is, and said so. Its voxels stay in the reference volume.
  std::vector<int> dropouts;
  for (std::size_t e = 1; e + 1 < stack.contours.size(); ++e) {
    const auto at = [&](std::size_t k) {
      return std::abs(bsolid::detail::section::area_centroid(outlines[k]).area);
    };
    const double here = at(e);
    if (!(here < 0.1 * at(e - 1) && here < 0.1 * at(e + 1))) continue;
    dropouts.push_back(slice_of[e]);
    const auto cut = static_cast<std::ptrdiff_t>(e);
    stack.contours.erase(stack.contours.begin() + cut);
    slice_of.erase(slice_of.begin() + cut);
    outlines.erase(outlines.begin() + cut);
    offsets.erase(offsets.begin() + cut);
    slice_voxels.erase(slice_voxels.begin() + cut);
    --e;
  }
  const std::size_t voxels = kept - tip_voxels;
  const std::string ax = kAxisName[axis];
  // The voxels of the end slices fill their slabs: the solid runs on to the slabs' outer faces,
  // half a slice beyond the end contours, by a copy of each end contour there. Then its volume
  // and the voxel count measure the same thing, also where the field of view cuts the muscle.
  {
    const Vector half = 0.5 * im.A[axis];
    std::vector<Point> first = stack.contours.front(), last = stack.contours.back();
    for (Point& x : first) x -= half;
    for (Point& x : last) x += half;
    stack.contours.insert(stack.contours.begin(), std::move(first));
    stack.contours.push_back(std::move(last));
    slice_of.insert(slice_of.begin(), slice_of.front());
    slice_of.push_back(slice_of.back());
  }
  const double pixel = std::sqrt(pixel_area);
  stack.outline_scale = pixel;
  stack.outline_what = "the in-plane pixel";
  stack.tolerance = 0.5 * pixel;
  stack.tolerance_what = "half the in-plane pixel";
  stack.fail_contour = [&](int i, const std::string& why) {
    throw DataError(file, "", "slice " + ax + " = " + std::to_string(slice_of[i]) + ": " + why);
  };
  stack.fail_stack = [&](const std::string& why) { throw DataError(file, "", what + ": " + why); };
  FitBlock block;
  stack.shape = choose_shape(block, options, kAxialDefaultDegrees, file);
  stack.smoothing = contour_smoothing(options, file);
  FitResult r = fit_contour_stack(stack, options);

  // ---- notes: what was read and every piece left out ----
  const double voxel_volume = std::abs(glm::determinant(im.A));
  auto& notes = r.report.notes;
  std::vector<std::string> ours;
  ours.push_back(what + ": " + std::to_string(voxels) + " of " + size + " voxels of " +
                 fixed(glm::length(im.A[0]), 3) + " x " + fixed(glm::length(im.A[1]), 3) + " x " +
                 fixed(glm::length(im.A[2]), 3) + " mm; sliced along " + ax + " (" + axis_why +
                 "): " + std::to_string(slice_of.size() - 2) + " contours, slices " +
                 std::to_string(slice_of.front()) + " to " + std::to_string(slice_of.back()) +
                 " (marching squares at 0.5)");
  if (!axis_warning.empty()) ours.push_back(axis_warning);
  if (!pieces_dropped.empty() || !holes_dropped.empty())
    ours.push_back("WARNING: kept the largest piece of each slice; left out " +
                   std::string(pieces_dropped.empty()
                                   ? ""
                                   : "other pieces on slices " + join_numbers(pieces_dropped)) +
                   (!pieces_dropped.empty() && !holes_dropped.empty() ? " and " : "") +
                   (holes_dropped.empty() ? "" : "holes on slices " + join_numbers(holes_dropped)) +
                   " (" + fixed(dropped_area, 1) + " mm^2 in all)");
  if (!offsets.empty()) {
    const auto [lo_d, hi_d] = std::minmax_element(offsets.begin(), offsets.end());
    double mean = 0;
    for (double d : offsets) mean += d;
    mean /= static_cast<double>(offsets.size());
    ours.push_back(
        "moved each outline along its normals so that it encloses the pixel centres of "
        "its slice (marching squares cuts the corners): " +
        fixed(mean, 3) + " pixels out on average (" + fixed(*lo_d, 3) + " to " + fixed(*hi_d, 3) +
        ")");
  }
  ours.push_back("the solid runs half a slice (" + fixed(0.5 * glm::length(im.A[axis]), 3) +
                 " mm) beyond the end contours, to the outer faces of the end slices, as the "
                 "voxels do");
  // A label on a face of the image (any of the six, not only the slicing axis's ends) runs on
  // beyond it: the field of view cut it there.
  const FaceVoxels on_face = face_voxels(mask, dims, lo, hi);
  for (int a = 0; a < 3; ++a)
    for (int end = 0; end < 2; ++end) {
      if (on_face[a][end] == 0) continue;
      r.report.cut_by_field_of_view = true;
      r.report.cut_faces.push_back(face_name(a, end, dims, "="));
      ours.push_back("WARNING: label " + std::to_string(label) + " touches the image's face " +
                     face_name(a, end, dims) + " (" + std::to_string(on_face[a][end]) +
                     " voxels on it): the field of view cuts the muscle there; the solid and the "
                     "reference volume are the part in view");
    }
  if (!tips.empty())
    ours.push_back("WARNING: left out the tip on slice" +
                   std::string(tips.size() > 1 ? "s " : " ") + join_numbers(tips) + " (" +
                   std::to_string(tip_voxels) +
                   " voxels): under a quarter of the next slice's section and off or far to its "
                   "side, it would bend the solid's end sideways and fold it; the reference volume "
                   "is the rest");
  if (!pieces_warning.empty()) ours.push_back(pieces_warning);
  if (!dropouts.empty())
    ours.push_back("WARNING: left out the contour" + std::string(dropouts.size() > 1 ? "s" : "") +
                   " of slice" + (dropouts.size() > 1 ? "s " : " ") + join_numbers(dropouts) +
                   ": under a tenth of both neighbouring slices' sections (a dropout of the "
                   "segmentation, or a waist thinner than the slices resolve); the solid bridges "
                   "it as it bridges a slice with no voxel, and its voxels stay in the reference "
                   "volume");
  if (!gaps.empty())
    ours.push_back("WARNING: slices " + join_numbers(gaps) + " have no voxel of label " +
                   std::to_string(label) + " between slices that have; the solid bridges them");
  if (branch.empty()) ours.insert(ours.begin(), im.notes.begin(), im.notes.end());
  notes.insert(notes.begin(), ours.begin(), ours.end());
  r.report.type = "label volume";
  r.report.frame = im.frame;
  r.report.name = path.filename().string() + " label " + std::to_string(label);
  r.report.source_volume = static_cast<double>(voxels) * voxel_volume;
  r.report.source_volume_what =
      std::to_string(voxels) + " voxels x " + fixed(voxel_volume, 4) + " mm^3";

  // ---- fidelity against the label's surface (marching cubes on the padded mask) ----
  // Only the label's bounding box, padded by one unlabelled voxel so that the surface closes.
  std::array<int, 3> box{};
  for (int a = 0; a < 3; ++a) box[a] = hi[a] - lo[a] + 3;
  vtkNew<vtkImageData> padded;
  padded->SetDimensions(box[0], box[1], box[2]);
  padded->SetOrigin(lo[0] - 1, lo[1] - 1, lo[2] - 1);  // in index units: points map as voxels do
  padded->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* pv = static_cast<unsigned char*>(padded->GetScalarPointer());
  std::fill(pv, pv + static_cast<std::size_t>(box[0]) * box[1] * box[2], 0);
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i)
        pv[(static_cast<std::size_t>(k - lo[2] + 1) * box[1] + j - lo[1] + 1) * box[0] + i - lo[0] +
           1] = mask[(static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i];
  vtkNew<vtkDiscreteMarchingCubes> mc;
  mc->SetInputData(padded);
  mc->SetValue(0, 1);
  mc->ComputeNormalsOff();
  mc->ComputeGradientsOff();
  mc->ComputeScalarsOff();
  mc->Update();
  vtkPolyData* surf = mc->GetOutput();
  std::vector<Point> verts(static_cast<std::size_t>(surf->GetNumberOfPoints()));
  for (vtkIdType n = 0; n < surf->GetNumberOfPoints(); ++n) {
    double p[3];
    surf->GetPoint(n, p);
    verts[n] = im.physical(p[0], p[1], p[2]);
  }
  std::vector<std::array<int, 3>> tris;
  vtkNew<vtkIdList> ids;
  vtkCellArray* polys = surf->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(ids);)
    if (ids->GetNumberOfIds() == 3)
      tris.push_back({static_cast<int>(ids->GetId(0)), static_cast<int>(ids->GetId(1)),
                      static_cast<int>(ids->GetId(2))});
  surface_fidelity(r.solid, verts, tris, r.report);
  r.report.surface_what = "the label's surface (discrete marching cubes)";
  return r;
}

// ---- branching: a label whose slices hold several pieces ----
// The pieces of each slice (4-connected, as marching squares separates them) are tracked from
// slice to slice by overlap, 26-connected as keep_largest_piece joins voxels: a piece and a piece
// of the next slice overlap when they come within one pixel of each other. A branch is a run of
// pieces, one per slice, each overlapping only the next and that one only it; where two merge into
// one, or one splits, the branches meet at the slab boundary between their slices, as the voxels
// do (each solid runs half a slice beyond its end contours), so no voxel is counted twice.
struct Branching : PieceGraph {
  // Per slice from lo[axis], the piece of each pixel of the in-plane bounding box (-1: none).
  std::vector<std::vector<int>> piece_at;
  std::array<int, 3> lo{}, hi{};
  int axis = 2;
};

Branching find_branches(const std::vector<unsigned char>& mask, const std::array<int, 3>& dims,
                        const std::array<int, 3>& lo, const std::array<int, 3>& hi, int axis,
                        std::size_t voxels) {
  Branching br;
  br.lo = lo, br.hi = hi, br.axis = axis;
  const int b = axis == 0 ? 1 : 0, c = axis == 2 ? 1 : 2;
  const int w = hi[b] - lo[b] + 1, h = hi[c] - lo[c] + 1;
  const auto voxel = [&](int s, int x, int y) {
    int ijk[3];
    ijk[axis] = s, ijk[b] = lo[b] + x, ijk[c] = lo[c] + y;
    return mask[(static_cast<std::size_t>(ijk[2]) * dims[1] + ijk[1]) * dims[0] + ijk[0]];
  };
  std::vector<std::pair<int, int>> stack;
  for (int s = lo[axis]; s <= hi[axis]; ++s) {
    std::vector<int> at(static_cast<std::size_t>(w) * h, -1);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (!voxel(s, x, y) || at[static_cast<std::size_t>(y) * w + x] >= 0) continue;
        const int id = static_cast<int>(br.pieces.size());
        br.pieces.push_back({s, 0.0, {}, {}, true});
        stack.assign(1, {x, y});
        at[static_cast<std::size_t>(y) * w + x] = id;
        while (!stack.empty()) {
          const auto [px, py] = stack.back();
          stack.pop_back();
          br.pieces[id].size += 1;
          const int nx[4] = {px - 1, px + 1, px, px}, ny[4] = {py, py, py - 1, py + 1};
          for (int q = 0; q < 4; ++q) {
            if (nx[q] < 0 || ny[q] < 0 || nx[q] >= w || ny[q] >= h) continue;
            int& a = at[static_cast<std::size_t>(ny[q]) * w + nx[q]];
            if (a >= 0 || !voxel(s, nx[q], ny[q])) continue;
            a = id;
            stack.push_back({nx[q], ny[q]});
          }
        }
      }
    // Overlaps with the slice below, within one pixel.
    if (!br.piece_at.empty()) {
      const auto& down = br.piece_at.back();
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const int a = at[static_cast<std::size_t>(y) * w + x];
          if (a < 0) continue;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int X = x + dx, Y = y + dy;
              if (X < 0 || Y < 0 || X >= w || Y >= h) continue;
              const int d = down[static_cast<std::size_t>(Y) * w + X];
              if (d >= 0) br.link(d, a);
            }
        }
    }
    br.piece_at.push_back(std::move(at));
  }
  br.prune(static_cast<double>(voxels), 9);
  return br;
}

// A branched label: each branch fitted as a label of its own, the regions "branch 1", ...
FitResult fit_branches(const LabelImage& im, const std::filesystem::path& path, long long label,
                       const Branching& br, int axis, const std::string& axis_why,
                       const std::string& axis_warning, const std::string& pieces_warning,
                       const FitOptions& options) {
  const auto& dims = im.dims;
  const int b = axis == 0 ? 1 : 0, c = axis == 2 ? 1 : 2;
  const int w = br.hi[b] - br.lo[b] + 1;
  const std::size_t nvox = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];

  FitResult all;
  std::vector<std::string> notes = im.notes;
  std::size_t total = 0;
  std::vector<std::string> branch_notes;
  double snapped = 0;
  bool unsnapped = false;
  for (std::size_t k = 0; k < br.branches.size(); ++k) {
    const auto& run = br.branches[k];
    const std::string name = "branch " + std::to_string(k + 1);
    std::vector<unsigned char> sub(nvox, 0);
    std::array<int, 3> lo{dims}, hi{-1, -1, -1};
    std::size_t voxels = 0;
    for (int n : run) {
      const auto& piece = br.pieces[n];
      const auto& at = br.piece_at[piece.slice - br.lo[axis]];
      for (std::size_t p = 0; p < at.size(); ++p) {
        if (at[p] != n) continue;
        int ijk[3];
        ijk[axis] = piece.slice, ijk[b] = br.lo[b] + static_cast<int>(p % w),
        ijk[c] = br.lo[c] + static_cast<int>(p / w);
        sub[(static_cast<std::size_t>(ijk[2]) * dims[1] + ijk[1]) * dims[0] + ijk[0]] = 1;
        for (int a = 0; a < 3; ++a)
          lo[a] = std::min(lo[a], ijk[a]), hi[a] = std::max(hi[a], ijk[a]);
      }
      voxels += static_cast<std::size_t>(piece.size);
    }
    FitResult r =
        fit_mask(im, path, label, name, sub, lo, hi, voxels, axis, axis_why, "", "", options);
    const auto [from, into] = br.neighbours(k);
    const std::string own = "label " + std::to_string(label) + " " + name + ": ";
    for (const auto& note : r.report.notes)
      branch_notes.push_back(note.rfind(own, 0) == 0 ? note : name + ": " + note);
    total += static_cast<std::size_t>(
        std::llround(*r.report.source_volume / std::abs(glm::determinant(im.A))));
    merge_branch_report(all.report, r.report, k == 0);
    // Where it meets other branches, its end face goes onto the slab boundary's plane, so that
    // neighbours meet on one plane.
    const Vector n = glm::normalize(glm::cross(im.A[b], im.A[c]));
    for (int end = 0; end < 2; ++end) {
      if ((end == 0 ? from : into).empty()) continue;
      double ijk[3] = {0, 0, 0};
      ijk[axis] = end == 0 ? br.pieces[run.front()].slice - 0.5 : br.pieces[run.back()].slice + 0.5;
      const auto moved = snap_junction(r.solid, im.physical(ijk[0], ijk[1], ijk[2]), n).moved;
      if (moved)
        snapped = std::max(snapped, *moved);
      else
        unsnapped = true;
    }
    all.regions.push_back({name, std::move(r.solid)});
  }
  std::size_t dropped = 0;
  std::vector<int> dropped_slices;
  for (const auto& piece : br.pieces)
    if (!piece.kept) {
      dropped += static_cast<std::size_t>(piece.size);
      if (dropped_slices.empty() || dropped_slices.back() != piece.slice)
        dropped_slices.push_back(piece.slice);
    }
  notes.push_back("label " + std::to_string(label) + " branches: its slices hold several pieces, " +
                  "tracked from slice to slice by overlap into " +
                  std::to_string(br.branches.size()) + " branches, each a solid (" +
                  br.layout("slices") +
                  "); where branches meet they share the slab boundary between their slices, so "
                  "the solids' union counts every voxel once");
  notes.push_back(unsnapped
                      ? std::string("WARNING: an end face where branches meet is not a "
                                    "clamped layer; it lies near, not on, the slab boundary")
                      : "where branches meet, each one's end layer of control points was "
                        "moved onto the plane of the slab boundary (at most " +
                            fixed(snapped, 4) + " mm), so their end faces lie in that one plane");
  if (dropped)
    notes.push_back("WARNING: left out " + std::to_string(dropped) +
                    " voxels in pieces on slices " + join_numbers(dropped_slices) +
                    " that form no branch (fewer than " + std::to_string(kBranchMinSlices) +
                    " slices, under " + fixed(100 * kBranchMinFraction, 0) +
                    "% of the label's voxels, or under 9 pixels a slice); the reference volume is "
                    "the rest");
  if (!axis_warning.empty()) notes.push_back(axis_warning);
  if (!pieces_warning.empty()) notes.push_back(pieces_warning);
  notes.insert(notes.end(), branch_notes.begin(), branch_notes.end());
  const double voxel_volume = std::abs(glm::determinant(im.A));
  all.report.notes = std::move(notes);
  all.report.type = "label volume";
  all.report.frame = im.frame;
  all.report.name = path.filename().string() + " label " + std::to_string(label);
  all.report.source_volume = static_cast<double>(total) * voxel_volume;
  all.report.source_volume_what = std::to_string(total) + " voxels in " +
                                  std::to_string(br.branches.size()) + " branches x " +
                                  fixed(voxel_volume, 4) + " mm^3";
  if (all.report.data_distance_max) all.report.data_distance_what += " (largest over the branches)";
  all.report.surface_what =
      "each branch's own voxels' surface (discrete marching cubes; largest over the branches)";
  all.solid = all.regions.front().solid;
  return all;
}

// A face section of at least this fraction of the label's mean section across that axis is a cut
// across the muscle (slice along that axis); below it, a graze of its side or of a tapering end.
// Measured (docs/formats/volumes.md): the shared real muscles cut by the view have 0.52 to 2.07 on
// those faces, the real grazes 0.01 to 0.09, a long label poking one pixel column out 0.18.
constexpr double kCutSection = 0.25;
// A principal axis farther than this from every image axis makes the slices oblique sections.
constexpr double kObliqueDegrees = 30;

struct SlicingAxis {
  int axis = 2;
  std::string why;      // for the "sliced along" note
  std::string warning;  // the muscle is oblique to the image, or empty
};

// The image axis to slice a label along (its largest piece `mask` in [lo, hi], `kept` voxels):
// --slice-axis; else the axis the field of view cuts it across (its voxels on a face across that
// axis are a sizeable section, kCutSection: the muscle runs on beyond the face, so it runs along
// that axis, whatever its part in view looks like); else the image axis nearest its principal
// axis (the largest-eigenvalue eigenvector of its voxel centres' covariance in millimetres).
SlicingAxis slicing_axis(const LabelImage& im, const std::vector<unsigned char>& mask,
                         const std::array<int, 3>& lo, const std::array<int, 3>& hi,
                         std::size_t kept, long long label, const FitOptions& options) {
  const auto& dims = im.dims;
  // The principal axis; index offsets from lo keep the sums small.
  glm::dvec3 sum(0.0);
  glm::dmat3 outer(0.0);
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        if (!mask[(static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i]) continue;
        const glm::dvec3 d(i - lo[0], j - lo[1], k - lo[2]);
        sum += d;
        outer += glm::outerProduct(d, d);
      }
  const double n = static_cast<double>(kept);
  const glm::dvec3 mean = sum / n;
  const glm::dmat3 covariance =
      im.A * (outer / n - glm::outerProduct(mean, mean)) * glm::transpose(im.A);
  glm::dvec3 values;
  glm::dmat3 vectors;
  bsolid::detail::symmetric_eigen3(covariance, values, vectors);
  std::array<double, 3> degrees{};
  for (int a = 0; a < 3; ++a)
    degrees[a] = std::acos(std::min(1.0, std::abs(glm::dot(vectors[2], glm::normalize(im.A[a]))))) *
                 180 / std::numbers::pi;
  const int nearest =
      static_cast<int>(std::min_element(degrees.begin(), degrees.end()) - degrees.begin());
  const std::string oblique =
      degrees[nearest] > kObliqueDegrees
          ? "WARNING: label " + std::to_string(label) +
                " is oblique to the image: its principal axis is " + fixed(degrees[nearest], 1) +
                " degrees from the nearest image axis (" + kAxisName[nearest] +
                "), so the contours are oblique sections of the muscle"
          : std::string();
  if (options.slice_axis) return {*options.slice_axis, options.option_name("slice_axis"), oblique};

  // Each face's voxels against the label's mean section across its axis (a 26-connected piece
  // has voxels on every slice of its box, so that mean is kept / slices). Of the axes cut across,
  // the one nearest the principal axis: a broad sheet leaving the view at its side as well as at
  // its end (MuscleMap's latissimus dorsi, 5141: i = 511 at 1.52, k = 0 at 1.45) runs along k.
  // Only a face across a long extent of the label is an end of it: a face across a short extent
  // is its side, and a sheet or crescent that the view cuts at its side holds a long strip of its
  // face there (the hard-shape side cuts: 2 to 9 times the mean section across i, their extent
  // along i a tenth of their length).
  const FaceVoxels on_face = face_voxels(mask, dims, lo, hi);
  std::array<double, 3> extent{};
  for (int a = 0; a < 3; ++a) extent[a] = (hi[a] - lo[a] + 1) * glm::length(im.A[a]);
  const double longest = *std::max_element(extent.begin(), extent.end());
  int cut_axis = -1, cut_end = 0;
  double cut_fraction = 0;
  for (int a = 0; a < 3; ++a)
    for (int end = 0; end < 2; ++end) {
      if (extent[a] < 0.5 * longest) continue;
      const double fraction =
          static_cast<double>(on_face[a][end]) * (hi[a] - lo[a] + 1) / static_cast<double>(kept);
      if (fraction < kCutSection) continue;
      const bool nearer = cut_axis < 0 || degrees[a] < degrees[cut_axis];
      if (nearer || (a == cut_axis && fraction > cut_fraction))
        cut_axis = a, cut_end = end, cut_fraction = fraction;
    }
  if (cut_axis >= 0)
    return {cut_axis,
            "cut by the field of view across it at " + face_name(cut_axis, cut_end, dims) + ", " +
                std::to_string(on_face[cut_axis][cut_end]) + " voxels there, " +
                fixed(cut_fraction, 2) + " of its mean section across " + kAxisName[cut_axis],
            ""};
  return {nearest,
          "the image axis nearest the label's principal axis, " + fixed(degrees[nearest], 1) +
              " degrees from it",
          oblique};
}

FitResult fit_label(const LabelImage& im, const std::filesystem::path& path, long long label,
                    const LabelStats& stats, const FitOptions& options) {
  const std::string file = path.string();
  const auto& dims = im.dims;
  const std::string size =
      std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " + std::to_string(dims[2]);
  const std::size_t nvox = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];

  // ---- the mask, its extent, the slicing axis ----
  // Only the label's bounding box is visited: with tens of labels at fine voxels, a pass over
  // the whole image per label would cost more than the fits.
  std::vector<unsigned char> mask(nvox);
  std::array<int, 3> lo{dims}, hi{-1, -1, -1};
  for (int k = stats.lo[2]; k <= stats.hi[2]; ++k)
    for (int j = stats.lo[1]; j <= stats.hi[1]; ++j)
      for (int i = stats.lo[0]; i <= stats.hi[0]; ++i) {
        const std::size_t m = (static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i;
        if (static_cast<long long>(im.value(im.index(i, j, k))) != label) continue;
        mask[m] = 1;
        const int ijk[3] = {i, j, k};
        for (int a = 0; a < 3; ++a)
          lo[a] = std::min(lo[a], ijk[a]), hi[a] = std::max(hi[a], ijk[a]);
      }
  // Only the largest 26-connected piece becomes the solid: a stray fragment (TotalSegmentator's
  // label 88 ends in two voxels 17 mm to the side of the next slice's section) would bend the
  // whole solid sideways and fold it.
  const LargestPiece piece = keep_largest_piece(mask, dims, lo, hi);
  if (options.slice_axis && (*options.slice_axis < 0 || *options.slice_axis > 2))
    throw DataError(file, "", options.option_name("slice_axis") + " must be i, j or k (0, 1 or 2)");
  for (int a = 0; a < 3; ++a)
    if (hi[a] == lo[a])
      throw DataError(file, "",
                      "label " + std::to_string(label) + " lies in a single slice along " +
                          kAxisName[a] + ": no solid to fit");
  const SlicingAxis choice = slicing_axis(im, mask, lo, hi, piece.kept, label, options);
  const int axis = choice.axis;
  const std::string& axis_why = choice.why;
  const std::string& axis_warning = choice.warning;
  const std::string pieces_warning =
      piece.pieces > 1
          ? "WARNING: label " + std::to_string(label) + " is in " + std::to_string(piece.pieces) +
                " pieces (26-connected); kept the largest (" + std::to_string(piece.kept) +
                " voxels) and left out " + std::to_string(stats.voxels - piece.kept) +
                " voxels; the reference volume is the piece kept"
          : std::string();
  if (!options.branches)
    return fit_mask(im, path, label, "", mask, lo, hi, piece.kept, axis, axis_why, axis_warning,
                    pieces_warning, options);
  const Branching br = find_branches(mask, dims, lo, hi, axis, piece.kept);
  if (br.branches.size() <= 1)
    return fit_mask(im, path, label, "", mask, lo, hi, piece.kept, axis, axis_why, axis_warning,
                    pieces_warning, options);
  return fit_branches(im, path, label, br, axis, axis_why, axis_warning, pieces_warning, options);
}

}  // namespace

FitResult fit_volume_input(const std::filesystem::path& path, const FitOptions& options) {
  const std::string file = path.string();
  check_settings(options, file);
  const LabelImage im = read_image(path);
  require_3d(im, file);
  const auto stats = label_stats(im, file);
  long long label = 0;
  if (options.label) {
    label = *options.label;
    if (label == 0)
      throw DataError(file, "", options.option_name("label") + " 0 is the background");
    if (!stats.count(label))
      throw DataError(file, "",
                      "label " + std::to_string(label) +
                          " is not in the volume (labels present: " + labels_present(stats) + ")");
  } else if (stats.size() == 1) {
    label = stats.begin()->first;
  } else {
    throw DataError(file, "",
                    "the volume holds several labels; choose one with " +
                        options.option_name("label") +
                        // Only a caller that offers several at once (bsfit --labels) says so.
                        (options.option_names.count("labels")
                             ? " (or fit them all with " + options.option_name("labels") + ")"
                             : std::string()) +
                        ": " + labels_present(stats));
  }
  return fit_label(im, path, label, stats.at(label), options);
}

LabelsFit fit_volume_labels(const std::filesystem::path& path, const LabelSelection& selection,
                            const FitOptions& options, const LabelProgress& progress) {
  const std::string file = path.string();
  assert(!options.label && "fit_labels takes the labels from the selection");
  check_settings(options, file);
  const LabelImage im = read_image(path);
  require_3d(im, file);
  const auto stats = label_stats(im, file);
  LabelsFit out;
  out.input = file;
  out.notes = im.notes;
  out.frame = im.frame;
  out.labels_present = stats.size();
  std::vector<long long> chosen = selection.labels;
  if (chosen.empty())
    for (const auto& [l, st] : stats) chosen.push_back(l);
  std::map<long long, std::size_t> seen;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    const long long l = chosen[i];
    if (l == 0)
      throw DataError(file, "", options.option_name("labels") + ": label 0 is the background");
    if (const auto it = seen.find(l); it != seen.end())
      throw DataError(file, "",
                      options.option_name("labels") + ": label " + std::to_string(l) +
                          " is chosen twice (entries " + std::to_string(it->second + 1) + " and " +
                          std::to_string(i + 1) + ")");
    seen[l] = i;
  }
  // Names: the table's, else "label N"; a name two labels share gets the label number after it.
  std::map<std::string, int> uses;
  for (long long l : chosen) {
    const auto it = selection.table.find(l);
    ++uses[it != selection.table.end() ? it->second.name : "label " + std::to_string(l)];
  }
  out.outcomes.resize(chosen.size());
  std::vector<std::size_t> to_fit;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    LabelOutcome& o = out.outcomes[i];
    o.label = chosen[i];
    const auto it = selection.table.find(o.label);
    o.name = it != selection.table.end() ? it->second.name : "label " + std::to_string(o.label);
    if (it != selection.table.end()) o.color = it->second.color;
    if (uses[o.name] > 1) o.name += " (label " + std::to_string(o.label) + ")";
    const auto st = stats.find(o.label);
    o.voxels = st != stats.end() ? st->second.voxels : 0;
    const auto skip = std::find_if(selection.skip.begin(), selection.skip.end(),
                                   [&](const std::string& p) { return name_matches(o.name, p); });
    if (skip != selection.skip.end()) {
      o.status = LabelStatus::Skipped;
      o.why = "its name matches \"" + *skip + "\"";
    } else if (st == stats.end()) {
      o.status = LabelStatus::Refused;
      o.why = "not in the volume";
    } else {
      to_fit.push_back(i);
    }
  }
  // Several labels at a time; each catches its own refusal so that the others go on. A misused
  // option is not a label's refusal: it is kept and thrown once all have run (a usage error).
  std::mutex report;
  std::size_t done = 0;
  std::optional<OptionError> misuse;
  bsolid::detail::parallel_for(
      static_cast<std::ptrdiff_t>(to_fit.size()), 1, [&](std::ptrdiff_t b, std::ptrdiff_t e) {
        for (std::ptrdiff_t n = b; n < e; ++n) {
          LabelOutcome& o = out.outcomes[to_fit[static_cast<std::size_t>(n)]];
          try {
            FitResult r = fit_label(im, path, o.label, stats.at(o.label), options);
            if (r.regions.empty()) r.regions.push_back({"", r.solid});
            r.report.input = file;
            r = finished(std::move(r), options);
            o.cut_by_field_of_view = r.report.cut_by_field_of_view;
            o.cut_faces = r.report.cut_faces;
            o.fit = std::move(r);
            o.status = LabelStatus::Fitted;
          } catch (const OptionError& err) {
            const std::lock_guard<std::mutex> lock(report);
            if (!misuse) misuse = err;
            continue;
          } catch (const DataError& err) {
            o.status = LabelStatus::Refused;
            o.why = err.reason();
          } catch (const Error& err) {
            o.status = LabelStatus::Refused;
            o.why = err.what();
          }
          if (progress) {
            const std::lock_guard<std::mutex> lock(report);
            progress(++done, to_fit.size(), o);
          }
        }
      });
  if (misuse) throw *misuse;
  return out;
}

}  // namespace bsolid::io::detail
