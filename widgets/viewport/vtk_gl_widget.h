#pragma once
// A QOpenGLWidget that hosts a vtkGenericOpenGLRenderWindow (Debian's VTK Qt support is
// built for Qt5, so a Qt6 app must host VTK itself). The recipe and its traps are in
// ../shared/DESIGN.md; each step is commented where it happens.

#include <QOpenGLWidget>
#include <QTimer>
#include <vtkSmartPointer.h>

#include "widgets/viewport/vtk_event_bridge.h"

class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkObject;
class QSurface;

namespace s4d::ui {

class VtkGlWidget : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit VtkGlWidget(QWidget* parent = nullptr);
  ~VtkGlWidget() override;

  vtkGenericOpenGLRenderWindow* renderWindow() const;
  vtkGenericRenderWindowInteractor* interactor() const;
  // Ask VTK to render at the next paint (data or camera changed); update() alone only re-blits.
  void requestRender();

  // Sets the default surface format and GL integration; call in main() before QApplication.
  static void prepareApplication();

 protected:
  void initializeGL() override;
  void paintGL() override;
  bool event(QEvent* event) override;

 private:
  void onMakeCurrent(vtkObject*, unsigned long, void*);
  void onIsCurrent(vtkObject*, unsigned long, void* callData);
  void onFrame(vtkObject*, unsigned long, void*);
  void onCursorChanged(vtkObject*, unsigned long, void* callData);
  void onCreateTimer(vtkObject*, unsigned long, void* callData);
  void onDestroyTimer(vtkObject*, unsigned long, void* callData);
  void updateSize();
  void cleanupContext();

  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  VtkEventBridge bridge_;
  QSurface* surface_ = nullptr;
  QTimer vtkTimer_;
  bool renderPending_ = true;
  bool inPaint_ = false;
};

}  // namespace s4d::ui
