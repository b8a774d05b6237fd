// Many labels at once (io/fit_labels.hpp): a segmentation written by the test -- uneven voxels,
// far from the origin, five labels of which one fits, one is cut by the field of view, one lies in
// a single slice, one is skipped by name -- gives one outcome per label, each fitted solid the
// same bit for bit as fitting that label alone, and the real TotalSegmentator muscles fit
// fold-free to their voxel volumes.
#include <bsolid/fold_certificate.hpp>
#include <bsolid/io/fit_labels.hpp>
#include <bsolid/measures.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace bsolid;

namespace {

constexpr double pi = std::numbers::pi;
const std::array<int, 3> kDims{40, 36, 30};
const std::array<double, 3> kSpacing{0.8, 0.9, 2.5};  // mm: anisotropic, as MRI is
const Point kOrigin(1000, -500, 300);                 // mm: far from the origin

bool in_ellipsoid(const Point& x, const Point& c, const Vector& semi) {
  const Vector d = (x - c) / semi;
  return glm::dot(d, d) <= 1;
}

// Labels by position (mm from the image origin): 3 and 5 ellipsoids, 11 a cylinder through the
// first slice, 7 a patch on one slice, 9 a small block (a "vessel").
unsigned char label_at(const Point& x) {
  if (in_ellipsoid(x, Point(9, 16, 37.5), Vector(7, 5, 28))) return 3;
  if (in_ellipsoid(x, Point(24, 16, 37.5), Vector(5, 6, 25))) return 5;
  if (x.z < 26 && glm::length(glm::dvec2(x.x - 27, x.y - 3.5)) < 2.6) return 11;
  if (x.z > 69 && x.z < 71 && x.x < 4 && x.y < 4) return 7;
  if (x.x > 20 && x.y > 28 && x.z > 10 && x.z < 30) return 9;
  return 0;
}

fs::path segmentation() {
  const fs::path d = fs::path(BSOLID_TEST_TMP) / "fit_labels";
  fs::create_directories(d);
  // One file per test: ctest runs this file's tests as parallel processes.
  const fs::path p =
      d / (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".nrrd");
  std::vector<unsigned char> v;
  for (int k = 0; k < kDims[2]; ++k)
    for (int j = 0; j < kDims[1]; ++j)
      for (int i = 0; i < kDims[0]; ++i)
        v.push_back(label_at(Point(i * kSpacing[0], j * kSpacing[1], k * kSpacing[2])));
  std::ofstream f(p, std::ios::binary);
  char head[400];
  std::snprintf(head, sizeof head,
                "NRRD0004\ntype: uint8\ndimension: 3\nspace: left-posterior-superior\nsizes: %d "
                "%d %d\nspace directions: (%g,0,0) (0,%g,0) (0,0,%g)\nkinds: domain domain "
                "domain\nendian: little\nencoding: raw\nspace origin: (%g,%g,%g)\n\n",
                kDims[0], kDims[1], kDims[2], kSpacing[0], kSpacing[1], kSpacing[2], kOrigin.x,
                kOrigin.y, kOrigin.z);
  f << head;
  f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size()));
  return p;
}

io::LabelTable table() {
  io::LabelTable t;
  t[3] = {"lateral", std::array<double, 3>{1, 0, 0}};
  t[5] = {"medial", std::array<double, 3>{0, 0, 1}};
  t[9] = {"small_vessel", std::nullopt};
  t[11] = {"lateral", std::nullopt};  // a name two labels share
  return t;
}

}  // namespace

TEST(FitLabels, EveryLabelHasItsOutcome) {
  const fs::path seg = segmentation();
  io::LabelSelection sel;
  sel.table = table();
  sel.skip = {"*VESSEL*"};
  std::vector<std::size_t> done;
  const io::LabelsFit fit =
      io::fit_labels(seg, sel, {}, [&](std::size_t d, std::size_t total, const io::LabelOutcome&) {
        EXPECT_EQ(total, 4u);  // 3, 5, 7 and 11 are tried (7 is refused in trying); 9 is skipped
        done.push_back(d);
      });
  EXPECT_EQ(fit.labels_present, 5u);
  ASSERT_EQ(fit.outcomes.size(), 5u);  // every label present, ascending
  const auto& o = fit.outcomes;
  EXPECT_EQ(o[0].label, 3);
  EXPECT_EQ(o[0].name, "lateral (label 3)");
  EXPECT_EQ(o[0].status, io::LabelStatus::Fitted);
  EXPECT_EQ(o[1].label, 5);
  EXPECT_EQ(o[1].name, "medial");
  EXPECT_EQ(o[1].status, io::LabelStatus::Fitted);
  EXPECT_FALSE(o[1].cut_by_field_of_view);
  EXPECT_EQ(o[2].label, 7);
  EXPECT_EQ(o[2].name, "label 7");
  EXPECT_EQ(o[2].status, io::LabelStatus::Refused);
  EXPECT_NE(o[2].why.find("lies in a single slice along k"), std::string::npos) << o[2].why;
  EXPECT_EQ(o[3].label, 9);
  EXPECT_EQ(o[3].status, io::LabelStatus::Skipped);
  EXPECT_EQ(o[3].why, "its name matches \"*VESSEL*\"");
  EXPECT_EQ(o[4].label, 11);
  EXPECT_EQ(o[4].name, "lateral (label 11)");
  EXPECT_EQ(o[4].status, io::LabelStatus::Fitted);
  EXPECT_TRUE(o[4].cut_by_field_of_view);
  EXPECT_EQ(o[4].cut_faces, std::vector<std::string>{"k=0"});
  EXPECT_TRUE(o[1].cut_faces.empty());
  EXPECT_EQ(done, (std::vector<std::size_t>{1, 2, 3, 4}));
  EXPECT_EQ(fit.count(io::LabelStatus::Fitted), 3u);
  EXPECT_EQ(fit.count(io::LabelStatus::Refused), 1u);
  EXPECT_EQ(fit.count(io::LabelStatus::Skipped), 1u);

  const io::Regions regions = fit.regions();
  ASSERT_EQ(regions.size(), 3u);
  EXPECT_EQ(regions[1].name, "medial");
  EXPECT_EQ(*regions[1].color, (std::array<double, 3>{0, 0, 1}));
  EXPECT_FALSE(regions[2].color.has_value());

  // Each solid is the one fitting that label alone gives, to the bit: fitting in parallel
  // changes nothing.
  for (const auto& out : o) {
    if (out.status != io::LabelStatus::Fitted) continue;
    io::FitOptions one;
    one.label = out.label;
    const io::FitResult alone = io::fit_input_file(seg, one);
    EXPECT_EQ(alone.solid.control_points(), out.fit->solid.control_points()) << out.label;
    EXPECT_EQ(alone.report.notes, out.fit->report.notes) << out.label;
    // Within 2% of the voxels' volume (the single-label tests hold the fit to the shape), and
    // no fold, proven.
    const double v = std::abs(volume(out.fit->solid));
    EXPECT_NEAR(v, *out.fit->report.source_volume, 0.02 * v) << out.label;
    EXPECT_TRUE(certify_jacobian(out.fit->solid).fold_free()) << out.label;
  }
  // Against the shape: the ellipsoid of label 5, within 4% (2.5 mm slices on a 25 mm semi-axis).
  const double ellipsoid = 4.0 / 3.0 * pi * 5 * 6 * 25;
  EXPECT_NEAR(std::abs(volume(o[1].fit->solid)), ellipsoid, 0.04 * ellipsoid);
}

