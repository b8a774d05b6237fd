// bssketch: sketch origin, insertion, axial and middle curves on bones in a VTK window and see the
// profile-curve solid follow (Sect. 6.2); saves a profiles file that bsfit fits.
#include "common.hpp"
#include "osim_options.hpp"

#include <bsolid/errors.hpp>
#include <bsolid/io/outputs.hpp>
#include <bsolid/view/display.hpp>
#include <bsolid/view/sketch.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace bsolid;

// The command line, as parsed (add_options says what each means).
struct Options {
  std::vector<std::string> bones;
  std::string profiles, save = "profiles.json", view_name, camera, size = "1000,800", play, record,
                        shot, log, solid;
  double scale = 1, lift = 10;
  tools::OsimBonesOptions osim;
  bool no_untangle = false;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("bones", o.bones, "bone meshes (.obj .off .ply .stl .vtp)")
      ->check(CLI::ExistingPath);
  app.add_option("--profiles", o.profiles, "start from this profiles file (and its bones)")
      ->check(CLI::ExistingPath);
  app.add_option("--save", o.save, "where s saves the profiles (default profiles.json)")
      ->check(tools::check_path);
  app.add_option(
         "--bone-scale,--mesh-scale", o.scale,
         "multiply the bones' coordinates (1000: metres to mm; --mesh-scale as in bsrender)")
      ->check(tools::check_positive);
  app.add_option("--lift", o.lift,
                 "axial and middle points stand this far off the bone (model units, default 10)")
      ->check(tools::check_non_negative);
  o.osim.add(app,
             "sketch on an OpenSim model's bones: --bodies A,B posed in ground at the default "
             "coordinates or --coordinate, in mm");
  o.osim.option->needs("--bodies");
  app.add_option("--view", o.view_name,
                 "initial view: anterior (default), posterior, lateral, ...");
  app.add_option("--camera", o.camera, "initial camera px,py,pz,fx,fy,fz,ux,uy,uz")
      ->excludes("--view");
  app.add_option("--size", o.size, "window size W,H in pixels (default 1000,800)");
  app.add_option("--play", o.play, "replay a vtkInteractorEventRecorder file, then stop")
      ->check(CLI::ExistingPath);
  app.add_option("--record", o.record, "record the session's events to this file")
      ->check(tools::check_path);
  app.add_option("--screenshot", o.shot, "PNG of the window at the end")->check(tools::check_path);
  app.add_option("--log", o.log, "write the pick log (also on stderr) to this file")
      ->check(tools::check_path);
  app.add_flag("--no-untangle", o.no_untangle,
               "show each fit as the picks make it, folds included (by default it is untangled as "
               "bsfit untangles it)");
  app.add_option(
      "--solid", o.solid,
      "write the last fitted solid at the end (" + tools::join(io::output_extensions(), " ") + ")");
}

// The session's options from the command line's, the OpenSim model's bones posed and read.
view::SketchOptions sketch_options(const Options& o) {
  view::SketchOptions so;
  for (const auto& b : o.bones) so.bones.push_back(b);
  so.bone_scale = o.scale;
  if (!o.profiles.empty()) so.profiles = o.profiles;
  so.save = o.save;
  so.lift = o.lift;
  if (!o.view_name.empty()) so.view = view::parse_view(o.view_name);
  if (!o.camera.empty()) {
    const auto c =
        tools::parse_numbers(o.camera, 9, "--camera", "nine numbers px,py,pz,fx,fy,fz,ux,uy,uz");
    so.camera = {Point(c[0], c[1], c[2]), Point(c[3], c[4], c[5]), Vector(c[6], c[7], c[8])};
  }
  so.size = tools::parse_size(o.size);
  if (!o.play.empty()) so.play = o.play;
  if (!o.record.empty()) so.record = o.record;
  if (!o.shot.empty()) so.screenshot = o.shot;
  if (!o.log.empty()) so.log = o.log;
  if (!o.solid.empty()) so.solid = o.solid;
  so.untangle = !o.no_untangle;
  io::OsimCoordinates pose;
  if (const auto model = o.osim.read(pose))
    so.bone_meshes = io::posed_bone_meshes(*model, tools::split_names(o.osim.bodies), pose, 1000);
  if (o.bones.empty() && o.profiles.empty() && o.osim.model.empty())
    throw std::invalid_argument("give bone meshes, --osim MODEL --bodies A,B or --profiles FILE");
  return so;
}

// The session's summary; the exit code says whether what was asked for was written.
int report(const view::SketchSummary& s, const Options& o) {
  std::printf("picks       %d on the bones, %d missed (background)\n", s.picks, s.misses);
  std::printf("precision   depth buffer %d bits; depth picks within %.3g of the exact ray pick\n",
              s.depth_bits, s.worst_error);
  if (s.solid_fitted)
    std::printf("solid       fitted; %s\n", s.certificate.c_str());
  else
    std::printf("solid       not fitted (too few points, or the picks make no solid)\n");
  std::printf("saved       %d time(s) to %s\n", s.saves, o.save.c_str());
  if (!o.osim.model.empty() && s.saves > 0)
    std::printf(
        "fit it      bsfit %s --osim %s --bodies %s%s -o SOLID.vtu (the model's bones are "
        "not listed in the file)\n",
        o.save.c_str(), o.osim.model.c_str(), o.osim.bodies.c_str(),
        o.osim.coordinates.empty() ? "" : " --coordinate ...");
  if (!o.shot.empty()) std::printf("screenshot  %s\n", o.shot.c_str());
  if (s.solid_written) std::printf("wrote       %s\n", o.solid.c_str());
  if (!o.solid.empty() && s.solid_fitted && !s.solid_written) {
    std::fprintf(stderr,
                 "bssketch: error: --solid %s not written: the last solid is not proven "
                 "fold-free (%s)\n",
                 o.solid.c_str(), s.certificate.c_str());
    return tools::kExitData;
  }
  if (!s.save_error.empty()) {
    // The session went on after the failed save (a later save may have succeeded), but when
    // the last one failed a replay or a script must not read exit 0 as "saved".
    std::fprintf(stderr, "bssketch: error: the last save failed (%d of %d failed): %s\n",
                 s.failed_saves, s.failed_saves + s.saves, s.save_error.c_str());
    return tools::kExitData;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bssketch: sketch a muscle on bones (profile curves, Sect. 6.2 of the paper).\n"
      "Keys: o origin, i insertion, a axial, m middle (what a click adds to); a click picks the\n"
      "bone under the cursor through the depth buffer; drag a point to move it along the bone;\n"
      "x delete, n clear the curve, u undo, r redo, s save, l lattice, f fibres, c camera,\n"
      "h help, q quit. Left drag off the points rotates, right drag zooms, middle drag pans.\n"
      "Views in OpenSim's frame: +x anterior, +y superior, +z lateral. Without an X display\n"
      "bssketch starts its own virtual one, Xvfb (for --play).\n"
      "Example: bssketch tibia.obj calcn.obj --save soleus.json; then bsfit soleus.json -o s.vtu"};
  Options o;
  add_options(app, o);
  app.set_version_flag("--version", std::string("bssketch ") + BSOLID_VERSION);
  if (const auto code = tools::parse_command_line(app, argc, argv, "bssketch")) return *code;

  return tools::run_tool("bssketch", [&] {
    const view::SketchOptions so = sketch_options(o);
    view::ensure_display();  // starts Xvfb when there is no display
    return report(view::run_sketch(so), o);
  });
}
