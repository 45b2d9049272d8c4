#pragma once
// Feeds the 3D view's layers beyond the LiDAR frame from the playhead: the scene map (LOD),
// the scene's surface mesh (static, uploaded once), the performer's highlighted points, the SMPL
// bodies (IMU, fitted, ground truth), the performer's trajectory, the camera frustum; owns the
// layer panel's state, the follow-the-performer camera and the point picker. Sources load once per
// sequence on a worker (pipeline::loadSceneLayerData); bodies are skinned per frame on a second
// worker (newest frame wins), so the GUI thread only copies vertices into the existing VTK arrays.

#include <QObject>
#include <QPointer>
#include <QString>
#include <QVector3D>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "core/pipeline/scene_layer_data.h"

class QAction;

namespace s4d {
class Sequence;
class CancellableJobContext;
}  // namespace s4d

namespace s4d::ui {
class ViewportWidget;
class LayerPanel;
class PointCloudLayer;
class TrajectoryLayer;
class SceneMapLayer;
class SceneMeshLayer;
class BodyMeshLayer;
class HumanPointsLayer;
class CameraFrustumLayer;
class ViewportPicker;
class LatestRequestWorker;
class InteractionDetail;
}  // namespace s4d::ui

namespace s4d::app {

class ActionRegistry;

struct SceneLayerIds {
  static inline const QString scene = "scene", lidar = "lidar", human = "human",
                              imuBody = "body.imu", fittedBody = "body.fitted",
                              truthBody = "body.truth", sensorTrajectory = "traj.sensor",
                              performerTrajectory = "traj.performer", frustum = "frustum",
                              sceneMesh = "mesh";
};

class SceneLayersController : public QObject {
  Q_OBJECT
 public:
  // `lidar` and `sensorTrajectory` belong to the caller (SequenceViewController); `panel`
  // may be null (tests).
  SceneLayersController(ui::ViewportWidget* viewport, ui::LayerPanel* panel,
                        ui::PointCloudLayer* lidar, ui::TrajectoryLayer* sensorTrajectory,
                        QObject* parent = nullptr, pipeline::SceneLayerDataOptions options = {});
  ~SceneLayersController() override;

  void setSequence(std::shared_ptr<const Sequence> sequence);
  void clear();
  void setFrame(int lidarFrame);  // the playhead moved

  void setLayerVisible(const QString& id, bool visible);
  bool layerVisible(const QString& id) const;
  void setLayerColour(const QString& id, const QColor& colour);
  void setLidarColourBy(int mode);  // PointCloudLayer::ColourBy as int
  void setFollowPerformer(bool follow);
  bool followPerformer() const { return follow_; }

  // View actions (layer toggles, follow, colour-by) with their default shortcuts.
  void registerActions(ActionRegistry& registry);

  // The project's accepted fits as the "fitted (accepted)" body (null or empty: none).
  void setAcceptedFitMotion(std::shared_ptr<const pipeline::FrameMotion> fitted);
  bool hasAcceptedFit() const { return fitted_ && !fitted_->empty(); }

  // The calibration the frustum is drawn with: the project's calib.intrinsics /
  // calib.extrinsics where stored, else the dataset's (the review panes pass what the video
  // overlays use, re-read on every project change). Until called: the label file's RGB_info.
  void setCalibration(const std::optional<CameraIntrinsics>& camera,
                      const Eigen::Matrix4d& lidarToCamera);
  const std::optional<CameraIntrinsics>& frustumCamera() const;
  const Eigen::Matrix4d& frustumLidarToCamera() const;

  // Colours the performer's trajectory by a per-pose value other than speed (e.g. the
  // evaluation's error): the layer panel row and the colour bar name `quantity` and `unit`.
  // Empty values go back to speed.
  void setPerformerTrajectoryValues(std::vector<double> values, const QString& quantity,
                                    const QString& unit);
  const QString& performerTrajectoryQuantity() const { return performerQuantity_; }

  const pipeline::SceneLayerData* data() const { return data_.get(); }
  ui::SceneMapLayer* sceneMap() const { return scene_.get(); }
  ui::SceneMeshLayer* sceneMesh() const { return mesh_.get(); }
  ui::HumanPointsLayer* humanPoints() const { return human_.get(); }
  ui::BodyMeshLayer* imuBody() const { return imuBody_.get(); }
  ui::BodyMeshLayer* fittedBody() const { return fittedBody_.get(); }
  ui::BodyMeshLayer* truthBody() const { return truthBody_.get(); }
  ui::TrajectoryLayer* performerTrajectory() const { return performerTraj_.get(); }
  ui::CameraFrustumLayer* frustum() const { return frustum_.get(); }
  ui::ViewportPicker* picker() const;
  // Bounds the points drawn while the playhead or camera moves (the LiDAR frame and the map).
  ui::InteractionDetail* interactionDetail() const { return detail_.get(); }
  // Blocks until loading and skinning are idle (tests only), then delivers their results.
  void waitForIdle();
  // The bodies of the current frame were asked of the worker and have not been shown yet.
  bool bodiesPending() const { return bodyFrameRequested_ >= 0; }

 signals:
  void dataLoaded();
  void bodiesShown(int frame);
  void statusMessage(const QString& text, int timeoutMs);
  void pointPicked(QVector3D point, QString layer);

 private:
  void onDataLoaded(std::shared_ptr<const pipeline::SceneLayerData> data, qulonglong generation);
  void onBodies(std::shared_ptr<const pipeline::BodyMeshes> bodies, qulonglong generation);
  void applyFrame();
  void followTo(const Eigen::Vector3d& target);
  void addPanelRows();
  void requestRender();
  void showPerformerSpeed();

  ui::ViewportWidget* viewport_;
  ui::LayerPanel* panel_;
  ui::PointCloudLayer* lidar_;
  ui::TrajectoryLayer* sensorTraj_;
  pipeline::SceneLayerDataOptions options_;
  std::unique_ptr<ui::SceneMapLayer> scene_;
  std::unique_ptr<ui::SceneMeshLayer> mesh_;
  std::unique_ptr<ui::HumanPointsLayer> human_;
  std::unique_ptr<ui::BodyMeshLayer> imuBody_, fittedBody_, truthBody_;
  std::unique_ptr<ui::TrajectoryLayer> performerTraj_;
  std::unique_ptr<ui::CameraFrustumLayer> frustum_;
  QPointer<ui::ViewportPicker> picker_;  // a child of the viewport
  std::unique_ptr<ui::LatestRequestWorker> loadWorker_, bodyWorker_;
  std::unique_ptr<ui::InteractionDetail> detail_;  // after the layers: goes first
  std::shared_ptr<CancellableJobContext> loadJob_;
  std::shared_ptr<const Sequence> sequence_;
  std::shared_ptr<const pipeline::SceneLayerData> data_;
  std::shared_ptr<const pipeline::FrameMotion> fitted_;  // read by the body worker (guarded)
  mutable std::mutex fittedMutex_;
  // setCalibration's camera (replaces the label file's once set).
  std::optional<std::pair<std::optional<CameraIntrinsics>, Eigen::Matrix4d>> calibration_;
  QString performerQuantity_;
  std::map<QString, bool> visible_;
  std::map<QString, QAction*> toggles_;
  qulonglong generation_ = 0;
  int frame_ = -1;
  int bodyFrameRequested_ = -1;  // -1: none outstanding
  int lidarColourBy_ = 0;
  bool follow_ = false;
  bool hasFollowAnchor_ = false;
  Eigen::Vector3d followAnchor_ = Eigen::Vector3d::Zero();
};

}  // namespace s4d::app
