#pragma once
// Body-pose corrections on top of the IMU pose (private to core/fit .cpp files: Ceres).
// An optimised joint j gets a local correction d_j (axis-angle): its local rotation becomes
// R_j exp(d_j). In the pelvis-offset frame of the IMU pose (frame_geometry.h) that turns
// joint j and everything below it by D_j = D_parent exp([Q_j d_j]) about the moved joint,
// where Q_j is the joint's IMU global rotation; a point skinned by joint j moves to
//   a' = p'_j + D_j (a - p_j),   p'_j = p'_parent + D_parent (p_j - p_parent).
// The root correction is applied after that (residuals::place).

#include <ceres/rotation.h>

#include <array>
#include <vector>

#include <Eigen/Core>

#include "core/fit/frame_geometry.h"

namespace s4d::fit {

// Which joints a pose block holds, in block order (3 values per joint).
struct PoseLayout {
  std::vector<int> joints;
  std::array<int, 24> slot;  // joint -> index in `joints`, -1 when not optimised
  explicit PoseLayout(std::vector<int> optimised) : joints(std::move(optimised)) {
    slot.fill(-1);
    for (std::size_t k = 0; k < joints.size(); ++k) slot[joints[k]] = static_cast<int>(k);
  }
  int size() const { return 3 * static_cast<int>(joints.size()); }
};

template <typename T>
struct PosedChain {
  std::array<std::array<T, 9>, 24> d;  // D_j, column-major (ceres rotation layout)
  std::array<std::array<T, 3>, 24> p;  // p'_j
  std::array<bool, 24> moved{};        // D_j != I (an optimised ancestor or itself)
};

// q = the frame's pose block (layout.size() values), or nullptr for the IMU pose.
template <typename T>
void computePosedChain(const FrameGeometry& fg, const std::array<int, 24>& parents,
                       const PoseLayout& layout, const T* q, PosedChain<T>& c) {
  for (int j = 0; j < 24; ++j) {
    const int par = parents[j];
    const bool own = q && layout.slot[j] >= 0;
    c.moved[j] = own || (par >= 0 && c.moved[par]);
    if (!c.moved[j]) {
      for (int k = 0; k < 3; ++k) c.p[j][k] = T(fg.jointOffsets[j][k]);
      continue;
    }
    // Position: carried by the parent's motion (the root joint never moves here).
    if (par >= 0 && c.moved[par]) {
      const Eigen::Vector3d bone = fg.jointOffsets[j] - fg.jointOffsets[par];
      for (int r = 0; r < 3; ++r)
        c.p[j][r] = c.p[par][r] + c.d[par][r] * T(bone[0]) + c.d[par][3 + r] * T(bone[1]) +
                    c.d[par][6 + r] * T(bone[2]);
    } else {
      for (int k = 0; k < 3; ++k) c.p[j][k] = T(fg.jointOffsets[j][k]);
    }
    if (!own) {
      c.d[j] = c.d[par];
      continue;
    }
    const T* dj = q + 3 * layout.slot[j];
    const Eigen::Matrix3d& qj = fg.jointRotations[j];
    T w[3];
    for (int r = 0; r < 3; ++r)
      w[r] = T(qj(r, 0)) * dj[0] + T(qj(r, 1)) * dj[1] + T(qj(r, 2)) * dj[2];
    std::array<T, 9> e;
    ceres::AngleAxisToRotationMatrix(w, e.data());
    if (par >= 0 && c.moved[par]) {
      for (int col = 0; col < 3; ++col)
        for (int r = 0; r < 3; ++r)
          c.d[j][3 * col + r] = c.d[par][r] * e[3 * col] + c.d[par][3 + r] * e[3 * col + 1] +
                                c.d[par][6 + r] * e[3 * col + 2];
    } else {
      c.d[j] = e;
    }
  }
}

// Offset a (skinned by `joint`) under the pose correction.
template <typename T>
void posePoint(const PosedChain<T>& c, const FrameGeometry& fg, int joint, const Eigen::Vector3d& a,
               T* out) {
  if (!c.moved[joint]) {
    for (int k = 0; k < 3; ++k) out[k] = T(a[k]);
    return;
  }
  const Eigen::Vector3d l = a - fg.jointOffsets[joint];
  const auto& d = c.d[joint];
  for (int r = 0; r < 3; ++r)
    out[r] = c.p[joint][r] + d[r] * T(l[0]) + d[3 + r] * T(l[1]) + d[6 + r] * T(l[2]);
}

// Direction n turned with `joint`.
template <typename T>
void poseDirection(const PosedChain<T>& c, int joint, const Eigen::Vector3d& n, T* out) {
  if (!c.moved[joint]) {
    for (int k = 0; k < 3; ++k) out[k] = T(n[k]);
    return;
  }
  const auto& d = c.d[joint];
  for (int r = 0; r < 3; ++r) out[r] = d[r] * T(n[0]) + d[3 + r] * T(n[1]) + d[6 + r] * T(n[2]);
}

}  // namespace s4d::fit
