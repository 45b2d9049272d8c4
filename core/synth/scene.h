#pragma once
// The synthetic scene: analytic primitives (oriented boxes, vertical cylinders) that can be
// ray cast exactly, plus the layout used by the generator (ground, stairs up to a platform,
// a ramp down from it, walls, crates, trees). World is Z-up, metres.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace s4d::synth {

struct OrientedBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d halfExtent = Eigen::Vector3d::Ones();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: box axes in world
  std::uint32_t color = 0x808080;                      // 0xRRGGBB albedo
  bool checker = false;  // top face drawn as a checkerboard (visual texture for the video)
};

struct VerticalCylinder {
  Eigen::Vector2d axisXY = Eigen::Vector2d::Zero();
  double zMin = 0, zMax = 1, radius = 0.2;
  std::uint32_t color = 0x6b4f2a;
};

struct RayHit {
  double distance = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, facing against the ray
  std::uint32_t color = 0;
  int primitive = -1;  // index over boxes then cylinders
};

// Triangles with one colour per face (the scene mesh; the performer for the renderer).
struct FaceColoredMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<std::uint32_t> faceColors;  // 0xRRGGBB, one per face
};

class Scene {
 public:
  std::vector<OrientedBox> boxes;
  std::vector<VerticalCylinder> cylinders;

  // Nearest hit along origin + t * direction (direction unit) with tMin < t < tMax.
  std::optional<RayHit> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                  double tMin, double tMax) const;
  // Walkable surfaces (ground, stairs, platform, ramp) lie below this height; tree crowns
  // and wall tops above it. Support searches start here so a step is never missed.
  static constexpr double kMaxSupportHeight = 2.0;
  // Height of the walkable surface under (x, y): the highest top below `below`.
  double heightAt(double x, double y, double below = kMaxSupportHeight) const;
  // True when p lies strictly inside some primitive other than `exclude` (by more than margin).
  bool inside(const Eigen::Vector3d& p, int exclude, double margin = 1e-3) const;

  // Surfaces as triangles no larger than maxEdge (so a pinhole rasterizer and a checker
  // texture stay accurate); ground tiles alternate colours.
  FaceColoredMesh triangulate(double maxEdge = 1.0) const;
};

// Key places of the default layout, used by the performer's script.
struct SceneLayout {
  double stairsX0 = 7.6, stairsX1 = 10.0;  // stairs climb along +x
  double stairsY0 = 5.0, stairsY1 = 9.0;
  double platformX1 = 13.0, platformHeight = 1.2;
  int stairSteps = 8;
  double rampX1 = 19.0;  // ramp runs down along +x from the platform
  double groundHalfSize = 30.0;
};

Scene buildDefaultScene(const SceneLayout& layout = {});

}  // namespace s4d::synth
