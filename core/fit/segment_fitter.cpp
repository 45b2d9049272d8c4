#include "core/fit/segment_fitter.h"

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/body/lbs.h"
#include "core/fit/ceres_log.h"
#include "core/fit/fit_residuals.h"
#include "core/fit/floor_lift.h"
#include "core/fit/frame_geometry.h"
#include "core/fit/points_init.h"
#include "core/fit/pose_chain.h"
#include "core/fit/posed_residuals.h"

namespace s4d::fit {
namespace {

using Params = std::array<double, 6>;
namespace rs = residuals;
// Derivative passes of the grouped functors: a root block (6) plus a legs-and-spine pose
// block (27) fit in three passes.
constexpr int kStride = 12;
template <typename F>
using Dynamic = ceres::DynamicAutoDiffCostFunction<F, kStride>;

enum Term {
  kData,
  kContact,
  kSlide,
  kPrior,
  kPriorVel,
  kTrans,
  kOrient,
  kJoints,
  kBound,
  kPosePrior,
  kTerms
};

std::vector<int> optimisedJoints(int mode) {
  if (mode == 1) return {1, 2, 3, 4, 5, 6, 7, 8, 9};  // hips, spine1, knees, spine2, ankles, spine3
  std::vector<int> all;
  if (mode == 2)
    for (int j = 1; j < 24; ++j) all.push_back(j);
  return all;
}

class CancelCallback : public ceres::IterationCallback {
 public:
  CancelCallback(JobContext& job, double begin, double end, int iterations)
      : job_(job), begin_(begin), end_(end), iterations_(iterations) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (job_.isCancelled()) return ceres::SOLVER_ABORT;
    job_.reportProgress(begin_ + (end_ - begin_) * std::min(1.0, double(s.iteration) / iterations_),
                        "fitting");
    return ceres::SOLVER_CONTINUE;
  }

 private:
  JobContext& job_;
  double begin_, end_;
  int iterations_;
};

// The current variables of the segment: per frame a root block and, when posed, a pose block.
struct Variables {
  std::vector<Params> x;
  std::vector<std::vector<double>> q;  // empty when the pose stays the IMU's
  bool posed() const { return !q.empty(); }
};

// Posed world positions of a frame's samples / joints with plain doubles.
struct FramePlacer {
  const BodyGeometry& g;
  const PoseLayout& layout;
  const FrameGeometry& fg;
  const Params& x;
  PosedChain<double> chain;
  FramePlacer(const BodyGeometry& g_, const PoseLayout& l, const FrameGeometry& f, const Params& x_,
              const std::vector<double>* q)
      : g(g_), layout(l), fg(f), x(x_) {
    computePosedChain(fg, g.parents, layout, q ? q->data() : nullptr, chain);
  }
  Eigen::Vector3d point(int joint, const Eigen::Vector3d& a) const {
    double p[3], w[3];
    posePoint(chain, fg, joint, a, p);
    ceres::AngleAxisRotatePoint(x.data(), p, w);
    return Eigen::Vector3d(w[0], w[1], w[2]) + g.restPelvis + Eigen::Vector3d(x[3], x[4], x[5]);
  }
  Eigen::Vector3d direction(int joint, const Eigen::Vector3d& n) const {
    double p[3], w[3];
    poseDirection(chain, joint, n, p);
    ceres::AngleAxisRotatePoint(x.data(), p, w);
    return Eigen::Vector3d(w[0], w[1], w[2]);
  }
};

std::pair<std::size_t, double> nearest(const Eigen::Vector3d& p,
                                       const std::vector<Eigen::Vector3d>& set) {
  std::size_t best = 0;
  double bestD2 = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < set.size(); ++k) {
    const double d2 = (set[k] - p).squaredNorm();
    if (d2 < bestD2) bestD2 = d2, best = k;
  }
  return {best, bestD2};
}

