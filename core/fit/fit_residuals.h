#pragma once
// Ceres cost functors of the joint fit (private to core/fit .cpp files: includes Ceres).
// Every frame has one 6-parameter block x = (root rotation correction as axis-angle,
// translation in the SMPL convention); a point with pelvis offset a sits at R(x) a + J0 + t.

#include <ceres/rotation.h>

#include <cmath>

#include <Eigen/Core>

namespace s4d::fit::residuals {

template <typename T>
void place(const T* x, const Eigen::Vector3d& a, const Eigen::Vector3d& j0, T* out) {
  const T av[3] = {T(a.x()), T(a.y()), T(a.z())};
  ceres::AngleAxisRotatePoint(x, av, out);
  for (int k = 0; k < 3; ++k) out[k] += T(j0[k]) + x[3 + k];
}

template <typename T>
void rotate(const T* x, const Eigen::Vector3d& a, T* out) {
  const T av[3] = {T(a.x()), T(a.y()), T(a.z())};
  ceres::AngleAxisRotatePoint(x, av, out);
}

// Human point y to the plane of its nearest mesh sample (offset a, normal n in IMU pose).
struct PointToPlane {
  Eigen::Vector3d a, n, y, j0;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    T p[3], nn[3];
    place(x, a, j0, p);
    rotate(x, n, nn);
    r[0] = nn[0] * (p[0] - T(y[0])) + nn[1] * (p[1] - T(y[1])) + nn[2] * (p[2] - T(y[2]));
    return true;
  }
};

// Mesh sample (offset a) to its nearest human point y.
struct PointToPoint {
  Eigen::Vector3d a, y, j0;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    T p[3];
    place(x, a, j0, p);
    for (int k = 0; k < 3; ++k) r[k] = p[k] - T(y[k]);
    return true;
  }
};

// Foot vertex (offset a) onto a scene plane (point q, unit normal n).
struct OnPlane {
  Eigen::Vector3d a, q, n, j0;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    T p[3];
    place(x, a, j0, p);
    r[0] = T(n[0]) * (p[0] - T(q[0])) + T(n[1]) * (p[1] - T(q[1])) + T(n[2]) * (p[2] - T(q[2]));
    return true;
  }
};

// The same foot vertex in two consecutive frames keeps its world position.
struct NoSlide {
  Eigen::Vector3d a0, a1, j0;
  template <typename T>
  bool operator()(const T* x0, const T* x1, T* r) const {
    T p0[3], p1[3];
    place(x0, a0, j0, p0);
    place(x1, a1, j0, p1);
    for (int k = 0; k < 3; ++k) r[k] = p1[k] - p0[k];
    return true;
  }
};

// Second difference of the translation.
struct TransAccel {
  template <typename T>
  bool operator()(const T* x0, const T* x1, const T* x2, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = x0[3 + k] - T(2) * x1[3 + k] + x2[3 + k];
    return true;
  }
};

// Frame-to-frame translation close to the IMU's (its drift is slow).
struct VelocityPrior {
  Eigen::Vector3d imuStep;
  template <typename T>
  bool operator()(const T* x0, const T* x1, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = x1[3 + k] - x0[3 + k] - T(imuStep[k]);
    return true;
  }
};

// Second differences of the 23 pelvis-relative joints (offsets a of three frames).
struct JointsAccel {
  const Eigen::Vector3d *a0, *a1, *a2;  // 24 offsets each (joint 0 = pelvis skipped)
  template <typename T>
  bool operator()(const T* x0, const T* x1, const T* x2, T* r) const {
    for (int j = 1; j < 24; ++j) {
      T p0[3], p1[3], p2[3];
      rotate(x0, a0[j], p0);
      rotate(x1, a1[j], p1);
      rotate(x2, a2[j], p2);
      for (int k = 0; k < 3; ++k) r[3 * (j - 1) + k] = p0[k] - T(2) * p1[k] + p2[k];
    }
    return true;
  }
};

// Orientation change between frames: || R1 - R0 ||_F / sqrt(2) (about the angle).
struct OrientChange {
  Eigen::Matrix3d r0, r1;  // IMU orientations
  template <typename T>
  bool operator()(const T* x0, const T* x1, T* r) const {
    const T s = T(1.0 / std::sqrt(2.0));
    for (int c = 0; c < 3; ++c) {
      T p0[3], p1[3];
      rotate(x0, Eigen::Vector3d(r0.col(c)), p0);
      rotate(x1, Eigen::Vector3d(r1.col(c)), p1);
      for (int k = 0; k < 3; ++k) r[3 * c + k] = s * (p1[k] - p0[k]);
    }
    return true;
  }
};

// Rotation correction close to zero (the IMU orientation).
struct OrientPrior {
  template <typename T>
  bool operator()(const T* x, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = x[k];
    return true;
  }
};

// Parameters close to given ones (the previous segment on the overlap).
struct Anchor {
  double target[6];
  template <typename T>
  bool operator()(const T* x, T* r) const {
    for (int k = 0; k < 6; ++k) r[k] = x[k] - T(target[k]);
    return true;
  }
};

}  // namespace s4d::fit::residuals
