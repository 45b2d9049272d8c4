#pragma once
// An annotator's per-frame edits of the performer's points (project frame item kind
// annotation_kinds::kHumanPointEdit, track 0): {"removed": [indices], "added": [[x, y, z]],
// "invalid": bool}, applied on top of the automatic segment.

#include <string>
#include <string_view>

#include "core/points/human_segmentation.h"

namespace s4d::points {

// The segment with the removed indices dropped, the added points appended and, when
// "invalid" is true, marked invalid. Centroid and validity rules are not re-run (call
// evaluateHumanSegment with the frame for that), except that an "invalid" mark always wins.
// Unknown members are ignored. Throws FormatError(where, ...) for bad JSON or shapes.
HumanSegment applyHumanPointEdits(const HumanSegment& segment, std::string_view editJson,
                                  const std::string& where = "human.points edit");

}  // namespace s4d::points
