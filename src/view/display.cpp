#include <bsolid/errors.hpp>
#include <bsolid/view/display.hpp>

#include <X11/Xlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace bsolid::view {

namespace {
// Set in the environment of the re-executed program, so that it does not try again.
constexpr const char* kUnderXvfb = "BSOLID_UNDER_XVFB";
}  // namespace

bool display_available() {
  // The probe's connection stays open for the program's life: an X server may reset when its
  // last client leaves (Xvfb under xvfb-run does), refusing VTK's connection a moment later.
  static Display* probe = nullptr;
  if (probe) return true;
  const char* name = std::getenv("DISPLAY");
  if (!name || !*name) return false;
  probe = XOpenDisplay(name);
  return probe != nullptr;
}

void ensure_display(int argc, char** argv) {
  if (display_available()) return;
  if (std::getenv(kUnderXvfb))
    throw Error("no X display even under xvfb-run (DISPLAY=" +
                std::string(std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "") + ")");
  setenv(kUnderXvfb, "1", 1);
  // 24 bits of depth buffer: picking precision depends on it (picking.hpp).
  std::vector<std::string> words = {
      "xvfb-run", "-a", "-s", "-screen 0 1600x1200x24 -nolisten tcp -noreset", "/proc/self/exe"};
  // /proc/self/exe is this program whatever argv[0] says; the new process sees the link's target.
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) self[n] = 0, words.back() = self;
  for (int i = 1; i < argc; ++i) words.push_back(argv[i]);
  std::vector<char*> args;
  for (auto& w : words) args.push_back(w.data());
  args.push_back(nullptr);
  execvp("xvfb-run", args.data());
  throw Error(std::string("no X display (DISPLAY is ") +
              (std::getenv("DISPLAY") ? "unreachable" : "unset") + ") and cannot run xvfb-run (" +
              std::strerror(errno) + "): install the Debian packages xvfb and xauth");
}

}  // namespace bsolid::view
