#pragma once
// Motions to evaluate, each with the LiDAR frames it covers, read from the places eval
// accepts (see `eval` in core/commands):
//   reference "ground_truth"  <seq>/ground_truth/smpl_gt.npz (rows on the LiDAR frames at their
//                             lidar_tstamps)
//   reference FILE.npz        poses (N,72), trans (N,3), optional frames (N,) LiDAR frame
//                             ids and betas (10,)
//   reference FILE.pkl        a labels file: second_person opt_pose/opt_trans on frame_num
//   estimate  glamr:FILE      a GLAMR result pickle (core/eval/glamr_import.h); no frame ids

#include <cstdint>
#include <string>
#include <vector>

#include "core/model/smpl_params.h"
#include "core/sequence/sequence_layout.h"

namespace s4d {
struct LidarTimeline;

struct FramedMotion {
  SmplMotion motion;
  std::vector<std::int64_t> frameIds;  // LiDAR frame id per entry; empty: paired by index
  std::string source;                  // the file it came from, for reports and errors
};

// Throws FormatError naming the file for missing or malformed files (wrong shapes, NaN,
// labels without opt_pose), InvalidArgument for a spec that names no known source.
// `lidar`: the sequence's frames when the caller has it open (else the sequence is opened).
FramedMotion readReferenceMotion(const SequenceLayout& layout, const std::string& spec,
                                 const LidarTimeline* lidar = nullptr);
FramedMotion readEstimateMotion(const std::string& spec);

}  // namespace s4d
