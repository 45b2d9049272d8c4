#include "widgets/viewport/x_display.h"

#include <X11/Xlib.h>

#include <cstdlib>

namespace s4d::ui {

bool xDisplayReachable() {
  // VTK 9.1 here has only the X11 backend and aborts without a display: ask X ourselves.
  static const bool reachable = [] {
    const char* name = std::getenv("DISPLAY");
    if (!name || !*name) return false;
    Display* d = XOpenDisplay(nullptr);
    if (!d) return false;
    XCloseDisplay(d);
    return true;
  }();
  return reachable;
}

}  // namespace s4d::ui
