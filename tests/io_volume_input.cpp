// Label volumes as bsfit inputs (src/io/inputs/volume.cpp): voxelised analytic shapes written by
// the test in every format, at several resolutions and anisotropic, rotated spacings, converge to
// the shape; the real tibialis anterior mask fits fold-free to its voxel volume and reproduces the
// shared contours; bad volumes are DataErrors that say what is wrong.
#include <bsolid/fold_certificate.hpp>
#include <bsolid/io/fit_input.hpp>
#include <bsolid/measures.hpp>
#include <bsolid/tessellate.hpp>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "expect_fit_error.hpp"

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkMetaImageWriter.h>
#include <vtkNIFTIImageHeader.h>
#include <vtkNIFTIImageWriter.h>
#include <vtkNew.h>
#include <vtkXMLImageDataWriter.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <sys/stat.h>

namespace fs = std::filesystem;
using namespace bsolid;

namespace {

constexpr double pi = std::numbers::pi;

fs::path tmp_dir() {
  const fs::path d = fs::path(BSOLID_TEST_TMP) / "volume_input" /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(d);
  return d;
}

// A label volume: voxel (i, j, k) at origin + R diag(spacing) (i, j, k), value label(x).
struct Volume {
  std::array<int, 3> dims{};
  std::array<double, 3> spacing{1, 1, 1};
  Point origin{0.0};
  glm::dmat3 R{1.0};  // columns: the axes' unit directions
  std::vector<unsigned char> v;
  Point at(int i, int j, int k) const {
    return origin + R * Vector(i * spacing[0], j * spacing[1], k * spacing[2]);
  }
  std::size_t count(unsigned char l) const { return std::count(v.begin(), v.end(), l); }
};

Volume voxelise(std::array<int, 3> dims, std::array<double, 3> spacing, Point origin, glm::dmat3 R,
                const std::function<unsigned char(const Point&)>& label) {
  Volume vol{dims, spacing, origin, R, {}};
  vol.v.resize(static_cast<std::size_t>(dims[0]) * dims[1] * dims[2]);
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i)
        vol.v[(static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i] = label(vol.at(i, j, k));
  return vol;
}

vtkNew<vtkImageData> image(const Volume& vol, bool with_direction) {
  vtkNew<vtkImageData> im;
  im->SetDimensions(vol.dims[0], vol.dims[1], vol.dims[2]);
  im->SetSpacing(vol.spacing[0], vol.spacing[1], vol.spacing[2]);
  im->SetOrigin(vol.origin.x, vol.origin.y, vol.origin.z);
  if (with_direction)
    im->SetDirectionMatrix(vol.R[0][0], vol.R[1][0], vol.R[2][0], vol.R[0][1], vol.R[1][1],
                           vol.R[2][1], vol.R[0][2], vol.R[1][2], vol.R[2][2]);
  im->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  std::copy(vol.v.begin(), vol.v.end(), static_cast<unsigned char*>(im->GetScalarPointer()));
  return im;
}

// Raw NRRD with "space directions" (the test's own writer: VTK has none).
fs::path write_nrrd(const Volume& vol, const fs::path& p,
                    const std::string& space = "left-posterior-superior") {
  std::ofstream f(p, std::ios::binary);
  f << "NRRD0004\ntype: uint8\ndimension: 3\nspace: " << space << "\nsizes: " << vol.dims[0] << " "
    << vol.dims[1] << " " << vol.dims[2] << "\nspace directions:";
  char buf[200];
  for (int a = 0; a < 3; ++a) {
    const Vector d = vol.R[a] * vol.spacing[a];
    std::snprintf(buf, sizeof buf, " (%.17g,%.17g,%.17g)", d.x, d.y, d.z);
    f << buf;
  }
  std::snprintf(buf, sizeof buf, "\nspace origin: (%.17g,%.17g,%.17g)\n", vol.origin.x,
                vol.origin.y, vol.origin.z);
  f << "\nkinds: domain domain domain\nendian: little\nencoding: raw" << buf << "\n";
  f.write(reinterpret_cast<const char*>(vol.v.data()), static_cast<std::streamsize>(vol.v.size()));
  return p;
}

fs::path write_volume(const Volume& vol, const std::string& name) {
  const fs::path p = tmp_dir() / name;
  const std::string ext = name.ends_with(".nii.gz") ? ".nii" : p.extension().string();
  if (ext == ".nrrd") return write_nrrd(vol, p);
  if (ext == ".vti") {
    vtkNew<vtkXMLImageDataWriter> w;
    w->SetInputData(image(vol, true));
    w->SetFileName(p.string().c_str());
    w->Write();
  } else if (ext == ".mha") {
    vtkNew<vtkMetaImageWriter> w;  // writes no orientation: axis-aligned volumes only
    w->SetInputData(image(vol, false));
    w->SetFileName(p.string().c_str());
    w->SetCompression(false);
    w->Write();
  } else if (ext == ".nii") {
    // The rotation and origin go into the qform; the image itself is at 0, axis-aligned.
    vtkNew<vtkNIFTIImageWriter> w;
    Volume at_zero = vol;
    at_zero.origin = Point(0.0);
    w->SetInputData(image(at_zero, false));
    vtkNew<vtkMatrix4x4> q;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) q->SetElement(r, c, vol.R[c][r]);
      q->SetElement(r, 3, vol.origin[r]);
    }
    w->SetQFormMatrix(q);
    w->SetFileName(p.string().c_str());
    w->Write();
  }
  return p;
}

glm::dmat3 rotation(double angle_deg) {  // about (1, 1, 0) / sqrt 2: tilts every image axis
  const double t = angle_deg * pi / 180, c = std::cos(t), s = std::sin(t);
  const Vector n = glm::normalize(Vector(1, 1, 0));
  glm::dmat3 R;
  for (int a = 0; a < 3; ++a) {
    Vector e(0.0);
    e[a] = 1;
    R[a] = e * c + glm::cross(n, e) * s + n * glm::dot(n, e) * (1 - c);
  }
  return R;
}

// The ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 <= 1 about `centre`, its long axis along `up`.
struct Ellipsoid {
  double a = 7, b = 5, c = 18;
  double volume() const { return 4.0 / 3.0 * pi * a * b * c; }
  // Distance of p from the surface, to first order (|F| / |grad F|); exact enough at the
  // sub-voxel distances measured here.
  double distance(const Point& p) const {
    const double F = p.x * p.x / (a * a) + p.y * p.y / (b * b) + p.z * p.z / (c * c) - 1;
    const Vector g(2 * p.x / (a * a), 2 * p.y / (b * b), 2 * p.z / (c * c));
    return std::abs(F) / glm::length(g);
  }
};

