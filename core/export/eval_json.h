#pragma once
// The JSON form of an evaluation, shared by `eval --json` and the export report:
//   mpjpe, pa_mpjpe, g_mpjpe   mean errors in mm
//   joint_statistics           {mpjpe|pa_mpjpe|g_mpjpe: statistics} in mm
//   ate, rpe                   statistics in metres (rmse, mean, median, std, min, max, sse,
//                              count), as evo reports them
//   alignment, scale, rotation (9, row-major), translation (3)
//   frames: estimate, reference, paired; per_frame (optional): frame ids and errors

#include <nlohmann/json_fwd.hpp>

#include "core/eval/statistics.h"
#include "core/eval/trajectory_alignment.h"
#include "core/export/motion_eval.h"

namespace s4d {

nlohmann::json statisticsToJson(const eval::ErrorStatistics& s);
nlohmann::json motionEvalToJson(const MotionEvalResult& r, eval::TrajectoryAlignment alignment,
                                bool perFrame);

}  // namespace s4d
