// The frames an .osim model's sockets name: bodies and joints' offset frames.
#include "io/osim/read.hpp"

namespace bsolid::io::osim {

Frame Frames::body_frame(const std::string& p, const std::string& where) const {
  std::string n = p;
  if (n.rfind("/bodyset/", 0) == 0)
    n = n.substr(9);
  else if (n.rfind("../", 0) == 0)
    n = n.substr(3);
  else if (!n.empty() && n[0] == '/')
    n = n.substr(1);
  if (!bodies_.count(n)) r_.fail(where, "'" + p + "' is not a body of this model");
  return {n, {}};
}

Frame Frames::resolve(const std::string& p, const std::string& joint, const std::string& where) {
  if (!joint.empty() && joint_frames_[joint].count(p)) return joint_frames_[joint].at(p);
  if (p.rfind("/jointset/", 0) == 0) {
    const std::string rest = p.substr(10);
    const auto k = rest.find('/');
    if (k != std::string::npos && joint_frames_.count(rest.substr(0, k)) &&
        joint_frames_[rest.substr(0, k)].count(rest.substr(k + 1)))
      return joint_frames_[rest.substr(0, k)].at(rest.substr(k + 1));
    r_.fail(where, "'" + p + "' is not a frame of this model");
  }
  return body_frame(p, where);
}

void Frames::add(const std::string& joint, const std::string& name, const Frame& frame) {
  joint_frames_[joint][name] = frame;
}

}  // namespace bsolid::io::osim