// The optimisation problem of one outer round: correspondences fixed at the current values.
class RoundProblem {
 public:
  RoundProblem(const FitInput& in, const BodyGeometry& g, const PoseLayout& layout, int first,
               const FitOptions& o, Variables& v, const BoundaryAnchor* anchor)
      : in_(in), g_(g), layout_(layout), first_(first), o_(o), v_(v) {
    ctx_.parents = &g_.parents;
    ctx_.layout = &layout_;
    ctx_.j0 = g_.restPelvis;
    ctx_.posed = v_.posed();
    ceres::Problem::Options po;
    po.enable_fast_removal = false;
    problem_ = std::make_unique<ceres::Problem>(po);
    for (auto& p : v_.x) problem_->AddParameterBlock(p.data(), 6);
    for (auto& q : v_.q) problem_->AddParameterBlock(q.data(), layout_.size());
    const int n = static_cast<int>(v_.x.size());
    for (int i = 0; i < n; ++i) {
      addData(i);
      addContact(i);
      add(kPrior, o_.wPrior,
          new ceres::AutoDiffCostFunction<rs::OrientPrior, 3, 6>(new rs::OrientPrior),
          {v_.x[i].data()});
      if (v_.posed())
        addPoseNear(kPosePrior, o_.wPosePrior, i, std::vector<double>(layout_.size(), 0.0));
    }
    for (int i = 0; i + 1 < n; ++i) {
      addSlide(i);
      const Eigen::Vector3d step =
          in_.frames[first_ + i + 1].imuTrans - in_.frames[first_ + i].imuTrans;
      // Robust: a one-frame glitch of the IMU translation (seen on stairs) is not followed.
      add(kPriorVel, o_.wPriorVelocity,
          new ceres::AutoDiffCostFunction<rs::VelocityPrior, 3, 6, 6>(new rs::VelocityPrior{step}),
          {v_.x[i].data(), v_.x[i + 1].data()}, o_.priorVelocityScale);
      add(kOrient, o_.wOrient,
          new ceres::AutoDiffCostFunction<rs::OrientChange, 9, 6, 6>(
              new rs::OrientChange{g_.frames[i].imuRotation, g_.frames[i + 1].imuRotation}),
          {v_.x[i].data(), v_.x[i + 1].data()});
    }
    for (int i = 1; i + 1 < n; ++i) {
      add(kTrans, o_.wTrans,
          new ceres::AutoDiffCostFunction<rs::TransAccel, 3, 6, 6, 6>(new rs::TransAccel),
          {v_.x[i - 1].data(), v_.x[i].data(), v_.x[i + 1].data()});
      // L_jts in two parts: the IMU joints turned by the root, and the pose corrections'
      // second differences times a typical bone length (the posed chain of three frames
      // in this term cost more than the rest of the fit together; measured).
      add(kJoints, o_.wJoints,
          new ceres::AutoDiffCostFunction<rs::JointsAccel, 69, 6, 6, 6>(new rs::JointsAccel{
              g_.frames[i - 1].jointOffsets.data(), g_.frames[i].jointOffsets.data(),
              g_.frames[i + 1].jointOffsets.data()}),
          {v_.x[i - 1].data(), v_.x[i].data(), v_.x[i + 1].data()});
      if (v_.posed()) {
        auto* cost = new Dynamic<rs::PoseAccel>(new rs::PoseAccel{layout_.size()});
        for (int k = 0; k < 3; ++k) cost->AddParameterBlock(layout_.size());
        cost->SetNumResiduals(layout_.size());
        add(kJoints, o_.wJoints * rs::PoseAccel::kBone * rs::PoseAccel::kBone, cost,
            {v_.q[i - 1].data(), v_.q[i].data(), v_.q[i + 1].data()});
      }
    }
    if (anchor) addAnchor(*anchor);
  }

  ceres::Problem& problem() { return *problem_; }

  LossTerms evaluate() {
    LossTerms t;
    double* out[kTerms] = {&t.meshToPoints,  &t.contact,     &t.footSlide,    &t.prior,
                           &t.priorVelocity, &t.smoothTrans, &t.smoothOrient, &t.smoothJoints,
                           &t.boundary,      &t.posePrior};
    for (int k = 0; k < kTerms; ++k) {
      if (ids_[k].empty()) continue;
      ceres::Problem::EvaluateOptions eo;
      eo.residual_blocks = ids_[k];
      eo.num_threads = 1;
      problem_->Evaluate(eo, out[k], nullptr, nullptr, nullptr);
    }
    return t;
  }

