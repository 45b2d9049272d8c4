#pragma once
// The video camera at the current frame as a wire pyramid: apex at the optical centre,
// base = the image rectangle back-projected to `depth` metres, plus a tick on the image's
// top edge so up/down is readable. Eight points are rewritten per frame; lines stay.

#include <vtkSmartPointer.h>
#include <QColor>
#include <array>

#include <Eigen/Core>

#include "core/model/camera.h"

class vtkActor;
class vtkPolyData;
class vtkRenderer;

namespace s4d::ui {

// The frustum's points in world coordinates: [0] centre, [1..4] image corners (0,0), (w,0),
// (w,h), (0,h) at `depth`, [5] the tick above the top edge's middle. `worldToCamera` is
// cam_pose (OpenCV axes). Distortion is ignored (the outline of the undistorted image).
std::array<Eigen::Vector3d, 6> frustumPoints(const CameraIntrinsics& intrinsics,
                                             const Eigen::Matrix4d& worldToCamera, double depth);

class CameraFrustumLayer {
 public:
  explicit CameraFrustumLayer(vtkRenderer* renderer, QColor colour = QColor(120, 230, 255));
  ~CameraFrustumLayer();

  void setCamera(const CameraIntrinsics& intrinsics, const Eigen::Matrix4d& worldToCamera,
                 int frame);
  void clear();
  void setDepth(double metres) { depth_ = metres; }

  int frame() const { return frame_; }
  void setVisible(bool visible);
  bool visible() const { return visible_; }
  void setColour(const QColor& colour);
  QColor colour() const { return colour_; }
  vtkActor* actor() const;

 private:
  void applyVisibility();

  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkPolyData> lines_;
  vtkSmartPointer<vtkActor> actor_;
  QColor colour_;
  double depth_ = 1.0;
  int frame_ = -1;
  bool visible_ = true;
};

}  // namespace s4d::ui
