#include "core/fit/segment_fitter.h"

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/body/lbs.h"
#include "core/fit/fit_residuals.h"
#include "core/fit/frame_geometry.h"

namespace s4d::fit {
namespace {

using Params = std::array<double, 6>;
namespace rs = residuals;

enum Term { kData, kContact, kSlide, kPrior, kPriorVel, kTrans, kOrient, kJoints, kBound, kTerms };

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

Eigen::Matrix3d correction(const Params& x) {
  return rodrigues(Eigen::Vector3d(x[0], x[1], x[2]));
}

// The optimisation problem of one outer round: correspondences fixed at the current params.
class RoundProblem {
 public:
  RoundProblem(const FitInput& in, const BodyGeometry& g, int first, const FitOptions& o,
               std::vector<Params>& x, const BoundaryAnchor* anchor)
      : in_(in), g_(g), first_(first), o_(o), x_(x) {
    ceres::Problem::Options po;
    po.enable_fast_removal = false;
    problem_ = std::make_unique<ceres::Problem>(po);
    for (auto& p : x_) problem_->AddParameterBlock(p.data(), 6);
    const int n = static_cast<int>(x_.size());
    for (int i = 0; i < n; ++i) {
      addData(i);
      addContact(i);
      add(kPrior, o_.wPrior, nullptr,
          new ceres::AutoDiffCostFunction<rs::OrientPrior, 3, 6>(new rs::OrientPrior), {i});
    }
    for (int i = 0; i + 1 < n; ++i) {
      addSlide(i);
      const Eigen::Vector3d step =
          in_.frames[first_ + i + 1].imuTrans - in_.frames[first_ + i].imuTrans;
      add(kPriorVel, o_.wPriorVelocity, nullptr,
          new ceres::AutoDiffCostFunction<rs::VelocityPrior, 3, 6, 6>(new rs::VelocityPrior{step}),
          {i, i + 1});
      add(kOrient, o_.wOrient, nullptr,
          new ceres::AutoDiffCostFunction<rs::OrientChange, 9, 6, 6>(
              new rs::OrientChange{g_.frames[i].imuRotation, g_.frames[i + 1].imuRotation}),
          {i, i + 1});
    }
    for (int i = 1; i + 1 < n; ++i) {
      add(kTrans, o_.wTrans, nullptr,
          new ceres::AutoDiffCostFunction<rs::TransAccel, 3, 6, 6, 6>(new rs::TransAccel),
          {i - 1, i, i + 1});
      add(kJoints, o_.wJoints, nullptr,
          new ceres::AutoDiffCostFunction<rs::JointsAccel, 69, 6, 6, 6>(new rs::JointsAccel{
              g_.frames[i - 1].jointOffsets.data(), g_.frames[i].jointOffsets.data(),
              g_.frames[i + 1].jointOffsets.data()}),
          {i - 1, i, i + 1});
    }
    if (anchor) addAnchor(*anchor);
  }

  ceres::Problem& problem() { return *problem_; }