 private:
  // robustScale > 0: a Cauchy loss of that scale under the weight.
  void add(Term term, double weight, ceres::CostFunction* cost, std::vector<double*> blocks,
           double robustScale = 0) {
    if (weight <= 0) {
      delete cost;
      return;
    }
    ceres::LossFunction* robust = robustScale > 0 ? new ceres::CauchyLoss(robustScale) : nullptr;
    auto* loss = new ceres::ScaledLoss(robust, weight, ceres::TAKE_OWNERSHIP);
    ids_[term].push_back(problem_->AddResidualBlock(cost, loss, blocks));
  }

  // A grouped functor over the root (and pose) blocks of `frames`.
  template <typename F>
  void addGrouped(Term term, double weight, F* functor, int residuals,
                  std::initializer_list<int> frames) {
    if (weight <= 0 || residuals == 0) {
      delete functor;
      return;
    }
    auto* cost = new Dynamic<F>(functor);
    std::vector<double*> blocks;
    for (const int f : frames) {
      cost->AddParameterBlock(6);
      blocks.push_back(v_.x[f].data());
      if (v_.posed()) {
        cost->AddParameterBlock(layout_.size());
        blocks.push_back(v_.q[f].data());
      }
    }
    cost->SetNumResiduals(residuals);
    add(term, weight, cost, blocks);
  }

  void addPoseNear(Term term, double weight, int i, std::vector<double> target) {
    if (weight <= 0) return;
    const int m = static_cast<int>(target.size());
    auto* cost = new Dynamic<rs::PoseNear>(new rs::PoseNear{std::move(target)});
    cost->AddParameterBlock(layout_.size());
    cost->SetNumResiduals(m);
    add(term, weight, cost, {v_.q[i].data()});
  }

  const std::vector<double>* pose(int i) const { return v_.posed() ? &v_.q[i] : nullptr; }

  void addData(int i) {
    const FitFrame& f = in_.frames[first_ + i];
    const FrameGeometry& fg = g_.frames[i];
    if (static_cast<int>(f.humanPoints.size()) < o_.minHumanPoints || fg.sampleOffsets.empty())
      return;
    const FramePlacer place(g_, layout_, fg, v_.x[i], pose(i));
    std::vector<Eigen::Vector3d> samples(fg.sampleOffsets.size());
    for (std::size_t k = 0; k < samples.size(); ++k)
      samples[k] = place.point(fg.sampleJoints[k], fg.sampleOffsets[k]);
    const double maxD2 = o_.maxCorrespondence * o_.maxCorrespondence;
    auto* functor = new rs::FrameData;
    functor->ctx = ctx_;
    functor->fg = &fg;
    functor->scale = o_.robustScale;
    for (const auto& y : f.humanPoints) {
      const auto [k, d2] = nearest(y, samples);
      if (d2 > maxD2) continue;
      functor->pairs.push_back(
          {fg.sampleOffsets[k], fg.sampleNormals[k], y, fg.sampleJoints[k], 1.0, true});
    }
    // The other Chamfer direction on a subset of the samples (about two per point).
    if (o_.samplesToPointsShare > 0) {
      const std::size_t want = 2 * f.humanPoints.size();
      const std::size_t stride = std::max<std::size_t>(1, samples.size() / want);
      const std::size_t used = (samples.size() + stride - 1) / stride;
      const double w = o_.samplesToPointsShare * double(f.humanPoints.size()) / double(used);
      for (std::size_t k = 0; k < samples.size(); k += stride) {
        const auto [m, d2] = nearest(samples[k], f.humanPoints);
        if (d2 > maxD2) continue;
        functor->pairs.push_back({fg.sampleOffsets[k], Eigen::Vector3d::Zero(), f.humanPoints[m],
                                  fg.sampleJoints[k], std::sqrt(w), false});
      }
    }
    addGrouped(kData, o_.wMeshToPoints, functor, functor->residualCount(), {i});
  }

