#include "widgets/layers/trajectory_layer.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyLine.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>

namespace s4d::ui {

TrajectoryLayer::TrajectoryLayer(vtkRenderer* renderer, QColor colour)
    : renderer_(renderer),
      line_(vtkSmartPointer<vtkPolyData>::New()),
      lineMapper_(vtkSmartPointer<vtkPolyDataMapper>::New()),
      lineActor_(vtkSmartPointer<vtkActor>::New()),
      marker_(vtkSmartPointer<vtkSphereSource>::New()),
      markerMapper_(vtkSmartPointer<vtkPolyDataMapper>::New()),
      markerActor_(vtkSmartPointer<vtkActor>::New()) {
  lineMapper_->SetInputData(line_);
  lineActor_->SetMapper(lineMapper_);
  lineActor_->GetProperty()->SetColor(colour.redF(), colour.greenF(), colour.blueF());
  lineActor_->GetProperty()->SetLineWidth(2.0f);
  lineActor_->GetProperty()->SetLighting(false);
  lineActor_->PickableOff();
  marker_->SetRadius(0.12);
  marker_->SetThetaResolution(16);
  marker_->SetPhiResolution(12);
  markerMapper_->SetInputConnection(marker_->GetOutputPort());
  markerActor_->SetMapper(markerMapper_);
  markerActor_->GetProperty()->SetColor(colour.redF(), colour.greenF(), colour.blueF());
  markerActor_->PickableOff();
  markerActor_->VisibilityOff();
  renderer_->AddActor(lineActor_);
  renderer_->AddActor(markerActor_);
}

TrajectoryLayer::~TrajectoryLayer() {
  renderer_->RemoveActor(lineActor_);
  renderer_->RemoveActor(markerActor_);
}

void TrajectoryLayer::setTrajectory(const Trajectory& trajectory) {
  positions_.clear();
  positions_.reserve(trajectory.size());
  vtkNew<vtkPoints> points;
  points->SetNumberOfPoints(static_cast<vtkIdType>(trajectory.size()));
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const auto& t = trajectory[i].translation;
    positions_.push_back(t);
    points->SetPoint(static_cast<vtkIdType>(i), t.x(), t.y(), t.z());
  }
  vtkNew<vtkCellArray> lines;
  if (trajectory.size() >= 2) {
    lines->InsertNextCell(static_cast<vtkIdType>(trajectory.size()));
    for (std::size_t i = 0; i < trajectory.size(); ++i) lines->InsertCellPoint(static_cast<vtkIdType>(i));
  }
  line_->SetPoints(points);
  line_->SetLines(lines);
  line_->Modified();
  setCurrentIndex(current_);
}

void TrajectoryLayer::setCurrentIndex(int index) {
  current_ = index;
  const bool show = visible_ && index >= 0 && index < static_cast<int>(positions_.size());
  markerActor_->SetVisibility(show);
  if (show) {
    const auto& p = positions_[static_cast<std::size_t>(index)];
    marker_->SetCenter(p.x(), p.y(), p.z());
  }
}

void TrajectoryLayer::setVisible(bool visible) {
  visible_ = visible;
  lineActor_->SetVisibility(visible);
  setCurrentIndex(current_);
}

bool TrajectoryLayer::visible() const { return visible_; }

}  // namespace s4d::ui
