// Label volumes read (label_image.hpp): the checks of each format's header and data made before
// its VTK reader runs, the reader chosen by the table of input kinds, and the geometry.
#include "io/inputs/label_image.hpp"

#include "io/inputs/label_mask.hpp"
#include "io/path_util.hpp"
#include "io/vtk_util.hpp"

#include <bsolid/io/fit_input.hpp>
#include <bsolid/io/limits.hpp>

#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkMetaImageReader.h>
#include <vtkNIFTIImageHeader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkNrrdReader.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataReader.h>

#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace bsolid::io::detail {

namespace {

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
    // MetaIO stops at a line that is not "key = value", with its messages on the console, and
    // leaves the image empty (the CLI fuzzer): such a line is named here instead.
    if (sep == " = " && line.find('=') == std::string::npos &&
        line.find_first_not_of(" \t") != std::string::npos)
      throw DataError(file, "",
                      "line " + std::to_string(n + 1) + " of the header is not \"key = value\"");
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
  // vtkNIFTIImageReader reads an unknown datatype, or one whose bitpix disagrees, out of bounds
  // (SIGSEGV on datatype 10, found by the CLI fuzzer).
  const auto i16 = [&](int at) {
    std::uint16_t v;
    std::memcpy(&v, h + at, 2);
    if (swap) v = __builtin_bswap16(v);
    return static_cast<int>(static_cast<std::int16_t>(v));
  };
  const int datatype = i16(version == 1 ? 70 : 12), bitpix = i16(version == 1 ? 72 : 14);
  const std::map<int, int> scalar_bits = {{2, 8},   {4, 16},   {8, 32},   {16, 32},   {64, 64},
                                          {256, 8}, {512, 16}, {768, 32}, {1024, 64}, {1280, 64}};
  if (const auto t = scalar_bits.find(datatype); t == scalar_bits.end() || t->second != bitpix)
    throw DataError(file, "",
                    "datatype " + std::to_string(datatype) + " with bitpix " +
                        std::to_string(bitpix) + " is not a NIfTI scalar type of that size");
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

// ---- the readers: each format's checks, its VTK reader, and the geometry it knows ----

// A NRRD header's geometry, all of it read here.
struct NrrdGeometry {
  std::array<int, 3> dims{};
  glm::dmat3 A{1.0};
  Point origin{0.0};
};

// What a format's reader gives.
struct Voxels {
  vtkImageData* data = nullptr;
  vtkSmartPointer<vtkAlgorithm> reader;       // holds `data`, or
  vtkSmartPointer<vtkImageData> ascii_image;  // an ASCII NRRD's voxels, read here
  glm::dmat4 world{1.0};  // applied after origin + direction * spacing (NIfTI's qform / sform)
  std::optional<glm::dmat3> directions;  // unit axis directions, when VTK's reader drops them
  std::optional<NrrdGeometry> nrrd;      // a NRRD's whole geometry
};

// A NRRD header's geometry: its sizes `n`, "space directions" (or "spacings") and "space origin";
// its "space" sets the image's frame and whether its rows are stored bottom-up.
NrrdGeometry nrrd_geometry(const std::map<std::string, std::string>& h,
                           const std::vector<double>& n, const std::string& file, LabelImage& im) {
  NrrdGeometry g;
  for (int a = 0; a < 3; ++a) g.dims[a] = static_cast<int>(n[a]);
  if (auto it = h.find("space directions"); it != h.end()) {
    const std::vector<double> v = strict_numbers(it->second, file, "space directions");
    if (v.size() != 9)
      throw DataError(file, "", "\"space directions\" must give three vectors of three numbers");
    for (int a = 0; a < 3; ++a) {
      g.A[a] = Vector(v[3 * a], v[3 * a + 1], v[3 * a + 2]);
      if (!(glm::length(g.A[a]) > 0))
        throw DataError(file, "",
                        std::string("\"space directions\": the vector of axis ") + kAxisName[a] +
                            " is zero (a spacing > 0 is its length)");
    }
  } else if (auto sp = h.find("spacings"); sp != h.end()) {
    const std::vector<double> v = strict_numbers(sp->second, file, "spacings");
    check_spacing(v, 3, file, "spacings");
    for (int a = 0; a < 3; ++a) g.A[a][a] = v[a];
  }
  if (auto it = h.find("space origin"); it != h.end()) {
    const std::vector<double> v = strict_numbers(it->second, file, "space origin");
    if (v.size() != 3) throw DataError(file, "", "\"space origin\" must give three numbers");
    g.origin = Point(v[0], v[1], v[2]);
  }
  if (auto it = h.find("space"); it != h.end()) {
    im.flip_j = it->second == "left-anterior-superior" || it->second == "LAS" ||
                it->second == "3D-left-handed";
    if (it->second == "left-posterior-superior" || it->second == "LPS") im.frame = "LPS";
    if (it->second == "right-anterior-superior" || it->second == "RAS") im.frame = "RAS";
  }
  return g;
}

Voxels read_nrrd(const std::filesystem::path& path, LabelImage& im) {
  const std::string file = path.string();
  Voxels out;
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
    out.ascii_image = read_ascii_nrrd(file, n);
    out.data = out.ascii_image;
  } else {
    r->SetFileName(file.c_str());
    run_reader(r, file);
    out.data = r->GetOutput(), out.reader = r;
  }
  out.nrrd = nrrd_geometry(h, n, file, im);
  return out;
}

