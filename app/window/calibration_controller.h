#pragma once
// Camera calibration in the GUI: the Calibration dock and menu. In pick mode a
// click in the video pane (VideoPane::pixelPicked) and a click in the 3D view (the scene
// layers' picker, snapped to the scene map or the LiDAR frame) make one 2D-3D pair, in
// either order; the pair is stored with its video and LiDAR frames as one undoable command.
// Solve runs the headless `pnp` solver on the GUI thread (milliseconds) and stores lidar2cam
// as one undo step; the video overlays re-project at once (they re-read the project on every
// change). Fit ground runs the RANSAC plane fit of the scene map on the job runner and
// stores calib.ground; the height is editable. Align IMU aligns the IMU root trajectory to
// the performer's LiDAR points (R_WI). Bad input leaves the project as it was and says why.

#include <QObject>
#include <QString>
#include <QVector3D>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "app/project/project_bound_session.h"
#include "core/calib/calibration_session.h"

namespace s4d::ui {
class CalibrationPanel;
class PairMarkerOverlay;
}  // namespace s4d::ui

namespace s4d::app {

class MainWindow;

class CalibrationController : public QObject {
  Q_OBJECT
 public:
  explicit CalibrationController(MainWindow* window);
  ~CalibrationController() override;

  void setPickMode(bool on);
  bool pickMode() const { return pickMode_; }
  // The two halves of a pair (connected to the video pane and the 3D view's picker). Either
  // order; the second stores the pair. Ignored outside pick mode.
  void onPixelPicked(double u, double v);
  void onPointPicked(const QVector3D& point, const QString& layer);
  // Each returns false (with the reason in the panel's status) when it cannot run.
  bool startRepick(const QString& key);  // the next completed pick replaces this pair
  bool deletePair(const QString& key);
  bool solve();
  bool fitGround();  // on the job runner; groundStored() or groundFailed() follows
  bool setGroundHeight(double height);
  bool alignImu();

  ui::CalibrationPanel* panel() const { return panel_; }
  ui::PairMarkerOverlay* markers() const { return markers_; }
  calib::CalibrationSession* session() const { return session_.get(); }
  const std::optional<calib::CalibSolve>& lastSolve() const { return lastSolve_; }
  bool hasPendingPixel() const { return pendingPixel_.has_value(); }
  bool hasPendingPoint() const { return pendingPoint_.has_value(); }
  bool fittingGround() const { return groundJob_ != 0; }

 signals:
  void pairStored(const QString& key);
  void solved();
  void groundStored();
  void groundFailed(const QString& message);
  void imuStored();

 private:
  struct PendingPixel {
    Eigen::Vector2d pixel;
    int videoFrame = -1, lidarFrame = -1;
  };
  void onSequenceOpened();
  bool ready(const QString& what);
  void completePair();
  void clearPending();
  void refresh();
  void updateHint();
  void updateMarkers();
  void fail(const QString& text);
  void setStatus(const QString& text);

  MainWindow* window_;
  ui::CalibrationPanel* panel_;
  ui::PairMarkerOverlay* markers_;
  ProjectBoundSession<calib::CalibrationSession> session_;
  std::optional<PendingPixel> pendingPixel_;
  std::optional<Eigen::Vector3d> pendingPoint_;
  QString pendingLayer_;
  QString repickKey_;
  bool pickMode_ = false;
  std::optional<calib::CalibSolve> lastSolve_;
  std::map<std::string, std::string> solvedValues_;  // pair values the residuals belong to
  int groundJob_ = 0;
};

}  // namespace s4d::app
