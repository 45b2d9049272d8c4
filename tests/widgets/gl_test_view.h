#pragma once
// The GL tests' view: a 400 x 300 window holding one viewport on a pure blue background
// (0, 0, 255), so a pixel check can tell any drawn point from the clear colour.

#include <vtkCamera.h>
#include <vtkRenderer.h>
#include <QImage>
#include <QTest>
#include <QWidget>

#include "widgets/viewport/viewport_widget.h"

namespace s4d::ui::testing {

struct View {
  QWidget window;
  ui::ViewportWidget* vp;
  View() {
    window.resize(400, 300);
    vp = new ui::ViewportWidget(&window);
    vp->setGeometry(0, 0, 400, 300);
    vtkRenderer* r = vp->renderer();
    r->GradientBackgroundOff();
    r->SetBackground(0.0, 0.0, 1.0);
    window.show();
  }
  // Looks down at the origin from `height` metres (top view, +Y up on screen).
  void lookDown(double height = 4.0) {
    vtkCamera* cam = vp->renderer()->GetActiveCamera();
    cam->SetFocalPoint(0, 0, 0);
    cam->SetPosition(0, 0, height);
    cam->SetViewUp(0, 1, 0);
    vp->renderer()->ResetCameraClippingRange();
  }
  QImage render() {
    vp->requestRender();
    QTest::qWait(30);
    return vp->grabImage();
  }
};

}  // namespace s4d::ui::testing
