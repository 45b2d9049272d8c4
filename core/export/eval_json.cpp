#include "core/export/eval_json.h"

#include <nlohmann/json.hpp>

namespace s4d {

nlohmann::json statisticsToJson(const eval::ErrorStatistics& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std},
          {"min", s.min},   {"max", s.max},   {"sse", s.sse},       {"count", s.count}};
}

nlohmann::json motionEvalToJson(const MotionEvalResult& r, eval::TrajectoryAlignment alignment,
                                bool perFrame) {
  nlohmann::json j;
  j["mpjpe"] = r.mpjpe.mean;
  j["pa_mpjpe"] = r.paMpjpe.mean;
  j["g_mpjpe"] = r.globalMpjpe.mean;
  j["joint_statistics"] = {{"mpjpe", statisticsToJson(r.mpjpe)},
                           {"pa_mpjpe", statisticsToJson(r.paMpjpe)},
                           {"g_mpjpe", statisticsToJson(r.globalMpjpe)}};
  j["ate"] = statisticsToJson(r.ate.statistics);
  j["rpe"] = statisticsToJson(r.rpe.statistics);
  j["units"] = {{"joints", "mm"}, {"trajectory", "m"}};
  j["alignment"] = std::string(eval::trajectoryAlignmentName(alignment));
  j["scale"] = r.alignment.scale;
  const auto& R = r.alignment.rotation;
  j["rotation"] = {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
  j["translation"] = {r.alignment.translation.x(), r.alignment.translation.y(),
                      r.alignment.translation.z()};
  j["frames"] = {{"estimate", r.estimateFrames},
                 {"reference", r.referenceFrames},
                 {"paired", r.frameIds.size()}};
  if (perFrame) {
    j["per_frame"] = {{"frame", r.frameIds},
                      {"mpjpe", r.body.mpjpe},
                      {"pa_mpjpe", r.body.paMpjpe},
                      {"g_mpjpe", r.body.globalMpjpe},
                      {"ate", r.ate.errors}};
  }
  return j;
}

}  // namespace s4d
