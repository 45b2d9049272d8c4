#include "core/track/box_kalman.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "core/base/error.h"

namespace s4d::track {

void BoxKalmanOptions::check() const {
  const double values[] = {measurementPositionStd, measurementAreaStd, measurementAspectStd,
                           processPositionStd,     processVelocityStd, processAreaStd,
                           processAreaVelocityStd, processAspectStd,   initialVelocityStd};
  for (double v : values) {
    if (!(v > 0) || !std::isfinite(v)) {
      throw InvalidArgument("BoxKalmanOptions: every standard deviation must be positive, got " +
                            std::to_string(v));
    }
  }
}

Eigen::Vector4d boxToMeasurement(const Box2d& b) {
  const double w = std::max(b.width(), 1e-6), h = std::max(b.height(), 1e-6);
  return {0.5 * (b.x1 + b.x2), 0.5 * (b.y1 + b.y2), w * h, w / h};
}

Box2d measurementToBox(double cx, double cy, double s, double r) {
  s = std::max(s, 1e-12);
  r = std::max(r, 1e-6);
  const double w = std::sqrt(s * r), h = s / w;
  return {cx - 0.5 * w, cy - 0.5 * h, cx + 0.5 * w, cy + 0.5 * h};
}

BoxKalman::BoxKalman(const Box2d& first, const BoxKalmanOptions& options) : options_(options) {
  const Eigen::Vector4d z = boxToMeasurement(first);
  x_.setZero();
  x_.head<4>() = z;
  const double h = height(), s = z(2);
  const double pos = options_.measurementPositionStd * h;
  const double vel = options_.initialVelocityStd * h;
  const double area = options_.measurementAreaStd * s;
  const double areaVel = options_.initialVelocityStd * s;
  p_.setZero();
  p_.diagonal() << pos * pos, pos * pos, area * area,
      options_.measurementAspectStd * options_.measurementAspectStd, vel * vel, vel * vel,
      areaVel * areaVel;
}

double BoxKalman::height() const {
  const double s = std::max(x_(2), 1e-12), r = std::max(x_(3), 1e-6);
  return std::sqrt(s / r);
}

void BoxKalman::predict() {
  // A shrinking box must not reach a negative area.
  if (x_(2) + x_(6) <= 0) x_(6) = 0;
  // F = [I3 0 I3; 0 1 0; 0 0 I3] on (cx, cy, s, r, vx, vy, vs): written out, no dense product.
  x_(0) += x_(4);
  x_(1) += x_(5);
  x_(2) += x_(6);
  // P = F P F^T: add velocity rows/cols onto the position ones.
  for (int k = 0; k < 3; ++k) p_.row(k) += p_.row(k + 4);
  for (int k = 0; k < 3; ++k) p_.col(k) += p_.col(k + 4);
  const double h = height(), s = std::max(x_(2), 1e-12);
  const double q[7] = {options_.processPositionStd * h,    options_.processPositionStd * h,
                       options_.processAreaStd * s,        options_.processAspectStd,
                       options_.processVelocityStd * h,    options_.processVelocityStd * h,
                       options_.processAreaVelocityStd * s};
  for (int k = 0; k < 7; ++k) p_(k, k) += q[k] * q[k];
}

void BoxKalman::update(const Box2d& box) {
  const Eigen::Vector4d z = boxToMeasurement(box);
  const double h = height(), s = std::max(x_(2), 1e-12);
  const double pos = options_.measurementPositionStd * h;
  const double area = options_.measurementAreaStd * s;
  Eigen::Vector4d rDiag(pos * pos, pos * pos, area * area,
                        options_.measurementAspectStd * options_.measurementAspectStd);
  // H selects the first four state entries.
  const Eigen::Vector4d innovation = z - x_.head<4>();
  Eigen::Matrix4d sMat = p_.topLeftCorner<4, 4>();
  sMat.diagonal() += rDiag;
  const Eigen::Matrix<double, 7, 4> pht = p_.leftCols<4>();
  const Eigen::Matrix<double, 7, 4> gain = sMat.ldlt().solve(pht.transpose()).transpose();
  x_ += gain * innovation;
  p_ -= gain * pht.transpose();
  p_ = 0.5 * (p_ + p_.transpose()).eval();
}

Box2d BoxKalman::box() const {
  return measurementToBox(x_(0), x_(1), x_(2), x_(3));
}

}  // namespace s4d::track
