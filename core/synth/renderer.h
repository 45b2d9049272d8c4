#pragma once
// A small CPU renderer for the synthetic video: flat-shaded triangles with a z-buffer drawn
// through a pinhole camera onto an enlarged canvas, then resampled through OpenCV's
// distortion model (k1 k2 p1 p2 k3), so the image obeys exactly the projection of FORMATS.md.
// One Renderer per thread (it owns its buffers); the distortion map is shared and immutable.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "core/model/camera.h"
#include "core/model/image.h"
#include "core/synth/scene.h"

namespace s4d::synth {

// Where each output (distorted) pixel looks on the pinhole canvas; built once per camera.
class DistortionMap {
 public:
  // maxCanvasScale bounds the canvas (a multiple of the output size per axis).
  explicit DistortionMap(const CameraIntrinsics& k, double maxCanvasScale = 1.6);
  const CameraIntrinsics& intrinsics() const { return k_; }
  int canvasWidth() const { return cw_; }
  int canvasHeight() const { return ch_; }
  double canvasCx() const { return ccx_; }
  double canvasCy() const { return ccy_; }
  const std::vector<float>& mapX() const { return mapX_; }
  const std::vector<float>& mapY() const { return mapY_; }

 private:
  CameraIntrinsics k_;
  int cw_ = 0, ch_ = 0;
  double ccx_ = 0, ccy_ = 0;
  std::vector<float> mapX_, mapY_;  // per output pixel, canvas coordinates
};

// Undistorts a normalized image point (inverse of OpenCV's model by fixed-point iteration).
Eigen::Vector2d undistortNormalized(const CameraIntrinsics& k, const Eigen::Vector2d& distorted);

class Renderer {
 public:
  explicit Renderer(std::shared_ptr<const DistortionMap> map);

  void begin(const Eigen::Isometry3d& worldToCamera);
  // Draws one mesh; light is the world direction towards the sun.
  void draw(const FaceColoredMesh& mesh);
  // Resamples the canvas into `out` (resized to the camera's size).
  void finish(ImageRgb8& out);

 private:
  void drawTriangle(const Eigen::Vector3d* cam, std::uint32_t shaded);
  std::shared_ptr<const DistortionMap> map_;
  Eigen::Isometry3d worldToCamera_ = Eigen::Isometry3d::Identity();
  std::vector<std::uint8_t> color_;  // canvas RGB
  std::vector<float> invDepth_;      // canvas 1/z, 0 = empty
  std::vector<Eigen::Vector3d> camVerts_;
};

}  // namespace s4d::synth
