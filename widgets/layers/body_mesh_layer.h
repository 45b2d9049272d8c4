#pragma once
// One SMPL body (IMU, fitted or ground truth) as a shaded mesh. The triangles are uploaded
// once (setTopology); each frame only the vertex positions and normals are rewritten in the
// existing arrays, so stepping frames never rebuilds the mesh.

#include <vtkSmartPointer.h>
#include <QColor>
#include <QString>

#include "core/body/body_model.h"

class vtkActor;
class vtkFloatArray;
class vtkPolyData;
class vtkPolyDataMapper;
class vtkRenderer;

namespace s4d::ui {

class BodyMeshLayer {
 public:
  BodyMeshLayer(vtkRenderer* renderer, QString name, QColor colour);
  ~BodyMeshLayer();
  BodyMeshLayer(const BodyMeshLayer&) = delete;
  BodyMeshLayer& operator=(const BodyMeshLayer&) = delete;

  // The mesh's triangles and vertex count; hides the body until the first setVertices.
  void setTopology(const FaceMatrix& faces, int vertexCount);
  // World positions of this frame's vertices (vertexCount rows). `frame` is what is shown
  // (for tests and the inspector). Throws InvalidArgument on a row-count mismatch.
  void setVertices(const VertexMatrix& vertices, int frame);
  // No body at this frame (the motion does not cover it): hidden until the next vertices.
  void clearFrame();
  void clear();  // topology too

  void setVisible(bool visible);  // the user's toggle; a body without a frame stays hidden
  bool visible() const { return visible_; }
  bool drawn() const;  // visible and has a frame
  void setColour(const QColor& colour);
  QColor colour() const { return colour_; }
  const QString& name() const { return name_; }
  int frame() const { return frame_; }
  int vertexCount() const { return vertexCount_; }
  vtkActor* actor() const;
  // The pelvis-ish centre of the shown vertices (mean), for follow-the-performer.
  Eigen::Vector3d centroid() const { return centroid_; }

 private:
  void updateNormals();
  void applyVisibility();

  vtkSmartPointer<vtkRenderer> renderer_;
  QString name_;
  QColor colour_;
  vtkSmartPointer<vtkPolyData> mesh_;
  vtkSmartPointer<vtkFloatArray> positions_;
  vtkSmartPointer<vtkFloatArray> normals_;
  vtkSmartPointer<vtkPolyDataMapper> mapper_;
  vtkSmartPointer<vtkActor> actor_;
  FaceMatrix faces_;
  int vertexCount_ = 0;
  int frame_ = -1;
  bool visible_ = true;
  Eigen::Vector3d centroid_ = Eigen::Vector3d::Zero();
};

}  // namespace s4d::ui
