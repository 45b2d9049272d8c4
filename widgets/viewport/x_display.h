#pragma once
// Whether an X display can be opened (kept apart: Xlib's macros clash with Qt's headers).

namespace s4d::ui {
bool xDisplayReachable();
}
