#pragma once
// A procedural body model in the SMPL layout, generated in code and deterministic, so every
// test and tool (Python included) can use a body without the licensed SMPL file.
//
// Frame as SMPL's template: Y up, the body faces +Z, left is +X, T-pose with the arms out.
// The pelvis joint sits at (0, -0.22, 0.02), the soles near y = -1.18 and the top of the
// head near y = 0.56 (about 1.74 m tall), close to SMPL's mean male template.
//  - surface: the zero level of a smooth union of tapered, partly flattened capsules around
//    the bones, polygonised by marching tetrahedra: one closed genus-0 mesh, triangles wound
//    counter-clockwise seen from outside;
//  - weights: soft nearest-bone weights, each bone's share blended 50/50 into the child
//    (and parent) joint at its ends, so rows sum to 1 and vary smoothly across joints;
//  - J_regressor: per joint, the 32 template vertices nearest to it with least-norm weights
//    that sum to 1 and reproduce the template joint exactly;
//  - shapedirs: 10 linear directions built from per-bone length and radial scales:
//    0 height, 1 girth, 2 leg length, 3 arm length, 4 torso girth, 5 limb girth,
//    6 shoulder width, 7 hip width, 8 head size, 9 torso length (about 5% per unit beta);
//  - posedirs: a small corrective bulge (1 cm at 90 degrees) along the normal of vertices
//    blended between a joint and its parent, proportional to (1 - cos angle) of that joint.

#include <filesystem>

#include "core/body/body_model.h"

namespace s4d {

struct ProceduralBodyOptions {
  double gridSpacing = 0.03;      // metres; smaller gives more vertices (0.03: about 8000)
  double correctiveBulge = 0.01;  // metres of posedirs bulge at a right angle; 0 = none
};

// The 24 template joints (SMPL order and kinematic tree).
const JointMatrix& proceduralTemplateJoints();

BodyModel makeProceduralBodyModel(const ProceduralBodyOptions& options = {});
// Writes makeProceduralBodyModel(options) as an SMPL-layout .npz (float64).
void writeProceduralBodyModel(const std::filesystem::path& path,
                              const ProceduralBodyOptions& options = {});

}  // namespace s4d