TEST(FitLabels, ChosenLabelsInTheirOrder) {
  const fs::path seg = segmentation();
  io::LabelSelection sel;
  sel.labels = {5, 42, 3};
  const io::LabelsFit fit = io::fit_labels(seg, sel);
  ASSERT_EQ(fit.outcomes.size(), 3u);
  EXPECT_EQ(fit.outcomes[0].label, 5);
  EXPECT_EQ(fit.outcomes[0].name, "label 5");
  EXPECT_EQ(fit.outcomes[1].status, io::LabelStatus::Refused);
  EXPECT_EQ(fit.outcomes[1].why, "not in the volume");
  EXPECT_EQ(fit.outcomes[2].status, io::LabelStatus::Fitted);
}

TEST(FitLabels, WholeFileProblemsThrow) {
  const fs::path seg = segmentation();
  io::LabelSelection sel;
  sel.labels = {3, 0};
  EXPECT_THROW(io::fit_labels(seg, sel), DataError);  // the background
  sel.labels = {3, 5, 3};
  try {
    io::fit_labels(seg, sel);
    ADD_FAILURE() << "a label chosen twice";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("label 3 is chosen twice (entries 1 and 3)"),
              std::string::npos)
        << e.what();
  }
  io::FitOptions with_label;
  with_label.label = 3;
  EXPECT_THROW(io::fit_labels(seg, {}, with_label), DataError);
  const fs::path mesh = fs::path(BSOLID_TEST_TMP) / "fit_labels" / "a.stl";
  std::ofstream(mesh) << "solid a\nendsolid a\n";
  EXPECT_THROW(io::fit_labels(mesh, {}), DataError);
}

// TotalSegmentator's four muscles (labels 86-89; names from its class map "total"), all cut by
// the field of view (the voxels they keep touch k = 0, and 86's and 87's k = 29 too), each
// within 1% of its voxels' volume and fold-free (proven).
TEST(FitLabels, TotalSegmentatorMuscles) {
  const fs::path seg =
      fs::path(BSOLID_SHARED_DATA) / "totalsegmentator-abdomen" / "example_seg.nii.gz";
  if (!fs::exists(seg)) GTEST_SKIP() << "no shared data at " << seg;
  io::LabelSelection sel;
  sel.labels = {86, 87, 88, 89};
  sel.table = {{86, {"autochthon_left", std::nullopt}},
               {87, {"autochthon_right", std::nullopt}},
               {88, {"iliopsoas_left", std::nullopt}},
               {89, {"iliopsoas_right", std::nullopt}}};
  const io::LabelsFit fit = io::fit_labels(seg, sel);
  EXPECT_EQ(fit.labels_present, 41u);
  // Voxel counts from the data's README.
  const std::size_t voxels[4] = {7050, 6635, 410, 360};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& o = fit.outcomes[i];
    ASSERT_EQ(o.status, io::LabelStatus::Fitted) << o.label << ": " << o.why;
    EXPECT_EQ(o.voxels, voxels[i]);
    EXPECT_TRUE(o.cut_by_field_of_view) << o.label;
    const std::vector<std::string> faces =
        o.label <= 87 ? std::vector<std::string>{"k=0", "k=29"} : std::vector<std::string>{"k=0"};
    EXPECT_EQ(o.cut_faces, faces) << o.label;
    const double v = std::abs(volume(o.fit->solid));
    EXPECT_NEAR(v, *o.fit->report.source_volume, 0.01 * v) << o.name;
    EXPECT_TRUE(certify_jacobian(o.fit->solid).fold_free()) << o.name;
  }
}
