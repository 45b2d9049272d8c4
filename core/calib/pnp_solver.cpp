#include "core/calib/pnp_solver.h"

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

namespace s4d::calib {
namespace {

// Singular values of the centred points, largest first.
template <int D>
Eigen::Matrix<double, D, 1> spread(const std::vector<Eigen::Matrix<double, D, 1>>& pts) {
  Eigen::Matrix<double, D, 1> mean = Eigen::Matrix<double, D, 1>::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix<double, D, D> cov = Eigen::Matrix<double, D, D>::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  // Eigenvalues come smallest first; clamp round-off below zero.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, D, D>> eig(cov);
  return eig.eigenvalues().reverse().cwiseMax(0.0).cwiseSqrt();
}

void checkPairs(const std::vector<Correspondence>& pairs, const PnpOptions& o) {
  if (pairs.size() < static_cast<std::size_t>(o.minPairs))
    throw DegenerateInput("PnP needs at least " + std::to_string(o.minPairs) +
                          " 2D-3D pairs, got " + std::to_string(pairs.size()));
  std::vector<Eigen::Vector3d> world;
  std::vector<Eigen::Vector2d> pixels;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (!pairs[i].pixel.allFinite() || !pairs[i].world.allFinite())
      throw DegenerateInput("PnP pair " + std::to_string(i + 1) + " holds NaN or infinity");
    world.push_back(pairs[i].world);
    pixels.push_back(pairs[i].pixel);
  }
  const Eigen::Vector3d s3 = spread<3>(world);
  if (!(s3(0) > 1e-9) || s3(1) < o.collinearityTolerance * s3(0))
    throw DegenerateInput(
        "PnP: the world points are (nearly) collinear or all the same; pick "
        "points spread over the scene");
  const Eigen::Vector2d s2 = spread<2>(pixels);
  if (!(s2(0) > 1e-9) || s2(1) < o.collinearityTolerance * s2(0))
    throw DegenerateInput(
        "PnP: the pixels are (nearly) collinear or all the same; pick "
        "points spread over the image");
}

cv::Mat cameraMatrix(const CameraIntrinsics& k) {
  return (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
}

Eigen::Isometry3d toIsometry(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d rot;
  cv::cv2eigen(r, rot);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rot;
  t.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return t;
}

}  // namespace

void PnpOptions::check() const {
  if (minPairs < 6) throw InvalidArgument("PnP: minPairs must be at least 6");
  if (!(ransacThresholdPx > 0)) throw InvalidArgument("PnP: ransacThresholdPx must be > 0");
  if (!(outlierThresholdPx > 0)) throw InvalidArgument("PnP: outlierThresholdPx must be > 0");
  if (ransacIterations < 1) throw InvalidArgument("PnP: ransacIterations must be >= 1");
  if (!(ransacConfidence > 0 && ransacConfidence < 1))
    throw InvalidArgument("PnP: ransacConfidence must be in (0, 1)");
}

PnpResult solveLidarToCamera(const std::vector<Correspondence>& pairs,
                             const CameraIntrinsics& camera, const Eigen::Isometry3d& lidarToWorld,
                             const PnpOptions& options) {
  options.check();
  if (!camera.valid() || !std::isfinite(camera.cx) || !std::isfinite(camera.cy))
    throw InvalidArgument("PnP: the camera intrinsics are not set (fx, fy, size)");
  if (!lidarToWorld.matrix().allFinite())
    throw InvalidArgument("PnP: the frame's LiDAR pose holds NaN");
  checkPairs(pairs, options);

  std::vector<cv::Point3d> objectPts;
  std::vector<cv::Point2d> imagePts;
  for (const auto& p : pairs) {
    objectPts.emplace_back(p.world.x(), p.world.y(), p.world.z());
    imagePts.emplace_back(p.pixel.x(), p.pixel.y());
  }
  const cv::Mat k = cameraMatrix(camera);
  const cv::Mat dist(1, 5, CV_64F, const_cast<double*>(camera.dist.data()));
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  bool ok = false;
  if (options.useRansac) {
    ok = cv::solvePnPRansac(objectPts, imagePts, k, dist, rvec, tvec, false,
                            options.ransacIterations, static_cast<float>(options.ransacThresholdPx),
                            options.ransacConfidence, inliers, cv::SOLVEPNP_EPNP);
  } else {
    ok = cv::solvePnP(objectPts, imagePts, k, dist, rvec, tvec, false, cv::SOLVEPNP_EPNP);
    for (int i = 0; i < static_cast<int>(pairs.size()); ++i) inliers.push_back(i);
  }
  if (!ok || inliers.size() < 4)
    throw DegenerateInput("PnP: no pose explains the pairs (" + std::to_string(inliers.size()) +
                          " consistent of " + std::to_string(pairs.size()) + "); check the picks");
  if (inliers.size() < static_cast<std::size_t>(options.minPairs))
    throw DegenerateInput("PnP: only " + std::to_string(inliers.size()) + " of " +
                          std::to_string(pairs.size()) + " pairs agree within " +
                          std::to_string(options.ransacThresholdPx) + " px; need " +
                          std::to_string(options.minPairs));

  // Levenberg-Marquardt on the consistent pairs, with the distortion model; once more on
  // the final inliers when the refined pose moves a pair across the outlier threshold.
  PnpResult result;
  for (int round = 0; round < 2; ++round) {
    std::vector<cv::Point3d> inObj;
    std::vector<cv::Point2d> inImg;
    for (const int i : inliers) {
      inObj.push_back(objectPts[static_cast<std::size_t>(i)]);
      inImg.push_back(imagePts[static_cast<std::size_t>(i)]);
    }
    cv::solvePnPRefineLM(
        inObj, inImg, k, dist, rvec, tvec,
        cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-12));
    result = PnpResult{};
    result.worldToCamera = toIsometry(rvec, tvec);
    if (!result.worldToCamera.matrix().allFinite())
      throw DegenerateInput("PnP: the refinement diverged; check the picks");
    result.lidarToCamera = result.worldToCamera * lidarToWorld;
    double sum = 0;
    std::vector<int> kept;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const Correspondence& p = pairs[i];
      PnpResidual r;
      const auto proj = projectWorldPoint(camera, result.worldToCamera, p.world);
      if (proj) {
        r.projected = *proj;
        r.errorPx = (*proj - p.pixel).norm();
      } else {
        r.errorPx = std::numeric_limits<double>::infinity();
      }
      r.outlier = !(r.errorPx <= options.outlierThresholdPx);
      if (!r.outlier) {
        ++result.inlierCount;
        sum += r.errorPx * r.errorPx;
        kept.push_back(static_cast<int>(i));
      }
      result.residuals.push_back(r);
    }
    result.inlierRmsPx = result.inlierCount > 0 ? std::sqrt(sum / result.inlierCount) : 0;
    if (kept == inliers || static_cast<int>(kept.size()) < options.minPairs) break;
    inliers = std::move(kept);
  }
  if (result.inlierCount < options.minPairs)
    throw DegenerateInput("PnP: after refinement only " + std::to_string(result.inlierCount) +
                          " pairs lie within " + std::to_string(options.outlierThresholdPx) +
                          " px; need " + std::to_string(options.minPairs));
  return result;
}

double rotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::AngleAxisd d(a.linear().transpose() * b.linear());
  return std::abs(d.angle()) * 180.0 / M_PI;
}

double translationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

}  // namespace s4d::calib