// Largest distance of the solid's sampled boundary from an analytic surface, in the frame where
// that surface is defined (world = R local + centre).
double boundary_error(const BSplineSolid& s, const std::function<double(const Point&)>& dist) {
  const SurfaceTessellation t = tessellate_surface(s, {6, 64, 64});
  double worst = 0;
  for (const Point& p : t.points) worst = std::max(worst, dist(p));
  return worst;
}

}  // namespace

// A voxelised ellipsoid at three resolutions, 2.5 x anisotropic and tilted 30 degrees out of the
// image axes, as NRRD with space directions: the volume stays within the count search's 0.5%, the
// surface RMS falls with the voxels (measured h = 1, 0.5, 0.25 mm: 0.20, 0.13, 0.08 mm) and the
// boundary stays within about a slice of the ellipsoid (the tips lie up to a slice beyond the end
// contours).
TEST(VolumeInput, EllipsoidConverges) {
  const Ellipsoid E;
  const glm::dmat3 R = rotation(30);
  const Point centre(3, -2, 40);
  double last_rms = INFINITY;
  for (double h : {1.0, 0.5, 0.25}) {
    const std::array<double, 3> sp{h, h, 2.5 * h};
    // Cover the ellipsoid in the tilted frame: half-widths 24 mm in every direction.
    std::array<int, 3> dims{};
    for (int a = 0; a < 3; ++a) dims[a] = static_cast<int>(std::ceil(48 / sp[a])) + 1;
    const Point origin = centre - R * Vector(24, 24, 24);
    const Volume vol = voxelise(dims, sp, origin, R, [&](const Point& x) {
      // The ellipsoid's long axis along world z, whatever the image axes.
      const Vector d = x - centre;
      return d.x * d.x / (E.a * E.a) + d.y * d.y / (E.b * E.b) + d.z * d.z / (E.c * E.c) <= 1 ? 1
                                                                                              : 0;
    });
    const fs::path file = write_volume(vol, "ellipsoid.nrrd");
    io::FitOptions o;
    // At 0.25 mm a fold of det J -0.3 (max 13,600) is proven in the end layer (w < 0.001, on the
    // boundary) and untangling does not remove it: a known limitation. Such a fit is refused,
    // naming the fold and that untangling was tried; allow_folds keeps it for the measures below.
    if (h < 0.5) {
      try {
        (void)io::fit_input_file(file, o);
        ADD_FAILURE() << "the 0.25 mm ellipsoid's fold was not refused";
      } catch (const DataError& e) {
        const std::string why = e.reason();
        EXPECT_EQ(e.file(), file.string());
        for (const char* word :
             {"the solid folds (proven)", "worst det J", "at (u, v, w) = (", "folded volume",
              "untangling was tried (", "could not prove it fold-free", "allow_folds"})
          EXPECT_NE(why.find(word), std::string::npos) << word << " not in: " << why;
      }
      o.allow_folds = true;
    }
    const io::FitResult r = io::fit_input_file(file, o);
    const double V = volume(r.solid);
    const double verr = std::abs(V - E.volume()) / E.volume();
    const double berr =
        boundary_error(r.solid, [&](const Point& p) { return E.distance(p - centre); });
    ASSERT_TRUE(r.report.surface_rms && r.report.source_volume);
    std::printf(
        "h %.3g: volume %.6g (analytic %.6g, error %.3g%%), voxels %.6g, boundary %.3g mm, "
        "Hausdorff %.3g RMS %.3g mm to the voxel surface, %zu contours\n",
        h, V, E.volume(), 100 * verr, *r.report.source_volume, berr, *r.report.surface_hausdorff,
        *r.report.surface_rms, r.contours.size());
    EXPECT_GT(jacobian_range(r.solid).min, 0);  // sampled: the certificate follows below
    // The voxel count is the shape's volume to within its surface voxels: 4% at the coarsest.
    EXPECT_NEAR(*r.report.source_volume, E.volume(), 0.04 * E.volume());
    // The counts are the fewest that meet the tolerance (half a pixel RMS) and the stack's volume
    // within 0.5%, so the volume error stays within about that instead of converging (measured
    // 0.11%, 0.034%, 0.22%), and the surface RMS falls with the pixel (measured 0.20, 0.13,
    // 0.08 mm: each halving cuts it by at least a third).
    EXPECT_LT(verr, 0.006);
    EXPECT_LT(*r.report.surface_rms, 0.67 * last_rms);
    const FoldCertificate cert = certify_jacobian(r.solid);
    std::printf("  certificate: %s\n", describe(cert, "mm").c_str());
    // The fit carries the certificate of its final solid: the same one, computed once.
    ASSERT_TRUE(r.regions[0].certificate);
    EXPECT_EQ(r.regions[0].certificate->sign, cert.sign);
    EXPECT_EQ(r.regions[0].certificate->lower, cert.lower);  // the same computation: exactly
    EXPECT_EQ(r.regions[0].certificate->span_sign, cert.span_sign);
    // Proven fold-free at 1 and 0.5 mm (above, at 0.25 mm, the fold is refused).
    if (h >= 0.5) {
      EXPECT_TRUE(cert.fold_free()) << describe(cert, "mm");
    } else {
      EXPECT_TRUE(cert.folded()) << describe(cert, "mm");
      ASSERT_EQ(r.untangling.size(), 1u);
      EXPECT_EQ(r.untangling[0].status, io::Untangling::Status::Failed);
      EXPECT_GE(r.untangling[0].rounds, 1);
    }
    // Within about a slice spacing of the analytic surface everywhere (measured 1.09, 0.98,
    // 0.83 spacings).
    EXPECT_LT(berr, 1.2 * sp[2]);
    last_rms = *r.report.surface_rms;
  }
}

