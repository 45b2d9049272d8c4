#pragma once
// What the `ape` and `rpe` headless commands share: reading the two trajectories in one
// format, evo-style time association (TUM) or index pairing (KITTI), the alignment and
// pose-relation options, and printing evo's statistics block (text or JSON).

#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/commands/args.h"
#include "core/eval/pose_error.h"
#include "core/eval/statistics.h"
#include "core/eval/trajectory_alignment.h"
#include "core/model/pose.h"

namespace s4d::cli {

struct TrajectoryPair {
  std::string referencePath, estimatePath;
  Trajectory reference, estimate;                     // associated: same length
  std::size_t referencePoses = 0, estimatePoses = 0;  // before association
  std::string format;                                 // "tum", "kitti", ...
};

// Declares --format --align --n-to-align --pose-relation --t-max-diff --t-offset --json.
void declareTrajectoryEvalOptions(ArgParser& args);
// Reads and associates REF EST (positional 0 and 1). Mismatches are FormatErrors.
TrajectoryPair readTrajectoryPair(const ArgParser& args);
eval::AlignmentOptions alignmentFrom(const ArgParser& args);
eval::PoseRelation poseRelationFrom(const ArgParser& args);

// evo's block: "       max\t0.123456" ... sorted by name.
void printStatistics(std::ostream& out, const eval::ErrorStatistics& s);
// {"rmse": ..., "mean": ..., "median", "std", "min", "max", "sse", "count"}
nlohmann::json statisticsJson(const eval::ErrorStatistics& s);
std::string alignmentLine(eval::TrajectoryAlignment mode, const eval::Similarity3& t);

}  // namespace s4d::cli
