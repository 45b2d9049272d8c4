#pragma once
// The static scene's surface mesh (the TSDF mesh `map --mesh` writes) as one shaded surface
// in a single colour. The mesh is static: its vertices, normals and triangles are copied into
// VTK arrays once in setMesh and drawn from the same GPU buffers every frame after.

#include <vtkSmartPointer.h>
#include <QColor>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "core/pointcloud/triangle_mesh.h"

class vtkActor;
class vtkPolyData;
class vtkPolyDataMapper;
class vtkRenderer;

namespace s4d::ui {

class SceneMeshLayer {
 public:
  explicit SceneMeshLayer(vtkRenderer* renderer, QColor colour = QColor(176, 168, 150));
  ~SceneMeshLayer();
  SceneMeshLayer(const SceneMeshLayer&) = delete;
  SceneMeshLayer& operator=(const SceneMeshLayer&) = delete;

  // `normals`: one unit normal per vertex (meshVertexNormals), or empty to compute them here.
  // Null clears the layer. Throws InvalidArgument for a face naming a missing vertex or a
  // normal count that is not the vertex count.
  void setMesh(std::shared_ptr<const TriangleMesh> mesh,
               const std::vector<Eigen::Vector3f>& normals = {});
  void clear() { setMesh(nullptr); }

  std::size_t vertexCount() const;
  std::size_t faceCount() const;
  // How many times the mesh was copied to VTK (once per setMesh, never per frame).
  int uploads() const { return uploads_; }

  void setVisible(bool visible);
  bool visible() const { return visible_; }
  bool drawn() const;  // visible and has triangles
  void setColour(const QColor& colour);
  QColor colour() const { return colour_; }
  vtkActor* actor() const;

 private:
  void applyVisibility();

  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkPolyData> surface_;
  vtkSmartPointer<vtkPolyDataMapper> mapper_;
  vtkSmartPointer<vtkActor> actor_;
  std::shared_ptr<const TriangleMesh> mesh_;
  QColor colour_;
  int uploads_ = 0;
  bool visible_ = true;
};

// Area-weighted unit vertex normals (zero for a vertex of degenerate triangles only). Pure:
// callable on a worker.
std::vector<Eigen::Vector3f> meshVertexNormals(const TriangleMesh& mesh);

}  // namespace s4d::ui
