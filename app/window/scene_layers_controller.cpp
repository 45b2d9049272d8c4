#include "app/window/scene_layers_controller.h"

#include <vtkCamera.h>
#include <vtkRenderer.h>
#include <QAction>
#include <QCoreApplication>
#include <QMetaObject>

#include "app/window/action_registry.h"
#include "core/base/job.h"
#include "core/pointcloud/scene_lod.h"
#include "core/sequence/sequence.h"
#include "widgets/common/latest_request_worker.h"
#include "widgets/layers/body_mesh_layer.h"
#include "widgets/layers/camera_frustum_layer.h"
#include "widgets/layers/human_points_layer.h"
#include "widgets/layers/point_cloud_layer.h"
#include "widgets/layers/scene_map_layer.h"
#include "widgets/layers/scene_mesh_layer.h"
#include "widgets/layers/trajectory_layer.h"
#include "widgets/panels/layer_panel.h"
#include "widgets/viewport/interaction_detail.h"
#include "widgets/viewport/viewport_picker.h"
#include "widgets/viewport/viewport_widget.h"

namespace s4d::app {
namespace {

const QStringList kColourByNames = {QObject::tr("height"), QObject::tr("intensity"),
                                    QObject::tr("ring"), QObject::tr("one colour")};

QString formatPoint(const QVector3D& p) {
  return QString("%1, %2, %3").arg(p.x(), 0, 'f', 3).arg(p.y(), 0, 'f', 3).arg(p.z(), 0, 'f', 3);
}

}  // namespace

SceneLayersController::SceneLayersController(ui::ViewportWidget* viewport, ui::LayerPanel* panel,
                                             ui::PointCloudLayer* lidar,
                                             ui::TrajectoryLayer* sensorTrajectory, QObject* parent,
                                             pipeline::SceneLayerDataOptions options)
    : QObject(parent),
      viewport_(viewport),
      panel_(panel),
      lidar_(lidar),
      sensorTraj_(sensorTrajectory),
      options_(std::move(options)),
      loadWorker_(std::make_unique<ui::LatestRequestWorker>()),
      bodyWorker_(std::make_unique<ui::LatestRequestWorker>()) {
  vtkRenderer* r = viewport_->renderer();
  scene_ = std::make_unique<ui::SceneMapLayer>(r);
  mesh_ = std::make_unique<ui::SceneMeshLayer>(r);
  human_ = std::make_unique<ui::HumanPointsLayer>(r);
  imuBody_ = std::make_unique<ui::BodyMeshLayer>(r, tr("IMU body"), QColor(90, 160, 255));
  fittedBody_ =
      std::make_unique<ui::BodyMeshLayer>(r, tr("fitted (accepted)"), QColor(250, 170, 60));
  truthBody_ =
      std::make_unique<ui::BodyMeshLayer>(r, tr("Ground-truth body"), QColor(120, 220, 120));
  performerTraj_ = std::make_unique<ui::TrajectoryLayer>(r, QColor(255, 120, 200));
  performerTraj_->setScalarBarPosition(0.9, 0.4);
  frustum_ = std::make_unique<ui::CameraFrustumLayer>(r);
  sensorTraj_->setScalarBarPosition(0.9, 0.05);
  for (const QString& id :
       {SceneLayerIds::scene, SceneLayerIds::lidar, SceneLayerIds::human, SceneLayerIds::imuBody,
        SceneLayerIds::fittedBody, SceneLayerIds::truthBody, SceneLayerIds::sensorTrajectory,
        SceneLayerIds::performerTrajectory, SceneLayerIds::frustum, SceneLayerIds::sceneMesh})
    visible_[id] = true;
  detail_ = std::make_unique<ui::InteractionDetail>(viewport_);
  detail_->addLayer(lidar_);
  detail_->addLayer(scene_->cloudLayer());
  picker_ = new ui::ViewportPicker(viewport_);
  picker_->addTarget(scene_->actor(), tr("scene map"));
  picker_->addTarget(lidar_->actor(), tr("LiDAR frame"));
  connect(picker_, &ui::ViewportPicker::pointPicked, this,
          [this](QVector3D p, QString layer, qlonglong index) {
            emit statusMessage(
                tr("selected %1 point #%2: %3").arg(layer).arg(index).arg(formatPoint(p)), 0);
            emit pointPicked(p, layer);
          });
  connect(picker_, &ui::ViewportPicker::pointHovered, this, [this](QVector3D p, QString layer) {
    emit statusMessage(tr("%1: %2").arg(layer, formatPoint(p)), 2000);
  });
  if (panel_) addPanelRows();
}

SceneLayersController::~SceneLayersController() {
  if (loadJob_) loadJob_->cancel();
  loadWorker_.reset();  // join before the layers go
  bodyWorker_.reset();
  delete picker_.data();  // it points at this controller's layers
}

void SceneLayersController::addPanelRows() {
  panel_->addLayer(SceneLayerIds::scene, tr("Scene map"), QColor(200, 200, 200), true);
  panel_->addLayer(SceneLayerIds::sceneMesh, tr("Scene mesh"), mesh_->colour(), true);
  panel_->addLayer(SceneLayerIds::lidar, tr("LiDAR frame"), QColor(230, 230, 230), true);
  panel_->addLayer(SceneLayerIds::human, tr("Performer points"), human_->colour(), true);
  panel_->addLayer(SceneLayerIds::imuBody, imuBody_->name(), imuBody_->colour(), true);
  panel_->addLayer(SceneLayerIds::fittedBody, fittedBody_->name(), fittedBody_->colour(), true);
  panel_->addLayer(SceneLayerIds::truthBody, truthBody_->name(), truthBody_->colour(), true);
  panel_->addLayer(SceneLayerIds::sensorTrajectory, tr("LiDAR trajectory (speed)"),
                   sensorTraj_->colour(), true);
  panel_->addLayer(SceneLayerIds::performerTrajectory, tr("Performer trajectory (speed)"),
                   performerTraj_->colour(), true);
  panel_->addLayer(SceneLayerIds::frustum, tr("Camera frustum"), frustum_->colour(), true);
  panel_->setLayerAvailable(SceneLayerIds::fittedBody, false, tr("no fitted motion yet"));
  panel_->setLayerAvailable(SceneLayerIds::sceneMesh, false, tr("no scene mesh"));
  panel_->setColourByChoices(kColourByNames, 0);
  connect(panel_, &ui::LayerPanel::visibilityToggled, this,
          &SceneLayersController::setLayerVisible);
  connect(panel_, &ui::LayerPanel::colourChosen, this, &SceneLayersController::setLayerColour);
  connect(panel_, &ui::LayerPanel::colourByChosen, this, &SceneLayersController::setLidarColourBy);
}

void SceneLayersController::registerActions(ActionRegistry& registry) {
  const std::pair<QString, QString> layers[] = {
      {SceneLayerIds::scene, tr("Show scene map")},
      {SceneLayerIds::lidar, tr("Show LiDAR frame")},
      {SceneLayerIds::human, tr("Show performer points")},
      {SceneLayerIds::imuBody, tr("Show IMU body")},
      {SceneLayerIds::fittedBody, tr("Show fitted body")},
      {SceneLayerIds::truthBody, tr("Show ground-truth body")},
      {SceneLayerIds::sensorTrajectory, tr("Show LiDAR trajectory")},
      {SceneLayerIds::performerTrajectory, tr("Show performer trajectory")},
      {SceneLayerIds::frustum, tr("Show camera frustum")},
      {SceneLayerIds::sceneMesh, tr("Show scene mesh")}};
  // Default shortcuts only where no other action has them already.
  auto freeKey = [&registry](const QString& text) {
    const QKeySequence key(text);
    return registry.actionForShortcut(key) ? QKeySequence() : key;
  };
  int key = 1;
  for (const auto& [id, text] : layers) {
    // Ctrl+Alt+1..9 in panel order; the mesh (added later) keeps the others' keys.
    const QString shortcut =
        id == SceneLayerIds::sceneMesh ? QString("Ctrl+Alt+M") : QString("Ctrl+Alt+%1").arg(key++);
    QAction* a = registry.add("layer." + id, text, tr("Layers"), freeKey(shortcut));
    a->setCheckable(true);
    a->setChecked(visible_[id]);
    connect(a, &QAction::toggled, this, [this, id = id](bool on) { setLayerVisible(id, on); });
    toggles_[id] = a;
  }
  QAction* follow =
      registry.add("view.follow", tr("Follow the performer"), tr("View"), freeKey("Ctrl+4"));
  follow->setCheckable(true);
  connect(follow, &QAction::toggled, this, &SceneLayersController::setFollowPerformer);
  toggles_["follow"] = follow;
  QAction* colour = registry.add("layer.lidarColour", tr("Next LiDAR colouring"), tr("Layers"),
                                 freeKey("Shift+C"));
  connect(colour, &QAction::triggered, this, [this] {
    const int next = (lidarColourBy_ + 1) % kColourByNames.size();
    setLidarColourBy(next);
    emit statusMessage(tr("LiDAR frame coloured by %1").arg(kColourByNames[next]), 2000);
  });
  QAction* unpick = registry.add("view.clearSelection", tr("Clear the selected point"), tr("View"),
                                 freeKey("Ctrl+Alt+0"));
  connect(unpick, &QAction::triggered, picker_.data(), &ui::ViewportPicker::clearSelection);
}

void SceneLayersController::setSequence(std::shared_ptr<const Sequence> sequence) {
  clear();
  sequence_ = std::move(sequence);
  if (!sequence_) return;
  const qulonglong generation = ++generation_;
  sensorTraj_->setScalars(ui::trajectorySpeeds(sequence_->lidarTrajectory()),
                          tr("LiDAR speed (m/s)"));
  loadJob_ = std::make_shared<CancellableJobContext>();
  loadWorker_->setHandler([this, seq = sequence_, job = loadJob_, options = options_,
                           generation](int) {
    try {
      pipeline::SceneLayerData loaded = pipeline::loadSceneLayerData(*seq, options, *job);
      if (loaded.sceneMesh) loaded.sceneMeshNormals = ui::meshVertexNormals(*loaded.sceneMesh);
      auto data = std::make_shared<const pipeline::SceneLayerData>(std::move(loaded));
      QMetaObject::invokeMethod(
          this, [this, data, generation] { onDataLoaded(data, generation); }, Qt::QueuedConnection);
    } catch (const Cancelled&) {
    }
  });
  loadWorker_->request(0);
  emit statusMessage(tr("Loading the scene map and bodies..."), 3000);
}

void SceneLayersController::clear() {
  ++generation_;
  if (loadJob_) loadJob_->cancel();
  loadWorker_->setHandler({});  // waits for a cancelled load to unwind
  bodyWorker_->setHandler({});
  loadJob_.reset();
  data_.reset();
  setAcceptedFitMotion(nullptr);
  sequence_.reset();
  frame_ = -1;
  bodyFrameRequested_ = -1;
  hasFollowAnchor_ = false;
  scene_->clear();
  mesh_->clear();
  human_->clear();
  for (auto* body : {imuBody_.get(), fittedBody_.get(), truthBody_.get()}) body->clear();
  performerTraj_->setTrajectory({});
  performerQuantity_.clear();
  calibration_.reset();
  frustum_->clear();
  picker_->clearSelection();
}

void SceneLayersController::onDataLoaded(std::shared_ptr<const pipeline::SceneLayerData> data,
                                         qulonglong generation) {
  if (generation != generation_) return;  // a newer sequence replaced it
  data_ = std::move(data);
  scene_->setLod(data_->sceneLod);
  try {
    mesh_->setMesh(data_->sceneMesh, data_->sceneMeshNormals);
  } catch (const std::exception& e) {
    mesh_->clear();
    emit statusMessage(tr("scene mesh %1: %2")
                           .arg(QString::fromStdString(data_->sceneMeshPath.string()), e.what()),
                       10000);
  }
  if (data_->bodyModel) {
    const auto& model = *data_->bodyModel;
    for (auto* body : {imuBody_.get(), fittedBody_.get(), truthBody_.get()})
      body->setTopology(model.faces(), model.vertexCount());
  }
  performerTraj_->setTrajectory(data_->performerTrajectory);
  showPerformerSpeed();
  if (panel_) {
    panel_->setLayerAvailable(SceneLayerIds::scene, data_->sceneLod != nullptr, tr("no scene map"));
    panel_->setLayerAvailable(SceneLayerIds::sceneMesh, mesh_->faceCount() > 0,
                              tr("no lidar_data/<seq>_mesh.ply (map --mesh writes it)"));
    panel_->setLayerAvailable(SceneLayerIds::imuBody, !data_->imu.empty(),
                              tr("no IMU motion in the labels"));
    panel_->setLayerAvailable(SceneLayerIds::truthBody, !data_->truth.empty(),
                              tr("no ground_truth/smpl_gt.npz"));
    panel_->setLayerAvailable(SceneLayerIds::frustum, frustumCamera().has_value(),
                              tr("no camera calibration (RGB_info or the project's)"));
  }
  bodyWorker_->setHandler([this, data = data_, generation](int frame) {
    std::shared_ptr<const pipeline::FrameMotion> fitted;
    {
      std::lock_guard lock(fittedMutex_);
      fitted = fitted_;
    }
    auto bodies = std::make_shared<const pipeline::BodyMeshes>(
        pipeline::bodiesAt(*data, frame, fitted.get()));
    QMetaObject::invokeMethod(
        this, [this, bodies, generation] { onBodies(bodies, generation); }, Qt::QueuedConnection);
  });
  if (!data_->problems.empty())
    emit statusMessage(QString::fromStdString(data_->problems.front()), 10000);
  applyFrame();
  emit dataLoaded();
}

void SceneLayersController::setFrame(int lidarFrame) {
  if (lidarFrame != frame_) detail_->moved();
  frame_ = lidarFrame;
  applyFrame();
}

void SceneLayersController::applyFrame() {
  if (!data_ || !sequence_ || frame_ < 0) return;
  const auto f = static_cast<std::size_t>(frame_);
  static const std::vector<Eigen::Vector3f> kNone;
  human_->setPoints(f < data_->humanPoints.size() ? data_->humanPoints[f] : kNone, frame_);
  const auto& camera = frustumCamera();
  const auto pose =
      camera ? pipeline::cameraPoseAt(frustumLidarToCamera(), sequence_->lidarTrajectory(), frame_)
             : std::nullopt;
  if (pose)
    frustum_->setCamera(*camera, *pose, frame_);
  else
    frustum_->clear();
  const int p = f < data_->performerIndex.size() ? data_->performerIndex[f] : -1;
  performerTraj_->setCurrentIndex(p);
  if (follow_ && p >= 0)
    followTo(data_->performerTrajectory[static_cast<std::size_t>(p)].translation);
  const bool wantBodies = (visible_[SceneLayerIds::imuBody] && !data_->imu.empty()) ||
                          (visible_[SceneLayerIds::truthBody] && !data_->truth.empty()) ||
                          (visible_[SceneLayerIds::fittedBody] && hasAcceptedFit());
  bodyFrameRequested_ = wantBodies ? frame_ : -1;
  if (wantBodies) bodyWorker_->request(frame_);
  requestRender();
}

void SceneLayersController::onBodies(std::shared_ptr<const pipeline::BodyMeshes> bodies,
                                     qulonglong generation) {
  if (generation != generation_) return;
  if (bodies->frame == bodyFrameRequested_) bodyFrameRequested_ = -1;
  auto show = [&](ui::BodyMeshLayer& layer, const std::optional<VertexMatrix>& v) {
    if (v)
      layer.setVertices(*v, bodies->frame);
    else
      layer.clearFrame();
  };
  show(*imuBody_, bodies->imu);
  show(*truthBody_, bodies->truth);
  show(*fittedBody_, bodies->fitted);
  requestRender();
  emit bodiesShown(bodies->frame);
}

void SceneLayersController::setAcceptedFitMotion(
    std::shared_ptr<const pipeline::FrameMotion> fitted) {
  {
    std::lock_guard lock(fittedMutex_);
    fitted_ = std::move(fitted);
  }
  if (panel_)
    panel_->setLayerAvailable(SceneLayerIds::fittedBody, hasAcceptedFit(),
                              tr("no accepted fit in the project"));
  if (!hasAcceptedFit()) fittedBody_->clearFrame();
  applyFrame();
}

void SceneLayersController::setCalibration(const std::optional<CameraIntrinsics>& camera,
                                           const Eigen::Matrix4d& lidarToCamera) {
  calibration_.emplace(camera, lidarToCamera);
  if (panel_ && data_)
    panel_->setLayerAvailable(SceneLayerIds::frustum, camera.has_value(),
                              tr("no camera calibration (RGB_info or the project's)"));
  applyFrame();
}

const std::optional<CameraIntrinsics>& SceneLayersController::frustumCamera() const {
  static const std::optional<CameraIntrinsics> kNone;
  if (calibration_) return calibration_->first;
  return data_ ? data_->intrinsics : kNone;
}

const Eigen::Matrix4d& SceneLayersController::frustumLidarToCamera() const {
  static const Eigen::Matrix4d kIdentity = Eigen::Matrix4d::Identity();
  if (calibration_) return calibration_->second;
  return data_ ? data_->lidarToCamera : kIdentity;
}

void SceneLayersController::setPerformerTrajectoryValues(std::vector<double> values,
                                                         const QString& quantity,
                                                         const QString& unit) {
  if (values.empty() || quantity.isEmpty()) return showPerformerSpeed();
  performerQuantity_ = quantity;
  performerTraj_->setScalars(std::move(values), tr("performer %1 (%2)").arg(quantity, unit));
  if (panel_)
    panel_->setLayerName(SceneLayerIds::performerTrajectory,
                         tr("Performer trajectory (%1)").arg(quantity));
  requestRender();
}

void SceneLayersController::showPerformerSpeed() {
  performerQuantity_ = tr("speed");
  static const Trajectory kNone;
  const Trajectory& traj = data_ ? data_->performerTrajectory : kNone;
  performerTraj_->setScalars(ui::trajectorySpeeds(traj), tr("performer speed (m/s)"));
  if (panel_)
    panel_->setLayerName(SceneLayerIds::performerTrajectory, tr("Performer trajectory (speed)"));
  requestRender();
}

void SceneLayersController::followTo(const Eigen::Vector3d& target) {
  vtkCamera* cam = viewport_->renderer()->GetActiveCamera();
  double pos[3], focal[3];
  cam->GetPosition(pos);
  cam->GetFocalPoint(focal);
  // First frame: look at the performer from where the camera is; then move with them.
  const Eigen::Vector3d from =
      hasFollowAnchor_ ? followAnchor_ : Eigen::Vector3d(focal[0], focal[1], focal[2]);
  const Eigen::Vector3d d = target - from;
  cam->SetPosition(pos[0] + d.x(), pos[1] + d.y(), pos[2] + d.z());
  cam->SetFocalPoint(focal[0] + d.x(), focal[1] + d.y(), focal[2] + d.z());
  viewport_->renderer()->ResetCameraClippingRange();
  followAnchor_ = target;
  hasFollowAnchor_ = true;
}

void SceneLayersController::setFollowPerformer(bool follow) {
  follow_ = follow;
  hasFollowAnchor_ = false;
  if (auto it = toggles_.find("follow"); it != toggles_.end()) {
    const QSignalBlocker block(it->second);
    it->second->setChecked(follow);
  }
  applyFrame();
}

void SceneLayersController::setLayerVisible(const QString& id, bool visible) {
  visible_[id] = visible;
  if (id == SceneLayerIds::scene) scene_->setVisible(visible);
  if (id == SceneLayerIds::sceneMesh) mesh_->setVisible(visible);
  if (id == SceneLayerIds::lidar) lidar_->setVisible(visible);
  if (id == SceneLayerIds::human) human_->setVisible(visible);
  if (id == SceneLayerIds::imuBody) imuBody_->setVisible(visible);
  if (id == SceneLayerIds::fittedBody) fittedBody_->setVisible(visible);
  if (id == SceneLayerIds::truthBody) truthBody_->setVisible(visible);
  if (id == SceneLayerIds::sensorTrajectory) sensorTraj_->setVisible(visible);
  if (id == SceneLayerIds::performerTrajectory) performerTraj_->setVisible(visible);
  if (id == SceneLayerIds::frustum) frustum_->setVisible(visible);
  if (panel_) panel_->setLayerVisible(id, visible);
  if (auto it = toggles_.find(id); it != toggles_.end()) {
    const QSignalBlocker block(it->second);
    it->second->setChecked(visible);
  }
  if (visible && (id == SceneLayerIds::imuBody || id == SceneLayerIds::truthBody ||
                  id == SceneLayerIds::fittedBody))
    applyFrame();
  requestRender();
}

bool SceneLayersController::layerVisible(const QString& id) const {
  auto it = visible_.find(id);
  return it != visible_.end() && it->second;
}

void SceneLayersController::setLayerColour(const QString& id, const QColor& colour) {
  using ColourBy = ui::PointCloudLayer::ColourBy;
  if (id == SceneLayerIds::scene) {
    scene_->setSolidColour(colour);
    scene_->setColourBy(ColourBy::Solid);
  }
  if (id == SceneLayerIds::lidar) {
    lidar_->setSolidColour(colour);
    setLidarColourBy(static_cast<int>(ColourBy::Solid));
  }
  if (id == SceneLayerIds::sceneMesh) mesh_->setColour(colour);
  if (id == SceneLayerIds::human) human_->setColour(colour);
  if (id == SceneLayerIds::imuBody) imuBody_->setColour(colour);
  if (id == SceneLayerIds::fittedBody) fittedBody_->setColour(colour);
  if (id == SceneLayerIds::truthBody) truthBody_->setColour(colour);
  if (id == SceneLayerIds::sensorTrajectory) sensorTraj_->setColour(colour);
  if (id == SceneLayerIds::performerTrajectory) performerTraj_->setColour(colour);
  if (id == SceneLayerIds::frustum) frustum_->setColour(colour);
  if (panel_) panel_->setLayerColour(id, colour);
  requestRender();
}

void SceneLayersController::setLidarColourBy(int mode) {
  if (mode < 0 || mode >= kColourByNames.size()) return;
  lidarColourBy_ = mode;
  lidar_->setColourBy(static_cast<ui::PointCloudLayer::ColourBy>(mode));
  if (panel_) panel_->setColourBy(mode);
  requestRender();
}

void SceneLayersController::waitForIdle() {
  loadWorker_->waitIdle();
  QCoreApplication::sendPostedEvents(this, QEvent::MetaCall);
  bodyWorker_->waitIdle();
  QCoreApplication::sendPostedEvents(this, QEvent::MetaCall);
}

ui::ViewportPicker* SceneLayersController::picker() const {
  return picker_.data();
}

void SceneLayersController::requestRender() {
  viewport_->requestRender();
}

}  // namespace s4d::app
