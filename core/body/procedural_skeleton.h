#pragma once
// Internal to the procedural body: its bones (capsules) and the implicit surface.

#include <vector>

#include <Eigen/Core>

#include "core/body/body_model.h"

namespace s4d::procedural {

// A tapered capsule from joint `owner` towards `child` (a joint, or -1 for an end piece
// such as the fingers or the top of the head). The cross-section is squashed by `squash`
// along world axis `squashAxis` (torso depth, flat hands and feet).
struct Bone {
  int owner;
  int child;
  Eigen::Vector3d a, b;
  double ra, rb;
  int squashAxis = 2;
  double squash = 1.0;
};

const std::vector<Bone>& bones();

// Signed distance-like value of bone `bone` at x (negative inside), and the clamped
// parameter t of x's projection onto the bone's axis.
double boneField(const Bone& bone, const Eigen::Vector3d& x, double* t = nullptr);

// The body's implicit function: smooth minimum of all bone fields.
double bodyField(const Eigen::Vector3d& x);

// Closed triangle mesh of bodyField = 0 on a grid of the given spacing.
void polygonise(double spacing, VertexMatrix& vertices, FaceMatrix& faces);

}  // namespace s4d::procedural