// A bent tube (centre line x = 6 sin(pi z / 40), circular cross-sections r = 4 across z, volume
// pi r^2 L by Cavalieri) in .vti (with a direction matrix), .mha, .nii and .nii.gz (with a
// rotation in the qform), slice spacing 2x the
// pixel: the same shape from every reader, and its volume converges. Measured: 1 mm pixels
// -5.4%, 0.5 mm -1.8% (first order: marching squares on a binary mask cuts the pixel corners,
// an area loss proportional to perimeter x pixel, large on this thin tube of radius 4 pixels).
TEST(VolumeInput, BentTubeInEveryFormat) {
  const double r0 = 4, L = 40;
  const auto tube = [&](const Point& x) -> unsigned char {
    const double cx = 6 * std::sin(pi * x.z / L);
    return x.z >= 0 && x.z <= L && (x.x - cx) * (x.x - cx) + x.y * x.y <= r0 * r0 ? 1 : 0;
  };
  double last = INFINITY;
  for (double h : {1.0, 0.5}) {
    const std::array<double, 3> sp{h, h, 2 * h};
    // The slices with centres at z = 0 .. L are labelled whole, and the solid runs to their outer
    // faces: the voxels' tube is L + one slice long.
    const double exact = pi * r0 * r0 * (L + sp[2]);
    const std::array<int, 3> dims{static_cast<int>(24 / h) + 1, static_cast<int>(12 / h) + 1,
                                  static_cast<int>(44 / sp[2]) + 1};
    const Point origin(-9, -6, -2);
    std::vector<double> volumes;
    for (const std::string name : {"tube.vti", "tube.mha", "tube.nii", "rotated.nii.gz"}) {
      // The .vti and the .nii.gz carry a rotation about z by 90 degrees (the image's i runs along
      // world y), the NIfTI in its qform.
      const bool rotated = name == "tube.vti" || name == "rotated.nii.gz";
      glm::dmat3 R(1.0);
      Point o = origin;
      std::array<int, 3> d = dims;
      std::array<double, 3> s = sp;
      if (rotated) {
        R[0] = Vector(0, 1, 0), R[1] = Vector(-1, 0, 0);
        std::swap(d[0], d[1]), std::swap(s[0], s[1]);
        o = Point(15, -6, -2);
      }
      const Volume vol = voxelise(d, s, o, R, tube);
      ASSERT_GT(vol.count(1), 0u);
      const io::FitResult r = io::fit_input_file(write_volume(vol, name));
      EXPECT_TRUE(certify_jacobian(r.solid).fold_free()) << name;
      volumes.push_back(volume(r.solid));
      // Physical coordinates: the solid sits where the tube is, in every format.
      const double worst = boundary_error(r.solid, [&](const Point& p) {
        const double cx = 6 * std::sin(pi * p.z / L);
        const double rad = std::hypot(p.x - cx, p.y);
        return p.z < 0.5 * sp[2] || p.z > L - 0.5 * sp[2] ? 0.0 : std::abs(rad - r0);
      });
      EXPECT_LT(worst, 1.5 * h) << name;  // a pixel and a half (marching squares + smoothing)
    }
    // One voxel set, three readers: .mha and .nii the same solid (up to NIfTI's float origin);
    // the rotated .vti's contours start elsewhere (its image axes differ), which moves the solid's
    // v = 0 and changes the volume by the fit's own discretisation (measured 0.04% with the
    // paper's arclength along w, 0.26% at the coarsest pixel with the shared slice parameters,
    // whose iso-w surfaces follow the slices rather than spreading the pixel steps along w).
    EXPECT_NEAR(volumes[2], volumes[1], 1e-6 * volumes[1]);
    EXPECT_NEAR(volumes[0], volumes[1], 3e-3 * volumes[1]);
    EXPECT_NEAR(volumes[3], volumes[0], 1e-6 * volumes[0]);  // the same rotation, gzipped NIfTI
    const double err = std::abs(volumes[0] - exact) / exact;
    std::printf("h %.3g: tube volume %.6g (exact %.6g, error %.3g%%)\n", h, volumes[0], exact,
                100 * err);
    EXPECT_LT(err, 0.6 * last);
    last = err;
  }
}

// The real tibialis anterior (1 x 1 x 7 mm MRI segmentation): fold-free, volume within 3% of the
// voxels (measured -0.44%: the solid stops at the first and last slice centres), boundary within
// about a voxel of the segmentation's surface (Hausdorff dominated by the 3.5 mm half slices at
// the ends; RMS below a pixel), and the contours are those of the shared contours.json, which was
// made by the same marching squares: the same point sets, slice by slice.
TEST(VolumeInput, RealTibialisAnterior) {
  const fs::path dir = fs::path(BSOLID_SHARED_DATA) / "tibialis-anterior";
  if (!fs::exists(dir / "mask.nrrd")) GTEST_SKIP() << "no shared data at " << dir;
  const io::FitResult r = io::fit_input_file(dir / "mask.nrrd");
  ASSERT_TRUE(r.report.source_volume && r.report.surface_hausdorff);
  EXPECT_NEAR(*r.report.source_volume, 94374, 0.5);  // 13,482 voxels x 7 mm^3 (its README)
  const double V = volume(r.solid);
  std::printf("TA: volume %.6g (voxels %.6g, %+.3g%%), Hausdorff %.3g mm, RMS %.3g mm\n", V,
              *r.report.source_volume, 100 * (V / *r.report.source_volume - 1),
              *r.report.surface_hausdorff, *r.report.surface_rms);
  EXPECT_TRUE(certify_jacobian(r.solid).fold_free());
  EXPECT_NEAR(V, *r.report.source_volume, 0.03 * *r.report.source_volume);
  EXPECT_LT(*r.report.surface_rms, 1.0);        // a pixel
  EXPECT_LT(*r.report.surface_hausdorff, 7.1);  // a voxel's diagonal, sqrt(1 + 1 + 49) mm

  std::ifstream in(dir / "contours.json");
  const nlohmann::json ref = nlohmann::json::parse(in);
  // The fitted contours are the file's and, first and last, the end ones moved half a slice out.
  ASSERT_EQ(r.contours.size(), ref["contours"].size() + 2);
  for (std::size_t i = 0; i < ref["contours"].size(); ++i) {
    std::vector<std::array<double, 3>> a, b;
    for (const Point& p : r.contours[i + 1]) a.push_back({p.x, p.y, p.z});
    for (const auto& p : ref["contours"][i]["points"])
      b.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
    // Both are the edge midpoints of the same pixels, in the same order from the same start (the
    // top, rightmost point); the label's outlines are then moved out along their normals to
    // enclose their pixels (measured 0.007 to 0.021 pixels here): within 0.05 mm point by point.
    ASSERT_EQ(a.size(), b.size()) << "contour " << i;
    double worst = 0;
    for (std::size_t k = 0; k < a.size(); ++k)
      worst = std::max(worst, std::hypot(a[k][0] - b[k][0], a[k][1] - b[k][1], a[k][2] - b[k][2]));
    EXPECT_LT(worst, 0.05) << "contour " << i;
  }
}

