#pragma once
// Greedy non-maximum suppression of scored boxes.

#include <vector>

#include "core/model/detection.h"

namespace s4d::detect {

// Keeps the best-scoring box of every group whose IoU exceeds `iouThreshold`: boxes are
// visited by descending score and dropped when they overlap a kept one by more than that,
// or when more than `maxContained` of their own area lies inside a kept box (HOG fires on a
// person at several nested scales, whose IoU is low). maxContained >= 1 turns that off.
// Returns the kept detections, best score first. Also drops boxes with an empty area.
std::vector<Detection> suppressNonMaxima(std::vector<Detection> detections, double iouThreshold,
                                         double maxContained = 1.0);

}  // namespace s4d::detect
