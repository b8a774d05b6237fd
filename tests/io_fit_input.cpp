// io/fit_input.hpp, the parts every input shares: the last stage of a fit (the fold certificate
// computed once and carried in NamedSolid::certificate; a fit not proven fold-free refused unless
// allow_folds; what untangling did), and the options that do not apply to an input, refused as
// OptionError (a usage error) before any fitting. Grids are the inputs here: their solid is exactly
// what the points say, so a fold planted in the points is a fold of the fit.
#include <bsolid/errors.hpp>
#include <bsolid/fold_certificate.hpp>
#include <bsolid/io/fit_input.hpp>
#include <bsolid/io/fit_labels.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

using namespace bsolid;
using nlohmann::json;

namespace {

// A degree-1 grid of 3 x 3 x 3 points on the cube [0, 10]^3 mm; `push` moves the centre point along
// x (past its +x neighbour at 10 mm when push > 5: x_u < 0 there, a proven fold).
std::string grid(double push = 0) {
  json points = json::array();
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        points.push_back({5.0 * i + (i == 1 && j == 1 && k == 1 ? push : 0), 5.0 * j, 5.0 * k});
  return json{{"type", "grid"},
              {"units", "mm"},
              {"degree", {1, 1, 1}},
              {"counts", {3, 3, 3}},
              {"points", points}}
      .dump();
}

const char* const kFile = "grid.json";  // as if read from here; never written

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(FitInput, AFoldFreeFitCarriesItsCertificate) {
  const io::FitResult r = io::fit_input_text(grid(), kFile);
  ASSERT_EQ(r.regions.size(), 1u);
  ASSERT_TRUE(r.regions[0].certificate);
  const FoldCertificate& c = *r.regions[0].certificate;
  EXPECT_EQ(c.sign, JacobianSign::Positive);
  // It is the certificate of the solid returned: certified afresh, the same bounds exactly (the
  // certificate is deterministic).
  const FoldCertificate again = certify_jacobian(r.regions[0].solid);
  EXPECT_EQ(c.lower, again.lower);
  EXPECT_EQ(c.upper, again.upper);
  ASSERT_EQ(r.untangling.size(), 1u);
  EXPECT_EQ(r.untangling[0].status, io::Untangling::Status::NotNeeded);
  EXPECT_FALSE(r.untangling[0].tried());
}

TEST(FitInput, AFoldedFitIsRefusedUnlessFoldsAreAllowed) {
  io::FitOptions o;
  o.option_names = {{"allow_folds", "--allow-folds"}};
  try {
    io::fit_input_text(grid(7), kFile, o);
    ADD_FAILURE() << "a folded fit was returned without allow_folds";
  } catch (const OptionError& e) {
    ADD_FAILURE() << "a fold is the data's, not a usage error: " << e.what();
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), kFile);
    for (const char* part :
         {"folds (proven) in ", "worst det J -", "at (u, v, w) = (", "untangling does not apply",
          // the grid plug-in's reason (UntanglePolicy), not a generic one
          "a grid's points are interpolated at u_max: they are the data",
          "kept only with --allow-folds"})
      EXPECT_TRUE(has(e.reason(), part)) << part << " not in: " << e.reason();
  }
  o.allow_folds = true;
  const io::FitResult r = io::fit_input_text(grid(7), kFile, o);
  ASSERT_TRUE(r.regions.at(0).certificate);
  EXPECT_EQ(r.regions[0].certificate->sign, JacobianSign::Folded);
  EXPECT_EQ(certify_jacobian(r.regions[0].solid).sign, JacobianSign::Folded);
  // A grid is not a contour stack: left as fitted, and the notes say so.
  EXPECT_EQ(r.untangling.at(0).status, io::Untangling::Status::NotApplicable);
  bool noted = false;
  for (const auto& n : r.report.notes) noted |= has(n, "left as fitted");
  EXPECT_TRUE(noted);
}

