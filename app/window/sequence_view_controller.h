#pragma once
// Keeps every pane on the playhead: when the current frame changes it loads that LiDAR
// frame on a worker (newest request wins) and shows it, asks the video source for the
// frame at the same master time, moves the trajectory marker and updates the inspector.

#include <QImage>
#include <QObject>
#include <QPointer>
#include <functional>
#include <memory>
#include <vector>

#include "app/window/timeline_lanes.h"
#include "core/model/point_cloud.h"
#include "core/pipeline/stream_clocks.h"

namespace s4d {
class Sequence;
class VideoFrameSource;
namespace overlay {
struct OverlayInputs;
}
}  // namespace s4d

namespace s4d::ui {
class ViewportWidget;
class VideoPane;
class TimelineWidget;
class InspectorPanel;
class PlaybackController;
class PointCloudLayer;
class TrajectoryLayer;
class CompositeGate;
class LatestRequestWorker;
class LayerPanel;
}  // namespace s4d::ui

namespace s4d::app {

class SceneLayersController;

struct StudioPanes {
  ui::ViewportWidget* viewport = nullptr;
  ui::VideoPane* video = nullptr;
  ui::TimelineWidget* timeline = nullptr;
  ui::InspectorPanel* inspector = nullptr;
  ui::PlaybackController* playback = nullptr;
  ui::LayerPanel* layers = nullptr;  // may be null
};

class SequenceViewController : public QObject {
  Q_OBJECT
 public:
  SequenceViewController(const StudioPanes& panes, QObject* parent = nullptr);
  ~SequenceViewController() override;

  // The video source may be null (no video, or it failed to open: `videoProblem` says why).
  void setSequence(std::shared_ptr<const Sequence> sequence,
                   std::shared_ptr<VideoFrameSource> video, const QString& videoProblem = {});
  void clear();
  // Master times of the bookmarks, shown as their own timeline lane.
  void setBookmarks(std::vector<double> times);

  const Sequence* sequence() const { return sequence_.get(); }
  std::shared_ptr<const Sequence> sharedSequence() const { return sequence_; }

  // How the video and IMU clocks map to master time (the video pane and lanes follow).
  // Until set, the video is assumed to start with the first LiDAR frame.
  void setStreamClocks(const pipeline::StreamClocks& clocks);
  const pipeline::StreamClocks& streamClocks() const { return clocks_; }
  // Lanes beyond LiDAR/video/bookmarks: IMU frames, tracks (from the overlay inputs), and
  // what the project holds (peaks, segments, review items).
  void setLaneExtras(int imuFrames, double imuRate,
                     std::shared_ptr<const overlay::OverlayInputs> tracks, ProjectLaneData project);
  // The LiDAR frame the 3D view shows now (-1 before the first one arrived).
  int shownLidarFrame() const;
  // The video frame that belongs to the current master time (-1 without video).
  int videoFrameForCurrentTime() const { return wantedVideoFrame_; }
  int videoFrameForTime(double masterTime) const;
  ui::PointCloudLayer* lidarLayer() const { return lidarLayer_.get(); }
  ui::TrajectoryLayer* trajectoryLayer() const { return trajectoryLayer_.get(); }
  // Scene map, bodies, performer points, frustum, picking (fed from the playhead).
  SceneLayersController* sceneLayers() const { return sceneLayers_.get(); }
  // Some piece of the playhead's frame (LiDAR cloud, bodies, video frame) is still on its
  // way: the 3D view's full detail waits for it.
  bool frameInProgress() const;
  // Another pane's piece of the playhead's frame made elsewhere (the video overlay): the
  // frame is in progress while `pending()` is true, and the owner calls framePieceArrived()
  // when it lands.
  void addFramePiece(std::function<bool()> pending);
  void framePieceArrived();
  // A step composes the window once, when every piece of its frame is in, or this long
  // after the step if one is late (default 100 ms). The 3D view's draw waits as long.
  void setStepDeadlineMs(int ms) { stepDeadlineMs_ = ms; }
  ui::CompositeGate* compositeGate() const;
  // Waits until the pending LiDAR load finished (tests only).
  void waitForLidarIdle();

 signals:
  void lidarFrameShown(int frame);
  void videoFrameShown(int frame);

 private:
  void onFrameChanged(int frame, double time);
  void onCloudLoaded(int frame, std::shared_ptr<const s4d::PointCloud> cloud, QString error);
  void onVideoFrame(int frame, QImage image, QString error);
  // Draws the held 3D view once the wanted frame's cloud and bodies are shown, and composes
  // the held window once every piece is in.
  void releaseRendersIfFrameComplete();
  void buildTimelineLanes();
  void updateInspector(int frame, double time);

  StudioPanes panes_;
  std::shared_ptr<const Sequence> sequence_;
  std::shared_ptr<VideoFrameSource> video_;
  std::unique_ptr<ui::PointCloudLayer> lidarLayer_;
  std::unique_ptr<ui::TrajectoryLayer> trajectoryLayer_;
  std::unique_ptr<ui::LatestRequestWorker> cloudWorker_;
  std::unique_ptr<SceneLayersController> sceneLayers_;  // after the layers: goes first
  std::vector<double> bookmarks_;
  pipeline::StreamClocks clocks_;
  LaneInputs laneExtras_;
  std::shared_ptr<const overlay::OverlayInputs> laneTracks_;
  int wantedVideoFrame_ = -1;
  int wantedLidarFrame_ = -1;
  int videoInFlight_ = -1;     // the wanted video frame until it (or its error) arrives
  int lidarFailedFrame_ = -1;  // the last LiDAR frame that failed to load
  bool cameraInitialized_ = false;
  std::vector<std::function<bool()>> extraPieces_;
  QPointer<ui::CompositeGate> gate_;  // a child of the window
  int stepDeadlineMs_ = 100;
};

}  // namespace s4d::app
