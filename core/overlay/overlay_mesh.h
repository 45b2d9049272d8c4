#pragma once
// A posed body mesh drawn into a video frame: the wireframe (each edge once, both ends in
// view) or filled triangles facing the camera, shaded by their slant and sorted back to front
// so a plain painter draws them correctly without a depth buffer.

#include <array>
#include <vector>

#include "core/body/body_model.h"
#include "core/overlay/overlay_primitives.h"
#include "core/overlay/overlay_projection.h"

namespace s4d::overlay {

// The unique edges of a triangle mesh (computed once per body model).
std::vector<std::array<int, 2>> meshEdges(const FaceMatrix& faces);

std::vector<Segment2d> projectWireframe(const OverlayCamera& camera, const VertexMatrix& vertices,
                                        const std::vector<std::array<int, 2>>& edges, Rgb colour);

std::vector<Triangle2d> projectFilledMesh(const OverlayCamera& camera, const VertexMatrix& vertices,
                                          const FaceMatrix& faces, Rgb colour);

}  // namespace s4d::overlay