  LossTerms evaluate() {
    LossTerms t;
    double* out[kTerms] = {&t.meshToPoints, &t.contact,       &t.footSlide,
                           &t.prior,        &t.priorVelocity, &t.smoothTrans,
                           &t.smoothOrient, &t.smoothJoints,  &t.boundary};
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
  void add(Term term, double weight, ceres::LossFunction* robust, ceres::CostFunction* cost,
           std::initializer_list<int> frames) {
    if (weight <= 0) {
      delete cost;
      delete robust;
      return;
    }
    std::vector<double*> blocks;
    for (const int f : frames) blocks.push_back(x_[f].data());
    auto* loss = new ceres::ScaledLoss(robust, weight, ceres::TAKE_OWNERSHIP);
    ids_[term].push_back(problem_->AddResidualBlock(cost, loss, blocks));
  }

  void addData(int i) {
    const FitFrame& f = in_.frames[first_ + i];
    const FrameGeometry& fg = g_.frames[i];
    if (static_cast<int>(f.humanPoints.size()) < o_.minHumanPoints || fg.sampleOffsets.empty())
      return;
    const Eigen::Matrix3d r = correction(x_[i]);
    const Eigen::Vector3d t(x_[i][3], x_[i][4], x_[i][5]);
    std::vector<Eigen::Vector3d> samples(fg.sampleOffsets.size());
    for (std::size_t k = 0; k < samples.size(); ++k)
      samples[k] = placeOffset(r, fg.sampleOffsets[k], g_.restPelvis, t);
    const double maxD2 = o_.maxCorrespondence * o_.maxCorrespondence;
    const auto nearest = [&](const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& set) {
      std::size_t best = 0;
      double bestD2 = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < set.size(); ++k) {
        const double d2 = (set[k] - p).squaredNorm();
        if (d2 < bestD2) bestD2 = d2, best = k;
      }
      return std::pair(best, bestD2);
    };
    for (const auto& y : f.humanPoints) {
      const auto [k, d2] = nearest(y, samples);
      if (d2 > maxD2) continue;
      add(kData, o_.wMeshToPoints, new ceres::CauchyLoss(o_.robustScale),
          new ceres::AutoDiffCostFunction<rs::PointToPlane, 1, 6>(
              new rs::PointToPlane{fg.sampleOffsets[k], fg.sampleNormals[k], y, g_.restPelvis}),
          {i});
    }
    // The other Chamfer direction on a subset of the samples (about two per point).
    if (o_.samplesToPointsShare <= 0) return;
    const std::size_t want = 2 * f.humanPoints.size();
    const std::size_t stride = std::max<std::size_t>(1, samples.size() / want);
    const std::size_t used = (samples.size() + stride - 1) / stride;
    const double w =
        o_.wMeshToPoints * o_.samplesToPointsShare * double(f.humanPoints.size()) / double(used);
    for (std::size_t k = 0; k < samples.size(); k += stride) {
      const auto [m, d2] = nearest(samples[k], f.humanPoints);
      if (d2 > maxD2) continue;
      add(kData, w, new ceres::CauchyLoss(o_.robustScale),
          new ceres::AutoDiffCostFunction<rs::PointToPoint, 3, 6>(
              new rs::PointToPoint{fg.sampleOffsets[k], f.humanPoints[m], g_.restPelvis}),
          {i});
    }
  }

  // Per stable sole set, its lowest vertex onto the local scene plane: the set's vertices
  // span a few centimetres of height, so pulling all of them would sink the foot.
  void addContact(int i) {
    if (!in_.scene || in_.scene->size() == 0) return;
    const FrameGeometry& fg = g_.frames[i];
    const Eigen::Matrix3d r = correction(x_[i]);
    const Eigen::Vector3d t(x_[i][3], x_[i][4], x_[i][5]);
    for (int s = 0; s < 4; ++s) {
      if (!fg.footStable[s]) continue;
      double lowest = std::numeric_limits<double>::infinity();
      const Eigen::Vector3d* best = nullptr;
      std::optional<ScenePlane> bestPlane;
      for (const auto& a : fg.footOffsets[s]) {
        const Eigen::Vector3d p = placeOffset(r, a, g_.restPelvis, t);
        const auto plane = in_.scene->localPlane(p, o_.contactRadius);
        if (!plane) continue;
        const double h = plane->signedDistance(p);
        if (h < lowest) lowest = h, best = &a, bestPlane = plane;
      }
      if (!best) continue;
      add(kContact, o_.wContact, nullptr,
          new ceres::AutoDiffCostFunction<rs::OnPlane, 1, 6>(
              new rs::OnPlane{*best, bestPlane->point, bestPlane->normal, g_.restPelvis}),
          {i});
    }
  }