TEST(FitInput, UntanglingOffIsSaidInTheRefusal) {
  io::FitOptions o;
  o.untangle = false;
  o.option_names = {{"untangle", "--no-untangle"}};
  try {
    io::fit_input_text(grid(7), kFile, o);
    ADD_FAILURE() << "a folded fit was returned";
  } catch (const DataError& e) {
    EXPECT_TRUE(has(e.reason(), "untangling was off (--no-untangle)")) << e.reason();
  }
  o.allow_folds = true;
  EXPECT_EQ(io::fit_input_text(grid(7), kFile, o).untangling.at(0).status,
            io::Untangling::Status::Off);
}

TEST(FitInput, OptionsThatDoNotApplyAreUsageErrors) {
  const auto refused = [](const io::FitOptions& o, const std::string& words,
                          const std::string& text = grid()) {
    try {
      io::fit_input_text(text, kFile, o);
      ADD_FAILURE() << "taken: " << words;
    } catch (const OptionError& e) {
      EXPECT_EQ(e.file(), kFile);
      EXPECT_TRUE(has(e.reason(), words)) << e.reason();
    }
  };
  io::FitOptions o;
  o.label = 3;
  refused(o, "label applies to a label volume, not to \"grid\"");
  o = {};
  o.settings["smoothing"] = 1;  // a grid would ignore it silently
  refused(o, "smoothing applies to a contours input, a label volume or a surface mesh");
  o.option_names = {{"smoothing", "--smoothing"}};
  refused(o, "--smoothing applies to");
  o = {};
  o.settings["end_tolerance"] = 1;
  refused(o, "end_tolerance applies to a profiles input");
  o = {};
  o.settings["smoothnes"] = 1;
  refused(o, "unknown setting \"smoothnes\"");
  o = {};
  o.control = std::array<int, 3>{4, 4, 4};
  refused(o, "a grid input fixes its control counts");
  o = {};
  o.branches = false;
  refused(o, "branches applies to a label volume or a surface mesh");
  // Several labels come from a label volume only.
  EXPECT_THROW(io::fit_labels(BSOLID_DATA "/soleus-contours.json", {}, {}), OptionError);
}

TEST(FitInput, AnUnknownInputIsTheDataNotTheUsage) {
  // A file that exists (a missing one is "no such file", checked first), refused by its name.
  const std::filesystem::path notes =
      std::filesystem::temp_directory_path() / "bsolid-io-fit-input-notes.md";
  std::ofstream(notes) << "# notes\n";
  try {
    io::fit_input_file(notes);
    ADD_FAILURE() << "a .md file was fitted";
  } catch (const OptionError& e) {
    ADD_FAILURE() << "the input file's kind is not a usage error: " << e.what();
  } catch (const DataError& e) {
    EXPECT_TRUE(has(e.reason(), "unknown input format \".md\"")) << e.reason();
  }
  std::filesystem::remove(notes);
}

TEST(FitInput, OneTableOfInputKinds) {
  using io::InputFileKind;
  for (const auto& e : io::volume_extensions())
    EXPECT_EQ(io::input_file_kind("seg" + e), InputFileKind::LabelVolume) << e;
  for (const auto& e : io::mesh_extensions())
    EXPECT_EQ(io::input_file_kind("bone" + e), InputFileKind::SurfaceMesh) << e;
  EXPECT_EQ(io::input_file_kind("dir/Muscle.JSON"), InputFileKind::Json);    // any case
  EXPECT_EQ(io::input_file_kind("SEG.NII.GZ"), InputFileKind::LabelVolume);  // taken whole
  EXPECT_EQ(io::input_file_kind("notes.gz"), InputFileKind::Unknown);
  EXPECT_EQ(io::input_file_kind("solid.vtu"), InputFileKind::Unknown);  // an output, not an input
  EXPECT_EQ(io::input_file_kind(".json"), InputFileKind::Unknown);      // a name is more than that
}
