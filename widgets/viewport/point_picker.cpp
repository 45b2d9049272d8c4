#include "widgets/viewport/point_picker.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkMapper.h>
#include <vtkMatrix4x4.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkRenderer.h>

namespace s4d::ui {
namespace {

// World -> display as one 4x4 (homogeneous), plus the eye and view direction for depth.
struct ScreenTransform {
  Eigen::Matrix4d worldToClip;
  double originX = 0, originY = 0, width = 1, height = 1;
  Eigen::Vector3d eye, forward;
};

ScreenTransform screenTransform(vtkRenderer* renderer) {
  ScreenTransform s;
  vtkCamera* cam = renderer->GetActiveCamera();
  vtkMatrix4x4* m =
      cam->GetCompositeProjectionTransformMatrix(renderer->GetTiledAspectRatio(), -1, 1);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) s.worldToClip(r, c) = m->GetElement(r, c);
  const int* size = renderer->GetSize();
  const int* origin = renderer->GetOrigin();
  s.width = size[0];
  s.height = size[1];
  s.originX = origin[0];
  s.originY = origin[1];
  double eye[3], focal[3];
  cam->GetPosition(eye);
  cam->GetFocalPoint(focal);
  s.eye = Eigen::Vector3d(eye[0], eye[1], eye[2]);
  s.forward = (Eigen::Vector3d(focal[0], focal[1], focal[2]) - s.eye).normalized();
  return s;
}

Eigen::Matrix4d actorMatrix(vtkActor* actor) {
  Eigen::Matrix4d a;
  vtkMatrix4x4* m = actor->GetMatrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a(r, c) = m->GetElement(r, c);
  return a;
}

}  // namespace

Eigen::Vector3d worldToDisplay(vtkRenderer* renderer, const Eigen::Vector3d& world) {
  const ScreenTransform s = screenTransform(renderer);
  const Eigen::Vector4d clip = s.worldToClip * world.homogeneous();
  const double x = s.originX + (clip.x() / clip.w() + 1.0) * 0.5 * s.width;
  const double y = s.originY + (clip.y() / clip.w() + 1.0) * 0.5 * s.height;
  return {x, y, (world - s.eye).dot(s.forward)};
}

PointPick pickNearestPoint(vtkRenderer* renderer, const std::vector<vtkActor*>& targets,
                           double displayX, double displayY, const PointPickOptions& options) {
  const ScreenTransform s = screenTransform(renderer);
  const double r2 = options.radiusPixels * options.radiusPixels;
  struct Candidate {
    vtkActor* actor;
    long long index;
    double pixel2, depth;
    Eigen::Vector3d world;
  };
  std::vector<Candidate> candidates;
  for (vtkActor* actor : targets) {
    if (!actor || !actor->GetVisibility() || !actor->GetMapper()) continue;
    auto* data = vtkPointSet::SafeDownCast(actor->GetMapper()->GetInputAsDataSet());
    if (!data || !data->GetPoints() || data->GetNumberOfPoints() == 0) continue;
    const Eigen::Matrix4d model = actorMatrix(actor);
    const Eigen::Matrix4d toClip = s.worldToClip * model;
    const Eigen::Matrix4f toClipF = toClip.cast<float>();
    auto* floats = vtkFloatArray::SafeDownCast(data->GetPoints()->GetData());
    const long long n = data->GetNumberOfPoints();
    // Scale from NDC to pixels folded into the test: |ndc - cursorNdc| in pixels.
    const float hx = static_cast<float>(0.5 * s.width), hy = static_cast<float>(0.5 * s.height);
    const float cx = static_cast<float>(displayX - s.originX - hx),
                cy = static_cast<float>(displayY - s.originY - hy);
    const float rr = static_cast<float>(r2);
    for (long long i = 0; i < n; ++i) {
      Eigen::Vector4f p;
      if (floats) {
        const float* f = floats->GetPointer(3 * i);
        p = Eigen::Vector4f(f[0], f[1], f[2], 1.0f);
      } else {
        double d[3];
        data->GetPoint(i, d);
        p = Eigen::Vector4f(static_cast<float>(d[0]), static_cast<float>(d[1]),
                            static_cast<float>(d[2]), 1.0f);
      }
      const Eigen::Vector4f c = toClipF * p;
      if (c.w() <= 0) continue;  // behind the camera
      const float inv = 1.0f / c.w();
      const float dx = c.x() * inv * hx - cx, dy = c.y() * inv * hy - cy;
      const float d2 = dx * dx + dy * dy;
      if (d2 > rr || std::abs(c.z() * inv) > 1.0f) continue;  // outside the radius or clipped
      const Eigen::Vector3d world = (model * p.cast<double>()).head<3>();
      candidates.push_back({actor, i, d2, (world - s.eye).dot(s.forward), world});
    }
  }
  PointPick pick;
  if (candidates.empty()) return pick;
  double front = std::numeric_limits<double>::infinity();
  for (const auto& c : candidates) front = std::min(front, c.depth);
  const double tolerance =
      std::max(options.depthToleranceMetres, options.depthToleranceFraction * std::abs(front));
  const Candidate* best = nullptr;
  for (const auto& c : candidates)
    if (c.depth <= front + tolerance && (!best || c.pixel2 < best->pixel2)) best = &c;
  pick.hit = true;
  pick.point = best->world;
  pick.index = best->index;
  pick.actor = best->actor;
  pick.pixelDistance = std::sqrt(best->pixel2);
  return pick;
}

}  // namespace s4d::ui