// A piece apart from the rest is left out, a hole in a slice is filled, and both are said; labels
// are chosen or refused with the labels present; an image axis can be chosen.
TEST(VolumeInput, PiecesHolesAndLabels) {
  Volume vol = voxelise({30, 30, 12}, {1, 1, 2}, Point(0.0), glm::dmat3(1.0), [](const Point& x) {
    const double r = std::hypot(x.x - 12, x.y - 12);
    if (x.z < 2 || x.z > 20) return 0;
    if (x.z > 9 && x.z < 13 && r < 2.5) return 0;                // a hole on slices 5 and 6
    if (x.z > 13 && x.z < 17 && x.x > 24 && x.y > 24) return 1;  // a second piece on 7 and 8
    return r < 8 ? 1 : x.x < 2 && x.y < 2 ? 2 : 0;               // label 2: a small block
  });
  const fs::path file = write_volume(vol, "pieces.nrrd");
  expect_data_error(file, "several labels; choose one with label: 1 (");
  io::FitOptions o;
  o.label = 7;
  expect_data_error(file, "label 7 is not in the volume (labels present: 1 (", o);
  o.label = 1;
  const auto notes_of = [](const io::FitResult& r) {
    std::string notes;
    for (const auto& n : r.report.notes) notes += n + "\n";
    return notes;
  };
  // The second piece touches the first nowhere (26-connected): left out before slicing, so the
  // label spans 20 mm in k and 16 in i and j.
  const io::FitResult whole = io::fit_input_file(file, o);
  const std::string across = notes_of(whole);
  EXPECT_NE(across.find("sliced along k (the image axis nearest the label's principal axis, 0.0 "
                        "degrees from it)"),
            std::string::npos)
      << across;
  EXPECT_NE(across.find("in 2 pieces (26-connected); kept the largest (1888 voxels) and left out "
                        "50 voxels"),
            std::string::npos)
      << across;
  EXPECT_NEAR(*whole.report.source_volume, 1888 * 2.0, 1e-9);  // the piece kept, 2 mm^3 voxels
  o.slice_axis = 2;
  const io::FitResult r = io::fit_input_file(file, o);
  const std::string notes = notes_of(r);
  EXPECT_NE(notes.find("left out holes on slices 5, 6"), std::string::npos) << notes;
  EXPECT_NE(notes.find("sliced along k (slice_axis)"), std::string::npos) << notes;
  EXPECT_EQ(r.contours.size(), 12u);  // 10 slices and a copy of each end one half a slice out
  EXPECT_TRUE(certify_jacobian(r.solid).fold_free());
}

// One 26-connected piece whose slices hold two: a prong joined to the belly by a bridge on slice 6
// stands apart on slices 7 to 10. Each of those keeps its largest outline and the rest is said
// (the one-piece-per-slice CVSF cannot hold both).
TEST(VolumeInput, SliceWithSeveralPiecesOfOneLabel) {
  Volume vol = voxelise({30, 30, 12}, {1, 1, 2}, Point(0.0), glm::dmat3(1.0), [](const Point& x) {
    if (x.z < 2 || x.z > 21) return 0;
    if (std::hypot(x.x - 10, x.y - 15) < 6) return 1;  // the belly
    const bool band = x.y > 13 && x.y < 17;
    if (band && x.z > 11 && x.z < 13 && x.x > 10 && x.x < 27) return 1;  // the bridge
    if (band && x.z > 13 && x.x > 22 && x.x < 27) return 1;              // the prong
    return 0;
  });
  const fs::path file = write_volume(vol, "prong.nrrd");
  io::FitOptions o;
  o.slice_axis = 2;
  o.branches = false;  // the largest piece of each slice only
  const io::FitResult r = io::fit_input_file(file, o);
  std::string notes;
  for (const auto& n : r.report.notes) notes += n + "\n";
  EXPECT_EQ(notes.find("26-connected"), std::string::npos) << notes;  // one piece in 3-D
  EXPECT_NE(notes.find("WARNING: kept the largest piece of each slice; left out other pieces on "
                       "slices 7, 8, 9, 10"),
            std::string::npos)
      << notes;
  // By default the prong (4 slices, 7% of the voxels) is a branch: the belly splits above the
  // bridge into itself and the prong.
  o.branches = true;
  const io::FitResult b = io::fit_input_file(file, o);
  ASSERT_EQ(b.regions.size(), 3u);
  notes.clear();
  for (const auto& n : b.report.notes) notes += n + "\n";
  EXPECT_NE(notes.find("branch 1 slices 1 to 6, into branches 2 and 3; branch 2 slices 7 to 10, "
                       "from branch 1; branch 3 slices 7 to 10, from branch 1"),
            std::string::npos)
      << notes;
  EXPECT_EQ(notes.find("kept the largest piece of each slice"), std::string::npos) << notes;
}

// A two-headed label like a gastrocnemius: two elliptic heads 14 mm apart that close in below
// until they overlap into one trunk, in uneven voxels far from the origin. It splits into a trunk
// and two heads, each a solid proven fold-free; where they meet their end faces lie in one plane
// (the slab boundary) to rounding, and the union's volume is the label's voxels' within 1% (no
// voxel counted twice). Keeping the largest piece of each slice instead loses a head: -31%.
TEST(VolumeInput, TwoHeadedLabelBranches) {
  const Point origin(-300, 120, 800);
  Volume vol =
      voxelise({44, 40, 44}, {0.9, 1.0, 2.0}, origin, glm::dmat3(1.0), [&](const Point& p) {
        const Vector x = p - origin;
        if (x.z < 6 || x.z > 80) return 0;
        const double d = 7 * std::min(1.0, (x.z - 6) / 34);
        for (const double cx : {22 - d, 22 + d})
          if (std::pow((x.x - cx) / 6, 2) + std::pow((x.y - 20) / 5, 2) <= 1) return 1;
        return 0;
      });
  const fs::path file = write_volume(vol, "two-heads.nrrd");
  const io::FitResult r = io::fit_input_file(file);
  ASSERT_EQ(r.regions.size(), 3u);
  EXPECT_EQ(r.regions[0].name, "branch 1");
  EXPECT_EQ(r.report.frame, "LPS");  // the NRRD's space, for pictures' named views
  std::string notes;
  for (const auto& n : r.report.notes) notes += n + "\n";
  EXPECT_NE(notes.find("into 3 branches, each a solid (branch 1 slices 3 to 18, into branches 2 "
                       "and 3; branch 2 slices 19 to 40, from branch 1; branch 3 slices 19 to 40, "
                       "from branch 1)"),
            std::string::npos)
      << notes;
  // Every voxel is in a branch: nothing left out.
  EXPECT_NEAR(*r.report.source_volume, static_cast<double>(vol.count(1)) * 0.9 * 2.0, 1e-6);
  double total = 0;
  for (const auto& reg : r.regions) {
    total += std::abs(volume(reg.solid));
    EXPECT_TRUE(certify_jacobian(reg.solid).fold_free()) << reg.name;
  }
  EXPECT_NEAR(total, *r.report.source_volume, 0.01 * total);
  // The trunk's top face (w = 1) and the heads' bottom faces (w = 0) lie in the plane between
  // slices 18 and 19, z = 800 + 18.5 x 2 mm, to rounding at 837 mm (1e-9 mm).
  for (std::size_t k = 0; k < 3; ++k)
    for (double u : {0.0, 0.3, 0.7, 1.0})
      for (int j = 0; j < 12; ++j) {
        const Point x = r.regions[k].solid.evaluate(u, j / 12.0, k == 0 ? 1.0 : 0.0);
        EXPECT_NEAR(x.z, 837.0, 1e-9) << r.regions[k].name << " at u " << u;
      }
  io::FitOptions largest;
  largest.branches = false;
  const io::FitResult one = io::fit_input_file(file, largest);
  EXPECT_EQ(one.regions.size(), 1u);
  EXPECT_LT(std::abs(volume(one.solid)), 0.75 * total);
}

