#include "widgets/viewport/viewport_widget.h"

#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <QGuiApplication>
#include <QLabel>
#include <QTimer>
#include <QVBoxLayout>

#include "widgets/viewport/vtk_gl_widget.h"
#include "widgets/viewport/vtk_native_widget.h"
#include "widgets/viewport/vtk_offscreen_widget.h"
#include "widgets/viewport/x_display.h"

namespace s4d::ui {

ViewportWidget::Backend ViewportWidget::chooseBackend() {
  if (qEnvironmentVariable("S4D_VIEWPORT") == "placeholder") return Backend::Placeholder;
  if (QGuiApplication::platformName() == QLatin1String("xcb")) return Backend::OpenGL;
  return xDisplayReachable() ? Backend::Offscreen : Backend::Placeholder;
}

QString ViewportWidget::backendName(Backend backend) {
  switch (backend) {
    case Backend::OpenGL:
      return QStringLiteral("OpenGL");
    case Backend::Offscreen:
      return QStringLiteral("offscreen");
    default:
      return QStringLiteral("placeholder");
  }
}

ViewportWidget::ViewportWidget(QWidget* parent) : ViewportWidget(chooseBackend(), parent) {}

ViewportWidget::ViewportWidget(Backend backend, QWidget* parent)
    : QWidget(parent), backend_(backend), renderer_(vtkSmartPointer<vtkRenderer>::New()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  renderer_->SetBackground(0.11, 0.12, 0.14);
  renderer_->SetBackground2(0.22, 0.24, 0.28);
  renderer_->GradientBackgroundOn();
  auto shown = [this] {  // an OpenGL host drew and showed a frame
    glRenderQueued_ = false;
    emit rendered();
  };
  switch (backend_) {
    case Backend::OpenGL:
      // A native X window VTK draws into keeps the main window on Qt's raster backing store;
      // the QOpenGLWidget host (kept for comparison) makes Qt compose all of it through GL.
      if (qEnvironmentVariable("S4D_VIEWPORT") != QLatin1String("qopenglwidget")) {
        native_ = new VtkNativeWidget(this);
        native_->renderWindow()->AddRenderer(renderer_);
        connect(native_, &VtkNativeWidget::frameShown, this, shown);
        surface_ = native_;
        break;
      }
      gl_ = new VtkGlWidget(this);
      gl_->renderWindow()->AddRenderer(renderer_);
      connect(gl_, &QOpenGLWidget::frameSwapped, this, shown);
      surface_ = gl_;
      break;
    case Backend::Offscreen:
      offscreen_ = new VtkOffscreenWidget(this);
      offscreen_->renderWindow()->AddRenderer(renderer_);
      surface_ = offscreen_;
      break;
    case Backend::Placeholder:
      placeholder_ = new QLabel(
          tr("3D view unavailable\n\nThis platform (%1) has no OpenGL widgets and no X display "
             "is reachable.\nRun the studio on an X display (or under xvfb-run) to see the 3D "
             "view;\neverything else works.")
              .arg(QGuiApplication::platformName()),
          this);
      placeholder_->setAlignment(Qt::AlignCenter);
      placeholder_->setWordWrap(true);
      placeholder_->setObjectName("viewportPlaceholder");
      surface_ = placeholder_;
      break;
  }
  surface_->setObjectName(surface_->objectName().isEmpty() ? "viewportSurface"
                                                           : surface_->objectName());
  layout->addWidget(surface_);
  setMinimumSize(160, 120);
  holdTimer_ = new QTimer(this);
  holdTimer_->setSingleShot(true);
  connect(holdTimer_, &QTimer::timeout, this, &ViewportWidget::releaseRenders);
}

vtkRenderer* ViewportWidget::renderer() const {
  return renderer_.Get();
}

vtkRenderWindow* ViewportWidget::renderWindow() const {
  if (native_) return native_->renderWindow();
  if (gl_) return gl_->renderWindow();
  if (offscreen_) return offscreen_->renderWindow();
  return nullptr;
}

vtkRenderWindowInteractor* ViewportWidget::interactor() const {
  if (native_) return native_->interactor();
  if (gl_) return gl_->interactor();
  if (offscreen_) return offscreen_->interactor();
  return nullptr;
}

void ViewportWidget::requestRender() {
  if (held_) {
    heldRender_ = true;
    return;
  }
  if (gl_ || native_) glRenderQueued_ = true;
  if (native_) native_->requestRender();
  if (gl_) gl_->requestRender();
  if (offscreen_) offscreen_->requestRender();
}

void ViewportWidget::holdRenders(int deadlineMs) {
  if (held_) return;
  held_ = true;
  holdTimer_->start(deadlineMs);
}

void ViewportWidget::releaseRenders() {
  if (!held_) return;
  held_ = false;
  holdTimer_->stop();
  if (heldRender_) {
    heldRender_ = false;
    requestRender();
  }
}

void ViewportWidget::resetCamera() {
  renderer_->ResetCamera();
  requestRender();
}

void ViewportWidget::setViewDirection(ViewDirection direction) {
  vtkCamera* cam = renderer_->GetActiveCamera();
  double focal[3];
  cam->GetFocalPoint(focal);
  const double dist = cam->GetDistance();
  switch (direction) {
    case ViewDirection::Top:  // world is Z-up
      cam->SetPosition(focal[0], focal[1], focal[2] + dist);
      cam->SetViewUp(0, 1, 0);
      break;
    case ViewDirection::Front:
      cam->SetPosition(focal[0], focal[1] - dist, focal[2]);
      cam->SetViewUp(0, 0, 1);
      break;
    case ViewDirection::Side:
      cam->SetPosition(focal[0] + dist, focal[1], focal[2]);
      cam->SetViewUp(0, 0, 1);
      break;
  }
  renderer_->ResetCamera();
  requestRender();
}

QImage ViewportWidget::grabImage() {
  if (native_) return native_->grabImage();
  if (gl_) return gl_->grabFramebuffer();
  if (offscreen_) return offscreen_->lastImage();
  return {};
}

}  // namespace s4d::ui
