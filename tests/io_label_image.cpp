// Reading a label volume, alone (src/io/inputs/label_image.cpp): the reader each extension of the
// table of input kinds takes (and no other), the geometry of small files written here in each
// format, the header checks made before VTK's readers run, and the labels a volume holds.
// The geometry is parsed from decimal text of small binary fractions (1.5, 2, 0.25) and products
// of those, so it is compared exactly; so are the voxel values, the counts and the messages.
#include "io/inputs/label_image.hpp"

#include <bsolid/errors.hpp>
#include <bsolid/io/fit_input.hpp>

#include <gtest/gtest.h>

#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNIFTIImageWriter.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLImageDataWriter.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace bsolid;
using namespace bsolid::io;
using namespace bsolid::io::detail;

namespace {

fs::path tmp_dir() {
  const fs::path d = fs::path(BSOLID_TEST_TMP) / "label_image" /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(d);
  return d;
}

// 3 x 4 x 5 voxels, value (i + 2 j + 3 k) % 7 at (i, j, k), i fastest.
constexpr std::array<int, 3> kDims{3, 4, 5};
std::string voxels() {
  std::string v;
  for (int k = 0; k < kDims[2]; ++k)
    for (int j = 0; j < kDims[1]; ++j)
      for (int i = 0; i < kDims[0]; ++i) v.push_back(static_cast<char>((i + 2 * j + 3 * k) % 7));
  return v;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// A NRRD of kDims uchar voxels with `fields` ("space: ...\n" lines) and the raw data attached.
std::string nrrd(const std::string& fields, const std::string& data = voxels()) {
  return "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 3 4 5\n" + fields + "encoding: raw\n\n" +
         data;
}

void expect_values(const LabelImage& im) {
  for (int k = 0; k < kDims[2]; ++k)
    for (int j = 0; j < kDims[1]; ++j)
      for (int i = 0; i < kDims[0]; ++i)
        ASSERT_EQ(im.value(im.index(i, j, k)), (i + 2 * j + 3 * k) % 7)
            << i << " " << j << " " << k;
}

// read_image(path) must throw a DataError naming the file whose reason contains `words`.
void expect_refused(const fs::path& path, const std::string& words) {
  try {
    read_image(path);
    ADD_FAILURE() << "no error; expected one with: " << words;
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
  }
}

LabelImage image_of(std::array<int, 3> dims, const std::vector<double>& values) {
  LabelImage im;
  im.dims = dims;
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t n = 0; n < values.size(); ++n) a->SetValue(static_cast<vtkIdType>(n), values[n]);
  im.scalars = a;
  return im;
}

}  // namespace

TEST(ImageFormat, OneReaderForEachExtensionOfTheInputTable) {
  // The table of input kinds decides what a label volume is; the readers' table has an entry for
  // each of its extensions and no other.
  std::set<std::string> registry, readers;
  for (const auto& e : volume_extensions()) registry.insert(e);
  for (const auto& [e, format] : image_readers()) readers.insert(e);
  EXPECT_EQ(readers, registry);
  EXPECT_EQ(image_readers().size(), readers.size());  // no extension twice
  for (const auto& e : volume_extensions()) {
    EXPECT_EQ(input_file_kind("seg" + e), InputFileKind::LabelVolume) << e;
    EXPECT_TRUE(image_format("seg" + e)) << e;
  }
  EXPECT_EQ(image_format("dir/SEG.NII.GZ"), ImageFormat::NiftiGz);  // any case, taken whole
  EXPECT_EQ(image_format("seg.nii"), ImageFormat::Nifti);
  EXPECT_EQ(image_format("seg.MHD"), ImageFormat::MetaImage);
  // Names the table does not call label volumes have no reader: a detached NRRD header (.nhdr),
  // which read_image once took on its own, meshes, and a bare extension.
  for (const char* name : {"seg.nhdr", "seg.gz", "bone.stl", "muscle.json", ".nrrd"}) {
    EXPECT_NE(input_file_kind(name), InputFileKind::LabelVolume) << name;
    EXPECT_FALSE(image_format(name)) << name;
  }
}

TEST(ReadImage, RefusesANameTheTableDoesNotList) {
  const fs::path p = tmp_dir() / "seg.nhdr";
  write(p, nrrd(""));
  expect_refused(p, "unknown label volume format \".nhdr\"");
}

