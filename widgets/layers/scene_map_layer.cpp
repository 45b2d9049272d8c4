#include "widgets/layers/scene_map_layer.h"

#include "core/pointcloud/scene_lod.h"

namespace s4d::ui {

int chooseLodLevel(const std::vector<std::size_t>& levelPoints, std::size_t budget) {
  for (std::size_t i = 0; i < levelPoints.size(); ++i)
    if (levelPoints[i] <= budget) return static_cast<int>(i);
  return levelPoints.empty() ? -1 : static_cast<int>(levelPoints.size()) - 1;
}

SceneMapLayer::SceneMapLayer(vtkRenderer* renderer, SceneMapLayerOptions options)
    : options_(options), cloud_(renderer, QStringLiteral("Scene map")) {
  cloud_.setPointSize(options_.pointSize);
  cloud_.setColourBy(PointCloudLayer::ColourBy::Height);
}

void SceneMapLayer::setLod(std::shared_ptr<const SceneLod> lod) {
  lod_ = std::move(lod);
  level_ = -1;
  upload();
}

void SceneMapLayer::setPointBudget(std::size_t points) {
  options_.pointBudget = points;
  upload();
}

float SceneMapLayer::voxelSize() const {
  return level_ >= 0 ? lod_->levels[static_cast<std::size_t>(level_)].voxelSize : 0.0f;
}

void SceneMapLayer::upload() {
  if (!lod_) {
    level_ = -1;
    cloud_.clear();
    return;
  }
  std::vector<std::size_t> sizes;
  for (const auto& l : lod_->levels) sizes.push_back(l.cloud.size());
  const int wanted = chooseLodLevel(sizes, options_.pointBudget);
  if (wanted == level_ && wanted >= 0) return;
  level_ = wanted;
  if (level_ < 0) {
    cloud_.clear();
    return;
  }
  cloud_.setCloud(lod_->levels[static_cast<std::size_t>(level_)].cloud, level_);
}

}  // namespace s4d::ui
