// bsrender: a picture (PNG) of solids, fibres and bones, drawn off screen with VTK.
#include "common.hpp"

#include <bsolid/view/display.hpp>
#include <bsolid/view/render.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using namespace bsolid;

const char* kind_name(view::InputKind k) {
  switch (k) {
    case view::InputKind::Solid:
      return "solid";
    case view::InputKind::Volume:
      return "volume mesh";
    case view::InputKind::Fibres:
      return "fibres";
    case view::InputKind::Mesh:
      return "mesh";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bsrender: a PNG picture of solids, fibres and bones, drawn off screen with VTK.\n"
      "Inputs: .json solid files (bsfit -o x.json), .vtu volume meshes, .vtp fibres (bsfibres) or\n"
      "surfaces, .obj .off .ply .stl meshes (bones). Views in OpenSim's frame (right leg): +x\n"
      "anterior, +y superior, +z lateral; a named view looks from that side with a parallel\n"
      "projection, superior and inferior with anterior up. Solid files fitted from a label volume\n"
      "declare its frame (LPS or RAS, +z superior) and the views follow it; there lateral and\n"
      "medial are refused (use left or right). Without an X display bsrender starts\n"
      "its own virtual one (Xvfb, Debian package xvfb).\n"
      "Colours: each region of a solid file in its \"color\", the other regions and inputs from a\n"
      "palette (bones in ivory and grey tones), named in a legend when there are two or more.\n"
      "Example: bsrender soleus.json fibres.vtp --view lateral --color PennationAngle:0 -o a.png"};
  std::vector<std::string> inputs;
  std::string output, view_name, camera, up, color, size = "800,600";
  double mesh_scale = 1, tube = 0;
  bool no_bar = false, no_legend = false, striations = false, quiet = false;
  app.add_option("inputs", inputs, "files to draw")->required()->check(CLI::ExistingPath);
  app.add_option("-o,--output", output, "the picture (.png)")->required();
  app.add_option(
      "--view", view_name,
      "anterior (default), posterior, lateral, medial, superior, inferior, left or right");
  app.add_option("--camera", camera,
                 "perspective camera px,py,pz,fx,fy,fz,ux,uy,uz: position, focal point, up "
                 "(model units; instead of --view)")
      ->excludes("--view");
  app.add_option("--up", up,
                 "the named view's up X,Y,Z instead of +y (+x for superior, inferior), e.g. 0,0,1 "
                 "for image data (LPS/RAS: superior +z)")
      ->excludes("--camera");
  app.add_option("--color", color,
                 "colour by a point or cell field, with a colour bar (viridis; JacobianDeterminant "
                 "cool-warm, centred on 0): JacobianDeterminant, Region, MaterialCoordinates:2 "
                 "(solids); PennationAngle:0, Length (fibres); NAME:K is component K, which a "
                 "vector field needs");
  app.add_flag("--no-color-bar", no_bar, "no colour bar with --color");
  app.add_flag("--no-legend", no_legend, "no legend of the regions' and inputs' colours");
  app.add_flag("--striations", striations,
               "stripes along the fibre direction on solid files and bsfit .vtp surfaces "
               "(their texture coordinates, from (v, w))");
  app.add_option("--size", size, "picture size W,H in pixels (default 800,600)");
  app.add_option("--mesh-scale", mesh_scale,
                 "multiply mesh coordinates (1000: OpenSim bones in metres to mm)")
      ->check(tools::check_positive);
  app.add_option("--tube-radius", tube,
                 "fibre tube radius, model units (default 0.25% of the scene)")
      ->check(tools::check_positive);
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.set_version_flag("--version", std::string("bsrender ") + BSOLID_VERSION);
  if (const auto code = tools::parse_command_line(app, argc, argv, "bsrender")) return *code;

  return tools::run_tool("bsrender", [&] {
    view::RenderOptions o;
    if (!view_name.empty()) o.view = view::parse_view(view_name);
    if (!camera.empty()) {
      const auto c = tools::parse_numbers(camera, 9, "--camera",
                                          "nine numbers px,py,pz,fx,fy,fz,ux,uy,uz (position, "
                                          "focal point, up)");
      o.camera = {Point(c[0], c[1], c[2]), Point(c[3], c[4], c[5]), Vector(c[6], c[7], c[8])};
    }
    if (!up.empty()) {
      const auto u = tools::parse_numbers(up, 3, "--up", "three numbers X,Y,Z");
      o.up = Vector(u[0], u[1], u[2]);
    }
    o.color = color;
    o.color_bar = !no_bar;
    o.legend = !no_legend;
    o.striations = striations;
    o.size = tools::parse_size(size);
    o.mesh_scale = mesh_scale;
    o.tube_radius = tube;
    view::ensure_display();  // starts Xvfb when there is no display
    const auto t0 = std::chrono::steady_clock::now();
    tools::progress("drawing " + std::to_string(inputs.size()) + " input(s)");
    std::vector<std::filesystem::path> paths(inputs.begin(), inputs.end());
    const view::RenderSummary s = view::render_png(paths, output, o);
    tools::progress_done();
    if (quiet) return 0;
    for (std::size_t i = 0; i < inputs.size(); ++i)
      std::printf("input       %s (%s)\n", inputs[i].c_str(), kind_name(s.kinds[i]));
    if (!s.frame.empty() && camera.empty())
      std::printf("frame       %s (declared by the solid files): the named views follow it\n",
                  s.frame.c_str());
    if (!color.empty())
      std::printf("color       %s %.6g .. %.6g on %zu of %zu input(s), %s %.6g .. %.6g\n",
                  s.color_title.c_str(), s.value_range[0], s.value_range[1], s.colored.size(),
                  inputs.size(), s.color_map.c_str(), s.color_range[0], s.color_range[1]);
    for (const auto& e : s.entries)
      std::printf("%s %s  %.3f %.3f %.3f\n", s.legend ? "legend     " : "colour     ",
                  e.label.c_str(), e.color[0], e.color[1], e.color[2]);
    if (striations)
      std::printf("striations  on %zu of %zu input(s)\n", s.striated.size(), inputs.size());
    std::printf("wrote       %s (%d x %d pixels)\n", output.c_str(), o.size[0], o.size[1]);
    std::printf("time        %.2f s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return 0;
  });
}
