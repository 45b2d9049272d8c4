#pragma once
// The image a VTK render window drew last, read back from VTK's own framebuffer (not from the
// screen, so it is right whatever overlaps the window), top row first.

#include <QImage>

class vtkRenderWindow;

namespace s4d::ui {

// Null when the window has no size yet.
QImage vtkWindowImage(vtkRenderWindow* window, double devicePixelRatio);

}  // namespace s4d::ui
