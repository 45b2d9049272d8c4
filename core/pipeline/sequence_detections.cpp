#include "core/pipeline/sequence_detections.h"

#include "core/base/error.h"
#include "core/formats/coco_json.h"
#include "core/formats/mot_text.h"
#include "core/sequence/sequence_layout.h"

namespace s4d::pipeline {

SequenceDetections readSequenceDetections(const SequenceLayout& layout, DetectionSource source) {
  SequenceDetections out;
  if (source != DetectionSource::Mot && !layout.detectionsCoco.empty()) {
    out.file = layout.detectionsCoco.string();
    for (const CocoResult& r : readCocoResults(layout.detectionsCoco)) {
      if (r.imageId < 0 || r.imageId > 100000000)
        throw FormatError(out.file,
                          "image_id " + std::to_string(r.imageId) + " is not a frame number");
      out.detections.push_back(r.detection);
      out.detections.back().frame = static_cast<int>(r.imageId);
    }
    return out;
  }
  if (source == DetectionSource::Coco)
    throw FormatError(layout.root.string(), "no COCO detections file (<seq>_detections_coco.json)");
  if (layout.detectionsMot.empty())
    throw FormatError(layout.root.string(),
                      source == DetectionSource::Mot
                          ? "no MOT detections file (<seq>_tracks_mot.txt)"
                          : "no detections (<seq>_detections_coco.json or <seq>_tracks_mot.txt)");
  out.file = layout.detectionsMot.string();
  out.detections = readMot(layout.detectionsMot);
  return out;
}

}  // namespace s4d::pipeline
