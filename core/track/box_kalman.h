#pragma once
// Constant-velocity Kalman filter on a box as (cx, cy, s = area, r = aspect w/h) with the
// velocities of cx, cy and s (the aspect is taken as constant, as SORT does). Noise scales
// with the box size, so one set of options fits small and large people.

#include <Eigen/Core>

#include "core/model/detection.h"

namespace s4d::track {

struct BoxKalmanOptions {
  // Standard deviations as fractions of the box height (positions) or of the area (s).
  double measurementPositionStd = 0.05;   // detector jitter of the centre, x height
  double measurementAreaStd = 0.10;       // x area
  double measurementAspectStd = 0.05;     // absolute, on w/h
  double processPositionStd = 0.02;       // x height, per frame
  double processVelocityStd = 0.01;       // x height, per frame^2
  double processAreaStd = 0.02;           // x area, per frame
  double processAreaVelocityStd = 0.005;  // x area, per frame^2
  double processAspectStd = 0.01;         // absolute, per frame
  double initialVelocityStd = 0.2;        // x height per frame: unknown motion at birth
  void check() const;  // throws InvalidArgument for non-positive or non-finite values
};

class BoxKalman {
 public:
  using State = Eigen::Matrix<double, 7, 1>;
  using Covariance = Eigen::Matrix<double, 7, 7>;

  BoxKalman(const Box2d& first, const BoxKalmanOptions& options);

  void predict();               // one frame ahead
  void update(const Box2d& z);  // fuse a measured box
  Box2d box() const;            // the current state as corners
  // Velocity of the centre in pixels per frame.
  double velocityX() const { return x_(4); }
  double velocityY() const { return x_(5); }
  const State& state() const { return x_; }

 private:
  double height() const;
  BoxKalmanOptions options_;
  State x_;
  Covariance p_;
};

// (cx, cy, s, r) of a box and back.
Eigen::Vector4d boxToMeasurement(const Box2d& b);
Box2d measurementToBox(double cx, double cy, double s, double r);

}  // namespace s4d::track