// As MetaIO, the NIfTI reader reads a short file without a word (uninitialised voxels): the
// file (.nii) or its one gzip stream (.nii.gz) must hold what the header needs.
void check_nifti_length(vtkNIFTIImageHeader* h, const std::filesystem::path& path, bool gzip) {
  const std::string file = path.string();
  double need = static_cast<double>(h->GetVoxOffset());
  double voxels = 1;
  for (int a = 1; a <= std::max<vtkTypeInt64>(1, std::min<vtkTypeInt64>(h->GetDim(0), 7)); ++a)
    voxels *= static_cast<double>(std::max<vtkTypeInt64>(1, h->GetDim(a)));
  need += voxels * h->GetBitPix() / 8;
  // .nii.gz: the whole file is one gzip stream, cut short or not.
  if (gzip) check_inflated(path, 0, need, true);
  const double have = gzip ? need : static_cast<double>(std::filesystem::file_size(path));
  if (have < need)
    throw DataError(file, "",
                    "the file is " + std::to_string(static_cast<long long>(have)) +
                        " bytes, its header needs " + std::to_string(static_cast<long long>(need)));
}

Voxels read_nifti(const std::filesystem::path& path, bool gzip, LabelImage& im) {
  const std::string file = path.string();
  Voxels out;
  auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();
  im.frame = "RAS";  // NIfTI's world coordinates (qform, sform) are RAS
  if (!r->CanReadFile(file.c_str())) {
    // A gzip stream that is corrupt or fails its CRC reads as no header at all: say why.
    if (gzip) (void)inflated_length(path, 0, std::uint64_t{1} << 32, true);
    throw DataError(file, "", "not a NIfTI file");
  }
  check_nifti_header(path);
  r->SetFileName(file.c_str());
  run_reader(r, file);
  out.data = r->GetOutput(), out.reader = r;
  vtkNIFTIImageHeader* h = r->GetNIFTIHeader();
  if (h) check_nifti_length(h, path, gzip);
  vtkMatrix4x4* m = h && h->GetSFormCode() > 0   ? r->GetSFormMatrix()
                    : h && h->GetQFormCode() > 0 ? r->GetQFormMatrix()
                                                 : nullptr;
  if (m)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) out.world[b][a] = m->GetElement(a, b);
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
  return out;
}

Voxels read_metaimage(const std::filesystem::path& path, LabelImage& im) {
  const std::string file = path.string();
  Voxels out;
  auto r = vtkSmartPointer<vtkMetaImageReader>::New();
  im.frame = "LPS";  // MetaImage's physical space is ITK's, LPS
  if (!r->CanReadFile(file.c_str())) throw DataError(file, "", "not a MetaImage file");
  const auto h = header_fields(file, " = ", "ElementDataFile");
  check_metaimage_header(path, h);
  r->SetFileName(file.c_str());
  run_reader(r, file);
  out.data = r->GetOutput(), out.reader = r;
  // vtkMetaImageReader ignores the orientation; its rows are the axes' directions.
  for (const char* key : {"TransformMatrix", "Rotation", "Orientation"})
    if (auto it = h.find(key); it != h.end()) {
      const std::vector<double> v = numbers_in(it->second);
      if (v.size() != 9) continue;
      glm::dmat3 D;
      for (int a = 0; a < 3; ++a) D[a] = Vector(v[3 * a], v[3 * a + 1], v[3 * a + 2]);
      out.directions = D;
      break;
    }
  return out;
}

