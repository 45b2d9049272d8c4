#pragma once
// A trajectory as a polyline with a marker at the current frame.

#include <QColor>
#include <vtkSmartPointer.h>

#include "core/model/pose.h"

class vtkActor;
class vtkPolyData;
class vtkPolyDataMapper;
class vtkRenderer;
class vtkSphereSource;

namespace s4d::ui {

class TrajectoryLayer {
 public:
  TrajectoryLayer(vtkRenderer* renderer, QColor colour);
  ~TrajectoryLayer();

  void setTrajectory(const Trajectory& trajectory);
  void setCurrentIndex(int index);  // moves the marker; -1 hides it
  void setVisible(bool visible);
  bool visible() const;
  int currentIndex() const { return current_; }
  std::size_t size() const { return positions_.size(); }

 private:
  vtkSmartPointer<vtkRenderer> renderer_;  // held: the layer may outlive the viewport widget
  std::vector<Eigen::Vector3d> positions_;
  vtkSmartPointer<vtkPolyData> line_;
  vtkSmartPointer<vtkPolyDataMapper> lineMapper_;
  vtkSmartPointer<vtkActor> lineActor_;
  vtkSmartPointer<vtkSphereSource> marker_;
  vtkSmartPointer<vtkPolyDataMapper> markerMapper_;
  vtkSmartPointer<vtkActor> markerActor_;
  int current_ = -1;
  bool visible_ = true;
};

}  // namespace s4d::ui
