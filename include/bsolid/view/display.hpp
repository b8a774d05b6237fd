#pragma once
// An X display for the tools that draw (bsrender, bssketch). Debian's VTK makes its OpenGL
// context through X only, even off screen; without a display it aborts. These functions let a
// tool find one or run itself under a virtual X server (Xvfb, through xvfb-run).
namespace bsolid::view {

/// True when $DISPLAY names an X server that accepts a connection.
bool display_available();

/// Returns when an X display is available. Otherwise re-executes this program (/proc/self/exe)
/// with the same arguments under `xvfb-run -a` with a 24-bit screen, and does not return; throws
/// Error when xvfb-run is not installed or when it already ran us and there is still no display.
void ensure_display(int argc, char** argv);

}  // namespace bsolid::view
