#include "widgets/viewport/viewport_picker.h"

#include <cstdlib>

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>

#include "widgets/viewport/viewport_widget.h"

namespace s4d::ui {

ViewportPicker::ViewportPicker(ViewportWidget* viewport, ViewportPickerOptions options)
    : QObject(viewport),
      viewport_(viewport),
      options_(options),
      callback_(vtkSmartPointer<vtkCallbackCommand>::New()),
      markerSource_(vtkSmartPointer<vtkSphereSource>::New()),
      marker_(vtkSmartPointer<vtkActor>::New()) {
  markerSource_->SetRadius(options_.markerRadius);
  markerSource_->SetThetaResolution(16);
  markerSource_->SetPhiResolution(12);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(markerSource_->GetOutputPort());
  marker_->SetMapper(mapper);
  marker_->GetProperty()->SetColor(1.0, 0.95, 0.2);
  marker_->GetProperty()->SetAmbient(0.6);
  marker_->PickableOff();
  marker_->VisibilityOff();
  renderer_ = viewport_->renderer();
  interactor_ = viewport_->interactor();
  renderer_->AddActor(marker_);
  hoverTimer_.setSingleShot(true);
  hoverTimer_.setInterval(options_.hoverIntervalMs);
  connect(&hoverTimer_, &QTimer::timeout, this, &ViewportPicker::onHoverTimer);
  callback_->SetClientData(this);
  callback_->SetCallback(&ViewportPicker::onEvent);
  // Passive: the trackball style grabs the interactor's focus on a button press, and then
  // only passive observers still see the release.
  callback_->PassiveObserverOn();
  if (vtkRenderWindowInteractor* iren = interactor_.Get()) {
    iren->AddObserver(vtkCommand::LeftButtonPressEvent, callback_);
    iren->AddObserver(vtkCommand::LeftButtonReleaseEvent, callback_);
    iren->AddObserver(vtkCommand::MouseMoveEvent, callback_);
  }
}

ViewportPicker::~ViewportPicker() {
  if (interactor_) interactor_->RemoveObserver(callback_);
  renderer_->RemoveActor(marker_);
}

void ViewportPicker::addTarget(vtkActor* actor, const QString& name) {
  targets_.emplace_back(actor, name);
}

QString ViewportPicker::nameOf(vtkActor* actor) const {
  for (const auto& [a, name] : targets_)
    if (a == actor) return name;
  return {};
}

PointPick ViewportPicker::pickAt(double displayX, double displayY) {
  std::vector<vtkActor*> actors;
  for (const auto& t : targets_) actors.push_back(t.first);
  PointPick pick =
      pickNearestPoint(viewport_->renderer(), actors, displayX, displayY, options_.pick);
  selection_ = pick;
  marker_->SetVisibility(pick.hit);
  if (pick.hit) {
    markerSource_->SetCenter(pick.point.data());
    emit pointPicked(QVector3D(pick.point.x(), pick.point.y(), pick.point.z()), nameOf(pick.actor),
                     pick.index);
  }
  viewport_->requestRender();
  return pick;
}

void ViewportPicker::clearSelection() {
  selection_ = {};
  marker_->VisibilityOff();
  viewport_->requestRender();
}

void ViewportPicker::onEvent(vtkObject* caller, unsigned long event, void* self, void*) {
  auto* picker = static_cast<ViewportPicker*>(self);
  auto* iren = static_cast<vtkRenderWindowInteractor*>(caller);
  if (!picker->enabled_) return;
  const int* pos = iren->GetEventPosition();
  switch (event) {
    case vtkCommand::LeftButtonPressEvent:
      picker->pressed_ = true;
      picker->pressX_ = pos[0];
      picker->pressY_ = pos[1];
      break;
    case vtkCommand::LeftButtonReleaseEvent: {
      const bool click = picker->pressed_ &&
                         std::abs(pos[0] - picker->pressX_) <= picker->options_.clickSlopPixels &&
                         std::abs(pos[1] - picker->pressY_) <= picker->options_.clickSlopPixels;
      picker->pressed_ = false;
      if (click) picker->pickAt(pos[0], pos[1]);
      break;
    }
    case vtkCommand::MouseMoveEvent:
      if (picker->pressed_) break;  // dragging the camera
      picker->hoverX_ = pos[0];
      picker->hoverY_ = pos[1];
      if (!picker->hoverTimer_.isActive()) picker->hoverTimer_.start();
      break;
    default:
      break;
  }
}

void ViewportPicker::onHoverTimer() {
  std::vector<vtkActor*> actors;
  for (const auto& t : targets_) actors.push_back(t.first);
  const PointPick pick =
      pickNearestPoint(viewport_->renderer(), actors, hoverX_, hoverY_, options_.pick);
  if (pick.hit) {
    hoverHit_ = true;
    emit pointHovered(QVector3D(pick.point.x(), pick.point.y(), pick.point.z()),
                      nameOf(pick.actor));
  } else if (hoverHit_) {
    hoverHit_ = false;
    emit hoverLeftPoints();
  }
}

}  // namespace s4d::ui
