#pragma once
// Pose blend shapes for a batch of frames: offsets = posedirs * features, the dominant cost
// of SMPL skinning (3V x 207 multiply-adds per frame). An AVX2/FMA kernel is used when the
// CPU has it (checked at run time, so the binary stays portable); Eigen's product otherwise.

#include <Eigen/Core>

namespace s4d {

inline constexpr int kPoseFeatureStride = 208;  // 207 features padded with one zero

// posedirs: rows x kPoseFeatureStride, row-major, last column zero.
// features: frames x kPoseFeatureStride, frame-major, last entry zero.
// out: frames x rows, frame-major (frame f's offsets at out + f * rows).
void poseBlendOffsets(const double* posedirs, Eigen::Index rows, const double* features, int frames,
                      double* out, bool allowSimd = true);

// True when poseBlendOffsets(..., allowSimd = true) runs the AVX2/FMA kernel here.
bool poseBlendHasSimd();

}  // namespace s4d
