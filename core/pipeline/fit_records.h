#pragma once
// How a fitted segment is kept in the project (annotation_kinds.h: fit.segment, fit.result,
// fit.motion under one key), shared by `--headless fit --project` and the studio's fit
// panel, and the input fingerprint that tells when a stored fit went stale (its sync,
// calibration or human points changed after it was fitted).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/fit/fit_input.h"
#include "core/fit/fit_point_edits.h"
#include "core/fit/segment_fitter.h"

namespace s4d {
class Command;
class ProjectStore;
}  // namespace s4d

namespace s4d::pipeline {

// "<method>_<first>_<last>" (the key of all three annotations).
std::string fitRecordKey(const std::string& method, int first, int last);

// One segment's fit ready to store: poses/trans cover frames first..last of the input.
// A record's state: "pending" (fitted, not reviewed), "accepted", "rejected", or "failed"
// (the solve failed: `failure` says why; its motion is the IMU's and it cannot be accepted).
struct FitRecord {
  std::string key, method = "joint", state = "pending", fingerprint;
  std::string failure;      // why the solve failed; empty unless state is "failed"
  std::string termination;  // Ceres' termination of the last round
  int first = 0, last = -1;
  std::vector<SmplPose> poses;
  std::vector<Eigen::Vector3d> trans;
  std::array<double, 10> betas{};
  std::vector<double> frameDataRms;     // per frame (m), NaN where no points
  std::vector<double> frameDataRmsImu;  // the same before the fit (IMU motion)
  double seconds = 0;
  int iterations = 0;
  fit::LossTerms initial, final;
  std::optional<double> imuGlobalMpjpe, fitGlobalMpjpe;  // mm, when a truth exists
  // Camera refinement (fit --refine-camera): the refined world -> camera of each video frame
  // of the segment, and the mean keypoint reprojection error (px) before and after.
  std::vector<int> cameraFrames;
  std::vector<Eigen::Matrix4d> cameraPoses;
  std::optional<double> cameraRmsBefore, cameraRmsAfter;
};

// The record of a segment of a fit (poses and trans sliced from the joined motion that
// starts at input frame `motionFirst`).
FitRecord makeFitRecord(const fit::FitResult& segment, const std::vector<SmplPose>& poses,
                        const std::vector<Eigen::Vector3d>& trans, int motionFirst,
                        const fit::FitInput& input, const std::string& method,
                        const std::string& fingerprint);

// The three annotations of the record as one undoable command ("Fit frames a..b").
std::unique_ptr<Command> storeFitRecordCommand(const FitRecord& record);
// fit.result of `key` with another state ("accepted" / "rejected" / "pending"), undoable.
// Throws InvalidArgument when the project has no such result, or to accept a failed fit.
std::unique_ptr<Command> setFitStateCommand(ProjectStore& store, const std::string& key,
                                            const std::string& state);

// One undo step that sets `state` on every stored fit whose segment lies within
// first..last. Accepting skips failed fits (listed in `skippedFailed`); `command` is null
// when no fit changes. Throws InvalidArgument for an unknown state.
struct FitDecision {
  std::unique_ptr<Command> command;
  std::vector<std::string> keys;           // the fits it changes
  std::vector<std::string> skippedFailed;  // failed fits in the range, never accepted
};
FitDecision decideFitsCommand(ProjectStore& store, int first, int last, const std::string& state);

// What the fit panel lists: every fit.result with its segment and metrics (no motion).
struct FitSummary {
  std::string key, state, method, fingerprint, failure;
  int iterations = 0;
  int first = 0, last = -1;
  double seconds = 0, finalLoss = 0, initialLoss = 0;
  std::optional<double> imuGlobalMpjpe, fitGlobalMpjpe;
  std::vector<double> frameDataRms, frameDataRmsImu;
};
// Sorted by first frame. Throws FormatError naming the project file for malformed values.
std::vector<FitSummary> readFitSummaries(ProjectStore& store);

// A stored fit.segment with its fit's state ("" when it has no fit.result yet).
struct StoredSegment {
  std::string key, label, state;
  int first = 0, last = -1;  // LiDAR frames (labels rows), inclusive
};
// Every readable fit.segment (first <= last), by first frame; unreadable ones are skipped.
std::vector<StoredSegment> readStoredSegments(ProjectStore& store);
// The losses' JSON as fit.result and the fit command's report write them.
nlohmann::json lossTermsJson(const fit::LossTerms& losses);
// The stored motion of one key (nullopt when absent).
std::optional<FitRecord> readFitMotion(ProjectStore& store, const std::string& key);

// G-MPJPE (mm) of the IMU motion and of the record against `truth` (one row per input frame,
// ground_truth/smpl_gt.npz) on the record's frames, as the Fit dock and `fits` list them.
// Throws InvalidArgument when the truth does not cover the record.
void addTruthErrors(FitRecord& record, const fit::FitInput& input, const SmplMotion& truth);

// The project's human-point edits of the performer (track 0), in frame order.
std::vector<fit::HumanPointEdit> readHumanPointEdits(ProjectStore& store);

// Fingerprint of what a fit of `sequenceDir` reads: the label file and scene map (size and
// modification time) and the project's sync, calibration and human-point edits.
std::string fitInputFingerprint(const std::filesystem::path& sequenceDir, ProjectStore* store);

}  // namespace s4d::pipeline
