#include "core/fit/camera_refinement.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "core/base/error.h"
#include "core/fit/ceres_log.h"

namespace s4d::fit {
namespace {

// The correction x = [angle-axis, translation] acting in camera coordinates:
// X_cam = R(x) * (start * X_world) + t(x).
template <typename T>
void correct(const T* x, const Eigen::Vector3d& pc, T* out) {
  const T p[3] = {T(pc.x()), T(pc.y()), T(pc.z())};
  ceres::AngleAxisRotatePoint(x, p, out);
  for (int i = 0; i < 3; ++i) out[i] += x[3 + i];
}

// Pinhole with OpenCV distortion (projectCameraPoint for jets); false behind the camera.
template <typename T>
bool project(const CameraIntrinsics& k, const T* pc, T* uv) {
  if (pc[2] <= T(1e-6)) return false;
  const T x = pc[0] / pc[2], y = pc[1] / pc[2];
  const T r2 = x * x + y * y;
  const T radial = T(1) + k.dist[0] * r2 + k.dist[1] * r2 * r2 + k.dist[4] * r2 * r2 * r2;
  const T xd = x * radial + T(2 * k.dist[2]) * x * y + k.dist[3] * (r2 + T(2) * x * x);
  const T yd = y * radial + k.dist[2] * (r2 + T(2) * y * y) + T(2 * k.dist[3]) * x * y;
  uv[0] = k.fx * xd + k.cx;
  uv[1] = k.fy * yd + k.cy;
  return true;
}

struct KeypointResidual {
  const CameraIntrinsics& k;
  Eigen::Vector3d pointInStart;  // the joint in the start camera's coordinates
  Eigen::Vector2d observed;
  double scale;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    T pc[3], uv[2];
    correct(x, pointInStart, pc);
    if (!project(k, pc, uv)) {
      r[0] = r[1] = T(0);
      return true;
    }
    r[0] = (uv[0] - observed.x()) / scale;
    r[1] = (uv[1] - observed.y()) / scale;
    return true;
  }
};

template <typename T>
T clampT(const T& v, double lo, double hi) {
  return v < T(lo) ? T(lo) : (v > T(hi) ? T(hi) : v);
}

// 1 - IoU of the observed box and the bounds of the projected body (clipped to the image,
// as a detector's box is).
struct BoxResidual {
  const CameraIntrinsics& k;
  std::vector<Eigen::Vector3d> pointsInStart;
  Box2d observed;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    T x1(1e18), y1(1e18), x2(-1e18), y2(-1e18);
    for (const auto& p : pointsInStart) {
      T pc[3], uv[2];
      correct(x, p, pc);
      if (!project(k, pc, uv)) continue;
      x1 = std::min(x1, uv[0]);
      y1 = std::min(y1, uv[1]);
      x2 = std::max(x2, uv[0]);
      y2 = std::max(y2, uv[1]);
    }
    const double w = k.width - 1.0, h = k.height - 1.0;
    x1 = clampT(x1, 0, w), x2 = clampT(x2, 0, w), y1 = clampT(y1, 0, h), y2 = clampT(y2, 0, h);
    const T iw = std::min(x2, T(observed.x2)) - std::max(x1, T(observed.x1));
    const T ih = std::min(y2, T(observed.y2)) - std::max(y1, T(observed.y1));
    const T inter = (iw > T(0) && ih > T(0)) ? iw * ih : T(0);
    const T area = (x2 > x1 && y2 > y1) ? (x2 - x1) * (y2 - y1) : T(0);
    const T uni = area + T(observed.area()) - inter;
    r[0] = uni > T(0) ? T(1) - inter / uni : T(1);
    return true;
  }
};

struct CorrectionPrior {
  double rotationSigma, translationSigma;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    for (int i = 0; i < 3; ++i) r[i] = x[i] / rotationSigma;
    for (int i = 0; i < 3; ++i) r[3 + i] = x[3 + i] / translationSigma;
    return true;
  }
};

double iouLoss(const Box2d& a, const std::optional<Box2d>& b) {
  if (!b) return 1.0;
  const double iw = std::min(a.x2, b->x2) - std::max(a.x1, b->x1);
  const double ih = std::min(a.y2, b->y2) - std::max(a.y1, b->y1);
  const double inter = iw > 0 && ih > 0 ? iw * ih : 0;
  const double uni = a.area() + b->area() - inter;
  return uni > 0 ? 1 - inter / uni : 1.0;
}

struct Measures {
  double keypointRms = 0, boxLoss = 0;
};

