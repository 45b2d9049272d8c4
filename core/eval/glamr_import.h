#pragma once
// Imports a GLAMR result pickle (NVlabs/GLAMR, as aitviewer's examples load it) as an
// SmplMotion for the global human pose benchmark:
//   person_data[<person>]: smpl_pose (N,69) body axis-angle, smpl_orient_world (N,3),
//   root_trans_world (N,3), smpl_beta (N,10)
// poses = concat(smpl_orient_world, smpl_pose); trans = root_trans_world. GLAMR estimates
// betas per frame; SmplMotion holds one shape, so the betas are averaged over the frames
// (or taken from one frame).

#include <filesystem>
#include <string>

#include "core/model/smpl_params.h"

namespace s4d::eval {

struct GlamrImportOptions {
  int person = 0;           // key of person_data (GLAMR uses int keys)
  int betasFrame = -1;      // -1: mean over frames; otherwise that frame's betas
  double framerate = 30.0;  // GLAMR files do not store one; times = i / framerate
  std::string gender = "neutral";
};

// Throws FormatError naming the file and the key on missing keys, wrong shapes, frame
// counts that disagree, or NaN/Inf values.
SmplMotion readGlamrMotion(const std::filesystem::path& path,
                           const GlamrImportOptions& options = {});

}  // namespace s4d::eval
