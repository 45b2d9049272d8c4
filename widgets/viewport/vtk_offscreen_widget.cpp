#include "widgets/viewport/vtk_offscreen_widget.h"

#include <vtkCommand.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkRenderWindow.h>
#include <QPainter>
#include <QTimer>

#include "widgets/viewport/interactor_style.h"
#include "widgets/viewport/vtk_window_image.h"

namespace s4d::ui {

VtkOffscreenWidget::VtkOffscreenWidget(QWidget* parent)
    : QWidget(parent), interactor_(vtkSmartPointer<vtkGenericRenderWindowInteractor>::New()) {
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(true);
  setAttribute(Qt::WA_OpaquePaintEvent);
  window_ = vtkSmartPointer<vtkRenderWindow>::New();
  window_->SetOffScreenRendering(1);
  window_->SetMultiSamples(0);
  window_->SetSize(std::max(width(), 16), std::max(height(), 16));
  window_->AddObserver(vtkCommand::EndEvent, this, &VtkOffscreenWidget::onRendered);
  interactor_->SetRenderWindow(window_);
  auto style = vtkSmartPointer<StudioInteractorStyle>::New();
  interactor_->SetInteractorStyle(style);
  interactor_->Initialize();
}

VtkOffscreenWidget::~VtkOffscreenWidget() {
  interactor_->SetRenderWindow(nullptr);
  window_->Finalize();
}

vtkRenderWindow* VtkOffscreenWidget::renderWindow() const {
  return window_;
}
vtkGenericRenderWindowInteractor* VtkOffscreenWidget::interactor() const {
  return interactor_.Get();
}

void VtkOffscreenWidget::requestRender() {
  if (pending_) return;
  pending_ = true;
  // Coalesce several requests of one event-loop turn into one render.
  QTimer::singleShot(0, this, [this] { renderNow(); });
}

void VtkOffscreenWidget::renderNow() {
  pending_ = false;
  window_->Render();  // onRendered grabs the image
}

void VtkOffscreenWidget::onRendered(vtkObject*, unsigned long, void*) {
  if (grabbing_) return;
  grabbing_ = true;
  image_ = vtkWindowImage(window_, devicePixelRatioF());
  grabbing_ = false;
  update();
}

void VtkOffscreenWidget::paintEvent(QPaintEvent*) {
  QPainter p(this);
  if (image_.isNull())
    p.fillRect(rect(), Qt::black);
  else
    p.drawImage(rect(), image_);
}

void VtkOffscreenWidget::resizeEvent(QResizeEvent*) {
  const double dpr = devicePixelRatioF();
  const int w = std::max(16, static_cast<int>(width() * dpr + 0.5));
  const int h = std::max(16, static_cast<int>(height() * dpr + 0.5));
  window_->SetSize(w, h);
  interactor_->UpdateSize(w, h);
  requestRender();
}

bool VtkOffscreenWidget::event(QEvent* e) {
  const bool forwarded = bridge_.forward(e, interactor_, devicePixelRatioF());
  return QWidget::event(e) || forwarded;
}

}  // namespace s4d::ui