Measures measure(const CameraIntrinsics& k, const CameraFrameObservation& f,
                 const Eigen::Isometry3d& pose, const std::vector<int>& used) {
  Measures m;
  double sum = 0;
  int n = 0;
  for (const int c : used) {
    const auto uv = projectWorldPoint(k, pose, f.joints[smplJointOfCoco(c)]);
    if (!uv) continue;
    sum += (*uv - Eigen::Vector2d((*f.keypoints)[c].x, (*f.keypoints)[c].y)).squaredNorm();
    ++n;
  }
  m.keypointRms = n ? std::sqrt(sum / n) : 0.0;
  if (f.box) {
    auto b = projectedBounds(k, pose, f.boxVertices);
    if (b) {
      b->x1 = std::clamp(b->x1, 0.0, k.width - 1.0), b->x2 = std::clamp(b->x2, 0.0, k.width - 1.0);
      b->y1 = std::clamp(b->y1, 0.0, k.height - 1.0);
      b->y2 = std::clamp(b->y2, 0.0, k.height - 1.0);
      m.boxLoss = iouLoss(*f.box, b);
    } else {
      m.boxLoss = 1.0;
    }
  }
  return m;
}

// The robust keypoint cost at the problem's current parameters.
double keypointCost(ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& blocks) {
  if (blocks.empty()) return 0;
  ceres::Problem::EvaluateOptions eo;
  eo.residual_blocks = blocks;
  eo.num_threads = 1;
  double cost = 0;
  problem.Evaluate(eo, &cost, nullptr, nullptr, nullptr);
  return cost;
}

}  // namespace

int smplJointOfCoco(int cocoIndex) {
  static constexpr int kMap[17] = {-1, -1, -1, -1, -1, 16, 17, 18, 19, 20, 21, 1, 2, 4, 5, 7, 8};
  return cocoIndex >= 0 && cocoIndex < 17 ? kMap[cocoIndex] : -1;
}

void CameraRefinementOptions::check() const {
  const auto require = [](bool ok, const char* what) {
    if (!ok) throw InvalidArgument(std::string("camera refinement: ") + what);
  };
  require(std::isfinite(wKeypoints) && wKeypoints >= 0, "wKeypoints must be >= 0");
  require(std::isfinite(wBox) && wBox >= 0, "wBox must be >= 0");
  require(std::isfinite(pixelScale) && pixelScale > 0, "pixelScale must be > 0");
  require(std::isfinite(keypointRobust) && keypointRobust > 0, "keypointRobust must be > 0");
  require(std::isfinite(minConfidence), "minConfidence must be finite");
  require(minKeypoints >= 0, "minKeypoints must be >= 0");
  require(std::isfinite(rotationSigma) && rotationSigma > 0, "rotationSigma must be > 0");
  require(std::isfinite(translationSigma) && translationSigma > 0, "translationSigma must be > 0");
  require(iterations >= 1, "iterations must be >= 1");
  require(std::isfinite(significance) && significance >= 0, "significance must be >= 0");
  require(std::isfinite(minBoxGain) && minBoxGain >= 0, "minBoxGain must be >= 0");
  require(std::isfinite(maxRotation) && maxRotation > 0, "maxRotation must be > 0");
  require(std::isfinite(maxTranslation) && maxTranslation > 0, "maxTranslation must be > 0");
}

std::optional<Box2d> projectedBounds(const CameraIntrinsics& camera,
                                     const Eigen::Isometry3d& worldToCamera,
                                     const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return std::nullopt;
  Box2d b{1e18, 1e18, -1e18, -1e18};
  for (const auto& p : points) {
    const auto uv = projectWorldPoint(camera, worldToCamera, p);
    if (!uv) return std::nullopt;
    b.x1 = std::min(b.x1, uv->x()), b.y1 = std::min(b.y1, uv->y());
    b.x2 = std::max(b.x2, uv->x()), b.y2 = std::max(b.y2, uv->y());
  }
  return b;
}

