#pragma once
// Options of the joint fit (the SLOPER4D optimization): weights of every loss term, the
// segment length and overlap, solver iterations, the stable-foot threshold, the robust-loss
// scale, the density of the mesh samples and threads. A preset file (JSON, or YAML when it
// ends in .yaml/.yml) holds any subset of the fields under the same names; unknown keys are
// refused.

#include <filesystem>
#include <string>

namespace s4d::fit {

struct FitOptions {
  // --- Segments.
  int segmentFrames = 100;  // k: LiDAR frames per segment
  int overlapFrames = 10;   // frames shared with the previous segment (cross-faded)

  // --- Loss weights: L = L_smt + sc L_sc + pri L_pri + m2p L_m2p,
  //     L_smt = trans L_trans + orient L_orit + joints L_jts.
  double wTrans = 0.1;   // squared second differences of the pelvis translation
  double wOrient = 0.1;  // squared orientation change between frames
  double wJoints = 0.1;  // squared second differences of the pelvis-relative joints
  // Stable feet onto the local scene floor plane (point to plane). Off by default: with the
  // windowed stable-foot marks, 1 and 10 raised G-MPJPE (11.0 -> 11.4 / 12.5 mm on seed 1)
  // and penetration (1.9 -> 2.3 / 2.8 mm on seed 2) against no pull; the scene map's floor
  // points sit a few mm off the true floor, and the generator's IMU barely drifts in height,
  // so the no-slip term does the work (measured). Real captures whose IMU drifts in height
  // may want 1.
  double wContact = 0.0;
  double wFootSlide = 10.0;      // stable feet keep their world position between frames
  double wPrior = 1.0;           // orientation close to the IMU's
  double wPriorVelocity = 10.0;  // frame-to-frame translation close to the IMU's
  // Metres: Cauchy scale of that velocity prior (0 = quadratic), so a one-frame glitch of
  // the IMU translation is not copied into the fit.
  double priorVelocityScale = 0.02;
  double wMeshToPoints = 1.0;  // Chamfer between visible-mesh samples and human points
  // Share of wMeshToPoints given to the samples-to-points direction: samples with no
  // LiDAR return nearby (dropouts, occluders) bias it, so it is off by default (measured).
  double samplesToPointsShare = 0.0;
  double wBoundary = 100.0;  // overlap frames close to the previous segment's result
  double wPosePrior = 1.0;   // body pose (radians per joint axis) close to the IMU's

  // --- Body pose: which joints the fit may turn away from the IMU pose.
  //     0 = none (root only), 1 = legs and spine (hips, knees, ankles, spine 1-3),
  //     2 = all 23 body joints.
  int poseMode = 1;
  // Outer rounds (the last ones) in which the pose is free: the earlier rounds settle the
  // root with the pose held (much cheaper: the pose derivatives are skipped).
  int poseRounds = 1;

  // --- Start.
  // 1: each frame starts at the IMU translation moved horizontally by the offset between
  // the human points' and the IMU body's centroids (points_init.h); 0: at the IMU's.
  int initFromPoints = 1;

  // --- Data term.
  double robustScale = 0.05;        // metres: Cauchy loss scale of the Chamfer residuals
  double sampleResolution = 0.004;  // radians between mesh sample rays (LiDAR-like)
  int minHumanPoints = 5;           // fewer points in a frame: no data term there
  double maxCorrespondence = 0.3;   // metres: farther nearest neighbours are ignored

  // --- Contact.
  // A sole set is stable (planted) in the IMU motion when its centroid moves slower than
  // stableFootSpeed over stableFootWindow frames on one side of the frame (stable_feet.h)
  // and its lowest vertex is at most stableFootHeight above the local scene plane. The
  // IMU's joint noise moves a planted foot about 10 mm per frame, so the old frame-to-frame
  // test (window 1, 0.1 m/s, no height) found 0-9% of the truth's planted soles; window 3 at
  // 0.2 m/s under 6 cm finds 69-76% at precision 0.57-0.65 (16 s light seeds 1-3, measured).
  double stableFootSpeed = 0.2;    // m/s
  int stableFootWindow = 3;        // frames; 1 = both frame-to-frame steps under the speed
  double stableFootHeight = 0.06;  // metres; 0 = no height test
  // Foot vertices below the local scene plane (in any frame) are pushed up to it. Off by
  // default: on the scene map's planes it lowered penetration (2.3 -> 1.2 mm) but raised
  // G-MPJPE (10.9 -> 19.0 mm) on seed 1; with the windowed marks 0.1 / 0.3 / 1 still cost
  // G-MPJPE 11.0 -> 13.4 / 15.3 / 16.4 mm for penetration 2.5 -> 2.0 / 1.8 / 1.5 mm. With the
  // depth measured into the solid (mesh_floor.h) and the 5 cm band, 1 gives penetration
  // 1.1 -> 0.5 / 0.8 -> 0.4 mm (IMU 0.6 / 0.7) for G-MPJPE 11.0 -> 16.4 / 10.3 -> 13.2 mm on
  // seeds 1 / 2 (measured).
  double wPenetration = 0.0;
  // Metres: a foot vertex deeper than this under its local plane is not pushed: the plane is
  // then another level's (the tread above, beside a foot at a step's edge), not its floor.
  // At w_penetration 1 it changed neither figure on seed 1 (G-MPJPE 16.4 mm either way).
  double penetrationBand = 0.05;
  double contactRadius = 0.3;  // metres: scene points farther from a foot are ignored
  // 1: after the solve, each frame is raised by how deep its foot vertices sit under their
  // level of the scene map (within penetrationBand; floor_lift.h); the pose and the
  // horizontal fit are kept. 16 s seeds 1 / 2 / 3: penetration 1.1 / 0.8 / 0.5 mm -> 0.4 /
  // 0.4 / 0.3 (IMU 0.6 / 0.7 / 1.2) for G-MPJPE 11.0 / 10.3 / 9.7 -> 11.0 / 11.4 / 10.0 mm
  // (measured).
  int liftSunkFeet = 1;
  // Frames: the lift is dilated and averaged over +-this many frames, so it is smooth and
  // never below a frame's own depth. 0 by default: 1 and 2 cost G-MPJPE (12.0 / 12.7 /
  // 10.4 and 13.0 / 13.8 / 10.8 mm on those seeds) for 0.1-0.2 mm less penetration.
  int liftHalfWindow = 0;

  // --- Solver.
  int iterations = 15;  // Ceres iterations per outer round
  int outerRounds = 3;  // correspondence re-association rounds per segment
  int threads = 2;      // Ceres threads (0 = hardware concurrency)

  // Throws InvalidArgument naming the first bad field.
  void check() const;
};

// Reads a preset: a JSON object, or a YAML mapping when the name ends in .yaml/.yml, with
// any of the fields above (snake_case names, see fitPresetJson()). Throws FormatError
// naming the file and the key for unknown keys, wrong types or values check() refuses.
// Fields the file does not name keep `base`'s values.
FitOptions readFitPreset(const std::filesystem::path& path, const FitOptions& base = {});
// Writes every field (atomically), as YAML when the name ends in .yaml/.yml, else JSON.
void writeFitPreset(const std::filesystem::path& path, const FitOptions& options);
// The preset as JSON / YAML text (every field).
std::string fitPresetJson(const FitOptions& options);
std::string fitPresetYaml(const FitOptions& options);
// True when `path` ends in .yaml or .yml (any case).
bool isYamlPresetPath(const std::filesystem::path& path);

}  // namespace s4d::fit
