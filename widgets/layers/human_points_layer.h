#pragma once
// The performer's segmented LiDAR returns of the current frame, drawn bigger and in one
// bright colour over the LiDAR frame so they stand out.

#include <QColor>
#include <vector>

#include <Eigen/Core>

#include "widgets/layers/point_cloud_layer.h"

namespace s4d::ui {

class HumanPointsLayer {
 public:
  explicit HumanPointsLayer(vtkRenderer* renderer, QColor colour = QColor(255, 60, 200));

  // Points of LiDAR frame `frame` (world coordinates); an empty list shows nothing.
  void setPoints(const std::vector<Eigen::Vector3f>& points, int frame);
  void clear() { cloud_.clear(); }

  int frame() const { return cloud_.tag(); }
  std::size_t pointCount() const { return cloud_.pointCount(); }
  void setVisible(bool visible) { cloud_.setVisible(visible); }
  bool visible() const { return cloud_.visible(); }
  void setColour(const QColor& colour);
  QColor colour() const { return colour_; }
  void setPointSize(float pixels) { cloud_.setPointSize(pixels); }
  vtkActor* actor() const { return cloud_.actor(); }

 private:
  PointCloudLayer cloud_;
  QColor colour_;
  PointCloud scratch_;  // reused between frames
};

}  // namespace s4d::ui
