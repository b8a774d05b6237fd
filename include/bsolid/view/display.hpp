#pragma once
// Implemented in src/view/display.cpp.
//
// An X display for the tools that draw (bsrender, bssketch). Debian's VTK makes its OpenGL
// context through X only, even off screen; without a display it aborts. These functions let a
// tool find one or start a virtual X server (Xvfb) of its own.
namespace bsolid::view {

/// True when $DISPLAY names an X server that accepts a connection.
bool display_available();

/// Makes sure an X display is available: when $DISPLAY is unset or unreachable, starts Xvfb on a
/// free display (a 24-bit screen), points $DISPLAY at it, and stops it when the program exits (or
/// dies). Throws Error when Xvfb is not installed or does not start.
void ensure_display();

}  // namespace bsolid::view
