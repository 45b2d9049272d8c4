#include "widgets/layers/trajectory_layer.h"

#include <algorithm>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>

namespace s4d::ui {

std::vector<double> trajectorySpeeds(const Trajectory& trajectory) {
  const std::size_t n = trajectory.size();
  std::vector<double> speed(n, 0.0);
  if (n < 2) return speed;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? i : i + 1;
    const double dt = trajectory[b].time - trajectory[a].time;
    if (dt > 0) speed[i] = (trajectory[b].translation - trajectory[a].translation).norm() / dt;
  }
  return speed;
}

TrajectoryLayer::TrajectoryLayer(vtkRenderer* renderer, QColor colour)
    : renderer_(renderer),
      line_(vtkSmartPointer<vtkPolyData>::New()),
      lineMapper_(vtkSmartPointer<vtkPolyDataMapper>::New()),
      lineActor_(vtkSmartPointer<vtkActor>::New()),
      marker_(vtkSmartPointer<vtkSphereSource>::New()),
      markerMapper_(vtkSmartPointer<vtkPolyDataMapper>::New()),
      markerActor_(vtkSmartPointer<vtkActor>::New()),
      lut_(vtkSmartPointer<vtkLookupTable>::New()),
      bar_(vtkSmartPointer<vtkScalarBarActor>::New()),
      colour_(colour) {
  lineMapper_->SetInputData(line_);
  lineMapper_->ScalarVisibilityOff();
  lineMapper_->SetLookupTable(lut_);
  lineActor_->SetMapper(lineMapper_);
  lineActor_->GetProperty()->SetLineWidth(2.0f);
  lineActor_->GetProperty()->SetLighting(false);
  lineActor_->PickableOff();
  marker_->SetRadius(0.12);
  marker_->SetThetaResolution(16);
  marker_->SetPhiResolution(12);
  markerMapper_->SetInputConnection(marker_->GetOutputPort());
  markerActor_->SetMapper(markerMapper_);
  markerActor_->PickableOff();
  markerActor_->VisibilityOff();
  // Blue (slow / small) to red (fast / large).
  lut_->SetHueRange(0.66, 0.0);
  lut_->SetNumberOfTableValues(64);
  lut_->Build();
  bar_->SetLookupTable(lut_);
  bar_->SetNumberOfLabels(3);
  bar_->SetMaximumWidthInPixels(70);
  bar_->SetMaximumHeightInPixels(200);
  bar_->SetPosition(0.9, 0.05);
  bar_->SetWidth(0.08);
  bar_->SetHeight(0.3);
  bar_->GetTitleTextProperty()->SetFontSize(12);
  bar_->GetLabelTextProperty()->SetFontSize(10);
  bar_->PickableOff();
  bar_->VisibilityOff();
  setColour(colour_);
  renderer_->AddActor(lineActor_);
  renderer_->AddActor(markerActor_);
  renderer_->AddViewProp(bar_);
}

TrajectoryLayer::~TrajectoryLayer() {
  renderer_->RemoveActor(lineActor_);
  renderer_->RemoveActor(markerActor_);
  renderer_->RemoveViewProp(bar_);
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
    for (std::size_t i = 0; i < trajectory.size(); ++i)
      lines->InsertCellPoint(static_cast<vtkIdType>(i));
  }
  line_->SetPoints(points);
  line_->SetLines(lines);
  applyScalars();
  setCurrentIndex(current_);
}

void TrajectoryLayer::setScalars(std::vector<double> values, const QString& title) {
  scalars_ = std::move(values);
  bar_->SetTitle(title.toUtf8().constData());
  applyScalars();
}

void TrajectoryLayer::clearScalars() {
  scalars_.clear();
  applyScalars();
}

void TrajectoryLayer::applyScalars() {
  const bool use = !scalars_.empty() && scalars_.size() == positions_.size();
  if (use) {
    vtkNew<vtkDoubleArray> values;
    values->SetName("value");
    values->SetNumberOfValues(static_cast<vtkIdType>(scalars_.size()));
    std::copy(scalars_.begin(), scalars_.end(), values->GetPointer(0));
    line_->GetPointData()->SetScalars(values);
    const auto [lo, hi] = std::minmax_element(scalars_.begin(), scalars_.end());
    const double top = *hi > *lo ? *hi : *lo + 1.0;
    lut_->SetTableRange(*lo, top);
    lineMapper_->SetScalarRange(*lo, top);
    lineMapper_->ScalarVisibilityOn();
  } else {
    line_->GetPointData()->SetScalars(nullptr);
    lineMapper_->ScalarVisibilityOff();
  }
  bar_->SetVisibility(use && visible_);
  line_->Modified();
}

void TrajectoryLayer::setScalarBarPosition(double x, double y) {
  bar_->SetPosition(x, y);
}

void TrajectoryLayer::setColour(const QColor& colour) {
  colour_ = colour;
  lineActor_->GetProperty()->SetColor(colour.redF(), colour.greenF(), colour.blueF());
  markerActor_->GetProperty()->SetColor(colour.redF(), colour.greenF(), colour.blueF());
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
  bar_->SetVisibility(visible && lineMapper_->GetScalarVisibility());
  setCurrentIndex(current_);
}

bool TrajectoryLayer::visible() const {
  return visible_;
}

vtkScalarBarActor* TrajectoryLayer::scalarBar() const {
  return bar_;
}

}  // namespace s4d::ui
