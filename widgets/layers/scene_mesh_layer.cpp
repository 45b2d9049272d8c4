#include "widgets/layers/scene_mesh_layer.h"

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

#include <algorithm>
#include <string>

#include "core/base/error.h"

namespace s4d::ui {

std::vector<Eigen::Vector3f> meshVertexNormals(const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3f> n(mesh.vertices.size(), Eigen::Vector3f::Zero());
  for (const auto& f : mesh.faces) {
    if (f[0] >= n.size() || f[1] >= n.size() || f[2] >= n.size()) continue;
    const Eigen::Vector3f& a = mesh.vertices[f[0]];
    // The cross product's length is twice the area: larger triangles weigh more.
    const Eigen::Vector3f fn = (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a);
    for (std::uint32_t v : f) n[v] += fn;
  }
  for (auto& v : n) {
    const float len = v.norm();
    if (len > 0) v /= len;
  }
  return n;
}

SceneMeshLayer::SceneMeshLayer(vtkRenderer* renderer, QColor colour)
    : renderer_(renderer),
      surface_(vtkSmartPointer<vtkPolyData>::New()),
      mapper_(vtkSmartPointer<vtkPolyDataMapper>::New()),
      actor_(vtkSmartPointer<vtkActor>::New()),
      colour_(colour) {
  mapper_->SetInputData(surface_);
  mapper_->ScalarVisibilityOff();
  actor_->SetMapper(mapper_);
  auto* p = actor_->GetProperty();
  p->SetInterpolationToGouraud();
  p->SetAmbient(0.3);
  p->SetDiffuse(0.7);
  p->SetSpecular(0.05);
  p->BackfaceCullingOff();  // a TSDF surface is seen from both sides (walls, under floors)
  actor_->PickableOff();
  setColour(colour_);
  actor_->SetVisibility(false);
  renderer_->AddActor(actor_);
}

SceneMeshLayer::~SceneMeshLayer() {
  renderer_->RemoveActor(actor_);
}

void SceneMeshLayer::setMesh(std::shared_ptr<const TriangleMesh> mesh,
                             const std::vector<Eigen::Vector3f>& normalsIn) {
  if (mesh && !mesh->indicesValid())
    throw InvalidArgument("scene mesh: a face names a vertex the mesh does not have");
  if (mesh && !normalsIn.empty() && normalsIn.size() != mesh->vertices.size())
    throw InvalidArgument("scene mesh: " + std::to_string(normalsIn.size()) + " normals for " +
                          std::to_string(mesh->vertices.size()) + " vertices");
  mesh_ = std::move(mesh);
  auto surface = vtkSmartPointer<vtkPolyData>::New();
  if (mesh_ && !mesh_->faces.empty()) {
    const auto nv = static_cast<vtkIdType>(mesh_->vertices.size());
    const auto nf = static_cast<vtkIdType>(mesh_->faces.size());
    vtkNew<vtkFloatArray> positions, normals;
    positions->SetNumberOfComponents(3);
    positions->SetNumberOfTuples(nv);
    normals->SetNumberOfComponents(3);
    normals->SetNumberOfTuples(nv);
    normals->SetName("normals");
    std::copy_n(mesh_->vertices.front().data(), 3 * nv, positions->GetPointer(0));
    const std::vector<Eigen::Vector3f> computed =
        normalsIn.empty() ? meshVertexNormals(*mesh_) : std::vector<Eigen::Vector3f>{};
    const auto& n = normalsIn.empty() ? computed : normalsIn;
    std::copy_n(n.front().data(), 3 * nv, normals->GetPointer(0));
    vtkNew<vtkIdTypeArray> offsets, connectivity;
    offsets->SetNumberOfValues(nf + 1);
    connectivity->SetNumberOfValues(3 * nf);
    vtkIdType* off = offsets->GetPointer(0);
    vtkIdType* con = connectivity->GetPointer(0);
    for (vtkIdType f = 0; f <= nf; ++f) off[f] = 3 * f;
    for (vtkIdType f = 0; f < nf; ++f)
      for (int c = 0; c < 3; ++c) con[3 * f + c] = mesh_->faces[static_cast<std::size_t>(f)][c];
    vtkNew<vtkPoints> points;
    points->SetData(positions);
    vtkNew<vtkCellArray> polys;
    polys->SetData(offsets, connectivity);
    surface->SetPoints(points);
    surface->SetPolys(polys);
    surface->GetPointData()->SetNormals(normals);
    ++uploads_;
  }
  surface_ = surface;
  mapper_->SetInputData(surface_);
  applyVisibility();
}

std::size_t SceneMeshLayer::vertexCount() const {
  return mesh_ ? mesh_->vertices.size() : 0;
}

std::size_t SceneMeshLayer::faceCount() const {
  return mesh_ ? mesh_->faces.size() : 0;
}

void SceneMeshLayer::setVisible(bool visible) {
  visible_ = visible;
  applyVisibility();
}

bool SceneMeshLayer::drawn() const {
  return actor_->GetVisibility() != 0;
}

void SceneMeshLayer::applyVisibility() {
  actor_->SetVisibility(visible_ && faceCount() > 0);
}

void SceneMeshLayer::setColour(const QColor& colour) {
  colour_ = colour;
  actor_->GetProperty()->SetColor(colour.redF(), colour.greenF(), colour.blueF());
}

vtkActor* SceneMeshLayer::actor() const {
  return actor_;
}

}  // namespace s4d::ui
