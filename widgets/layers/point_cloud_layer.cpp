#include "widgets/layers/point_cloud_layer.h"

#include <algorithm>
#include <cmath>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkTypeInt64Array.h>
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
      actor_(vtkSmartPointer<vtkActor>::New()),
      xyz_(vtkSmartPointer<vtkFloatArray>::New()),
      offsets_(vtkSmartPointer<vtkTypeInt64Array>::New()),
      connectivity_(vtkSmartPointer<vtkTypeInt64Array>::New()),
      colours_(vtkSmartPointer<vtkUnsignedCharArray>::New()),
      stridedConnectivity_(vtkSmartPointer<vtkTypeInt64Array>::New()) {
  xyz_->SetNumberOfComponents(3);
  vtkNew<vtkPoints> points;
  points->SetData(xyz_);
  data_->SetPoints(points);
  vtkNew<vtkCellArray> verts;
  data_->SetVerts(verts);
  colours_->SetName("colours");
  colours_->SetNumberOfComponents(3);
  data_->GetPointData()->SetScalars(colours_);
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
  const auto n = static_cast<vtkIdType>(count_);
  if (xyzBuffer_.size() < 3 * count_ + 3) xyzBuffer_.resize(3 * count_ + 3);
  std::copy_n(reinterpret_cast<const float*>(cloud.xyz.data()), 3 * count_, xyzBuffer_.data());
  xyz_->SetArray(xyzBuffer_.data(), 3 * n, 1);  // 1: VTK must not free the buffer
  data_->GetPoints()->Modified();
  updateCells();
  intensity_.assign(cloud.intensity.begin(), cloud.intensity.end());
  ring_.assign(cloud.ring.begin(), cloud.ring.end());
  recolour();
}

void PointCloudLayer::setDrawLimit(std::size_t maxPoints) {
  if (maxPoints == drawLimit_) return;
  drawLimit_ = maxPoints;
  updateCells();
  data_->Modified();
}

void PointCloudLayer::updateCells() {
  // One vertex cell per drawn point. Drawing all: offsets 0..n and connectivity 0..n-1 are
  // the same identity range, so both view one buffer that is filled once and only grows.
  const std::size_t stride =
      drawLimit_ > 0 && count_ > drawLimit_ ? (count_ + drawLimit_ - 1) / drawLimit_ : 1;
  drawn_ = (count_ + stride - 1) / stride;
  if (iota_.size() < drawn_ + 1) {
    const std::size_t old = iota_.size();
    iota_.resize(drawn_ + 1 + drawn_ / 8);  // headroom: frames vary by a few points
    for (std::size_t i = old; i < iota_.size(); ++i) iota_[i] = static_cast<vtkTypeInt64>(i);
  }
  const auto m = static_cast<vtkIdType>(drawn_);
  offsets_->SetArray(iota_.data(), m + 1, 1);  // 1: VTK must not free the buffer
  if (stride == 1) {
    connectivity_->SetArray(iota_.data(), m, 1);
    data_->GetVerts()->SetData(offsets_, connectivity_);
    return;
  }
  stridedIds_.resize(drawn_);
  for (std::size_t i = 0; i < drawn_; ++i) stridedIds_[i] = static_cast<vtkTypeInt64>(i * stride);
  stridedConnectivity_->SetArray(stridedIds_.data(), m, 1);
  data_->GetVerts()->SetData(offsets_, stridedConnectivity_);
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
  if (colourBuffer_.size() < 3 * count_ + 3) colourBuffer_.resize(3 * count_ + 3);
  unsigned char* out = colourBuffer_.data();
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
    const float* p = xyzBuffer_.data();
    // Robust range (2nd to 98th percentile) so a few stray returns do not flatten the ramp;
    // taken on an even sample of at most 8k heights (the same range, a fraction of the cost).
    const std::size_t stride = std::max<std::size_t>(1, count_ / 8192);
    zSample_.clear();
    for (std::size_t i = 0; i < count_; i += stride) zSample_.push_back(p[3 * i + 2]);
    float lo = 0, hi = 1;
    if (!zSample_.empty()) {
      const std::size_t m = zSample_.size();
      const std::size_t a = m / 50, b = m - 1 - m / 50;
      std::nth_element(zSample_.begin(), zSample_.begin() + a, zSample_.end());
      lo = zSample_[a];
      std::nth_element(zSample_.begin() + a, zSample_.begin() + b, zSample_.end());
      hi = zSample_[b];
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
  colours_->SetArray(out, 3 * static_cast<vtkIdType>(count_), 1);
  data_->Modified();
}

}  // namespace s4d::ui
