#include "core/commands/trajectory_eval_cli.h"

#include <cstdio>
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/eval/trajectory_association.h"
#include "core/formats/trajectory_io.h"

namespace s4d::cli {

void declareTrajectoryEvalOptions(ArgParser& args) {
  args.option("format").option("align").option("n-to-align").option("pose-relation");
  args.option("t-max-diff").option("t-offset").flag("json");
}

namespace {

TrajectoryFormat formatFrom(const ArgParser& args, const std::string& refPath, std::string& name) {
  name = args.get("format");
  if (name.empty()) {
    const TrajectoryFormat f = detectTrajectoryFormat(refPath);
    name = f == TrajectoryFormat::Tum        ? "tum"
           : f == TrajectoryFormat::Kitti    ? "kitti"
           : f == TrajectoryFormat::Sloper4d ? "sloper4d"
                                             : "capture-time";
    return f;
  }
  if (name == "tum") return TrajectoryFormat::Tum;
  if (name == "kitti") return TrajectoryFormat::Kitti;
  if (name == "sloper4d") return TrajectoryFormat::Sloper4d;
  throw UsageError("--format expects tum, kitti or sloper4d, got '" + name + "'");
}

}  // namespace

TrajectoryPair readTrajectoryPair(const ArgParser& args) {
  TrajectoryPair p;
  p.referencePath = args.positional()[0];
  p.estimatePath = args.positional()[1];
  const TrajectoryFormat format = formatFrom(args, p.referencePath, p.format);
  Trajectory ref = readTrajectory(p.referencePath, format);
  Trajectory est = readTrajectory(p.estimatePath, format);
  p.referencePoses = ref.size();
  p.estimatePoses = est.size();
  if (format == TrajectoryFormat::Kitti) {
    // No times: pose i belongs to pose i, as evo_ape kitti requires.
    if (ref.size() != est.size())
      throw FormatError(p.estimatePath,
                        "has " + std::to_string(est.size()) + " poses but the reference has " +
                            std::to_string(ref.size()) + " (KITTI poses pair by index)");
    p.reference = std::move(ref);
    p.estimate = std::move(est);
    return p;
  }
  eval::AssociationOptions o;
  o.maxTimeDifference = args.getDouble("t-max-diff", o.maxTimeDifference);
  o.estimateTimeOffset = args.getDouble("t-offset", o.estimateTimeOffset);
  if (!(o.maxTimeDifference >= 0)) throw UsageError("--t-max-diff must be >= 0");
  try {
    eval::AssociatedTrajectories a = eval::associateByTime(ref, est, o);
    p.reference = std::move(a.reference);
    p.estimate = std::move(a.estimate);
  } catch (const InvalidArgument& e) {
    throw FormatError(p.estimatePath, e.what());
  }
  return p;
}

eval::AlignmentOptions alignmentFrom(const ArgParser& args) {
  eval::AlignmentOptions o;
  const std::string name = args.get("align", "none");
  const auto mode = eval::parseTrajectoryAlignment(name);
  if (!mode)
    throw UsageError("--align expects none, se3, sim3, origin or scale, got '" + name + "'");
  o.mode = *mode;
  o.alignFrames = static_cast<int>(args.getInt("n-to-align", -1));
  return o;
}

eval::PoseRelation poseRelationFrom(const ArgParser& args) {
  const std::string name = args.get("pose-relation", "trans_part");
  const auto r = eval::parsePoseRelation(name);
  if (!r)
    throw UsageError(
        "--pose-relation expects trans_part, angle_deg, angle_rad, rot_part or full, got '" + name +
        "'");
  return *r;
}

void printStatistics(std::ostream& out, const eval::ErrorStatistics& s) {
  const std::pair<const char*, double> rows[] = {
      {"max", s.max},   {"mean", s.mean}, {"median", s.median}, {"min", s.min},
      {"rmse", s.rmse}, {"sse", s.sse},   {"std", s.std}};
  char line[96];
  for (const auto& [name, value] : rows) {
    std::snprintf(line, sizeof line, "%10s\t%.6f\n", name, value);
    out << line;
  }
}

nlohmann::json statisticsJson(const eval::ErrorStatistics& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std},
          {"min", s.min},   {"max", s.max},   {"sse", s.sse},       {"count", s.count}};
}

std::string alignmentLine(eval::TrajectoryAlignment mode, const eval::Similarity3& t) {
  using eval::TrajectoryAlignment;
  switch (mode) {
    case TrajectoryAlignment::None:
      return "(not aligned)";
    case TrajectoryAlignment::Se3:
      return "(with SE(3) Umeyama alignment)";
    case TrajectoryAlignment::Sim3: {
      char b[96];
      std::snprintf(b, sizeof b, "(with Sim(3) Umeyama alignment, scale correction %.6f)", t.scale);
      return b;
    }
    case TrajectoryAlignment::Origin:
      return "(with origin alignment)";
    case TrajectoryAlignment::ScaleOnly: {
      char b[64];
      std::snprintf(b, sizeof b, "(scale corrected: %.6f)", t.scale);
      return b;
    }
  }
  return "";
}

}  // namespace s4d::cli
