#pragma once
// BVH skeleton motion (Noitom, CMU, MocapBank, the generator's) to SMPL pose parameters and
// root translation.
//
// Per SMPL joint j driven by BVH joint b (smpl_joint_map.h), the global rotation G_j is the
// one that turns SMPL's rest bones of j (to its driven children) onto the BVH bones of this
// frame: one bone -> the BVH joint's rotation times a fixed rest alignment C_j (the shortest
// turn of SMPL's rest bone onto the BVH rest bone; it keeps the BVH twist), then corrected to
// point exactly along the BVH bone; several bones (pelvis, spine3) -> the least-squares
// rotation of their directions. So a BVH T-pose maps to the SMPL rest pose, and a BVH whose
// rest pose differs (arms down) maps to the corresponding SMPL posture. Local rotations are
// G_parent^T G_j as axis-angle.
// The mocap world is Y-up (BVH); SLOPER4D's world is Z-up: the root orientation and the
// translation are turned by Rx(+90 deg), as the public tools and core/synth do. Translation
// is SMPL's: pelvis = J0(betas) + trans.

#include <array>
#include <string>

#include "core/base/job.h"
#include "core/body/body_model.h"
#include "core/formats/bvh.h"
#include "core/mocap/smpl_joint_map.h"
#include "core/model/smpl_params.h"

namespace s4d::mocap {

struct BvhToSmplOptions {
  // Metres per BVH unit: 0.01 for centimetres (Noitom, the generator, MocapBank). 0 = from
  // the skeleton: the BVH leg length (hip to ankle) scaled to the body model's.
  double unitScale = 0.01;
  bool yUpToZUp = true;  // false keeps the BVH's own Y-up axes
  // Body whose rest joints give SMPL's bone directions and J0; nullptr = the procedural
  // body's template (close to SMPL's mean shape), which supports zero betas only.
  const BodyModel* model = nullptr;
  std::array<double, 10> betas{};  // written to the motion; shape the model's rest joints
};

struct BvhToSmplResult {
  SmplMotion motion;  // poses (N,72), trans (N,3), betas, framerate = 1 / frame time
  SmplJointMap map;
  double unitScale = 0;  // the scale used (chosen one when options.unitScale was 0)
};

// Throws FormatError(source, ...) for an unknown skeleton (see mapBvhToSmpl), a motion
// without frames or with a frame time <= 0; InvalidArgument for non-zero betas without a
// model or a negative unitScale; Cancelled via `job`.
BvhToSmplResult convertBvhToSmpl(const BvhMotion& motion, const std::string& source,
                                 const BvhToSmplOptions& options = {}, JobContext* job = nullptr);

// Writes the motion as core/synth writes mocap_data/<seq>_second.npz: poses (N,72),
// trans (N,3), betas (10,), mocap_framerate () float64.
void writeSmplMotionNpz(const std::filesystem::path& path, const SmplMotion& motion);
// Reads such a file (poses, trans required; betas and mocap_framerate optional, the rate
// defaulting to 100 Hz). Throws FormatError naming the file for missing arrays, wrong
// shapes, NaNs or a rate that is not one positive number.
SmplMotion readSmplMotionNpz(const std::filesystem::path& path);

}  // namespace s4d::mocap
