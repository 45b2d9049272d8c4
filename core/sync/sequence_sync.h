#pragma once
// Synchronization of a SLOPER4D sequence folder by its jumps: IMU jumps from the mocap
// npz (foot heights by forward kinematics), LiDAR and video suggestions (or the
// annotator's peak times), matched to the LiDAR peaks (the master clock) and fitted into
// one clock model per stream.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/base/job.h"
#include "core/sync/clock_model.h"
#include "core/sync/jump_peaks.h"
#include "core/sync/peak_matching.h"
#include "core/sync/stream_peaks.h"
#include "core/sync/video_heights.h"
#include "core/sync/waveform_alignment.h"

namespace s4d::sync {

struct SequenceSyncOptions {
  std::filesystem::path modelNpz;  // SMPL-layout body model; empty = the procedural body
  // The annotator's peak times (master clock / video clock); empty = the suggestions.
  std::vector<double> lidarPeaks, videoPeaks;
  // The annotator's IMU peak times (mocap clock); empty = the jumps the public rule finds.
  std::vector<double> imuPeaks;
  JumpPeakOptions imu;
  LidarPeakOptions lidar;
  VideoPeakOptions video;
  PeakMatchOptions match;
  ClockFitOptions fit;
  // Re-time the suggested video peaks by matching each jump's whole waveform to the IMU's
  // foot height (see waveform_alignment.h), a first step before the world heights below;
  // the annotator's given times are kept.
  bool refineByWaveform = true;
  // The same for the LiDAR suggestions. Off: the lowest point's flight fitted with the known
  // g (LidarPeakOptions::flightHalfWindow) times a jump better than the waveform, whose
  // crouch and landing differ between the ankles and the soles.
  bool refineLidarByWaveform = false;
  WaveformAlignOptions waveform;
  // Rounds of re-timing the matched video peaks by the performer's world heights
  // (video_heights.h: keypoints from <seq>_detections_coco.json, else box bottoms, lifted
  // with the LiDAR trajectory's camera poses); 0 = off.
  int videoWorldRounds = 3;
  // Then look for confirmed LiDAR jumps left without a video peak (its image-row suggestion
  // was too weak: a far performer on a bobbing camera) where the clock puts them. The peaks
  // found so were 10 ms off until a frame with a wrong camera pose was dropped as an outlier
  // (VideoApexOptions::flight); now within 2.2 ms on seeds 2 and 5.
  bool findMissingVideoJumps = true;
  VideoApexOptions videoApex;
};

struct StreamSync {
  std::string stream;              // "video" or "imu"
  std::vector<double> peaks;       // on the stream's clock
  std::vector<double> peakScores;  // per peak (1 for given or IMU peaks)
  PeakMatch match;                 // against the LiDAR peaks
  std::optional<ClockFit> fit;     // empty when nothing matched (see message)
  std::string message;
};

struct SequenceSync {
  std::vector<double> lidarPeaks;  // master clock (LiDAR, absolute seconds)
  std::vector<double> lidarScores;
  StreamSync video, imu;
};

// Throws FormatError for unreadable files and InvalidArgument when the folder has no
// labels pickle or no LiDAR peaks at all. A stream without matched peaks gets no fit and
// a message (never an identity model).
// `job` (may be null) gets the progress per stage and is checked for cancellation between
// them (Cancelled is thrown).
SequenceSync synchronizeSequence(const std::filesystem::path& sequenceDir,
                                 const SequenceSyncOptions& options = {},
                                 JobContext* job = nullptr);

}  // namespace s4d::sync