TEST(ReadImage, NrrdGeometryFromItsHeader) {
  const fs::path p = tmp_dir() / "seg.nrrd";
  write(p, nrrd("space: left-posterior-superior\n"
                "space directions: (0,2,0) (1.5,0,0) (0,0,0.25)\n"
                "space origin: (10,-20,30.5)\n"));
  const LabelImage im = read_image(p);
  EXPECT_EQ(im.dims, kDims);
  EXPECT_EQ(im.A[0], Vector(0, 2, 0));
  EXPECT_EQ(im.A[1], Vector(1.5, 0, 0));
  EXPECT_EQ(im.A[2], Vector(0, 0, 0.25));
  EXPECT_EQ(im.origin, Point(10, -20, 30.5));
  EXPECT_EQ(im.physical(1, 2, 4), Point(13, -18, 31.5));
  EXPECT_EQ(im.frame, "LPS");
  EXPECT_FALSE(im.flip_j);
  // vtkNrrdReader takes a first axis of 9 or fewer samples for vector components; the voxels
  // are read through them in order all the same.
  EXPECT_EQ(im.components, 3);
  expect_values(im);
}

TEST(ReadImage, NrrdAsciiAndSpacings) {
  // ASCII voxels are read here (vtkNrrdReader would take the text for bytes); the spacings give
  // a diagonal A, no space a frame of "".
  std::string text;
  for (char v : voxels()) text += std::to_string(static_cast<int>(v)) + " ";
  const fs::path p = tmp_dir() / "seg.nrrd";
  write(p,
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 3 4 5\nspacings: 0.5 1 2\n"
        "encoding: ascii\n\n" +
            text);
  const LabelImage im = read_image(p);
  EXPECT_EQ(im.A, glm::dmat3(glm::dvec3(0.5, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 2)));
  EXPECT_EQ(im.origin, Point(0.0));
  EXPECT_EQ(im.frame, "");
  expect_values(im);
}

TEST(ReadImage, NrrdHeaderChecks) {
  const fs::path d = tmp_dir();
  const auto refused = [&](const std::string& name, const std::string& text,
                           const std::string& words) {
    write(d / name, text);
    expect_refused(d / name, words);
  };
  refused("two.nrrd", "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 3 4\nencoding: raw\n\nabc",
          "a label volume is a 3-D NRRD (dimension: 3, three sizes)");
  refused("nan.nrrd", nrrd("spacings: nan 1 1\n"), "\"spacings\": \"nan\" is not a finite number");
  refused("zero.nrrd", nrrd("spacings: 0 1 1\n"),
          "\"spacings\": the spacing along i is 0, not a finite number > 0");
  refused("flat.nrrd", nrrd("space directions: (1,0,0) (0,0,0) (0,0,1)\n"),
          "\"space directions\": the vector of axis j is zero");
  refused("short.nrrd", nrrd("", voxels().substr(0, 50)),
          "the raw data is 50 bytes, its sizes need 60");
  refused("control.nrrd", nrrd(std::string("content: a\x01z\n")),
          "line 5 of the header holds a control byte (0x01)");
  refused("notnrrd.nrrd", "hello\n", "not a NRRD file");
  refused("dependent.nrrd", nrrd("space directions: (1,0,0) (2,0,0) (0,0,1)\n"),
          "the image's axes are not independent (zero voxel volume)");
}

TEST(ReadImage, MetaImageGeometryAndLength) {
  const fs::path d = tmp_dir();
  // The rows of TransformMatrix are the axes' directions (vtkMetaImageReader drops them).
  const std::string header =
      "ObjectType = Image\nNDims = 3\nDimSize = 3 4 5\nElementSpacing = 1 2 0.5\n"
      "Offset = 1 2 3\nTransformMatrix = 0 1 0 -1 0 0 0 0 1\nElementType = MET_UCHAR\n"
      "ElementDataFile = LOCAL\n";
  write(d / "seg.mha", header + voxels());
  const LabelImage im = read_image(d / "seg.mha");
  EXPECT_EQ(im.dims, kDims);
  EXPECT_EQ(im.A[0], Vector(0, 1, 0));
  EXPECT_EQ(im.A[1], Vector(-2, 0, 0));
  EXPECT_EQ(im.A[2], Vector(0, 0, 0.5));
  EXPECT_EQ(im.origin, Point(1, 2, 3));
  EXPECT_EQ(im.frame, "LPS");
  expect_values(im);
  write(d / "short.mha", header + voxels().substr(0, 59));
  expect_refused(d / "short.mha", "the data is 59 bytes, DimSize needs 60");
  write(d / "nodata.mhd",
        "NDims = 3\nDimSize = 3 4 5\nElementType = MET_UCHAR\nElementDataFile = gone.raw\n");
  expect_refused(d / "nodata.mhd", "does not exist");
  write(d / "bad.mha",
        "NDims = 3\nDimSize = 3 4 5\nElementSpacing = 1 -1 1\n"
        "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
            voxels());
  expect_refused(d / "bad.mha", "\"ElementSpacing\": the spacing along j is -1");
}

