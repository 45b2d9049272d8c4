#include "widgets/viewport/vtk_native_widget.h"

#include <vtkCommand.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkRenderWindow.h>
#include <QEvent>
#include <QGuiApplication>

#include "widgets/viewport/interactor_style.h"
#include "widgets/viewport/vtk_window_image.h"

namespace s4d::ui {

VtkNativeWidget::VtkNativeWidget(QWidget* parent)
    : QWidget(parent),
      window_(vtkSmartPointer<vtkRenderWindow>::New()),
      interactor_(vtkSmartPointer<vtkGenericRenderWindowInteractor>::New()) {
  // A native window of its own, painted by VTK only; its ancestors stay alien widgets (each
  // native ancestor would be flushed on its own).
  setAttribute(Qt::WA_DontCreateNativeAncestors);
  setAttribute(Qt::WA_NativeWindow);
  setAttribute(Qt::WA_PaintOnScreen);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setAttribute(Qt::WA_NoSystemBackground);
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(true);

  window_->SetMultiSamples(0);  // Debian's default of 8 doubles the draw time on llvmpipe
  window_->AddObserver(vtkCommand::CursorChangedEvent, this, &VtkNativeWidget::onCursorChanged);
  window_->AddObserver(vtkCommand::EndEvent, this, &VtkNativeWidget::onRenderEnd);
  interactor_->SetRenderWindow(window_);
  interactor_->AddObserver(vtkCommand::CreateTimerEvent, this, &VtkNativeWidget::onCreateTimer);
  interactor_->AddObserver(vtkCommand::DestroyTimerEvent, this, &VtkNativeWidget::onDestroyTimer);
  vtkTimer_.setSingleShot(true);
  connect(&vtkTimer_, &QTimer::timeout, this, [this] { interactor_->TimerEvent(); });
  interactor_->SetInteractorStyle(vtkSmartPointer<StudioInteractorStyle>::New());
  // The interactor is initialized at the first paint: Initialize() renders, and VTK would
  // open a window of its own if it had no X window to draw into yet.
}

VtkNativeWidget::~VtkNativeWidget() {
  // Before QWidget's destructor destroys the X window VTK's context draws into.
  interactor_->SetRenderWindow(nullptr);
  window_->Finalize();
}

vtkRenderWindow* VtkNativeWidget::renderWindow() const {
  return window_.Get();
}
vtkGenericRenderWindowInteractor* VtkNativeWidget::interactor() const {
  return interactor_.Get();
}

void VtkNativeWidget::requestRender() {
  update();
}

bool VtkNativeWidget::ensureInitialized() {
  if (initialized_) return true;
  if (!isVisible() || width() <= 0 || height() <= 0) return false;
  // Qt's own connection to the X server: VTK's render window needs one before it may size
  // a window it was handed, and another connection would have to be closed again.
  auto* x11 = qGuiApp->nativeInterface<QNativeInterface::QX11Application>();
  if (!x11 || !x11->display()) return false;
  window_->SetDisplayId(static_cast<void*>(x11->display()));
  window_->SetWindowId(reinterpret_cast<void*>(winId()));
  updateSize();
  initialized_ = true;
  interactor_->Initialize();  // renders once
  return true;
}

void VtkNativeWidget::paintEvent(QPaintEvent*) {
  // An update or an expose: either way the window's pixels must be drawn again (X keeps no
  // copy of them), so VTK renders.
  if (initialized_)
    interactor_->Render();
  else
    ensureInitialized();  // renders once
}

void VtkNativeWidget::resizeEvent(QResizeEvent*) {
  if (initialized_) updateSize();
}

void VtkNativeWidget::updateSize() {
  // VTK works in device pixels.
  const double dpr = devicePixelRatioF();
  const int w = std::max(1, static_cast<int>(width() * dpr + 0.5));
  const int h = std::max(1, static_cast<int>(height() * dpr + 0.5));
  window_->SetSize(w, h);
  interactor_->UpdateSize(w, h);
  window_->SetDPI(static_cast<int>(72 * dpr));
}

QImage VtkNativeWidget::grabImage() {
  if (!ensureInitialized()) return {};
  interactor_->Render();
  return vtkWindowImage(window_, devicePixelRatioF());
}

void VtkNativeWidget::onRenderEnd(vtkObject*, unsigned long, void*) {
  emit frameShown();
}

void VtkNativeWidget::onCursorChanged(vtkObject*, unsigned long, void* callData) {
  showVtkCursor(this, callData);
}

void VtkNativeWidget::onCreateTimer(vtkObject*, unsigned long, void*) {
  vtkTimer_.start(10);
}
void VtkNativeWidget::onDestroyTimer(vtkObject*, unsigned long, void*) {
  vtkTimer_.stop();
}

bool VtkNativeWidget::event(QEvent* e) {
  // Moved into another top-level window, Qt destroys this X window and makes a new one:
  // release VTK's context while the old window exists; the next paint binds the new one.
  if (e->type() == QEvent::ParentAboutToChange && initialized_) {
    window_->Finalize();
    initialized_ = false;
  }
  // Input goes to VTK in device pixels, Y flipped.
  const bool forwarded = initialized_ && bridge_.forward(e, interactor_, devicePixelRatioF());
  const bool handled = QWidget::event(e);
  if (forwarded && e->type() == QEvent::MouseButtonPress) setFocus(Qt::MouseFocusReason);
  return handled || forwarded;
}

}  // namespace s4d::ui
