#pragma once
// Click-to-select and hover readout in the 3D view. Listens to the viewport's interactor: a
// left click that does not drag (the trackball keeps drags) selects the nearest point of the
// registered layers under the cursor (pickNearestPoint) and marks it; moving the mouse with
// no button held reports the point under the cursor, coalesced to one search per
// `hoverIntervalMs`. PnP correspondence picking listens to pointPicked.

#include <vtkSmartPointer.h>
#include <QObject>
#include <QString>
#include <QTimer>
#include <QVector3D>
#include <vector>

#include "widgets/viewport/point_picker.h"

class vtkActor;
class vtkCallbackCommand;
class vtkObject;
class vtkRenderWindowInteractor;
class vtkRenderer;
class vtkSphereSource;

namespace s4d::ui {

class ViewportWidget;

struct ViewportPickerOptions {
  PointPickOptions pick;
  int clickSlopPixels = 3;  // a press and release closer than this is a click, not a drag
  int hoverIntervalMs = 40;
  double markerRadius = 0.06;  // metres
};

class ViewportPicker : public QObject {
  Q_OBJECT
 public:
  explicit ViewportPicker(ViewportWidget* viewport, ViewportPickerOptions options = {});
  ~ViewportPicker() override;

  // Points of `actor` become pickable under `name` (e.g. "scene map", "LiDAR frame").
  void addTarget(vtkActor* actor, const QString& name);
  void setEnabled(bool enabled) { enabled_ = enabled; }
  // Picks at a display position (VTK pixels, origin bottom-left) as a click would.
  PointPick pickAt(double displayX, double displayY);
  // The last selection (hit == false when none).
  const PointPick& selection() const { return selection_; }
  void clearSelection();

 signals:
  void pointPicked(QVector3D point, QString layer, qlonglong index);
  void pointHovered(QVector3D point, QString layer);
  void hoverLeftPoints();

 private:
  static void onEvent(vtkObject* caller, unsigned long event, void* self, void*);
  void onHoverTimer();
  QString nameOf(vtkActor* actor) const;

  ViewportWidget* viewport_;
  ViewportPickerOptions options_;
  std::vector<std::pair<vtkActor*, QString>> targets_;
  vtkSmartPointer<vtkCallbackCommand> callback_;
  vtkSmartPointer<vtkSphereSource> markerSource_;
  vtkSmartPointer<vtkActor> marker_;
  // Held here: the picker is a child of the viewport and outlives the viewport's own
  // destructor body, so it must not reach the renderer through the viewport then.
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkRenderWindowInteractor> interactor_;
  PointPick selection_;
  QTimer hoverTimer_;
  int pressX_ = 0, pressY_ = 0, hoverX_ = 0, hoverY_ = 0;
  bool pressed_ = false;
  bool enabled_ = true;
  bool hoverHit_ = false;
};

}  // namespace s4d::ui
