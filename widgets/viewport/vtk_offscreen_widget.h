#pragma once
// The 3D view for platforms without OpenGL widgets (QT_QPA_PLATFORM=offscreen, where
// showing a QOpenGLWidget segfaults in Qt 6.4) when an X display is still reachable: VTK
// renders offscreen through GLX and the image is shown in a plain widget.

#include <QImage>
#include <QWidget>
#include <vtkSmartPointer.h>
#include <vtkSmartPointer.h>

#include "widgets/viewport/vtk_event_bridge.h"

class vtkRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkObject;

namespace s4d::ui {

class VtkOffscreenWidget : public QWidget {
  Q_OBJECT
 public:
  explicit VtkOffscreenWidget(QWidget* parent = nullptr);
  ~VtkOffscreenWidget() override;

  vtkRenderWindow* renderWindow() const;
  vtkGenericRenderWindowInteractor* interactor() const;
  void requestRender();
  const QImage& lastImage() const { return image_; }

 protected:
  void paintEvent(QPaintEvent*) override;
  void resizeEvent(QResizeEvent*) override;
  bool event(QEvent* event) override;

 private:
  void onRendered(vtkObject*, unsigned long, void*);
  void renderNow();

  vtkSmartPointer<vtkRenderWindow> window_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  VtkEventBridge bridge_;
  QImage image_;
  bool pending_ = false;
  bool grabbing_ = false;
};

}  // namespace s4d::ui