  // Per stable sole set, its lowest vertex onto the local scene plane: the set's vertices
  // span a few centimetres of height, so pulling all of them would sink the foot. In every
  // frame, foot vertices below (or just above) their plane get a hinge that only pushes up:
  // a rotated foot would otherwise sink the vertex that was not the lowest.
  void addContact(int i) {
    if (!in_.scene || in_.scene->size() == 0) return;
    const FrameGeometry& fg = g_.frames[i];
    const FramePlacer place(g_, layout_, fg, v_.x[i], pose(i));
    auto* functor = new rs::FrameContact;
    functor->ctx = ctx_;
    functor->fg = &fg;
    const bool contact = o_.wContact > 0, hinge = o_.wPenetration > 0;
    const double hingeWeight = contact ? std::sqrt(o_.wPenetration / o_.wContact) : 1.0;
    constexpr double kHingeMargin = 0.02;  // metres: vertices this close may sink next round
    constexpr double kFloorNormalZ = 0.8;  // planes steeper than about 37 degrees: no hinge
    for (int s = 0; s < 4; ++s) {
      if (!fg.footStable[s] && !hinge) continue;
      double lowest = std::numeric_limits<double>::infinity();
      int best = -1;
      std::optional<ScenePlane> bestPlane;
      for (std::size_t k = 0; k < fg.footOffsets[s].size(); ++k) {
        const Eigen::Vector3d p = place.point(fg.footJoints[s][k], fg.footOffsets[s][k]);
        const auto plane = in_.scene->localPlane(p, o_.contactRadius);
        if (!plane) continue;
        const double h = plane->signedDistance(p);
        if (h < lowest) lowest = h, best = static_cast<int>(k), bestPlane = plane;
        // Only floors hold a foot up: a riser's or wall's normal has no sign to trust.
        if (hinge && h < kHingeMargin && h > -o_.penetrationBand &&
            plane->normal.z() > kFloorNormalZ)
          functor->touches.push_back({fg.footOffsets[s][k], plane->point, plane->normal,
                                      fg.footJoints[s][k], true, hingeWeight});
      }
      // A stable sole rests on a floor: near a step's edge the local plane may be the
      // riser's, and pulling onto it sinks the foot (measured on the stairs).
      if (best < 0 || !fg.footStable[s] || !contact || bestPlane->normal.z() <= kFloorNormalZ)
        continue;
      functor->touches.push_back({fg.footOffsets[s][best], bestPlane->point, bestPlane->normal,
                                  fg.footJoints[s][best], false, 1.0});
    }
    const int m = static_cast<int>(functor->touches.size());
    addGrouped(kContact, contact ? o_.wContact : o_.wPenetration, functor, m, {i});
  }

  void addSlide(int i) {
    const FrameGeometry &f0 = g_.frames[i], &f1 = g_.frames[i + 1];
    auto* functor = new rs::PairSlide;
    functor->ctx = ctx_;
    functor->fg0 = &f0;
    functor->fg1 = &f1;
    for (int s = 0; s < 4; ++s) {
      if (!f0.footStable[s] || !f1.footStable[s]) continue;
      const std::size_t m = std::min(f0.footOffsets[s].size(), f1.footOffsets[s].size());
      for (std::size_t k = 0; k < m; ++k)
        functor->vertices.push_back(
            {f0.footOffsets[s][k], f1.footOffsets[s][k], f0.footJoints[s][k], f1.footJoints[s][k]});
    }
    const int m = 3 * static_cast<int>(functor->vertices.size());
    addGrouped(kSlide, o_.wFootSlide, functor, m, {i, i + 1});
  }

  void addAnchor(const BoundaryAnchor& anchor) {
    const int n = static_cast<int>(v_.x.size());
    for (std::size_t k = 0; k < anchor.poses.size(); ++k) {
      const int i = anchor.first + static_cast<int>(k) - first_;
      if (i < 0 || i >= n) continue;
      const SmplPose& p = anchor.poses[k];
      const Eigen::Matrix3d delta =
          rodrigues(Eigen::Vector3d(p[0], p[1], p[2])) * g_.frames[i].imuRotation.transpose();
      const Eigen::AngleAxisd aa(delta);
      auto* functor = new rs::Anchor;
      const Eigen::Vector3d v = aa.angle() * aa.axis();
      for (int c = 0; c < 3; ++c) {
        functor->target[c] = v[c];
        functor->target[3 + c] = anchor.trans[k][c];
      }
      add(kBound, o_.wBoundary, new ceres::AutoDiffCostFunction<rs::Anchor, 6, 6>(functor),
          {v_.x[i].data()});
      if (!v_.posed()) continue;
      // The anchor's body pose as a correction of this frame's IMU pose.
      const SmplPose& imu = in_.frames[first_ + i].imuPose;
      std::vector<double> target(layout_.size());
      for (std::size_t s = 0; s < layout_.joints.size(); ++s) {
        const int j = layout_.joints[s];
        const Eigen::Matrix3d local =
            rodrigues(Eigen::Vector3d(imu[3 * j], imu[3 * j + 1], imu[3 * j + 2])).transpose() *
            rodrigues(Eigen::Vector3d(p[3 * j], p[3 * j + 1], p[3 * j + 2]));
        const Eigen::AngleAxisd d(local);
        for (int c = 0; c < 3; ++c) target[3 * s + c] = d.angle() * d.axis()[c];
      }
      addPoseNear(kBound, o_.wBoundary, i, std::move(target));
    }
  }

