// The "fibres" input of bsfit (src/io/inputs/fibres.cpp, docs/formats/fibres.md): on the bundled
// synthetic fibre sets the fitted solids give back the generator's fibre length and pennation;
// reversed fibres are turned round and counted; every bad input is a DataError naming the JSON
// path.
//
// Where the truth comes from: data/generate_fibre_sets.py builds every region as one fibre curve
// translated over a parallelogram, so all its fibres share one length and one pair of end angles,
// known in closed form; it writes them under "truth" in each file, and these tests read them from
// there. Tolerances: 1% in fibre length and 1 degree in mean pennation (the issue's), 2 degrees at
// a single end and for attachment angles: the generator's 0.15 mm digitiser noise moves an
// interpolating quadratic's end tangent by several degrees per fibre, which a region's 40-100
// fibres average down to about half a degree (the generator's docstring gives the spread over
// twelve seeds: at most 0.8 degrees mean, 1.7 degrees at an end).
#include <bsolid/architecture.hpp>
#include <bsolid/fold_certificate.hpp>
#include <bsolid/io/fit_input.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

namespace fs = std::filesystem;
using namespace bsolid;
using nlohmann::json;

namespace {

constexpr double kDeg = 180 / std::numbers::pi;

fs::path tmp_dir() {
  const fs::path d = fs::path(BSOLID_TEST_TMP) / "fibres_input";
  fs::create_directories(d);
  return d;
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

fs::path write(const json& j, const std::string& name = "bad.json") {
  const fs::path p = tmp_dir() / name;
  std::ofstream(p) << j.dump();
  return p;
}

void expect_error(const json& j, const std::string& path, const std::string& words,
                  const io::FitOptions& options = {}) {
  const fs::path file = write(j);
  try {
    io::fit_input_file(file, options);
    ADD_FAILURE() << "no error; expected one at " << path;
  } catch (const DataError& e) {
    EXPECT_EQ(e.json_path(), path) << e.what();
    EXPECT_NE(e.reason().find(words), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), file.string());
  }
}

// A small clean two-region set: region "a" of 3 layers along +x, "b" beside it; straight fibres
// along z with a little bend.
json small() {
  json regions = json::array();
  for (int r = 0; r < 2; ++r) {
    json layers = json::array();
    for (int i = 0; i < 3; ++i) {
      json layer = json::array();
      for (int j = 0; j < 4; ++j) {
        json f = json::array();
        for (int k = 0; k < 4; ++k)
          f.push_back({3.0 * i + 0.3 * k * k, 40.0 * r + 5.0 * j, 10.0 * k});
        layer.push_back(f);
      }
      layers.push_back(layer);
    }
    regions.push_back({{"name", r == 0 ? "a" : "b"}, {"layers", layers}});
  }
  return {{"type", "fibres"}, {"units", "mm"}, {"name", "small"}, {"regions", regions}};
}

struct Measured {
  io::FitResult fit;
  MuscleFibres fibres;
  std::vector<Architecture> arch;  // regions, then the whole muscle
};

Measured measure(const fs::path& file, std::optional<Vector> line, bool allow_folds = false) {
  io::FitOptions o;
  o.allow_folds = allow_folds;
  Measured m{io::fit_input_file(file, o), {}, {}};
  std::vector<const BSplineSolid*> solids;
  for (const auto& r : m.fit.regions) solids.push_back(&r.solid);
  FibreSampling s;
  s.count = 2000;
  s.samples = 8;
  s.line_of_action = line;
  m.fibres = sample_muscle_fibres(solids, s);
  m.arch = architectures(m.fibres);
  return m;
}

// The region's measures against its truth (pennation to the tendon, z).
void expect_truth(const Architecture& a, const json& t, const std::string& what) {
  const double L = t["fibre_length"];
  EXPECT_NEAR(a.length.mean, L, 0.01 * L) << what;
  const auto& p = t["pennation_deg_to_tendon"];
  EXPECT_NEAR(a.pennation.mean * kDeg, p["mean"].get<double>(), 1.0) << what;
  EXPECT_NEAR(a.pennation_start.mean * kDeg, p["origin"].get<double>(), 2.0) << what;
  EXPECT_NEAR(a.pennation_end.mean * kDeg, p["insertion"].get<double>(), 2.0) << what;
  const auto& at = t["attachment_deg"];
  EXPECT_NEAR(a.attachment_start.mean * kDeg, at["origin"].get<double>(), 2.0) << what;
  EXPECT_NEAR(a.attachment_end.mean * kDeg, at["insertion"].get<double>(), 2.0) << what;
  std::printf(
      "%-24s length %.3f (truth %.1f, %+.2f%%)  pennation %.2f (%.2f, %+.2f deg), ends %.2f %.2f "
      "(%.1f %.1f), attachment %.2f %.2f (%.1f %.1f)\n",
      what.c_str(), a.length.mean, L, 100 * (a.length.mean / L - 1), a.pennation.mean * kDeg,
      p["mean"].get<double>(), a.pennation.mean * kDeg - p["mean"].get<double>(),
      a.pennation_start.mean * kDeg, a.pennation_end.mean * kDeg, p["origin"].get<double>(),
      p["insertion"].get<double>(), a.attachment_start.mean * kDeg, a.attachment_end.mean * kDeg,
      at["origin"].get<double>(), at["insertion"].get<double>());
}

bool has_note(const io::FitReport& r, const std::string& words) {
  for (const auto& n : r.notes)
    if (n.find(words) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(FibresInput, UnipennateGivesBackItsTruth) {
  const fs::path file = fs::path(BSOLID_DATA) / "fibres-unipennate.json";
  const json truth = read_json(file)["truth"];
  const Measured tendon = measure(file, Vector(0, 0, 1));
  ASSERT_EQ(tendon.fit.regions.size(), 1u);
  EXPECT_EQ(tendon.fit.regions[0].name, "unipennate");
  expect_truth(tendon.arch[0], truth, "unipennate, tendon");
  EXPECT_GT(jacobian_range(tendon.fit.solid).min, 0);
  // The volume of the ideal parallelepiped; the noise moves its faces by ~0.15 mm on ~20 mm of
  // thickness, so 1%.
  EXPECT_NEAR(tendon.arch[0].volume, truth["volume"].get<double>(),
              0.01 * truth["volume"].get<double>());

  // The default line of action: the principal long axis, which the generator computed for the
  // ideal solid; the fitted one's is within half a degree of it, and the pennation to it within 1.
  const Measured principal = measure(file, std::nullopt);
  const auto& ax = truth["principal_axis"];
  const Vector want(ax[0].get<double>(), ax[1].get<double>(), ax[2].get<double>());
  EXPECT_LT(line_angle(principal.fibres.line_of_action, want) * kDeg, 0.5);
  EXPECT_NEAR(principal.arch[0].pennation.mean * kDeg,
              truth["pennation_deg_to_principal_axis"].get<double>(), 1.0);

  // Reversed fibres: the generator's three, by region, layer and fibre.
  const auto& r = tendon.fit.report;
  EXPECT_TRUE(has_note(r, "reversed 3 fibres digitised insertion to origin")) << r.notes.size();
  for (const auto& f : truth["reversed_fibres"]) {
    const std::string id = f[0].get<std::string>() + " " + std::to_string(f[1].get<int>()) + "/" +
                           std::to_string(f[2].get<int>());
    EXPECT_TRUE(has_note(r, id)) << id;
  }
  // Fidelity: the digitised points against the solid, within a few noise levels.
  ASSERT_TRUE(r.data_distance_max.has_value());
  EXPECT_LT(*r.data_distance_rms, 3 * truth["noise_mm"].get<double>());
}

TEST(FibresInput, BipennateHalvesGiveBackTheirTruth) {
  const fs::path file = fs::path(BSOLID_DATA) / "fibres-bipennate.json";
  const json truth = read_json(file)["truth"];
  const Measured m = measure(file, std::nullopt);
  ASSERT_EQ(m.fit.regions.size(), 2u);
  EXPECT_EQ(m.fit.regions[0].name, "lateral");
  EXPECT_EQ(m.fit.regions[1].name, "medial");
  // Mirror symmetry puts the principal long axis on the tendon (z): the default line of action
  // and the given one agree, and both halves are right-handed solids (one needed its v flipped).
  EXPECT_LT(line_angle(m.fibres.line_of_action, Vector(0, 0, 1)) * kDeg, 0.5);
  for (std::size_t r = 0; r < 2; ++r) {
    expect_truth(m.arch[r], truth["regions"][m.fit.regions[r].name], m.fit.regions[r].name);
    EXPECT_GT(jacobian_range(m.fit.regions[r].solid).min, 0);
  }
  expect_truth(m.arch[2], truth, "bipennate, whole");
  EXPECT_NEAR(m.arch[2].volume, truth["volume"].get<double>(),
              0.01 * truth["volume"].get<double>());
  EXPECT_TRUE(has_note(m.fit.report, "reversed 2 fibres"));
}

TEST(FibresInput, SoleusRegionsGiveBackTheirTruth) {
  const fs::path file = fs::path(BSOLID_DATA) / "soleus-fibres.json";
  const json truth = read_json(file)["truth"];
  // Its marginal region folds as fitted (a fibre set is not untangled): kept with allow_folds.
  const Measured m = measure(file, Vector(0, 0, 1), true);
  ASSERT_EQ(m.fit.regions.size(), 3u);
  for (std::size_t r = 0; r < 3; ++r) {
    const std::string& name = m.fit.regions[r].name;
    expect_truth(m.arch[r], truth["regions"][name], "soleus " + name);
    EXPECT_GT(jacobian_range(m.fit.regions[r].solid).min, 0) << name;
  }
  // The first region's solid is the result's `solid`.
  EXPECT_EQ(m.fit.solid.control_points(), m.fit.regions[0].solid.control_points());
  EXPECT_TRUE(has_note(m.fit.report, "reversed 3 fibres"));
}

// Issue 27: a fit not proven fold-free is refused, naming the fold; allow_folds keeps it. The
// soleus's marginal region folds as fitted and, a fibre set, is not untangled.
TEST(FibresInput, FoldedRegionRefusedUnlessAllowed) {
  const fs::path file = fs::path(BSOLID_DATA) / "soleus-fibres.json";
  try {
    (void)io::fit_input_file(file);
    ADD_FAILURE() << "the folded marginal region was not refused";
  } catch (const DataError& e) {
    const std::string why = e.reason();
    EXPECT_EQ(e.file(), file.string());
    for (const char* word :
         {"region marginal folds (proven) in ", "worst det J -", " mm^3 at (u, v, w) = (",
          "folded volume ", "untangling does not apply", "kept only with allow_folds"})
      EXPECT_NE(why.find(word), std::string::npos) << word << " not in: " << why;
    // The regions proven fold-free are not named.
    EXPECT_EQ(why.find("posterior"), std::string::npos) << why;
    EXPECT_EQ(why.find("anterior"), std::string::npos) << why;
  }
  io::FitOptions o;
  o.allow_folds = true;
  const io::FitResult r = io::fit_input_file(file, o);
  ASSERT_EQ(r.regions.size(), 3u);
  ASSERT_EQ(r.untangling.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& reg = r.regions[k];
    ASSERT_TRUE(reg.certificate) << reg.name;
    // The carried certificate is the final solid's: the same computation gives the same bits.
    const FoldCertificate again = certify_jacobian(reg.solid);
    EXPECT_EQ(reg.certificate->sign, again.sign) << reg.name;
    EXPECT_EQ(reg.certificate->lower, again.lower) << reg.name;
    EXPECT_EQ(reg.certificate->span_sign, again.span_sign) << reg.name;
    const bool marginal = reg.name == "marginal";
    EXPECT_EQ(reg.certificate->folded(), marginal) << reg.name;
    EXPECT_EQ(r.untangling[k].status,
              marginal ? io::Untangling::Status::NotApplicable : io::Untangling::Status::NotNeeded)
        << reg.name;
    EXPECT_FALSE(r.untangling[k].moved()) << reg.name;
  }
}

TEST(FibresInput, FitBlocksAndOptions) {
  json j = small();
  j["fit"] = {{"degree", {2, 2, 2}}, {"control_points", {3, 4, 4}}};
  j["regions"][1]["fit"] = {{"control_points", {3, 3, 5}}};
  const io::FitResult r = io::fit_input_file(write(j, "blocks.json"));
  ASSERT_EQ(r.regions.size(), 2u);
  EXPECT_EQ(r.regions[0].solid.distinct(2), 4);  // the file's block
  EXPECT_EQ(r.regions[1].solid.distinct(1), 3);  // the region's own
  EXPECT_EQ(r.regions[1].solid.distinct(2), 5);
  io::FitOptions o;
  o.control = std::array<int, 3>{4, 4, 6};
  o.degree = std::array<int, 3>{1, 2, 3};
  const io::FitResult c = io::fit_input_file(write(j, "blocks.json"), o);
  for (const auto& reg : c.regions) {  // the command line over both blocks
    EXPECT_EQ(reg.solid.distinct(2), 6);
    EXPECT_EQ(reg.solid.degree(0), 1);
    EXPECT_EQ(reg.solid.degree(2), 3);
  }
  // The digitised points lie on the solid to well under the layer spacing (3 mm) for fibres this
  // smooth (a parabola 2.7 mm deep over 30 mm).
  ASSERT_TRUE(c.report.data_distance_max.has_value());
  EXPECT_LT(*c.report.data_distance_max, 0.3);
  EXPECT_LT(*r.report.data_distance_max, 0.3);
}

TEST(FibresInput, RepairsAreNoted) {
  json j = small();
  auto& layer = j["regions"][0]["layers"][1];
  json rev = json::array();
  for (auto it = layer.rbegin(); it != layer.rend(); ++it) rev.push_back(*it);
  layer = rev;  // side to side the other way
  auto& f = j["regions"][1]["layers"][2][1];
  json back = json::array();
  for (auto it = f.rbegin(); it != f.rend(); ++it) back.push_back(*it);
  f = back;  // insertion to origin
  j["regions"][1]["layers"][0][0].insert(j["regions"][1]["layers"][0][0].begin() + 1,
                                         j["regions"][1]["layers"][0][0][1]);  // a repeated point
  const io::FitResult r = io::fit_input_file(write(j, "repairs.json"));
  EXPECT_TRUE(has_note(r.report, "reversed 1 fibre digitised insertion to origin"))
      << r.report.notes[0];
  EXPECT_TRUE(has_note(r.report, "b 2/1"));
  EXPECT_TRUE(has_note(r.report, "side-to-side order of 1 layer"));
  EXPECT_TRUE(has_note(r.report, "a layer 1"));
  EXPECT_TRUE(has_note(r.report, "dropped 1 point"));
}

TEST(FibresInput, BadFilesNameTheJsonPath) {
  const json good = small();
  json j = good;
  j["regions"] = json::array();
  expect_error(j, "/regions", "at least 1");
  j = good, j.erase("regions");
  expect_error(j, "/", "missing key \"regions\"");
  j = good, j["regions"][0]["layers"] = json::array();
  expect_error(j, "/regions/0/layers", "a region without layers");
  j = good, j["regions"][0]["layers"] = json::array({good["regions"][0]["layers"][0]});
  expect_error(j, "/regions/0/layers", "at least two layers");
  j = good, j["regions"][1]["layers"][2] = json::array();
  expect_error(j, "/regions/1/layers/2", "a layer without fibres");
  j = good, j["regions"][0]["layers"][1][3] = json::array({{1.0, 2.0, 3.0}});
  expect_error(j, "/regions/0/layers/1/3", "at least two distinct points, this one has 1");
  j = good, j["regions"][0]["layers"][1][3] = json::array({{1.0, 2.0, 3.0}, {1.0, 2.0, 3.0}});
  expect_error(j, "/regions/0/layers/1/3", "at least two distinct points");
  j = good, j["regions"][0]["layers"][1][2][1][2] = nullptr;
  expect_error(j, "/regions/0/layers/1/2/1/2", "expected a number");
  j = good, j["regions"][0]["layers"][1][2][1] = {1.0, 2.0};
  expect_error(j, "/regions/0/layers/1/2/1", "[x, y, z]");
  j = good, j["regions"][1]["name"] = "a";
  expect_error(j, "/regions/1/name", "duplicate region name \"a\" (also at /regions/0/name)");
  j = good, j["regions"][1]["name"] = "";
  expect_error(j, "/regions/1/name", "needs a name");
  j = good, j["regions"][1].erase("name");
  expect_error(j, "/regions/1", "missing key \"name\"");
  j = good, j["regions"][0]["layers"][2] = "layer";
  expect_error(j, "/regions/0/layers/2", "expected a layer");
  j = good;
  for (auto& layer : j["regions"][0]["layers"]) layer = json::array({layer[0]});
  expect_error(j, "/regions/0/layers", "single fibre");
  // A layer that crosses the one above: layer 2 of region b (x = 6) pulled to x = 1, between
  // layers 0 and 1, for its last two fibres.
  j = good;
  for (int f = 2; f < 4; ++f)
    for (auto& p : j["regions"][1]["layers"][2][f]) p[0] = p[0].get<double>() - 5.0;
  expect_error(j, "/regions/1/layers/2", "layer 2 crosses layer 1");
  // The fit blocks and the command line.
  j = good, j["fit"] = {{"control_points", {3, 1, 4}}};
  expect_error(j, "/fit/control_points/1", "cannot carry degree 2");
  j = good, j["regions"][1]["fit"] = {{"degree", {2, 0, 2}}};
  expect_error(j, "/regions/1/fit/degree/1", "out of range");
  j = good, j["fit"] = "auto";
  expect_error(j, "/fit", "expected an object");
  io::FitOptions o;
  o.control = std::array<int, 3>{2, 4, 4};
  try {
    io::fit_input_file(write(good), o);
    ADD_FAILURE() << "control 2,4,4 with degree 2 was taken";
  } catch (const DataError& e) {
    EXPECT_NE(e.reason().find("control: "), std::string::npos) << e.what();
  }
  o = {};
  o.settings["smoothing"] = 1;
  try {
    io::fit_input_file(write(good), o);
    ADD_FAILURE() << "--smoothing was taken";
  } catch (const OptionError& e) {  // the caller's option, not the file: a usage error
    EXPECT_NE(e.reason().find("smoothing applies to a contours input"), std::string::npos)
        << e.what();
  }
  o = {};
  o.bones = {"tibia.obj"};
  EXPECT_THROW(io::fit_input_file(write(good), o), OptionError);
}

TEST(FibresInput, NonFiniteNumbers) {
  // JSON has no NaN or infinity: a bare NaN is no JSON, 1e999 overflows and is named by path.
  std::string text = small().dump();
  const std::string first = "[0.0,0.0,0.0]";
  const auto at = text.find(first);
  ASSERT_NE(at, std::string::npos);
  std::string nan = text;
  nan.replace(at, first.size(), "[NaN,0.0,0.0]");
  const fs::path p = tmp_dir() / "nan.json";
  std::ofstream(p) << nan;
  EXPECT_THROW(io::fit_input_file(p), DataError);
  std::string inf = text;
  inf.replace(at, first.size(), "[1e999,0.0,0.0]");
  std::ofstream(p, std::ios::trunc) << inf;
  try {
    io::fit_input_file(p);
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_EQ(e.json_path(), "/regions/0/layers/0/0/0/0") << e.what();
  }
}
