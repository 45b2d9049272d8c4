#include "core/fit/sequence_fitter.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>

#include "core/base/error.h"
#include "core/body/lbs.h"

namespace s4d::fit {

std::vector<SegmentRange> planSegments(int first, int last, int k, int overlap) {
  if (first > last) throw InvalidArgument("fit: empty frame range");
  if (k < 3 || overlap < 0 || overlap >= k)
    throw InvalidArgument("fit: segment length must be >= 3 and overlap in [0, k)");
  std::vector<SegmentRange> out;
  int s = first;
  while (true) {
    int e = std::min(last, s + k - 1);
    // A tail shorter than half a segment is folded into this one.
    if (last - e > 0 && last - e < k / 2) e = last;
    out.push_back({s, e});
    if (e == last) break;
    s = e - overlap + 1;
  }
  return out;
}

namespace {

// Every joint's rotation slerped from a to b.
SmplPose blendPose(const SmplPose& a, const SmplPose& b, double w) {
  SmplPose p = b;
  for (int j = 0; j < 24; ++j) {
    const Eigen::Quaterniond qa(rodrigues(Eigen::Vector3d(a[3 * j], a[3 * j + 1], a[3 * j + 2])));
    const Eigen::Quaterniond qb(rodrigues(Eigen::Vector3d(b[3 * j], b[3 * j + 1], b[3 * j + 2])));
    const Eigen::AngleAxisd aa(qa.slerp(w, qb));
    const Eigen::Vector3d v = aa.angle() * aa.axis();
    for (int c = 0; c < 3; ++c) p[3 * j + c] = v[c];
  }
  return p;
}

}  // namespace

SequenceFitResult fitSequence(const FitInput& input, int first, int last, const FitOptions& options,
                              JobContext& job) {
  options.check();
  const int n = static_cast<int>(input.frames.size());
  if (first < 0 || last >= n || first > last)
    throw InvalidArgument("fit: frame range outside the input");
  const auto start = std::chrono::steady_clock::now();
  const auto plan = planSegments(first, last, options.segmentFrames, options.overlapFrames);
  SequenceFitResult out;
  out.first = first;
  out.last = last;
  out.poses.resize(last - first + 1);
  out.trans.resize(last - first + 1);
  for (std::size_t s = 0; s < plan.size(); ++s) {
    SubJobContext sub(job, double(s) / plan.size(), double(s + 1) / plan.size());
    BoundaryAnchor anchor;
    // A failed neighbour (its frames hold the IMU motion) neither anchors nor blends.
    const bool joined = s > 0 && !out.segments.back().failed();
    if (joined) {
      anchor.first = plan[s].first;
      for (int f = plan[s].first; f <= plan[s - 1].last; ++f) {
        anchor.poses.push_back(out.poses[f - first]);
        anchor.trans.push_back(out.trans[f - first]);
      }
    }
    FitResult r =
        fitSegment(input, plan[s].first, plan[s].last, options, sub, joined ? &anchor : nullptr);
    const int shared = s > 0 ? plan[s - 1].last - plan[s].first + 1 : 0;
    for (int i = 0; i < static_cast<int>(r.size()); ++i) {
      const int f = plan[s].first + i - first;
      if (i < shared && r.failed()) continue;  // the overlap keeps the previous segment's
      if (i < shared && joined) {
        const double w = double(i + 1) / (shared + 1);  // 0 -> previous, 1 -> this segment
        out.poses[f] = blendPose(out.poses[f], r.poses[i], w);
        out.trans[f] = (1 - w) * out.trans[f] + w * r.trans[i];
      } else {
        out.poses[f] = r.poses[i];
        out.trans[f] = r.trans[i];
      }
    }
    out.segments.push_back(std::move(r));
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace s4d::fit