// The NRRD "space" names the axes' meaning only: an LAS file (whose rows vtkNrrdReader flips)
// gives the same contours as the LPS file with the same numbers.
TEST(VolumeInput, NrrdSpaceDoesNotMoveVoxels) {
  const Volume vol = voxelise({20, 16, 10}, {1, 1, 2}, Point(0.0), glm::dmat3(1.0),
                              [](const Point& x) -> unsigned char {
                                return std::hypot(x.x - 8, x.y - 6) < 4 + x.z / 8 && x.z > 1 &&
                                       x.z < 17;  // a cone frustum off the centre: flips show
                              });
  const io::FitResult lps = io::fit_input_file(write_nrrd(vol, tmp_dir() / "lps.nrrd"));
  const io::FitResult las =
      io::fit_input_file(write_nrrd(vol, tmp_dir() / "las.nrrd", "left-anterior-superior"));
  ASSERT_EQ(las.contours.size(), lps.contours.size());
  for (std::size_t i = 0; i < lps.contours.size(); ++i)
    EXPECT_EQ(las.contours[i], lps.contours[i]) << "contour " << i;
}

// A NIfTI whose xyzt_units say metres is read in millimetres, and the note says so.
TEST(VolumeInput, NiftiInMetres) {
  const Volume vol =
      voxelise({16, 16, 10}, {1e-3, 1e-3, 2e-3}, Point(0.0), glm::dmat3(1.0),
               [](const Point& x) -> unsigned char {
                 return std::hypot(x.x - 8e-3, x.y - 8e-3) < 5e-3 && x.z > 1e-3 && x.z < 17e-3;
               });
  const fs::path p = tmp_dir() / "metres.nii";
  vtkNew<vtkNIFTIImageWriter> w;
  w->SetInputData(image(vol, false));
  vtkNew<vtkNIFTIImageHeader> h;
  h->SetXYZTUnits(vtkNIFTIImageHeader::UnitsMeter | vtkNIFTIImageHeader::UnitsSec);
  w->SetNIFTIHeader(h);
  w->SetFileName(p.string().c_str());
  w->Write();
  const io::FitResult r = io::fit_input_file(p);
  EXPECT_EQ(r.report.frame, "RAS");  // NIfTI's world coordinates
  // 2 mm^3 voxels, to NIfTI's float pixdim (1e-7 relative).
  EXPECT_NEAR(*r.report.source_volume, 2.0 * vol.count(1), 1e-6 * vol.count(1));
  bool noted = false;
  for (const auto& n : r.report.notes)
    noted |= n.find("converted from metres") != std::string::npos;
  EXPECT_TRUE(noted);
}

// Bad volumes: errors that name the file and say what is wrong.
TEST(VolumeInput, BadVolumes) {
  const auto blob = [](const Point& x) -> unsigned char {
    return std::hypot(x.x - 8, x.y - 8, (x.z - 8) / 2) < 5 ? 1 : 0;
  };
  expect_data_error(write_volume(voxelise({16, 16, 8}, {1, 1, 2}, Point(0.0), glm::dmat3(1.0),
                                          [](const Point&) { return 0; }),
                                 "empty.nrrd"),
                    "no labelled voxel");
  expect_data_error(
      write_volume(voxelise({16, 16, 1}, {1, 1, 2}, Point(0, 0, 8), glm::dmat3(1.0), blob),
                   "one-slice.nrrd"),
      "one slice along k");
  expect_data_error(write_volume(voxelise({16, 16, 8}, {1, 1, 2}, Point(0.0), glm::dmat3(1.0),
                                          [](const Point& x) -> unsigned char {
                                            return x.z == 8 && x.x > 3 && x.x < 9 && x.y > 3 &&
                                                   x.y < 9;
                                          }),
                                 "flat.nrrd"),
                    "lies in a single slice along k");
  // A first axis of 9 or fewer voxels, which vtkNrrdReader alone takes for vector components.
  const Volume narrow = voxelise(
      {8, 20, 10}, {1, 1, 2}, Point(0.0), glm::dmat3(1.0), [](const Point& x) -> unsigned char {
        return std::hypot(x.x - 3.5, x.y - 10) < 3 && x.z > 2 && x.z < 16;
      });
  const io::FitResult nr = io::fit_input_file(write_volume(narrow, "narrow.nrrd"));
  EXPECT_NEAR(*nr.report.source_volume, 2.0 * narrow.count(1), 1e-9);
  const fs::path junk = tmp_dir() / "junk.nrrd";
  std::ofstream(junk) << "this is not an image\n";
  expect_data_error(junk, "NRRD");
  // A header without sizes crashed vtkNrrdReader; raw data shorter than its sizes was read
  // without a word. Both are refused before VTK reads the data.
  const fs::path no_sizes = tmp_dir() / "no-sizes.nrrd";
  std::ofstream(no_sizes) << "NRRD0004\ntype: uint8\n";
  expect_data_error(no_sizes, "3-D NRRD");
  const fs::path zero = tmp_dir() / "zero.nrrd";
  std::ofstream(zero) << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 0 4 4\nencoding: raw\n\n";
  expect_data_error(zero, "three positive whole numbers");
  const fs::path short_raw = tmp_dir() / "short-raw.nrrd";
  std::ofstream(short_raw, std::ios::binary)
      << "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 10 10 10\nencoding: raw\n\n"
      << std::string(50, '\1');
  expect_data_error(short_raw, "the raw data is 50 bytes, its sizes need 2000");
  // MetaIO read a short or missing data file with a console message only (uninitialised voxels
  // became labels).
  const fs::path short_mha = tmp_dir() / "short.mha";
  std::ofstream(short_mha, std::ios::binary)
      << "ObjectType = Image\nNDims = 3\nDimSize = 40 40 40\nElementType = MET_UCHAR\n"
         "ElementDataFile = LOCAL\n"
      << std::string(64, '\1');
  expect_data_error(short_mha, "the data is 64 bytes, DimSize needs 64000");
  const fs::path no_raw = tmp_dir() / "no-raw.mhd";
  std::ofstream(no_raw) << "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\n"
                           "ElementType = MET_UCHAR\nElementDataFile = absent.raw\n";
  expect_data_error(no_raw, "absent.raw does not exist");
  const fs::path flat_mha = tmp_dir() / "2d.mha";
  std::ofstream(flat_mha) << "ObjectType = Image\nNDims = 2\nDimSize = 4 4\n"
                             "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n";
  expect_data_error(flat_mha, "3-D MetaImage");
  // A NIfTI whose data stops short of its header's dimensions: write a good one, cut it.
  const fs::path short_nii = write_volume(
      voxelise({16, 16, 8}, {1, 1, 2}, Point(0.0), glm::dmat3(1.0), blob), "short.nii");
  fs::resize_file(short_nii, fs::file_size(short_nii) - 100);
  expect_data_error(short_nii, "bytes, its header needs");
  const fs::path truncated = tmp_dir() / "short.vti";
  std::ofstream(truncated) << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\"";
  EXPECT_THROW(io::fit_input_file(truncated), DataError);
  expect_data_error(tmp_dir() / "absent.nii", "no such file");
  // Options of other inputs are refused, not ignored.
  const fs::path ok =
      write_volume(voxelise({16, 16, 8}, {1, 1, 2}, Point(0.0), glm::dmat3(1.0), blob), "ok.nrrd");
  io::FitOptions o;
  o.slices = 12;
  expect_data_error(ok, "slices applies to a surface mesh", o);
  o.option_names = {{"slices", "--slices"}};
  expect_data_error(ok, "--slices applies to a surface mesh", o);
}

