#pragma once
// Aligning an estimated trajectory to a reference before APE/RPE, as evo does it:
//   Se3   Umeyama without scale on the positions (evo --align)
//   Sim3  Umeyama with scale (evo --align --correct_scale): positions scaled by s, then
//         the rigid part applied (p' = R s p + t, R' = R R_i)
//   Origin  the estimate's first pose moved onto the reference's first pose
//         (evo --align_origin): T = ref_0 * est_0^-1 applied on the left
//   ScaleOnly  Umeyama scale only (evo --correct_scale alone): positions times s

#include <optional>
#include <string_view>

#include "core/eval/umeyama.h"
#include "core/model/pose.h"

namespace s4d::eval {

enum class TrajectoryAlignment { None, Se3, Sim3, Origin, ScaleOnly };

// "none", "se3", "sim3", "origin", "scale".
std::optional<TrajectoryAlignment> parseTrajectoryAlignment(std::string_view name);
std::string_view trajectoryAlignmentName(TrajectoryAlignment alignment);

struct AlignmentOptions {
  TrajectoryAlignment mode = TrajectoryAlignment::None;
  // Umeyama on the first this many poses only (evo --n_to_align); -1 = all.
  int alignFrames = -1;
};

// Changes `estimate` in place and returns the transform applied (identity for None).
// Both trajectories must have the same length (associated). Throws InvalidArgument when
// they are empty or differ in length, or when Umeyama is degenerate.
Similarity3 alignTrajectory(Trajectory& estimate, const Trajectory& reference,
                            const AlignmentOptions& options);

// p' = s R p + t on positions, R' = R R_i on rotations.
void applySimilarity(Trajectory& trajectory, const Similarity3& transform);

}  // namespace s4d::eval
