#include "core/synth/renderer.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace s4d::synth {
namespace {
constexpr double kNear = 0.05;
const Eigen::Vector3d kSun = Eigen::Vector3d(0.45, 0.25, 0.86).normalized();

void distort(const CameraIntrinsics& k, double x, double y, double& xd, double& yd) {
  const double r2 = x * x + y * y;
  const double radial = 1 + k.dist[0] * r2 + k.dist[1] * r2 * r2 + k.dist[4] * r2 * r2 * r2;
  xd = x * radial + 2 * k.dist[2] * x * y + k.dist[3] * (r2 + 2 * x * x);
  yd = y * radial + k.dist[2] * (r2 + 2 * y * y) + 2 * k.dist[3] * x * y;
}
}  // namespace

Eigen::Vector2d undistortNormalized(const CameraIntrinsics& k, const Eigen::Vector2d& d) {
  double x = d.x(), y = d.y();
  for (int i = 0; i < 30; ++i) {
    const double r2 = x * x + y * y;
    const double radial = 1 + k.dist[0] * r2 + k.dist[1] * r2 * r2 + k.dist[4] * r2 * r2 * r2;
    const double dx = 2 * k.dist[2] * x * y + k.dist[3] * (r2 + 2 * x * x);
    const double dy = k.dist[2] * (r2 + 2 * y * y) + 2 * k.dist[3] * x * y;
    x = (d.x() - dx) / radial;
    y = (d.y() - dy) / radial;
  }
  return {x, y};
}

DistortionMap::DistortionMap(const CameraIntrinsics& k, double maxCanvasScale) : k_(k) {
  const int w = k.width, h = k.height;
  mapX_.resize(static_cast<std::size_t>(w) * h);
  mapY_.resize(mapX_.size());
  std::vector<Eigen::Vector2d> und(mapX_.size());
  double minX = 1e9, maxX = -1e9, minY = 1e9, maxY = -1e9;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector2d n((u - k.cx) / k.fx, (v - k.cy) / k.fy);
      Eigen::Vector2d p = undistortNormalized(k, n);
      double xd, yd;  // keep only where the inversion converged (inside the lens' range)
      distort(k, p.x(), p.y(), xd, yd);
      if (std::hypot(xd - n.x(), yd - n.y()) > 1e-6) p = n;
      const Eigen::Vector2d px(k.fx * p.x() + k.cx, k.fy * p.y() + k.cy);
      und[static_cast<std::size_t>(v) * w + u] = px;
      minX = std::min(minX, px.x());
      maxX = std::max(maxX, px.x());
      minY = std::min(minY, px.y());
      maxY = std::max(maxY, px.y());
    }
  minX = std::max(minX, -0.5 * (maxCanvasScale - 1) * w) - 2;
  minY = std::max(minY, -0.5 * (maxCanvasScale - 1) * h) - 2;
  maxX = std::min(maxX, w + 0.5 * (maxCanvasScale - 1) * w) + 2;
  maxY = std::min(maxY, h + 0.5 * (maxCanvasScale - 1) * h) + 2;
  const int ox = static_cast<int>(std::floor(minX)), oy = static_cast<int>(std::floor(minY));
  cw_ = static_cast<int>(std::ceil(maxX)) - ox;
  ch_ = static_cast<int>(std::ceil(maxY)) - oy;
  ccx_ = k.cx - ox;
  ccy_ = k.cy - oy;
  for (std::size_t i = 0; i < und.size(); ++i) {
    mapX_[i] = static_cast<float>(und[i].x() - ox);
    mapY_[i] = static_cast<float>(und[i].y() - oy);
  }
}

Renderer::Renderer(std::shared_ptr<const DistortionMap> map) : map_(std::move(map)) {
  const std::size_t n = static_cast<std::size_t>(map_->canvasWidth()) * map_->canvasHeight();
  color_.resize(3 * n);
  invDepth_.resize(n);
}

void Renderer::begin(const Eigen::Isometry3d& worldToCamera) {
  worldToCamera_ = worldToCamera;
  const int cw = map_->canvasWidth(), ch = map_->canvasHeight();
  // Sky: a vertical gradient, so empty pixels are not flat black.
  for (int y = 0; y < ch; ++y) {
    const double f = static_cast<double>(y) / ch;
    const std::uint8_t r = static_cast<std::uint8_t>(150 + 60 * f),
                       g = static_cast<std::uint8_t>(185 + 40 * f), b = 235;
    std::uint8_t* row = color_.data() + 3 * static_cast<std::size_t>(y) * cw;
    for (int x = 0; x < cw; ++x) {
      row[3 * x] = r;
      row[3 * x + 1] = g;
      row[3 * x + 2] = b;
    }
  }
  std::fill(invDepth_.begin(), invDepth_.end(), 0.0f);
}

