#pragma once
// Tracks and trajectories of the export:
//   <seq>_tracks.txt       MOTChallenge text of the tracked boxes (export_inputs.h: the
//                          project's track.box items, else the sequence's MOT file)
//   <seq>_sensor.tum       the LiDAR (scanner) trajectory, LiDAR clock
//   <seq>_performer.tum    the performer's pelvis (SMPL joint 0, global orientation) of the
//                          current motion, on the label frames' LiDAR times
//   <seq>_scanner_body.tum the scanning person's pelvis (first_person pose/mocap_trans)

#include <filesystem>
#include <vector>

#include "core/base/job.h"
#include "core/body/body_model.h"
#include "core/export/export_inputs.h"

namespace s4d {

// Returns false (writes nothing) when there are no tracks.
bool exportTracks(const ExportInputs& in, const std::filesystem::path& path);

// LiDAR time of each label frame: lidar_traj's t column, else the PCD time of frame_num.
std::vector<double> labelFrameTimes(const ExportInputs& in);

// Writes the TUM files above into `dir` (the scanner body only when the labels have its
// motion); returns the files written.
std::vector<std::filesystem::path> exportTrajectories(const ExportInputs& in,
                                                      const BodyModel& model,
                                                      const std::filesystem::path& dir,
                                                      JobContext& job);

}  // namespace s4d
