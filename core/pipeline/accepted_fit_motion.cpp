#include "core/pipeline/accepted_fit_motion.h"

#include "core/labels/labels.h"
#include "core/pipeline/current_motion.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"

namespace s4d::pipeline {

FrameMotion acceptedFitMotion(const SceneLayerData& data, ProjectStore& store) {
  FrameMotion out;
  if (data.imu.empty()) return out;  // fit segments index the label frames of that motion
  labels::Labels labelRows;
  labelRows.secondPerson.motion = data.imu.motion;
  const CurrentMotion current = currentMotion(labelRows, &store);
  if (current.acceptedSegments == 0) return out;
  out.motion = current.motion;
  out.shaped = data.imu.shaped;
  out.row.assign(data.imu.row.size(), -1);
  for (std::size_t f = 0; f < out.row.size(); ++f) {
    const int r = data.imu.row[f];
    if (r >= 0 && static_cast<std::size_t>(r) < current.segmentOfFrame.size() &&
        !current.segmentOfFrame[static_cast<std::size_t>(r)].empty())
      out.row[f] = r;
  }
  return out;
}

std::string acceptedFitSignature(ProjectStore& store) {
  std::string s = std::to_string(store.count(annotation_kinds::kFitMotion));
  for (const AnnotationEntry& e : store.list(annotation_kinds::kFitResult))
    s += "|" + e.key + "=" + e.value;
  return s;
}

}  // namespace s4d::pipeline