  const FitInput& in_;
  const BodyGeometry& g_;
  const PoseLayout& layout_;
  int first_;
  const FitOptions& o_;
  Variables& v_;
  rs::PosedContext ctx_;
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<ceres::ResidualBlockId> ids_[kTerms];
};

// RMS point-to-plane distance of each frame's human points to the nearest posed sample.
double dataRms(const FitFrame& f, const FramePlacer& place) {
  const FrameGeometry& fg = place.fg;
  if (f.humanPoints.empty() || fg.sampleOffsets.empty()) return std::nan("");
  std::vector<Eigen::Vector3d> samples(fg.sampleOffsets.size());
  for (std::size_t k = 0; k < samples.size(); ++k)
    samples[k] = place.point(fg.sampleJoints[k], fg.sampleOffsets[k]);
  double sum = 0;
  for (const auto& y : f.humanPoints) {
    const std::size_t k = nearest(y, samples).first;
    const double d = place.direction(fg.sampleJoints[k], fg.sampleNormals[k]).dot(samples[k] - y);
    sum += d * d;
  }
  return std::sqrt(sum / f.humanPoints.size());
}

Eigen::Vector3d logRotation(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

// Raises each solved frame until its foot vertices are out of the scene floor (floor_lift.h).
void liftSunkFeet(const FitInput& input, const BodyGeometry& g, const PoseLayout& layout,
                  const FitOptions& o, Variables& v) {
  if (!input.scene || input.scene->size() == 0) return;
  FloorLiftOptions lo;
  lo.radius = o.contactRadius;
  lo.band = o.penetrationBand;
  lo.halfWindow = o.liftHalfWindow;
  const int n = static_cast<int>(v.x.size());
  std::vector<double> depths(n, 0.0);
  std::vector<Eigen::Vector3d> feet;
  for (int i = 0; i < n; ++i) {
    const FrameGeometry& fg = g.frames[i];
    const FramePlacer place(g, layout, fg, v.x[i], v.posed() ? &v.q[i] : nullptr);
    feet.clear();
    for (int s = 0; s < 4; ++s)
      for (std::size_t k = 0; k < fg.footOffsets[s].size(); ++k)
        feet.push_back(place.point(fg.footJoints[s][k], fg.footOffsets[s][k]));
    depths[i] = sunkDepth(*input.scene, feet, lo);
  }
  const std::vector<double> lift = smoothLift(depths, lo.halfWindow);
  for (int i = 0; i < n; ++i) v.x[i][5] += lift[i];
}

// Why the solve's result is no fit (a non-finite variable or loss, or no progress at the
// iteration limit); empty when it is one.
std::string resultProblem(const FitResult& r, const Variables& v) {
  const auto finite = [](const auto& blocks) {
    for (const auto& b : blocks)
      for (const double x : b)
        if (!std::isfinite(x)) return false;
    return true;
  };
  if (!finite(v.x) || !finite(v.q)) return "the solve produced a non-finite pose or translation";
  if (!std::isfinite(r.initial.total())) return "the initial loss is not finite";
  if (!std::isfinite(r.final.total())) return "the final loss is not finite";
  // Stopped at the iteration limit without lowering the loss: not a fit.
  if (r.termination == "NO_CONVERGENCE" && !(r.final.total() < r.initial.total()))
    return "did not converge: the loss stayed at " + std::to_string(r.initial.total()) + " after " +
           std::to_string(r.iterations) + " iterations";
  return {};
}

}  // namespace