  void addSlide(int i) {
    const FrameGeometry &f0 = g_.frames[i], &f1 = g_.frames[i + 1];
    for (int s = 0; s < 4; ++s) {
      if (!f0.footStable[s] || !f1.footStable[s]) continue;
      const std::size_t m = std::min(f0.footOffsets[s].size(), f1.footOffsets[s].size());
      for (std::size_t v = 0; v < m; ++v)
        add(kSlide, o_.wFootSlide, nullptr,
            new ceres::AutoDiffCostFunction<rs::NoSlide, 3, 6, 6>(
                new rs::NoSlide{f0.footOffsets[s][v], f1.footOffsets[s][v], g_.restPelvis}),
            {i, i + 1});
    }
  }

  void addAnchor(const BoundaryAnchor& anchor) {
    const int n = static_cast<int>(x_.size());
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
      add(kBound, o_.wBoundary, nullptr, new ceres::AutoDiffCostFunction<rs::Anchor, 6, 6>(functor),
          {i});
    }
  }

  const FitInput& in_;
  const BodyGeometry& g_;
  int first_;
  const FitOptions& o_;
  std::vector<Params>& x_;
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<ceres::ResidualBlockId> ids_[kTerms];
};

// RMS point-to-plane distance of each frame's human points to the nearest sample.
double dataRms(const FitFrame& f, const FrameGeometry& fg, const Params& x,
               const Eigen::Vector3d& j0) {
  if (f.humanPoints.empty() || fg.sampleOffsets.empty()) return std::nan("");
  const Eigen::Matrix3d r = correction(x);
  const Eigen::Vector3d t(x[3], x[4], x[5]);
  double sum = 0;
  for (const auto& y : f.humanPoints) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t bk = 0;
    for (std::size_t k = 0; k < fg.sampleOffsets.size(); ++k) {
      const double d2 = (placeOffset(r, fg.sampleOffsets[k], j0, t) - y).squaredNorm();
      if (d2 < best) best = d2, bk = k;
    }
    const double d =
        (r * fg.sampleNormals[bk]).dot(placeOffset(r, fg.sampleOffsets[bk], j0, t) - y);
    sum += d * d;
  }
  return std::sqrt(sum / f.humanPoints.size());
}

}  // namespace

FitResult fitSegment(const FitInput& input, int first, int last, const FitOptions& options,
                     JobContext& job, const BoundaryAnchor* anchor) {
  options.check();
  const auto start = std::chrono::steady_clock::now();
  SubJobContext geomJob(job, 0.0, 0.2);
  const BodyGeometry g = computeBodyGeometry(input, first, last, options, geomJob);
  const int n = last - first + 1;
  std::vector<Params> x(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& t = input.frames[first + i].imuTrans;
    x[i] = {0, 0, 0, t.x(), t.y(), t.z()};
  }
  FitResult result;
  result.first = first;
  result.last = last;
  for (int round = 0; round < options.outerRounds; ++round) {
    job.throwIfCancelled();
    RoundProblem rp(input, g, first, options, x, anchor);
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
    ceres::Solve(so, &rp.problem(), &summary);
    job.throwIfCancelled();
    result.iterations += static_cast<int>(summary.iterations.size());
    if (round + 1 == options.outerRounds) result.final = rp.evaluate();
  }
  result.poses.resize(n);
  result.trans.resize(n);
  result.frameDataRms.resize(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d r = correction(x[i]) * g.frames[i].imuRotation;
    const Eigen::AngleAxisd aa(r);
    const Eigen::Vector3d v = aa.angle() * aa.axis();
    result.poses[i] = input.frames[first + i].imuPose;
    for (int c = 0; c < 3; ++c) result.poses[i][c] = v[c];
    result.trans[i] = Eigen::Vector3d(x[i][3], x[i][4], x[i][5]);
    result.frameDataRms[i] = dataRms(input.frames[first + i], g.frames[i], x[i], g.restPelvis);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  job.reportProgress(1.0, "segment fitted");
  return result;
}

}  // namespace s4d::fit
