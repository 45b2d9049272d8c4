#pragma once
// Translates Qt input events into VTK interactor events: positions scaled by the device
// pixel ratio with Y flipped, modifiers, wheel deltas accumulated to whole 120ths, keys as
// key-press plus char events. Shared by the GL and the offscreen viewport backends.

class QEvent;
class QWidget;
class vtkRenderWindowInteractor;

namespace s4d::ui {

class VtkEventBridge {
 public:
  // Returns true when the event was forwarded to the interactor.
  bool forward(QEvent* event, vtkRenderWindowInteractor* interactor, double devicePixelRatio);

 private:
  int wheelAccumulator_ = 0;
};

// Shows on `widget` the cursor a VTK CursorChangedEvent asks for (its call data: the shape).
void showVtkCursor(QWidget* widget, void* cursorChangedCallData);

}  // namespace s4d::ui
