#include "widgets/layers/camera_frustum_layer.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <Eigen/Geometry>

namespace s4d::ui {

std::array<Eigen::Vector3d, 6> frustumPoints(const CameraIntrinsics& k,
                                             const Eigen::Matrix4d& worldToCamera, double depth) {
  const Eigen::Matrix4d camToWorld = worldToCamera.inverse();
  auto toWorld = [&](double u, double v, double d) {
    const Eigen::Vector4d pc((u - k.cx) / k.fx * d, (v - k.cy) / k.fy * d, d, 1.0);
    return Eigen::Vector3d((camToWorld * pc).head<3>());
  };
  const double w = k.width, h = k.height;
  return {Eigen::Vector3d(camToWorld.block<3, 1>(0, 3)),
          toWorld(0, 0, depth),
          toWorld(w, 0, depth),
          toWorld(w, h, depth),
          toWorld(0, h, depth),
          toWorld(w / 2, -0.15 * h, depth)};
}

CameraFrustumLayer::CameraFrustumLayer(vtkRenderer* renderer, QColor colour)
    : renderer_(renderer),
      lines_(vtkSmartPointer<vtkPolyData>::New()),
      actor_(vtkSmartPointer<vtkActor>::New()),
      colour_(colour) {
  vtkNew<vtkPoints> points;
  points->SetNumberOfPoints(6);
  for (int i = 0; i < 6; ++i) points->SetPoint(i, 0, 0, 0);
  vtkNew<vtkCellArray> cells;
  const vtkIdType segments[][2] = {{0, 1}, {0, 2}, {0, 3}, {0, 4}, {1, 2},
                                   {2, 3}, {3, 4}, {4, 1}, {1, 5}, {5, 2}};
  for (const auto& s : segments) cells->InsertNextCell(2, s);
  lines_->SetPoints(points);
  lines_->SetLines(cells);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(lines_);
  actor_->SetMapper(mapper);
  actor_->GetProperty()->SetLineWidth(2.0f);
  actor_->GetProperty()->SetLighting(false);
  actor_->PickableOff();
  setColour(colour_);
  applyVisibility();
  renderer_->AddActor(actor_);
}

CameraFrustumLayer::~CameraFrustumLayer() {
  renderer_->RemoveActor(actor_);
}

void CameraFrustumLayer::setCamera(const CameraIntrinsics& intrinsics,
                                   const Eigen::Matrix4d& worldToCamera, int frame) {
  if (!intrinsics.valid()) {
    clear();
    return;
  }
  const auto pts = frustumPoints(intrinsics, worldToCamera, depth_);
  vtkPoints* points = lines_->GetPoints();
  for (int i = 0; i < 6; ++i) points->SetPoint(i, pts[i].data());
  points->Modified();
  lines_->Modified();
  frame_ = frame;
  applyVisibility();
}

void CameraFrustumLayer::clear() {
  frame_ = -1;
  applyVisibility();
}

void CameraFrustumLayer::setVisible(bool visible) {
  visible_ = visible;
  applyVisibility();
}

void CameraFrustumLayer::applyVisibility() {
  actor_->SetVisibility(visible_ && frame_ >= 0);
}

void CameraFrustumLayer::setColour(const QColor& colour) {
  colour_ = colour;
  actor_->GetProperty()->SetColor(colour.redF(), colour.greenF(), colour.blueF());
}

vtkActor* CameraFrustumLayer::actor() const {
  return actor_;
}

}  // namespace s4d::ui
