#pragma once
// Screen-space point picking: the point of the given actors nearest to a display position
// within a pixel radius (snapping), preferring the front-most surface so a click on a wall
// does not return a point behind it. Works on every backend (no GL read-back), on the points
// the layers draw (the scene map's visible level of detail, the LiDAR frame).

#include <vector>

#include <Eigen/Core>

class vtkActor;
class vtkRenderer;

namespace s4d::ui {

struct PointPickOptions {
  double radiusPixels = 8.0;  // snapping radius
  // Candidates farther than the nearest one by more than this (metres, or this fraction of
  // its depth when larger) are behind the surface under the cursor and are ignored.
  double depthToleranceMetres = 0.15;
  double depthToleranceFraction = 0.02;
};

struct PointPick {
  bool hit = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // world coordinates
  long long index = -1;                             // point index in the actor's data
  vtkActor* actor = nullptr;
  double pixelDistance = 0;  // from the cursor to the point's projection
};

// Where a world point lands in display coordinates (VTK: pixels, origin bottom-left) and its
// depth along the view direction; depth <= 0 means behind the camera.
Eigen::Vector3d worldToDisplay(vtkRenderer* renderer, const Eigen::Vector3d& world);

// `displayX/Y` in VTK display coordinates (as the interactor reports them). Invisible actors
// and actors without point data are skipped.
PointPick pickNearestPoint(vtkRenderer* renderer, const std::vector<vtkActor*>& targets,
                           double displayX, double displayY, const PointPickOptions& options = {});

}  // namespace s4d::ui
