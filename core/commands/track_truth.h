#pragma once
// Scoring the tracker on a synthetic sequence: ground_truth/tracks.json names the person
// behind every detection (file order of the MOT and COCO files), so the detections
// themselves, labelled with their true identity, are the ground truth of the association.

#include <filesystem>
#include <string>
#include <vector>

#include "core/eval/mot_metrics.h"
#include "core/model/detection.h"

namespace s4d::cli {

// "performer", "passerby_K" or "false_positive" per detection. FormatError names the file.
std::vector<std::string> readTrackTruth(const std::filesystem::path& tracksJson);

struct TrackTruthReport {
  eval::MotMetrics all;        // every true person
  eval::MotMetrics performer;  // the performer's boxes and the IDs they got
  int performerTracks = 0;     // tracks whose boxes are mostly the performer's
  // Join hints accepted, best first, skipping wrong ones, until the performer has no ID
  // switch left (or no correct hint remains).
  int joinsAccepted = 0, wrongHintsSkipped = 0, performerSwitchesLeft = 0;
};

// `tracked`: the tracker's output in the detection files' order; truth from readTrackTruth.
// Throws FormatError (naming `truthFile`) when the counts differ.
TrackTruthReport scoreAgainstTruth(const std::vector<Detection>& tracked,
                                   const std::vector<std::string>& truth,
                                   const std::string& truthFile);

}  // namespace s4d::cli