std::vector<CameraFrameRefinement> refineCameraPerFrame(
    const CameraIntrinsics& camera, const std::vector<CameraFrameObservation>& frames,
    const CameraRefinementOptions& options, JobContext& job) {
  options.check();
  if (!camera.valid()) throw InvalidArgument("camera refinement: invalid intrinsics");
  std::vector<CameraFrameRefinement> out(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (i % 16 == 0) {
      job.throwIfCancelled();
      job.reportProgress(double(i) / frames.size(), "refining the camera");
    }
    const CameraFrameObservation& f = frames[i];
    CameraFrameRefinement& r = out[i];
    r.worldToCamera = f.worldToCamera;
    std::vector<int> used;
    if (f.keypoints)
      for (int c = 0; c < 17; ++c) {
        const Keypoint2d& kp = (*f.keypoints)[c];
        if (smplJointOfCoco(c) < 0 || kp.confidence < options.minConfidence) continue;
        if (!std::isfinite(kp.x) || !std::isfinite(kp.y)) continue;
        if (!f.joints[smplJointOfCoco(c)].allFinite()) continue;
        if ((f.worldToCamera * f.joints[smplJointOfCoco(c)]).z() <= 1e-3) continue;
        used.push_back(c);
      }
    const bool boxUsable = f.box && f.box->area() > 0 && options.wBox > 0 &&
                           projectedBounds(camera, f.worldToCamera, f.boxVertices).has_value();
    const bool keypointsUsable = static_cast<int>(used.size()) >= std::max(1, options.minKeypoints);
    if (!keypointsUsable) used.clear();
    const Measures before = measure(camera, f, f.worldToCamera, used);
    r.keypointRmsBefore = r.keypointRmsAfter = before.keypointRms;
    r.boxLossBefore = r.boxLossAfter = before.boxLoss;
    if (!keypointsUsable && !boxUsable) continue;

    double x[6] = {0, 0, 0, 0, 0, 0};
    ceres::Problem problem;
    std::vector<ceres::ResidualBlockId> keypointBlocks;
    if (keypointsUsable && options.wKeypoints > 0) {
      // MSE: each of the n keypoints weighs 1 / n.
      const double w = options.wKeypoints / used.size();
      for (const int c : used) {
        auto* cost = new ceres::AutoDiffCostFunction<KeypointResidual, 2, 6>(new KeypointResidual{
            camera, f.worldToCamera * f.joints[smplJointOfCoco(c)],
            Eigen::Vector2d((*f.keypoints)[c].x, (*f.keypoints)[c].y), options.pixelScale});
        auto* loss = new ceres::ScaledLoss(new ceres::CauchyLoss(options.keypointRobust), w,
                                           ceres::TAKE_OWNERSHIP);
        keypointBlocks.push_back(problem.AddResidualBlock(cost, loss, x));
      }
    }
    if (boxUsable) {
      BoxResidual* box = new BoxResidual{camera, {}, *f.box};
      box->pointsInStart.reserve(f.boxVertices.size());
      for (const auto& v : f.boxVertices) box->pointsInStart.push_back(f.worldToCamera * v);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<BoxResidual, 1, 6>(box),
                               new ceres::ScaledLoss(nullptr, options.wBox, ceres::TAKE_OWNERSHIP),
                               x);
    }
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<CorrectionPrior, 6, 6>(
            new CorrectionPrior{options.rotationSigma, options.translationSigma}),
        nullptr, x);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = options.iterations;
    so.logging_type = ceres::SILENT;
    so.num_threads = 1;
    const double keypointCostBefore = keypointCost(problem, keypointBlocks);
    ceres::Solver::Summary summary;
    routeCeresLogToStudioLog();
    ceres::Solve(so, &problem, &summary);
    bool finite = summary.IsSolutionUsable();
    for (const double v : x) finite = finite && std::isfinite(v);
    if (!finite) continue;  // keep the calibration
    Eigen::Isometry3d d = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d aa(x[0], x[1], x[2]);
    if (aa.norm() > 0)
      d.linear() = Eigen::AngleAxisd(aa.norm(), aa.normalized()).toRotationMatrix();
    d.translation() = Eigen::Vector3d(x[3], x[4], x[5]);
    r.worldToCamera = d * f.worldToCamera;
    r.refined = true;
    r.keypointsUsed = static_cast<int>(used.size());
    r.boxUsed = boxUsable;
    const Measures after = measure(camera, f, r.worldToCamera, used);
    if (options.gate) {
      const bool plausible =
          aa.norm() <= options.maxRotation && d.translation().norm() <= options.maxTranslation;
      bool significant = false;
      if (!keypointBlocks.empty()) {
        const double dof = 2.0 * keypointBlocks.size() - 6.0;
        const double left = keypointCost(problem, keypointBlocks);
        const double drop = keypointCostBefore - left;
        significant = drop > 0 &&
                      (dof <= 0 || drop / 6.0 > options.significance * std::max(left, 1e-12) / dof);
      } else {
        significant = before.boxLoss - after.boxLoss >= options.minBoxGain;
      }
      if (!plausible || !significant) {
        r.worldToCamera = f.worldToCamera;
        r.refined = false;
        r.gated = true;
        continue;  // the "after" measures stay the calibration's
      }
    }
    r.keypointRmsAfter = after.keypointRms;
    r.boxLossAfter = after.boxLoss;
  }
  job.reportProgress(1.0, "camera refined");
  return out;
}

}  // namespace s4d::fit
