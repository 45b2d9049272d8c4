#pragma once
// PLY files (ascii, binary_little_endian, binary_big_endian): vertex properties
// (float/double x y z, intensity / scalar_intensity, ring, time, red green blue) into a
// PointCloud, plus face lists (vertex_indices) into a TriangleMesh. Other elements and
// properties are skipped.

#include <filesystem>
#include <string>

#include "core/model/point_cloud.h"
#include "core/pointcloud/ply_header.h"
#include "core/pointcloud/triangle_mesh.h"

namespace s4d {

// Vertices as a point cloud (faces are skipped, not parsed).
PointCloud readPlyCloud(const std::filesystem::path& path);
// Vertices, colours and faces; polygons become triangle fans; every index is checked.
TriangleMesh readPlyMesh(const std::filesystem::path& path);

// From bytes in memory; `name` is used in errors. faces may be null (skipped).
PointCloud decodePly(const std::string& name, const std::uint8_t* data, std::size_t size,
                     std::vector<std::array<std::uint32_t, 3>>* faces);

// Cloud: float x y z, then float intensity, ushort ring, double time, uchar red green blue
// when the cloud has them. Mesh: float x y z [uchar red green blue], face list uchar uint
// vertex_indices. Files are replaced atomically; InvalidArgument on inconsistent input.
void writePly(const std::filesystem::path& path, const PointCloud& cloud,
              PlyEncoding encoding = PlyEncoding::BinaryLittleEndian);
void writePly(const std::filesystem::path& path, const TriangleMesh& mesh,
              PlyEncoding encoding = PlyEncoding::BinaryLittleEndian);

}  // namespace s4d