FitResult fitSegment(const FitInput& input, int first, int last, const FitOptions& options,
                     JobContext& job, const BoundaryAnchor* anchor) {
  options.check();
  const auto start = std::chrono::steady_clock::now();
  SubJobContext geomJob(job, 0.0, 0.2);
  const BodyGeometry g = computeBodyGeometry(input, first, last, options, geomJob);
  const PoseLayout layout(optimisedJoints(options.poseMode));
  const int n = last - first + 1;
  Variables v;
  v.x.resize(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& t = input.frames[first + i].imuTrans;
    v.x[i] = {0, 0, 0, t.x(), t.y(), t.z()};
  }
  if (layout.size() > 0) v.q.assign(n, std::vector<double>(layout.size(), 0.0));
  FitResult result;
  result.first = first;
  result.last = last;
  result.frameDataRmsImu.resize(n);
  for (int i = 0; i < n; ++i)
    result.frameDataRmsImu[i] =
        dataRms(input.frames[first + i], FramePlacer(g, layout, g.frames[i], v.x[i], nullptr));
  const Variables imuStart = v;  // what a failed solve falls back to
  if (options.initFromPoints) {
    const std::vector<Eigen::Vector3d> offsets = pointsInitOffsets(input, g, first);
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) v.x[i][3 + c] += offsets[i][c];
  }
  for (int round = 0; round < options.outerRounds; ++round) {
    job.throwIfCancelled();
    RoundProblem rp(input, g, layout, first, options, v, anchor);
    if (round < options.outerRounds - options.poseRounds)
      for (auto& q : v.q) rp.problem().SetParameterBlockConstant(q.data());
    if (round == 0) result.initial = rp.evaluate();
    ceres::Solver::Options so;
    so.max_num_iterations = options.iterations;
    so.num_threads = options.threads;
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    if (!ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) &&
        !ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE))
      so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    const double b = 0.2 + 0.8 * round / options.outerRounds;
    CancelCallback cb(job, b, b + 0.8 / options.outerRounds, options.iterations);
    so.callbacks.push_back(&cb);
    ceres::Solver::Summary summary;
    routeCeresLogToStudioLog();
    ceres::Solve(so, &rp.problem(), &summary);
    job.throwIfCancelled();
    result.iterations += static_cast<int>(summary.iterations.size());
    result.termination = ceres::TerminationTypeToString(summary.termination_type);
    if (!summary.IsSolutionUsable()) {
      result.failure = "round " + std::to_string(round + 1) + ": " + summary.message;
      break;
    }
    if (round + 1 == options.outerRounds) result.final = rp.evaluate();
  }
  if (!result.failed()) result.failure = resultProblem(result, v);
  if (result.failed()) {
    v = imuStart;
    result.final = result.initial;
  } else if (options.liftSunkFeet) {
    liftSunkFeet(input, g, layout, options, v);
  }
  result.poses.resize(n);
  result.trans.resize(n);
  result.frameDataRms.resize(n);
  for (int i = 0; i < n; ++i) {
    const Params& x = v.x[i];
    const Eigen::Matrix3d corr = rodrigues(Eigen::Vector3d(x[0], x[1], x[2]));
    SmplPose& pose = result.poses[i];
    pose = input.frames[first + i].imuPose;
    const Eigen::Vector3d root = logRotation(corr * g.frames[i].imuRotation);
    for (int c = 0; c < 3; ++c) pose[c] = root[c];
    for (std::size_t s = 0; s < layout.joints.size(); ++s) {
      const int j = layout.joints[s];
      const double* d = &v.q[i][3 * s];
      const Eigen::Vector3d local =
          logRotation(rodrigues(Eigen::Vector3d(pose[3 * j], pose[3 * j + 1], pose[3 * j + 2])) *
                      rodrigues(Eigen::Vector3d(d[0], d[1], d[2])));
      for (int c = 0; c < 3; ++c) pose[3 * j + c] = local[c];
    }
    result.trans[i] = Eigen::Vector3d(x[3], x[4], x[5]);
    const FramePlacer place(g, layout, g.frames[i], x, v.posed() ? &v.q[i] : nullptr);
    result.frameDataRms[i] = dataRms(input.frames[first + i], place);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  job.reportProgress(1.0, "segment fitted");
  return result;
}

}  // namespace s4d::fit
