#include "widgets/layers/body_mesh_layer.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include "core/base/error.h"

namespace s4d::ui {

BodyMeshLayer::BodyMeshLayer(vtkRenderer* renderer, QString name, QColor colour)
    : renderer_(renderer),
      name_(std::move(name)),
      colour_(colour),
      mesh_(vtkSmartPointer<vtkPolyData>::New()),
      positions_(vtkSmartPointer<vtkFloatArray>::New()),
      normals_(vtkSmartPointer<vtkFloatArray>::New()),
      mapper_(vtkSmartPointer<vtkPolyDataMapper>::New()),
      actor_(vtkSmartPointer<vtkActor>::New()) {
  positions_->SetNumberOfComponents(3);
  normals_->SetNumberOfComponents(3);
  normals_->SetName("normals");
  vtkNew<vtkPoints> points;
  points->SetData(positions_);
  mesh_->SetPoints(points);
  mesh_->GetPointData()->SetNormals(normals_);
  mapper_->SetInputData(mesh_);
  mapper_->ScalarVisibilityOff();
  actor_->SetMapper(mapper_);
  auto* p = actor_->GetProperty();
  p->SetInterpolationToGouraud();
  p->SetAmbient(0.25);
  p->SetDiffuse(0.75);
  p->SetSpecular(0.15);
  p->SetSpecularPower(20);
  actor_->PickableOff();
  setColour(colour_);
  actor_->SetVisibility(false);
  renderer_->AddActor(actor_);
}

BodyMeshLayer::~BodyMeshLayer() {
  renderer_->RemoveActor(actor_);
}

void BodyMeshLayer::setTopology(const FaceMatrix& faces, int vertexCount) {
  faces_ = faces;
  vertexCount_ = vertexCount;
  frame_ = -1;
  positions_->SetNumberOfTuples(vertexCount);
  normals_->SetNumberOfTuples(vertexCount);
  std::fill_n(positions_->GetPointer(0), 3 * vertexCount, 0.0f);
  std::fill_n(normals_->GetPointer(0), 3 * vertexCount, 0.0f);
  const vtkIdType nf = faces.rows();
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(nf + 1);
  connectivity->SetNumberOfValues(3 * nf);
  for (vtkIdType f = 0; f <= nf; ++f) offsets->SetValue(f, 3 * f);
  for (vtkIdType f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) connectivity->SetValue(3 * f + c, faces(f, c));
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);
  mesh_->SetPolys(polys);
  mesh_->Modified();
  applyVisibility();
}

void BodyMeshLayer::setVertices(const VertexMatrix& vertices, int frame) {
  if (vertices.rows() != vertexCount_)
    throw InvalidArgument("body mesh '" + name_.toStdString() +
                          "': " + std::to_string(vertices.rows()) +
                          " vertices but the topology has " + std::to_string(vertexCount_));
  float* out = positions_->GetPointer(0);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int v = 0; v < vertexCount_; ++v) {
    for (int c = 0; c < 3; ++c) out[3 * v + c] = static_cast<float>(vertices(v, c));
    sum += vertices.row(v).transpose();
  }
  centroid_ = vertexCount_ ? Eigen::Vector3d(sum / vertexCount_) : Eigen::Vector3d::Zero();
  updateNormals();
  positions_->Modified();
  mesh_->GetPoints()->Modified();
  mesh_->Modified();
  frame_ = frame;
  applyVisibility();
}

// Area-weighted vertex normals (the cross product's length is twice the triangle's area).
void BodyMeshLayer::updateNormals() {
  const float* p = positions_->GetPointer(0);
  float* n = normals_->GetPointer(0);
  std::fill_n(n, 3 * vertexCount_, 0.0f);
  for (Eigen::Index f = 0; f < faces_.rows(); ++f) {
    const int a = faces_(f, 0), b = faces_(f, 1), c = faces_(f, 2);
    const Eigen::Vector3f pa(p + 3 * a), pb(p + 3 * b), pc(p + 3 * c);
    const Eigen::Vector3f fn = (pb - pa).cross(pc - pa);
    for (int v : {a, b, c})
      for (int k = 0; k < 3; ++k) n[3 * v + k] += fn[k];
  }
  for (int v = 0; v < vertexCount_; ++v) {
    Eigen::Map<Eigen::Vector3f> nv(n + 3 * v);
    const float len = nv.norm();
    if (len > 0) nv /= len;
  }
  normals_->Modified();
}

void BodyMeshLayer::clearFrame() {
  frame_ = -1;
  applyVisibility();
}

void BodyMeshLayer::clear() {
  setTopology(FaceMatrix(0, 3), 0);
}

void BodyMeshLayer::setVisible(bool visible) {
  visible_ = visible;
  applyVisibility();
}

bool BodyMeshLayer::drawn() const {
  return actor_->GetVisibility() != 0;
}

void BodyMeshLayer::applyVisibility() {
  actor_->SetVisibility(visible_ && frame_ >= 0 && vertexCount_ > 0);
}

void BodyMeshLayer::setColour(const QColor& colour) {
  colour_ = colour;
  actor_->GetProperty()->SetColor(colour.redF(), colour.greenF(), colour.blueF());
}

vtkActor* BodyMeshLayer::actor() const {
  return actor_;
}

}  // namespace s4d::ui
