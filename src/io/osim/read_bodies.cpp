// The bodies of an .osim model: the ground and BodySet, with their meshes.
#include "io/osim/read.hpp"

namespace bsolid::io::osim {

std::vector<OsimMesh> read_meshes(const Reader& r, const XMLElement* frame,
                                  const std::string& where, const std::filesystem::path& dir) {
  std::vector<OsimMesh> out;
  const XMLElement* g = frame->FirstChildElement("attached_geometry");
  if (!g) return out;
  for (const XMLElement* m = g->FirstChildElement("Mesh"); m; m = m->NextSiblingElement("Mesh")) {
    const std::string w = below(where + "/attached_geometry", m);
    OsimMesh mesh;
    mesh.file = r.text(r.need(m, "mesh_file", w));
    if (m->FirstChildElement("scale_factors")) mesh.scale = r.vec3(m, "scale_factors", w);
    for (const auto& candidate : {dir / mesh.file, dir / "Geometry" / mesh.file,
                                  dir.parent_path() / "Geometry" / mesh.file})
      if (std::filesystem::is_regular_file(candidate)) {
        mesh.found = candidate;
        break;
      }
    out.push_back(mesh);
  }
  return out;
}

std::vector<OsimBody> read_bodies(const Reader& r, const XMLElement* model,
                                  const std::filesystem::path& dir) {
  std::vector<OsimBody> bodies;
  const XMLElement* ground = model->FirstChildElement("Ground");
  bodies.push_back({ground ? name_of(ground) : "ground", 0,
                    ground ? read_meshes(r, ground, "Ground", dir) : std::vector<OsimMesh>{}});
  if (bodies[0].name.empty()) bodies[0].name = "ground";
  std::set<std::string> body_names = {bodies[0].name};
  if (const XMLElement* set = model->FirstChildElement("BodySet"))
    if (const XMLElement* objects = set->FirstChildElement("objects"))
      for (const XMLElement* b = objects->FirstChildElement("Body"); b;
           b = b->NextSiblingElement("Body")) {
        const std::string w = below("BodySet", b);
        OsimBody body{name_of(b), r.number_or(b, "mass", w, 0.0), read_meshes(r, b, w, dir)};
        if (body.name.empty()) r.fail(w, "a Body without a name");
        if (!body_names.insert(body.name).second) r.fail(w, "a second body named " + body.name);
        bodies.push_back(body);
      }
  return bodies;
}

}  // namespace bsolid::io::osim
