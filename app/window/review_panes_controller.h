#pragma once
// The review experience around the playhead: video overlays (computed off the GUI thread,
// newest request wins), the plot dock, the extra timeline lanes and the stream clocks, and
// the keyboard actions for them (overlay toggles, next/previous item on the selected lane,
// loop range, lane selection).

#include <QObject>
#include <QPointer>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "app/project/project_session.h"
#include "core/model/camera.h"
#include "core/overlay/overlay_primitives.h"
#include "core/pipeline/sequence_extras.h"

class QMainWindow;

namespace s4d {
class Sequence;
}
namespace s4d::overlay {
struct TrackBoxes;
}
namespace s4d::ui {
class LatestRequestWorker;
class PlotPanel;
}  // namespace s4d::ui

namespace s4d::app {

class ActionRegistry;
class JobRunner;
class SequenceViewController;
struct StudioPanes;

class ReviewPanesController : public QObject {
  Q_OBJECT
 public:
  ReviewPanesController(QMainWindow* window, ActionRegistry* actions, JobRunner* jobs,
                        SequenceViewController* view, const StudioPanes& panes);
  ~ReviewPanesController() override;

  // Starts reading the sequence's extras on a worker; panes fill when done.
  void setSequence(std::shared_ptr<const Sequence> sequence);
  // The project's clocks, peaks, segments and review items (null: none). Re-read on change.
  void setProject(ProjectSession* project);

  // The project's 2D tracks, drawn as the boxes layer instead of the sequence's detection
  // files (null: the files' boxes). Set by the track editor whenever the tracks change.
  void setTrackBoxes(std::shared_ptr<const overlay::TrackBoxes> boxes);
  bool hasTrackBoxes() const { return trackBoxes_ != nullptr; }

  const overlay::OverlayLayers& layers() const { return layers_; }
  void setLayers(const overlay::OverlayLayers& layers);
  ui::PlotPanel* plotPanel() const { return plots_; }
  bool extrasReady() const { return extras_ != nullptr; }
  const pipeline::SequenceExtras* extras() const { return extras_.get(); }
  // The frames of the newest overlay handed to the video pane (-1 before any).
  int overlayVideoFrame() const { return shownVideoFrame_; }
  int overlayLidarFrame() const { return shownLidarFrame_; }
  // The calibration the overlays project with: the project's calib.intrinsics /
  // calib.extrinsics where stored, else the dataset's (nullopt camera: none).
  const std::optional<CameraIntrinsics>& overlayCamera() const { return camera_; }
  const Eigen::Matrix4d& overlayLidarToCamera() const { return lidarToCamera_; }

  // Another controller (the FitController) owns the fitted body shown in the 3D view: this
  // one stops setting it. Without an owner it shows the accepted fits itself.
  void setFittedBodyOwner(QObject* owner) { fittedBodyOwner_ = owner; }

  // Moves the playhead to the next / previous item of the timeline's selected lane.
  void jumpToItem(int direction);
  void waitForOverlayIdle();  // tests only

 signals:
  void extrasLoaded();
  void overlayShown(int videoFrame, int lidarFrame);

 private:
  struct Pending {
    int videoFrame = -1, lidarFrame = -1;
    overlay::OverlayLayers layers;
    std::optional<CameraIntrinsics> camera;
    std::optional<Eigen::Matrix4d> lidarToCamera;
    std::shared_ptr<const overlay::TrackBoxes> trackBoxes;
  };
  void createActions(QMainWindow* window);
  void onFrameChanged(int frame, double time);
  void requestOverlay();
  void onExtras(std::shared_ptr<const pipeline::SequenceExtras> extras);
  void refreshClocksAndLanes();
  void fillPlots();
  void refreshCalibration();
  void refreshAcceptedFit();

  ActionRegistry* actions_;
  JobRunner* jobs_;
  SequenceViewController* view_;
  std::unique_ptr<StudioPanes> panes_;
  ui::PlotPanel* plots_ = nullptr;
  QPointer<ProjectSession> project_;  // null once the window drops it
  std::shared_ptr<const Sequence> sequence_;
  std::shared_ptr<const pipeline::SequenceExtras> extras_;
  overlay::OverlayLayers layers_;
  std::shared_ptr<const overlay::TrackBoxes> trackBoxes_;
  std::unique_ptr<ui::LatestRequestWorker> worker_;
  std::mutex pendingMutex_;
  Pending pending_;  // what the worker computes next (guarded)
  int requestSerial_ = 0;
  int shownSerial_ = 0;  // the request whose overlay the video pane shows (or that failed)
  int shownVideoFrame_ = -1, shownLidarFrame_ = -1;
  int extrasJob_ = 0;
  std::optional<CameraIntrinsics> camera_;
  Eigen::Matrix4d lidarToCamera_ = Eigen::Matrix4d::Identity();
  std::string acceptedFitSignature_;
  QPointer<QObject> fittedBodyOwner_;  // non-null: refreshAcceptedFit leaves the body to it
};

}  // namespace s4d::app
