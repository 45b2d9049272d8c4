#pragma once
// A point cloud drawn in the 3D view, coloured by height, intensity, ring or one colour.
// The geometry is uploaded when set; changing only the colour mode re-colours in place.
// Stepping frames reuses the layer's buffers: no VTK array is made or freed per frame.

#include <QColor>
#include <QString>
#include <vtkSmartPointer.h>
#include <vtkType.h>

#include <vector>

#include "core/model/point_cloud.h"

class vtkActor;
class vtkFloatArray;
class vtkTypeInt64Array;
class vtkPolyData;
class vtkUnsignedCharArray;
class vtkPolyDataMapper;
class vtkRenderer;

namespace s4d::ui {

class PointCloudLayer {
 public:
  enum class ColourBy { Height, Intensity, Ring, Solid };

  PointCloudLayer(vtkRenderer* renderer, QString name);
  ~PointCloudLayer();

  // `tag` identifies what is shown (a frame index), for tests and the inspector.
  void setCloud(const PointCloud& cloud, int tag = -1);
  void clear();
  void setColourBy(ColourBy mode);
  void setSolidColour(const QColor& colour);
  void setPointSize(float pixels);
  void setVisible(bool visible);
  // Draws at most `maxPoints` of the cloud (an even stride through it; 0: all of them), kept
  // across setCloud: while the playhead or camera moves the view draws a bounded number of
  // points. Only the vertex cells change: the points and colours stay uploaded.
  void setDrawLimit(std::size_t maxPoints);
  std::size_t drawLimit() const { return drawLimit_; }
  std::size_t drawnCount() const { return drawn_; }  // points drawn now

  bool visible() const;
  int tag() const { return tag_; }
  std::size_t pointCount() const { return count_; }
  const QString& name() const { return name_; }
  vtkActor* actor() const;

 private:
  void recolour();
  void updateCells();

  vtkSmartPointer<vtkRenderer> renderer_;  // held: the layer may outlive the viewport widget
  QString name_;
  vtkSmartPointer<vtkPolyData> data_;
  vtkSmartPointer<vtkPolyDataMapper> mapper_;
  vtkSmartPointer<vtkActor> actor_;
  // VTK arrays viewing the buffers below (SetArray, never freed by VTK); the buffers only
  // grow, so a frame of the usual size costs a copy of its points and colours, no allocation.
  vtkSmartPointer<vtkFloatArray> xyz_;
  // The cell array uses these as they are (64-bit arrays are not copied).
  vtkSmartPointer<vtkTypeInt64Array> offsets_, connectivity_;
  vtkSmartPointer<vtkUnsignedCharArray> colours_;
  std::vector<float> xyzBuffer_;
  std::vector<vtkTypeInt64> iota_;  // 0, 1, 2, ...: the vertex cells' offsets and connectivity
  std::vector<vtkTypeInt64> stridedIds_;  // the drawn points' ids under a draw limit
  vtkSmartPointer<vtkTypeInt64Array> stridedConnectivity_;
  std::vector<unsigned char> colourBuffer_;
  std::vector<float> zSample_;  // scratch for the height percentiles
  std::vector<float> intensity_;
  std::vector<std::uint16_t> ring_;
  ColourBy mode_ = ColourBy::Height;
  QColor solid_ = QColor(230, 230, 230);
  std::size_t count_ = 0;
  std::size_t drawLimit_ = 0, drawn_ = 0;
  int tag_ = -1;
};

}  // namespace s4d::ui
