#pragma once
// The 3D view on xcb: a native X child window that VTK's own GLX render window draws into
// and swaps. Unlike a QOpenGLWidget it keeps the rest of the main window on Qt's raster
// backing store: a QOpenGLWidget makes Qt compose the whole top-level through OpenGL and
// copy its image at every flush (on a 1280 x 1024 window under llvmpipe about half of a
// 127 ms composite). Here a step flushes only the panes that changed, and the 3D view
// presents itself with one swap.

#include <vtkSmartPointer.h>
#include <QImage>
#include <QTimer>
#include <QWidget>

#include "widgets/viewport/vtk_event_bridge.h"

class vtkRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkObject;

namespace s4d::ui {

class VtkNativeWidget : public QWidget {
  Q_OBJECT
 public:
  explicit VtkNativeWidget(QWidget* parent = nullptr);
  ~VtkNativeWidget() override;

  vtkRenderWindow* renderWindow() const;
  vtkGenericRenderWindowInteractor* interactor() const;
  // Draw at the next paint (data or camera changed).
  void requestRender();
  // The image VTK drew last, read back from its framebuffer (renders first when owed).
  QImage grabImage();

  // Qt must not paint this widget: VTK owns its pixels.
  QPaintEngine* paintEngine() const override { return nullptr; }

 signals:
  void frameShown();  // VTK drew and swapped a frame

 protected:
  void paintEvent(QPaintEvent*) override;
  void resizeEvent(QResizeEvent*) override;
  bool event(QEvent* event) override;

 private:
  bool ensureInitialized();
  void updateSize();
  void onCursorChanged(vtkObject*, unsigned long, void* callData);
  void onCreateTimer(vtkObject*, unsigned long, void*);
  void onDestroyTimer(vtkObject*, unsigned long, void*);
  void onRenderEnd(vtkObject*, unsigned long, void*);

  vtkSmartPointer<vtkRenderWindow> window_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  VtkEventBridge bridge_;
  QTimer vtkTimer_;
  bool initialized_ = false;
};

}  // namespace s4d::ui
