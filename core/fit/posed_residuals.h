#pragma once
// The cost functors of the joint fit that see the body pose (private to core/fit .cpp files:
// Ceres). Each frame has a root block x (6: rotation correction, translation) and, when the
// pose is optimised, a pose block q (PoseLayout::size() values). The functors take the
// blocks of their frames in order: x0 [q0] x1 [q1] ... They group all residuals of a frame
// (or frame pair / triple) so the posed kinematic chain is computed once per evaluation.

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "core/fit/fit_residuals.h"
#include "core/fit/pose_chain.h"

namespace s4d::fit::residuals {

struct PosedContext {
  const std::array<int, 24>* parents = nullptr;
  const PoseLayout* layout = nullptr;
  Eigen::Vector3d j0 = Eigen::Vector3d::Zero();
  bool posed = false;  // the blocks include pose blocks

  template <typename T>
  const T* root(T const* const* p, int frame) const {
    return p[posed ? 2 * frame : frame];
  }
  template <typename T>
  void chain(T const* const* p, int frame, const FrameGeometry& fg, PosedChain<T>& c) const {
    computePosedChain(fg, *parents, *layout, posed ? p[2 * frame + 1] : (const T*)nullptr, c);
  }
  // World position of offset a (skinned by joint) in a frame.
  template <typename T>
  void world(const T* x, const PosedChain<T>& c, const FrameGeometry& fg, int joint,
             const Eigen::Vector3d& a, T* out) const {
    T posedA[3];
    posePoint(c, fg, joint, a, posedA);
    ceres::AngleAxisRotatePoint(x, posedA, out);
    for (int k = 0; k < 3; ++k) out[k] += T(j0[k]) + x[3 + k];
  }
};

// Scales a residual vector so its squared norm is the Cauchy cost s^2 log(1 + |r|^2 / s^2):
// r *= sqrt(log1p(u) / u) with u = |r|^2 / s^2. The factor tends to 1 as u -> 0 and is taken
// as 1 below u = 1e-12 (an error of u / 2). Written as s sqrt(log(1 + u)) / |r| it was 0 for
// u under the double epsilon (log(1 + u) rounds to 0) with an infinite derivative: a point a
// nanometre from its plane made Ceres stop on a non-finite Jacobian.
template <typename T>
void cauchy(T* r, int n, double s) {
  T r2(0);
  for (int k = 0; k < n; ++k) r2 += r[k] * r[k];
  const T u = r2 / T(s * s);
  if (!(u > T(1e-12))) return;  // quadratic there
  using std::log1p;
  using std::sqrt;
  const T f = sqrt(log1p(u) / u);
  for (int k = 0; k < n; ++k) r[k] *= f;
}

// Chamfer residuals of one frame: human point to the plane of its nearest sample (1 value)
// or sample to its nearest point (3 values), each Cauchy-robust and weighted.
struct FrameData {
  struct Pair {
    Eigen::Vector3d a, n, y;
    int joint = 0;
    double sqrtWeight = 1;
    bool toPlane = true;
  };
  PosedContext ctx;
  const FrameGeometry* fg = nullptr;
  std::vector<Pair> pairs;
  double scale = 0.05;

  int residualCount() const {
    int m = 0;
    for (const auto& p : pairs) m += p.toPlane ? 1 : 3;
    return m;
  }
  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    PosedChain<T> c;
    ctx.chain(p, 0, *fg, c);
    const T* x = ctx.root(p, 0);
    for (const Pair& q : pairs) {
      T w[3];
      ctx.world(x, c, *fg, q.joint, q.a, w);
      if (q.toPlane) {
        T nj[3], nw[3];
        poseDirection(c, q.joint, q.n, nj);
        ceres::AngleAxisRotatePoint(x, nj, nw);
        r[0] = nw[0] * (w[0] - T(q.y[0])) + nw[1] * (w[1] - T(q.y[1])) + nw[2] * (w[2] - T(q.y[2]));
        cauchy(r, 1, scale);
        r[0] *= T(q.sqrtWeight);
        r += 1;
      } else {
        for (int k = 0; k < 3; ++k) r[k] = w[k] - T(q.y[k]);
        cauchy(r, 3, scale);
        for (int k = 0; k < 3; ++k) r[k] *= T(q.sqrtWeight);
        r += 3;
      }
    }
    return true;
  }
};

// Stable foot vertices of one frame onto their scene planes (point q, unit normal n); a
// hinge touch only pushes a vertex that is below its plane up to it (0 above).
struct FrameContact {
  struct Touch {
    Eigen::Vector3d a, q, n;
    int joint = 0;
    bool hinge = false;
    double weight = 1.0;  // square root of the touch's weight relative to the term's
  };
  PosedContext ctx;
  const FrameGeometry* fg = nullptr;
  std::vector<Touch> touches;
  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    PosedChain<T> c;
    ctx.chain(p, 0, *fg, c);
    const T* x = ctx.root(p, 0);
    for (std::size_t k = 0; k < touches.size(); ++k) {
      const Touch& t = touches[k];
      T w[3];
      ctx.world(x, c, *fg, t.joint, t.a, w);
      const T d = T(t.n[0]) * (w[0] - T(t.q[0])) + T(t.n[1]) * (w[1] - T(t.q[1])) +
                  T(t.n[2]) * (w[2] - T(t.q[2]));
      r[k] = T(t.weight) * ((t.hinge && d > T(0)) ? T(0) : d);
    }
    return true;
  }
};

// Stable foot vertices keep their world position from one frame to the next.
struct PairSlide {
  struct Vertex {
    Eigen::Vector3d a0, a1;
    int joint0 = 0, joint1 = 0;
  };
  PosedContext ctx;
  const FrameGeometry *fg0 = nullptr, *fg1 = nullptr;
  std::vector<Vertex> vertices;
  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    PosedChain<T> c0, c1;
    ctx.chain(p, 0, *fg0, c0);
    ctx.chain(p, 1, *fg1, c1);
    const T *x0 = ctx.root(p, 0), *x1 = ctx.root(p, 1);
    for (const Vertex& v : vertices) {
      T w0[3], w1[3];
      ctx.world(x0, c0, *fg0, v.joint0, v.a0, w0);
      ctx.world(x1, c1, *fg1, v.joint1, v.a1, w1);
      for (int k = 0; k < 3; ++k) r[k] = w1[k] - w0[k];
      r += 3;
    }
    return true;
  }
};

// Second differences of the pose corrections (radians; weighted by kBone^2 so they count
// like the displacement of a joint that far from its parent).
struct PoseAccel {
  static constexpr double kBone = 0.4;  // metres
  int size = 0;
  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    for (int k = 0; k < size; ++k) r[k] = p[0][k] - T(2) * p[1][k] + p[2][k];
    return true;
  }
};

// L_pri of the body pose: the pose block near `target` (zero = the IMU pose).
struct PoseNear {
  std::vector<double> target;
  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    for (std::size_t k = 0; k < target.size(); ++k) r[k] = p[0][k] - T(target[k]);
    return true;
  }
};

}  // namespace s4d::fit::residuals
