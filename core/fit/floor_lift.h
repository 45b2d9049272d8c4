#pragma once
// The fit's last step: a frame whose foot vertices sit under the scene's floor is raised
// until none does. The solve trades a few millimetres of foot depth for the data and prior
// terms (its feet end up 5-10 mm deep over whole steps on generated sequences), and a hinge
// inside the solve bent the legs instead (G-MPJPE 11.0 -> 16.4 mm, fit_options.h); moving
// the root up by the measured depth keeps the pose and the horizontal fit.

#include <vector>

#include <Eigen/Core>

#include "core/fit/scene_index.h"

namespace s4d::fit {

struct FloorLiftOptions {
  double radius = 0.3;      // metres: scene points farther from a foot vertex are ignored
  double band = 0.05;       // metres: a vertex deeper than this is under another level's plane
  double minNormalZ = 0.8;  // only planes within about 37 degrees of level hold a foot up
  double levelBand = 0.03;  // metres: scene points this close in height form the foot's level
  int halfWindow = 0;       // frames: the lift is dilated, then averaged over +-halfWindow
};

// How far (metres, >= 0) the vertices must move straight up so that none lies under its
// local floor plane (SceneIndex::levelPlane: through the mean of the level's points, so one
// noisy point does not raise the foot); vertices with no level plane near them, or deeper
// than the band, do not count.
double sunkDepth(const SceneIndex& scene, const std::vector<Eigen::Vector3d>& footVertices,
                 const FloorLiftOptions& options = {});

// Smooths per-frame depths into per-frame lifts without falling below any frame's own
// depth: the running maximum over +-halfWindow frames, then its running mean over as many.
// Every output is >= its input, a constant stays constant, and a lone spike is spread into
// a ramp instead of a one-frame jump.
std::vector<double> smoothLift(const std::vector<double>& depths, int halfWindow);

}  // namespace s4d::fit