TEST(ReadImage, VtiWithAnExtentOffZero) {
  // An extent that starts at (2, 0, 1) puts the first voxel at origin + A (2, 0, 1).
  vtkNew<vtkImageData> data;
  data->SetExtent(2, 4, 0, 3, 1, 5);
  data->SetSpacing(0.5, 2, 1);
  data->SetOrigin(1, 1, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* p = static_cast<unsigned char*>(data->GetScalarPointer());
  const std::string v = voxels();
  std::copy(v.begin(), v.end(), p);
  const fs::path path = tmp_dir() / "seg.vti";
  vtkNew<vtkXMLImageDataWriter> w;
  w->SetInputData(data);
  w->SetFileName(path.string().c_str());
  ASSERT_EQ(w->Write(), 1);
  const LabelImage im = read_image(path);
  EXPECT_EQ(im.dims, kDims);
  EXPECT_EQ(im.A, glm::dmat3(glm::dvec3(0.5, 0, 0), glm::dvec3(0, 2, 0), glm::dvec3(0, 0, 1)));
  EXPECT_EQ(im.origin, Point(2, 1, 2));
  EXPECT_EQ(im.frame, "");
  expect_values(im);
}

TEST(ReadImage, NiftiPlainAndCompressed) {
  vtkNew<vtkImageData> data;
  data->SetDimensions(kDims[0], kDims[1], kDims[2]);
  data->SetSpacing(0.5, 2, 1.5);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* p = static_cast<unsigned char*>(data->GetScalarPointer());
  const std::string v = voxels();
  std::copy(v.begin(), v.end(), p);
  for (const char* name : {"seg.nii", "seg.nii.gz"}) {
    const fs::path path = tmp_dir() / name;
    vtkNew<vtkNIFTIImageWriter> w;
    w->SetInputData(data);
    w->SetFileName(path.string().c_str());
    w->Write();
    const LabelImage im = read_image(path);
    EXPECT_EQ(im.dims, kDims) << name;
    EXPECT_EQ(glm::length(im.A[0]), 0.5) << name;
    EXPECT_EQ(glm::length(im.A[1]), 2) << name;
    EXPECT_EQ(glm::length(im.A[2]), 1.5) << name;
    EXPECT_EQ(im.frame, "RAS") << name;
    EXPECT_EQ(im.to_mm, 1) << name;
    expect_values(im);
  }
  // A .nii.gz that is not gzip says so before the NIfTI reader sees it.
  const fs::path bad = tmp_dir() / "bad.nii.gz";
  write(bad, std::string(400, 'x'));
  expect_refused(bad, "the compressed data is corrupt");
}

TEST(LabelStats, CountsBoundsAndMessages) {
  // 2 x 2 x 2: label 3 at (1, 0, 0) and (1, 1, 1), label 5 at (0, 1, 0).
  LabelImage im = image_of({2, 2, 2}, {0, 3, 5, 0, 0, 0, 0, 3});
  const auto stats = label_stats(im, "f");
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_EQ(stats.at(3).voxels, 2u);
  EXPECT_EQ(stats.at(3).lo, (std::array<int, 3>{1, 0, 0}));
  EXPECT_EQ(stats.at(3).hi, (std::array<int, 3>{1, 1, 1}));
  EXPECT_EQ(stats.at(5).voxels, 1u);
  EXPECT_EQ(labels_present(stats), "3 (2 voxels), 5 (1 voxels)");
  try {
    label_stats(image_of({2, 1, 1}, {0, 2.5}), "f");
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_NE(e.reason().find("voxel 1 holds 2.5"), std::string::npos) << e.what();
  }
  try {
    label_stats(image_of({2, 1, 1}, {0, 0}), "f");
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_NE(e.reason().find("no labelled voxel"), std::string::npos) << e.what();
  }
}

TEST(LabelStats, AVolumeNeedsThreeDimensions) {
  EXPECT_NO_THROW(require_3d(image_of({2, 2, 2}, std::vector<double>(8, 1)), "f"));
  try {
    require_3d(image_of({2, 1, 3}, std::vector<double>(6, 1)), "f");
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_NE(e.reason().find("the volume has one slice along j (2 x 1 x 3 voxels)"),
              std::string::npos)
        << e.what();
  }
}