Voxels read_vti(const std::filesystem::path& path) {
  const std::string file = path.string();
  Voxels out;
  auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
  if (!r->CanReadFile(file.c_str())) throw DataError(file, "", "not a VTK XML ImageData file");
  check_vti_header(path);
  r->SetFileName(file.c_str());
  run_reader(r, file);
  out.data = r->GetOutput(), out.reader = r;
  return out;
}

// The geometry of a reader's image (not a NRRD's): its extent, spacing, origin and directions
// (the header's, where VTK's reader drops them), then the world transform and the units.
void vtk_geometry(const Voxels& v, vtkDataArray* s, const std::string& file, LabelImage& im) {
  vtkImageData* data = v.data;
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
  if (v.directions) {
    D = *v.directions;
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
  const glm::dmat3 R(v.world);
  im.A = R * im.A;
  im.origin = R * first + Vector(v.world[3]);
  im.A *= im.to_mm, im.origin *= im.to_mm;
}

}  // namespace

const std::vector<std::pair<std::string, ImageFormat>>& image_readers() {
  static const std::vector<std::pair<std::string, ImageFormat>> table = {
      {".nrrd", ImageFormat::Nrrd},      {".nii", ImageFormat::Nifti},
      {".nii.gz", ImageFormat::NiftiGz}, {".mha", ImageFormat::MetaImage},
      {".mhd", ImageFormat::MetaImage},  {".vti", ImageFormat::Vti}};
  return table;
}

std::optional<ImageFormat> image_format(const std::filesystem::path& path) {
  if (input_file_kind(path) != InputFileKind::LabelVolume) return std::nullopt;
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  // The longest extension the name ends with (".nii.gz" before ".nii"), as input_file_kind reads.
  std::optional<ImageFormat> format;
  std::size_t longest = 0;
  for (const auto& [e, f] : image_readers())
    if (name.size() > e.size() && e.size() > longest &&
        name.compare(name.size() - e.size(), e.size(), e) == 0)
      format = f, longest = e.size();
  return format;
}

LabelImage read_image(const std::filesystem::path& path) {
  const std::string file = path.string();
  check_input_file(path);
  LabelImage im;
  const std::optional<ImageFormat> format = image_format(path);
  if (!format)
    throw DataError(file, "", "unknown label volume format \"" + lower_extension(path) + "\"");
  Voxels v;
  switch (*format) {
    case ImageFormat::Nrrd:
      v = read_nrrd(path, im);
      break;
    case ImageFormat::Nifti:
    case ImageFormat::NiftiGz:
      v = read_nifti(path, *format == ImageFormat::NiftiGz, im);
      break;
    case ImageFormat::MetaImage:
      v = read_metaimage(path, im);
      break;
    case ImageFormat::Vti:
      v = read_vti(path);
      break;
  }
  vtkImageData* data = v.data;
  if (!data || !data->GetPointData() || !data->GetPointData()->GetScalars())
    throw DataError(file, "", "the image has no voxel values");
  vtkDataArray* s = data->GetPointData()->GetScalars();
  im.scalars = s;
  im.components = s->GetNumberOfComponents();
  if (v.nrrd) {
    im.dims = v.nrrd->dims, im.A = v.nrrd->A, im.origin = v.nrrd->origin;
    if (static_cast<std::size_t>(s->GetNumberOfTuples()) * im.components !=
        static_cast<std::size_t>(im.dims[0]) * im.dims[1] * im.dims[2])
      throw DataError(file, "", "the image's voxel count does not match its sizes");
  } else {
    vtk_geometry(v, s, file, im);
  }
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(glm::length(im.A[a])) || !std::isfinite(glm::length(im.origin)))
      throw DataError(file, "", "the image's geometry is not finite");
  if (std::abs(glm::determinant(im.A)) == 0)
    throw DataError(file, "", "the image's axes are not independent (zero voxel volume)");
  return im;
}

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

void require_3d(const LabelImage& im, const std::string& file) {
  const auto& dims = im.dims;
  for (int a = 0; a < 3; ++a)
    if (dims[a] < 2)
      throw DataError(file, "",
                      "the volume has one slice along " + std::string(kAxisName[a]) + " (" +
                          std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " +
                          std::to_string(dims[2]) + " voxels): a solid needs a 3-D label");
}

}  // namespace bsolid::io::detail