namespace {

// `file` with its first `from` replaced by `to` (a header field of a good volume spoiled).
fs::path spoiled(const fs::path& file, const std::string& name, const std::string& from,
                 const std::string& to) {
  std::ifstream in(file, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from << " not in " << file;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const fs::path out = tmp_dir() / name;
  std::ofstream(out, std::ios::binary) << text;
  return out;
}

// The float at byte `at` of a NIfTI-1 header set to x.
fs::path nifti_with(const fs::path& good, const std::string& name, int at, float x) {
  const fs::path out = tmp_dir() / name;
  fs::copy_file(good, out, fs::copy_options::overwrite_existing);
  std::fstream f(out, std::ios::binary | std::ios::in | std::ios::out);
  f.seekp(at);
  f.write(reinterpret_cast<const char*>(&x), sizeof x);
  return out;
}

}  // namespace

// NaN, infinite, zero or negative spacing, and a NaN origin or direction, in every format: each
// refused naming its field (VTK's readers took "nan" for no value, then 1, and fitted).
TEST(VolumeInput, GeometryFieldsAreFiniteAndSpacingsPositive) {
  const Volume vol = voxelise({16, 16, 8}, {1, 1, 2}, Point(0.0), glm::dmat3(1.0),
                              [](const Point& x) -> unsigned char {
                                return std::hypot(x.x - 8, x.y - 8, (x.z - 8) / 2) < 5 ? 1 : 0;
                              });
  const fs::path vti = write_volume(vol, "geometry.vti"), mha = write_volume(vol, "geometry.mha"),
                 nrrd = write_volume(vol, "geometry.nrrd"), nii = write_volume(vol, "geometry.nii");
  for (const fs::path& good : {vti, mha, nrrd, nii})
    EXPECT_NO_THROW(io::fit_input_file(good)) << good;
  expect_data_error(spoiled(vti, "nan-spacing.vti", "Spacing=\"1 1 2\"", "Spacing=\"nan 1 2\""),
                    "\"Spacing\": \"nan\" is not a finite number");
  expect_data_error(spoiled(vti, "zero-spacing.vti", "Spacing=\"1 1 2\"", "Spacing=\"1 0 2\""),
                    "\"Spacing\": the spacing along j is 0, not a finite number > 0");
  expect_data_error(spoiled(vti, "neg-spacing.vti", "Spacing=\"1 1 2\"", "Spacing=\"1 1 -2\""),
                    "\"Spacing\": the spacing along k is -2, not a finite number > 0");
  expect_data_error(spoiled(vti, "inf-origin.vti", "Origin=\"", "Origin=\"inf "),
                    "\"Origin\": \"inf\" is not a finite number");
  expect_data_error(spoiled(mha, "nan.mha", "ElementSpacing = 1 1 2", "ElementSpacing = 1 nan 2"),
                    "\"ElementSpacing\": \"nan\" is not a finite number");
  expect_data_error(spoiled(mha, "neg.mha", "ElementSpacing = 1 1 2", "ElementSpacing = -1 1 2"),
                    "\"ElementSpacing\": the spacing along i is -1, not a finite number > 0");
  expect_data_error(spoiled(mha, "nan-offset.mha", "Offset = 0 0 0", "Offset = 0 nan 0"),
                    "\"Offset\": \"nan\" is not a finite number");
  expect_data_error(
      spoiled(mha, "nan-matrix.mha", "TransformMatrix = 1 0 0", "TransformMatrix = nan 0 0"),
      "\"TransformMatrix\": \"nan\" is not a finite number");
  expect_data_error(
      spoiled(nrrd, "zero.nrrd", "space directions: (1,0,0)", "space directions: (0,0,0)"),
      "\"space directions\": the vector of axis i is zero");
  expect_data_error(
      spoiled(nrrd, "nan.nrrd", "space directions: (1,0,0)", "space directions: (nan,0,0)"),
      "\"space directions\": \"nan\" is not a finite number");
  expect_data_error(spoiled(nrrd, "spacings.nrrd", "space directions: (1,0,0) (0,1,0) (0,0,2)",
                            "spacings: 1 1 0"),
                    "\"spacings\": the spacing along k is 0, not a finite number > 0");
  expect_data_error(spoiled(nrrd, "nan-origin.nrrd", "space origin: (", "space origin: (nan"),
                    "\"space origin\"");
  // pixdim[1..3] at bytes 80, 84, 88; qoffset_x .. z at 268, 272, 276 (the writer sets a qform).
  expect_data_error(nifti_with(nii, "nan-pixdim.nii", 84, std::numeric_limits<float>::quiet_NaN()),
                    "\"pixdim[1..3]\": the spacing along j is nan, not a finite number > 0");
  expect_data_error(nifti_with(nii, "neg-pixdim.nii", 80, -1.0f),
                    "\"pixdim[1..3]\": the spacing along i is -1, not a finite number > 0");
  expect_data_error(nifti_with(nii, "inf-qoffset.nii", 272, std::numeric_limits<float>::infinity()),
                    "\"qoffset_y\" holds a number that is not finite");
}

// An input that is not a regular file (a directory, a FIFO, a device) is refused before a byte
// is read, by its kind; so is a file past the size limit, naming the limit and its variable.
TEST(VolumeInput, NotARegularFileOrTooLarge) {
  const fs::path dir = tmp_dir() / "folder.nrrd";
  fs::create_directories(dir);
  expect_data_error(dir, "not a regular file (a directory)");
  const fs::path fifo = tmp_dir() / "pipe.nii";
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  expect_data_error(fifo, "not a regular file (a FIFO or pipe)");
  fs::remove(fifo);
  const Volume vol = voxelise({16, 16, 8}, {1, 1, 2}, Point(0.0), glm::dmat3(1.0),
                              [](const Point& x) -> unsigned char { return x.z > 4 && x.x > 3; });
  const fs::path big = write_volume(vol, "limit.nrrd");
  setenv("BSOLID_MAX_INPUT_BYTES", "1000", 1);
  expect_data_error(big, std::to_string(fs::file_size(big)) +
                             " bytes in one input file exceed the limit of 1000 (set "
                             "BSOLID_MAX_INPUT_BYTES to raise it)");
  unsetenv("BSOLID_MAX_INPUT_BYTES");
}

// A staircase-pixelated elliptic cylinder (a = 24, b = 14 mm, 8 slices of 3 mm, one empty slice
// at either end) at 1 and 0.25 mm pixels, and the same image moved 2 m away: the solid's volume
// within 0.5% of the exact pi a b H (the label fills whole slabs, so H = 24 mm; measured +0.15%
// and -0.41%), fold-free by the sampled det J, and the far copy the near one translated (to 1e-6 of
// the size: the fit runs in a local frame, so only rounding differs).
TEST(VolumeInput, StaircaseEllipseAnyPixelAnywhere) {
  const double a = 24, b = 14, dz = 3, exact = pi * a * b * 8 * dz;
  for (double h : {1.0, 0.25}) {
    std::array<int, 3> dims{static_cast<int>(std::ceil(2 * (a + 3) / h)),
                            static_cast<int>(std::ceil(2 * (b + 3) / h)), 10};
    const Point centre((dims[0] - 1) * h / 2 + 0.3 * h, (dims[1] - 1) * h / 2 - 0.2 * h, 0);
    BSplineSolid near;
    // The far copy at 1 mm only: at 0.25 mm the surface fidelity alone takes seconds.
    for (const Vector shift : {Vector(0.0), Vector(1200, -900, 1600)}) {
      if (h < 1 && shift != Vector(0.0)) continue;
      const Volume vol =
          voxelise(dims, {h, h, dz}, Point(shift), glm::dmat3(1.0), [&](const Point& x) {
            const Vector d = x - Point(shift) - centre;
            const int k = static_cast<int>(std::lround((x.z - shift.z) / dz));
            return k >= 1 && k <= 8 && d.x * d.x / (a * a) + d.y * d.y / (b * b) <= 1 ? 1 : 0;
          });
      const auto t0 = std::chrono::steady_clock::now();
      const io::FitResult r = io::fit_input_file(write_volume(vol, "ellipse.nrrd"));
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double V = volume(r.solid), err = (V - exact) / exact;
      std::printf("h %.3g shift %.0f: volume %.6g (exact %.6g, %+.3f%%), voxels %+.3f%%, %.2f s\n",
                  h, shift.z, V, exact, 100 * err, 100 * (*r.report.source_volume / exact - 1),
                  secs);
      EXPECT_LT(std::abs(err), 0.005) << "h " << h;
      EXPECT_TRUE(certify_jacobian(r.solid).fold_free());
      if (shift == Vector(0.0)) {
        near = r.solid;
        continue;
      }
      ASSERT_EQ(near.control_points().size(), r.solid.control_points().size());
      double d = 0;
      for (std::size_t i = 0; i < near.control_points().size(); ++i)
        d = std::max(d,
                     glm::length(r.solid.control_points()[i] - shift - near.control_points()[i]));
      EXPECT_LT(d, 1e-6 * 2 * a) << "h " << h;
    }
  }
}

// A label in the first slice of the image is cut by the field of view: a warning names that face
// and its voxels, and the report lists it.
TEST(VolumeInput, FieldOfViewCutIsWarned) {
  const Volume vol =
      voxelise({30, 30, 20}, {1, 1, 2}, Point(0.0), glm::dmat3(1.0), [](const Point& x) {
        const double dx = x.x - 14.5, dy = x.y - 14.5;
        return x.z < 36.5 && dx * dx + dy * dy <= 100 ? 1 : 0;  // slices 0 to 18 of 0 to 19
      });
  const std::size_t on_k0 = vol.count(1) / 19;  // a cylinder: every slice holds the same pixels
  const io::FitResult r = io::fit_input_file(write_volume(vol, "cut.nrrd"));
  int faces = 0;
  for (const auto& n : r.report.notes)
    faces += n.find("WARNING") != std::string::npos && n.find("face") != std::string::npos;
  EXPECT_EQ(faces, 1);  // slice 19 is empty and the sides are in view: one face only
  const std::string want = "WARNING: label 1 touches the image's face k = 0 (" +
                           std::to_string(on_k0) + " voxels on it): the field of view cuts";
  EXPECT_TRUE(std::any_of(r.report.notes.begin(), r.report.notes.end(), [&](const std::string& n) {
    return n.find(want) == 0;
  })) << want;
  EXPECT_TRUE(r.report.cut_by_field_of_view);
  EXPECT_EQ(r.report.cut_faces, std::vector<std::string>{"k=0"});
}

namespace {

std::string joined(const std::vector<std::string>& notes) {
  std::string all;
  for (const auto& n : notes) all += n + "\n";
  return all;
}

// The number after `before` in `text` (NaN when `before` is not there).
double number_after(const std::string& text, const std::string& before) {
  const auto at = text.find(before);
  return at == std::string::npos ? NAN : std::strtod(text.c_str() + at + before.size(), nullptr);
}

}  // namespace

// A gastrocnemius cut by the bottom of the field of view (issue 27): the muscle runs along k, but
// only its lower 68 mm are in view, under its two heads' 90 mm width, so its bounding box and its
// principal axis (measured: 0.0 degrees from i, sd 20.6 mm against 17.2 along k) lie along i. It
// is sliced along k, across the cut, because the muscle runs on beyond that face (1.36 times its
// mean section across k lies on it); the report names the face. MRI-like voxels, 0.8 x 0.8 x 5 mm.
TEST(VolumeInput, CutAcrossTheFieldOfViewSetsTheSlicingAxis) {
  // Semi-axes 45 (i), 25 (j), 60 (k) mm about z = 8 mm: cut at z = 0, its top 68 mm inside.
  const Point c(50, 35, 8);
  const auto gastrocnemius = [&](const Point& x) {
    const Vector d = x - c;
    return d.x * d.x / (45.0 * 45) + d.y * d.y / (25.0 * 25) + d.z * d.z / (60.0 * 60) <= 1 ? 1 : 0;
  };
  const Volume vol =
      voxelise({126, 89, 15}, {0.8, 0.8, 5}, Point(0.0), glm::dmat3(1.0), gastrocnemius);
  const fs::path file = write_volume(vol, "gastrocnemius.nrrd");
  const io::FitResult r = io::fit_input_file(file);
  const std::string notes = joined(r.report.notes);
  EXPECT_NE(notes.find("sliced along k (cut by the field of view across it at k = 0, "),
            std::string::npos)
      << notes;
  EXPECT_NE(notes.find("WARNING: label 1 touches the image's face k = 0 ("), std::string::npos)
      << notes;
  EXPECT_EQ(r.report.cut_faces, std::vector<std::string>{"k=0"});
  EXPECT_TRUE(r.report.cut_by_field_of_view);
  // The premise: the bounding box is longest along i (the old rule's choice).
  int ilo = vol.dims[0], ihi = -1, klo = vol.dims[2], khi = -1;
  for (int k = 0; k < vol.dims[2]; ++k)
    for (int j = 0; j < vol.dims[1]; ++j)
      for (int i = 0; i < vol.dims[0]; ++i)
        if (vol.v[(static_cast<std::size_t>(k) * vol.dims[1] + j) * vol.dims[0] + i])
          ilo = std::min(ilo, i), ihi = std::max(ihi, i), klo = std::min(klo, k),
          khi = std::max(khi, k);
  EXPECT_GT((ihi - ilo + 1) * 0.8, (khi - klo + 1) * 5.0);
  // Volume within 1% of the voxels (twice the contour pipeline's 0.5% target; measured +0.14%,
  // and +0.50% when sliced along i), proven fold-free.
  const double err = std::abs(volume(r.solid)) / *r.report.source_volume - 1;
  std::printf("along k: volume %+.3f%% of the voxels\n", 100 * err);
  EXPECT_LT(std::abs(err), 0.01);
  EXPECT_TRUE(certify_jacobian(r.solid).fold_free());
}

// A label grazing a side face of the image (i = 0) is cut there too: the face is reported (the
// slicing axis's ends are not the only faces), while a graze too small to be a cut across the
// muscle (measured: 46 voxels, 0.18 of its mean section across i, under the 0.25 of a cut) leaves
// the slicing axis to its principal axis (k).
TEST(VolumeInput, SideFaceCutIsReported) {
  // Semi-axes 8, 8, 30 mm along k, centred 7.5 mm from the face i = 0: one pixel column out.
  const Volume vol =
      voxelise({24, 24, 34}, {1, 1, 2}, Point(0.0), glm::dmat3(1.0), [](const Point& x) {
        const Vector d = x - Point(7.5, 12, 33);
        return d.x * d.x / 64 + d.y * d.y / 64 + d.z * d.z / 900 <= 1 ? 1 : 0;
      });
  std::size_t on_i0 = 0;
  for (int k = 0; k < vol.dims[2]; ++k)
    for (int j = 0; j < vol.dims[1]; ++j)
      on_i0 += vol.v[(static_cast<std::size_t>(k) * vol.dims[1] + j) * vol.dims[0]];
  ASSERT_GT(on_i0, 0u);
  const io::FitResult r = io::fit_input_file(write_volume(vol, "side.nrrd"));
  const std::string notes = joined(r.report.notes);
  EXPECT_EQ(r.report.cut_faces, std::vector<std::string>{"i=0"});
  EXPECT_TRUE(r.report.cut_by_field_of_view);
  EXPECT_NE(
      notes.find("touches the image's face i = 0 (" + std::to_string(on_i0) + " voxels on it)"),
      std::string::npos)
      << notes;
  EXPECT_NE(notes.find("sliced along k (the image axis nearest the label's principal axis"),
            std::string::npos)
      << notes;
}

// An elongated label tilted 20 degrees from k (in the i-k plane) is sliced along k, and the note
// gives the angle (within 1 degree: the voxels move the principal axis by a fraction of a degree);
// at 40 degrees from k it is still nearest k, and a warning says the muscle is oblique.
TEST(VolumeInput, TiltedLabelSlicedAlongNearestAxis) {
  for (const double tilt : {20.0, 40.0}) {
    const double t = tilt * pi / 180;
    const Vector along(std::sin(t), 0, std::cos(t)), across(std::cos(t), 0, -std::sin(t));
    const Point c(20, 15, 30);
    const Volume vol =
        voxelise({41, 31, 61}, {1, 1, 1}, Point(0.0), glm::dmat3(1.0), [&](const Point& x) {
          const Vector d = x - c;
          const double u = glm::dot(d, along) / 25, v = glm::dot(d, across) / 6, w = d.y / 6;
          return u * u + v * v + w * w <= 1 ? 1 : 0;
        });
    const io::FitResult r = io::fit_input_file(write_volume(vol, "tilted.nrrd"));
    const std::string notes = joined(r.report.notes);
    const std::string why = "sliced along k (the image axis nearest the label's principal axis, ";
    EXPECT_NEAR(number_after(notes, why), tilt, 1.0) << notes;
    EXPECT_EQ(notes.find("oblique") != std::string::npos, tilt > 30) << notes;
    EXPECT_TRUE(r.report.cut_faces.empty());
  }
}
