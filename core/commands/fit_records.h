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

#include "core/fit/fit_input.h"
#include "core/fit/fit_point_edits.h"
#include "core/fit/segment_fitter.h"

namespace s4d {
class Command;
class ProjectStore;
}  // namespace s4d

namespace s4d::fit {

// "<method>_<first>_<last>" (the key of all three annotations).
std::string fitRecordKey(const std::string& method, int first, int last);

// One segment's fit ready to store: poses/trans cover frames first..last of the input.
struct FitRecord {
  std::string key, method = "joint", state = "pending", fingerprint;
  int first = 0, last = -1;
  std::vector<SmplPose> poses;
  std::vector<Eigen::Vector3d> trans;
  std::array<double, 10> betas{};
  std::vector<double> frameDataRms;     // per frame (m), NaN where no points
  std::vector<double> frameDataRmsImu;  // the same before the fit (IMU motion)
  double seconds = 0;
  int iterations = 0;
  LossTerms initial, final;
  std::optional<double> imuGlobalMpjpe, fitGlobalMpjpe;  // mm, when a truth exists
  // Camera refinement (fit --refine-camera): the refined world -> camera of each video frame
  // of the segment, and the mean keypoint reprojection error (px) before and after.
  std::vector<int> cameraFrames;
  std::vector<Eigen::Matrix4d> cameraPoses;
  std::optional<double> cameraRmsBefore, cameraRmsAfter;
};

// The record of a segment of a fit (poses and trans sliced from the joined motion that
// starts at input frame `motionFirst`).
FitRecord makeFitRecord(const FitResult& segment, const std::vector<SmplPose>& poses,
                        const std::vector<Eigen::Vector3d>& trans, int motionFirst,
                        const FitInput& input, const std::string& method,
                        const std::string& fingerprint);

// The three annotations of the record as one undoable command ("Fit frames a..b").
std::unique_ptr<Command> storeFitRecordCommand(const FitRecord& record);
// fit.result of `key` with another state ("accepted" / "rejected" / "pending"), undoable.
// Throws InvalidArgument when the project has no such result.
std::unique_ptr<Command> setFitStateCommand(ProjectStore& store, const std::string& key,
                                            const std::string& state);

// What the fit panel lists: every fit.result with its segment and metrics (no motion).
struct FitSummary {
  std::string key, state, method, fingerprint;
  int first = 0, last = -1;
  double seconds = 0, finalLoss = 0, initialLoss = 0;
  std::optional<double> imuGlobalMpjpe, fitGlobalMpjpe;
  std::vector<double> frameDataRms, frameDataRmsImu;
};
// Sorted by first frame. Throws FormatError naming the project file for malformed values.
std::vector<FitSummary> readFitSummaries(ProjectStore& store);
// The stored motion of one key (nullopt when absent).
std::optional<FitRecord> readFitMotion(ProjectStore& store, const std::string& key);

// The project's human-point edits of the performer (track 0), in frame order.
std::vector<HumanPointEdit> readHumanPointEdits(ProjectStore& store);

// Fingerprint of what a fit of `sequenceDir` reads: the label file and scene map (size and
// modification time) and the project's sync, calibration and human-point edits.
std::string fitInputFingerprint(const std::filesystem::path& sequenceDir, ProjectStore* store);

}  // namespace s4d::fit
