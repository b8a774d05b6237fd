#include <bsolid/errors.hpp>
#include <bsolid/view/display.hpp>

#include <X11/Xlib.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

namespace bsolid::view {

namespace {

pid_t xvfb = 0;  // the virtual X server this process started, if any

void stop_xvfb() {
  if (xvfb <= 0) return;
  kill(xvfb, SIGTERM);
  waitpid(xvfb, nullptr, 0);
  xvfb = 0;
}

}  // namespace

bool display_available() {
  // The probe's connection stays open for the program's life: an X server may reset when its
  // last client leaves (Xvfb does by default), refusing VTK's connection a moment later.
  static Display* probe = nullptr;
  if (probe) return true;
  const char* name = std::getenv("DISPLAY");
  if (!name || !*name) return false;
  probe = XOpenDisplay(name);
  return probe != nullptr;
}

void ensure_display() {
  if (display_available()) return;
  // Xvfb picks a free display number itself and writes it to the pipe (-displayfd): no race with
  // other programs starting servers at the same time, as xvfb-run -a has.
  int fds[2];
  if (pipe(fds) != 0)
    throw Error(std::string("no X display, and no pipe: ") + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) throw Error(std::string("no X display, and cannot fork: ") + std::strerror(errno));
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // the server goes when we go, however we go
    close(fds[0]);
    const std::string fd = std::to_string(fds[1]);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    // 24-bit colour; the depth buffer's precision (picking.hpp) is the GL driver's.
    execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1600x1200x24", "-nolisten",
           "tcp", "-noreset", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  std::string number;
  char c = 0;
  while (read(fds[0], &c, 1) == 1 && c != '\n') number += c;
  close(fds[0]);
  xvfb = pid;
  if (number.empty()) {
    int status = 0;
    waitpid(pid, &status, 0);
    xvfb = 0;
    throw Error(std::string("no X display (DISPLAY is ") +
                (std::getenv("DISPLAY") ? "unreachable" : "unset") + ") and no virtual one: " +
                (WIFEXITED(status) && WEXITSTATUS(status) == 127
                     ? "Xvfb is not installed (Debian package xvfb)"
                     : "Xvfb did not start"));
  }
  std::atexit(stop_xvfb);
  setenv("DISPLAY", (":" + number).c_str(), 1);
  if (!display_available()) throw Error("started Xvfb on :" + number + " but cannot connect to it");
}

}  // namespace bsolid::view