void Renderer::draw(const FaceColoredMesh& mesh) {
  camVerts_.resize(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    camVerts_[i] = worldToCamera_ * mesh.vertices[i].cast<double>();
  const Eigen::Matrix3d R = worldToCamera_.linear();
  const Eigen::Vector3d sunCam = R * kSun;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    const Eigen::Vector3d tri[3] = {camVerts_[face[0]], camVerts_[face[1]], camVerts_[face[2]]};
    if (tri[0].z() < kNear && tri[1].z() < kNear && tri[2].z() < kNear) continue;
    const Eigen::Vector3d n = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
    const double len = n.norm();
    if (len < 1e-14) continue;
    const double lambert = std::abs(n.dot(sunCam)) / len;
    const double light = 0.38 + 0.62 * lambert;
    const std::uint32_t c = f < mesh.faceColors.size() ? mesh.faceColors[f] : 0x808080;
    auto ch = [&](int s) {
      return static_cast<std::uint32_t>(std::min(255.0, ((c >> s) & 0xff) * light)) << s;
    };
    drawTriangle(tri, ch(16) | ch(8) | ch(0));
  }
}

void Renderer::drawTriangle(const Eigen::Vector3d* tri, std::uint32_t shaded) {
  // Clip against the near plane (Sutherland-Hodgman): up to 4 vertices.
  Eigen::Vector3d poly[4];
  int count = 0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& a = tri[i];
    const Eigen::Vector3d& b = tri[(i + 1) % 3];
    const bool ina = a.z() >= kNear, inb = b.z() >= kNear;
    if (ina) poly[count++] = a;
    if (ina != inb) poly[count++] = a + (b - a) * ((kNear - a.z()) / (b.z() - a.z()));
  }
  if (count < 3) return;
  const CameraIntrinsics& k = map_->intrinsics();
  const double cx = map_->canvasCx(), cy = map_->canvasCy();
  const int cw = map_->canvasWidth(), chh = map_->canvasHeight();
  double sx[4], sy[4], iz[4];
  for (int i = 0; i < count; ++i) {
    iz[i] = 1.0 / poly[i].z();
    sx[i] = k.fx * poly[i].x() * iz[i] + cx;
    sy[i] = k.fy * poly[i].y() * iz[i] + cy;
  }
  const std::uint8_t r = (shaded >> 16) & 0xff, g = (shaded >> 8) & 0xff, b = shaded & 0xff;
  for (int t = 1; t + 1 < count; ++t) {
    const int i0 = 0, i1 = t, i2 = t + 1;
    const double area =
        (sx[i1] - sx[i0]) * (sy[i2] - sy[i0]) - (sx[i2] - sx[i0]) * (sy[i1] - sy[i0]);
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({sx[i0], sx[i1], sx[i2]}))));
    const int x1 =
        std::min(cw - 1, static_cast<int>(std::ceil(std::max({sx[i0], sx[i1], sx[i2]}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({sy[i0], sy[i1], sy[i2]}))));
    const int y1 =
        std::min(chh - 1, static_cast<int>(std::ceil(std::max({sy[i0], sy[i1], sy[i2]}))));
    if (x0 > x1 || y0 > y1) continue;
    const double inv = 1.0 / area;
    for (int y = y0; y <= y1; ++y) {
      const double py = y;  // pixel centres at integer coordinates (OpenCV)
      // Edge functions are linear in x: evaluate at x0 and step.
      const double px0 = x0;
      double w0 = ((sx[i2] - sx[i1]) * (py - sy[i1]) - (sy[i2] - sy[i1]) * (px0 - sx[i1])) * inv;
      double w1 = ((sx[i0] - sx[i2]) * (py - sy[i2]) - (sy[i0] - sy[i2]) * (px0 - sx[i2])) * inv;
      const double d0 = -(sy[i2] - sy[i1]) * inv, d1 = -(sy[i0] - sy[i2]) * inv;
      float* depthRow = invDepth_.data() + static_cast<std::size_t>(y) * cw;
      std::uint8_t* colorRow = color_.data() + 3 * static_cast<std::size_t>(y) * cw;
      for (int x = x0; x <= x1; ++x, w0 += d0, w1 += d1) {
        const double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const float z = static_cast<float>(w0 * iz[i0] + w1 * iz[i1] + w2 * iz[i2]);
        if (z <= depthRow[x]) continue;
        depthRow[x] = z;
        colorRow[3 * x] = r;
        colorRow[3 * x + 1] = g;
        colorRow[3 * x + 2] = b;
      }
    }
  }
}

void Renderer::finish(ImageRgb8& out) {
  const CameraIntrinsics& k = map_->intrinsics();
  if (out.width != k.width || out.height != k.height) out = ImageRgb8(k.width, k.height);
  const cv::Mat canvas(map_->canvasHeight(), map_->canvasWidth(), CV_8UC3, color_.data());
  const cv::Mat mx(k.height, k.width, CV_32FC1, const_cast<float*>(map_->mapX().data()));
  const cv::Mat my(k.height, k.width, CV_32FC1, const_cast<float*>(map_->mapY().data()));
  cv::Mat dst(k.height, k.width, CV_8UC3, out.pixels.data());
  cv::remap(canvas, dst, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
}

}  // namespace s4d::synth
