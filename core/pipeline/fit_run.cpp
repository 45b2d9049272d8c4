#include "core/pipeline/fit_run.h"

#include "core/base/error.h"
#include "core/fit/icp_baseline.h"

namespace s4d::pipeline {

int FitRun::failedSegments() const {
  int n = 0;
  for (const auto& s : fit.segments) n += s.failed() ? 1 : 0;
  return n;
}

FitRun runFit(const fit::FitInput& input, const FitRunRequest& r, JobContext& job) {
  if (r.first < 0 || r.last < r.first || r.last >= static_cast<int>(input.frames.size()))
    throw InvalidArgument("the fit range " + std::to_string(r.first) + ".." +
                          std::to_string(r.last) + " lies outside the " +
                          std::to_string(input.frames.size()) + " label frames");
  FitRun run;
  if (r.method == "joint") {
    run.fit = fit::fitSequence(input, r.first, r.last, r.options, job);
  } else if (r.method == "icp") {
    fit::FitResult icp = fit::icpBaseline(input, r.first, r.last, r.options, job);
    run.fit.first = r.first;
    run.fit.last = r.last;
    run.fit.poses = icp.poses;
    run.fit.trans = icp.trans;
    run.fit.seconds = icp.seconds;
    run.fit.segments.push_back(std::move(icp));
  } else {
    throw InvalidArgument("fit method must be joint or icp, got '" + r.method + "'");
  }
  const bool truthCovers = r.truth && r.truth->size() == input.frames.size();
  for (const fit::FitResult& s : run.fit.segments) {
    run.records.push_back(
        makeFitRecord(s, run.fit.poses, run.fit.trans, r.first, input, r.method, r.fingerprint));
    if (truthCovers) addTruthErrors(run.records.back(), input, *r.truth);
  }
  return run;
}

}  // namespace s4d::pipeline
