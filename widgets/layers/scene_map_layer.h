#pragma once
// The scene map drawn from its levels of detail: the finest level whose point count fits the
// budget is uploaded once when the map is set, so orbiting a 20M-point map draws a bounded
// number of points per frame. The map is static: nothing is re-uploaded per frame.

#include <QColor>
#include <QString>
#include <cstddef>
#include <memory>
#include <vector>

#include "widgets/layers/point_cloud_layer.h"

namespace s4d {
struct SceneLod;
}

namespace s4d::ui {

struct SceneMapLayerOptions {
  std::size_t pointBudget = 1'500'000;  // points drawn; keeps a software/VM GL interactive
  float pointSize = 1.5f;
};

// Index of the finest level (levels ordered finest first) with at most `budget` points;
// the coarsest level when none fits; -1 when there are no levels.
int chooseLodLevel(const std::vector<std::size_t>& levelPoints, std::size_t budget);

class SceneMapLayer {
 public:
  SceneMapLayer(vtkRenderer* renderer, SceneMapLayerOptions options = {});

  // Keeps `lod` alive (the picker reads the drawn level's points). Null clears the layer.
  void setLod(std::shared_ptr<const SceneLod> lod);
  void clear() { setLod(nullptr); }
  void setPointBudget(std::size_t points);  // re-chooses the level (uploads again if it changes)

  int level() const { return level_; }  // -1 when empty
  std::size_t pointCount() const { return cloud_.pointCount(); }
  float voxelSize() const;
  const SceneLod* lod() const { return lod_.get(); }

  void setVisible(bool visible) { cloud_.setVisible(visible); }
  bool visible() const { return cloud_.visible(); }
  void setColourBy(PointCloudLayer::ColourBy mode) { cloud_.setColourBy(mode); }
  void setSolidColour(const QColor& colour) { cloud_.setSolidColour(colour); }
  vtkActor* actor() const { return cloud_.actor(); }
  PointCloudLayer* cloudLayer() { return &cloud_; }  // e.g. to bound what is drawn

 private:
  void upload();

  SceneMapLayerOptions options_;
  PointCloudLayer cloud_;
  std::shared_ptr<const SceneLod> lod_;
  int level_ = -1;
};

}  // namespace s4d::ui
