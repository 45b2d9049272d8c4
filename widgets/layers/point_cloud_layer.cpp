#include "widgets/layers/point_cloud_layer.h"

#include <algorithm>
#include <cmath>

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
#include <vtkUnsignedCharArray.h>

namespace s4d::ui {
namespace {

// A perceptually ordered ramp (dark blue -> cyan -> yellow -> red) for height/intensity.
void ramp(double t, unsigned char out[3]) {
  t = std::clamp(t, 0.0, 1.0);
  static const double stops[5][3] = {
      {0.15, 0.2, 0.6}, {0.1, 0.6, 0.9}, {0.3, 0.85, 0.45}, {0.98, 0.85, 0.2}, {0.9, 0.25, 0.15}};
  const double x = t * 4.0;
  const int i = std::min(3, static_cast<int>(x));
  const double f = x - i;
  for (int c = 0; c < 3; ++c)
    out[c] = static_cast<unsigned char>(255.0 * (stops[i][c] * (1 - f) + stops[i + 1][c] * f));
}

}  // namespace

PointCloudLayer::PointCloudLayer(vtkRenderer* renderer, QString name)
    : renderer_(renderer),
      name_(std::move(name)),
      data_(vtkSmartPointer<vtkPolyData>::New()),
      mapper_(vtkSmartPointer<vtkPolyDataMapper>::New()),
      actor_(vtkSmartPointer<vtkActor>::New()) {
  mapper_->SetInputData(data_);
  mapper_->SetScalarModeToUsePointData();
  actor_->SetMapper(mapper_);
  actor_->GetProperty()->SetPointSize(2.0f);
  actor_->GetProperty()->SetLighting(false);
  actor_->PickableOn();
  renderer_->AddActor(actor_);
}

PointCloudLayer::~PointCloudLayer() { renderer_->RemoveActor(actor_); }

void PointCloudLayer::setCloud(const PointCloud& cloud, int tag) {
  tag_ = tag;
  count_ = cloud.size();
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(static_cast<vtkIdType>(count_));
  std::copy_n(reinterpret_cast<const float*>(cloud.xyz.data()), 3 * count_, xyz->GetPointer(0));
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  // One vertex cell per point, built from offsets/connectivity arrays without per-cell calls.
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(static_cast<vtkIdType>(count_ + 1));
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(count_));
  for (vtkIdType i = 0; i <= static_cast<vtkIdType>(count_); ++i) offsets->SetValue(i, i);
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(count_); ++i) connectivity->SetValue(i, i);
  vtkNew<vtkCellArray> verts;
  verts->SetData(offsets, connectivity);
  data_->SetPoints(points);
  data_->SetVerts(verts);
  intensity_ = cloud.intensity;
  ring_ = cloud.ring;
  recolour();
}

void PointCloudLayer::clear() {
  setCloud(PointCloud{}, -1);
}

void PointCloudLayer::setColourBy(ColourBy mode) {
  mode_ = mode;
  recolour();
}

void PointCloudLayer::setSolidColour(const QColor& colour) {
  solid_ = colour;
  recolour();
}

void PointCloudLayer::setPointSize(float pixels) { actor_->GetProperty()->SetPointSize(pixels); }
void PointCloudLayer::setVisible(bool visible) { actor_->SetVisibility(visible); }
vtkActor* PointCloudLayer::actor() const { return actor_; }
bool PointCloudLayer::visible() const { return actor_->GetVisibility() != 0; }

void PointCloudLayer::recolour() {
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetName("colours");
  colours->SetNumberOfComponents(3);
  colours->SetNumberOfTuples(static_cast<vtkIdType>(count_));
  unsigned char* out = colours->GetPointer(0);
  ColourBy mode = mode_;
  if (mode == ColourBy::Intensity && intensity_.size() != count_) mode = ColourBy::Height;
  if (mode == ColourBy::Ring && ring_.size() != count_) mode = ColourBy::Height;
  if (mode == ColourBy::Solid) {
    for (std::size_t i = 0; i < count_; ++i) {
      out[3 * i] = solid_.red();
      out[3 * i + 1] = solid_.green();
      out[3 * i + 2] = solid_.blue();
    }
  } else if (mode == ColourBy::Height) {
    const float* p = count_ ? static_cast<vtkFloatArray*>(data_->GetPoints()->GetData())->GetPointer(0) : nullptr;
    // Robust range (2nd to 98th percentile) so a few stray returns do not flatten the ramp.
    std::vector<float> z(count_);
    for (std::size_t i = 0; i < count_; ++i) z[i] = p[3 * i + 2];
    float lo = 0, hi = 1;
    if (count_ > 0) {
      const std::size_t a = count_ / 50, b = count_ - 1 - count_ / 50;
      std::nth_element(z.begin(), z.begin() + a, z.end());
      lo = z[a];
      std::nth_element(z.begin(), z.begin() + b, z.end());
      hi = z[b];
    }
    const float span = hi > lo ? hi - lo : 1.0f;
    for (std::size_t i = 0; i < count_; ++i) ramp((p[3 * i + 2] - lo) / span, out + 3 * i);
  } else if (mode == ColourBy::Intensity) {
    float hi = 0;
    for (float v : intensity_) hi = std::max(hi, v);
    const float scale = hi > 0 ? 1.0f / hi : 1.0f;
    for (std::size_t i = 0; i < count_; ++i) ramp(std::sqrt(intensity_[i] * scale), out + 3 * i);
  } else {
    for (std::size_t i = 0; i < count_; ++i) ramp((ring_[i] % 32) / 31.0, out + 3 * i);
  }
  data_->GetPointData()->SetScalars(colours);
  data_->Modified();
}

}  // namespace s4d::ui
