#pragma once
// A trajectory as a polyline with a marker at the current frame. The line has one colour, or
// is coloured by a per-frame value (speed, an error) with a colour bar naming it.

#include <vtkSmartPointer.h>
#include <QColor>
#include <QString>

#include "core/model/pose.h"

class vtkActor;
class vtkPolyData;
class vtkPolyDataMapper;
class vtkRenderer;
class vtkLookupTable;
class vtkScalarBarActor;
class vtkSphereSource;

namespace s4d::ui {

// Speed (m/s) at each pose by central differences of position over time (one-sided at the
// ends; 0 where the time does not advance).
std::vector<double> trajectorySpeeds(const Trajectory& trajectory);

class TrajectoryLayer {
 public:
  TrajectoryLayer(vtkRenderer* renderer, QColor colour);
  ~TrajectoryLayer();

  void setTrajectory(const Trajectory& trajectory);
  void setCurrentIndex(int index);  // moves the marker; -1 hides it
  // Colours the line by one value per pose (size() values; otherwise the line goes back to
  // its single colour) and shows a colour bar titled `title`; the range is [min, max].
  void setScalars(std::vector<double> values, const QString& title);
  void clearScalars();
  bool hasScalars() const { return !scalars_.empty(); }
  // Colour bar anchor in normalized viewport coordinates (lower-left corner).
  void setScalarBarPosition(double x, double y);
  void setColour(const QColor& colour);
  QColor colour() const { return colour_; }
  void setVisible(bool visible);
  bool visible() const;
  vtkScalarBarActor* scalarBar() const;
  int currentIndex() const { return current_; }
  std::size_t size() const { return positions_.size(); }

 private:
  void applyScalars();

  vtkSmartPointer<vtkRenderer> renderer_;  // held: the layer may outlive the viewport widget
  std::vector<Eigen::Vector3d> positions_;
  vtkSmartPointer<vtkPolyData> line_;
  vtkSmartPointer<vtkPolyDataMapper> lineMapper_;
  vtkSmartPointer<vtkActor> lineActor_;
  vtkSmartPointer<vtkSphereSource> marker_;
  vtkSmartPointer<vtkPolyDataMapper> markerMapper_;
  vtkSmartPointer<vtkActor> markerActor_;
  vtkSmartPointer<vtkLookupTable> lut_;
  vtkSmartPointer<vtkScalarBarActor> bar_;
  std::vector<double> scalars_;
  QColor colour_;
  int current_ = -1;
  bool visible_ = true;
};

}  // namespace s4d::ui
