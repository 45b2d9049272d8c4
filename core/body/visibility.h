#pragma once
// What a LiDAR at a viewpoint sees of a body mesh: vertex normals, faces visible from the
// viewpoint (front-facing and not hidden behind other faces) and points sampled on the
// visible surface at a LiDAR-like angular density.
//
// The test runs in a spherical frame centred at the viewpoint and looking at the mesh's
// centroid: azimuth/elevation cells of the given angular resolution, one exact ray per
// cell centre (Moller-Trumbore) against the front faces, nearest hit kept (a z-buffer).

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/body/body_model.h"

namespace s4d {

// Area-weighted vertex normals (unit length; zero for unused vertices).
VertexMatrix vertexNormals(const VertexMatrix& vertices, const FaceMatrix& faces);

struct VisibilityOptions {
  double angularResolution = 0.002;  // radians per z-buffer cell (about 0.11 degrees)
  double depthTolerance = 0.01;      // metres: a face is visible if no nearer than this is hit
};

// One flag per face: true when front-facing and not occluded from `viewpoint`.
std::vector<bool> visibleFaces(const VertexMatrix& vertices, const FaceMatrix& faces,
                               const Eigen::Vector3d& viewpoint,
                               const VisibilityOptions& options = {});

struct LidarSamplingOptions {
  double azimuthResolution = 0.0035;    // radians between rays horizontally (0.2 degrees)
  double elevationResolution = 0.0035;  // radians between rays vertically
};

struct SurfaceSample {
  Eigen::Vector3d point;
  int face;
};
// First hits of a grid of rays from `viewpoint` (one per angular cell) on the mesh.
std::vector<SurfaceSample> sampleVisibleSurface(const VertexMatrix& vertices,
                                                const FaceMatrix& faces,
                                                const Eigen::Vector3d& viewpoint,
                                                const LidarSamplingOptions& options = {});

}  // namespace s4d
