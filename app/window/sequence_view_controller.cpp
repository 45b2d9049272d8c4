#include "app/window/sequence_view_controller.h"

#include <QImage>
#include <QMetaObject>

#include "app/window/scene_layers_controller.h"
#include "app/window/video_follow.h"
#include "core/overlay/overlay_sources.h"
#include "core/pipeline/video_overlay.h"
#include "core/sequence/sequence.h"
#include "core/video/video_frame_source.h"
#include "widgets/common/composite_gate.h"
#include "widgets/common/latest_request_worker.h"
#include "widgets/layers/point_cloud_layer.h"
#include "widgets/layers/trajectory_layer.h"
#include "widgets/panels/inspector_panel.h"
#include "widgets/timeline/playback_controller.h"
#include "widgets/timeline/timeline_widget.h"
#include "widgets/video/qimage_from_rgb.h"
#include "widgets/video/video_pane.h"
#include "widgets/viewport/interaction_detail.h"
#include "widgets/viewport/viewport_widget.h"

namespace s4d::app {

SequenceViewController::SequenceViewController(const StudioPanes& panes, QObject* parent)
    : QObject(parent), panes_(panes), cloudWorker_(std::make_unique<ui::LatestRequestWorker>()) {
  lidarLayer_ =
      std::make_unique<ui::PointCloudLayer>(panes_.viewport->renderer(), tr("LiDAR frame"));
  trajectoryLayer_ =
      std::make_unique<ui::TrajectoryLayer>(panes_.viewport->renderer(), QColor(250, 200, 60));
  sceneLayers_ = std::make_unique<SceneLayersController>(panes_.viewport, panes_.layers,
                                                         lidarLayer_.get(), trajectoryLayer_.get());
  connect(panes_.playback, &ui::PlaybackController::currentFrameChanged, this,
          &SequenceViewController::onFrameChanged);
  connect(panes_.timeline, &ui::TimelineWidget::scrubbed, panes_.playback,
          &ui::PlaybackController::seekTime);
  connect(sceneLayers_.get(), &SceneLayersController::bodiesShown, this,
          &SequenceViewController::releaseRendersIfFrameComplete);
  if (ui::InteractionDetail* detail = sceneLayers_->interactionDetail())
    detail->setFrameInProgress([this] { return frameInProgress(); });
  gate_ = new ui::CompositeGate(panes_.viewport->window());
  QWidget* surface = panes_.viewport->surfaceWidget();
  if (surface && surface->testAttribute(Qt::WA_NativeWindow)) gate_->addNativeChild(surface);
}

void SequenceViewController::addFramePiece(std::function<bool()> pending) {
  extraPieces_.push_back(std::move(pending));
}

void SequenceViewController::framePieceArrived() {
  releaseRendersIfFrameComplete();
}

ui::CompositeGate* SequenceViewController::compositeGate() const {
  return gate_;
}

bool SequenceViewController::frameInProgress() const {
  const bool cloudPending = wantedLidarFrame_ >= 0 && lidarLayer_->tag() != wantedLidarFrame_ &&
                            wantedLidarFrame_ != lidarFailedFrame_;
  if (cloudPending || sceneLayers_->bodiesPending() || videoInFlight_ >= 0) return true;
  for (const auto& pending : extraPieces_)
    if (pending()) return true;
  return false;
}

SequenceViewController::~SequenceViewController() {
  cloudWorker_.reset();  // joins before the layers go
  if (video_) video_->setReadyCallback({});
}

void SequenceViewController::setSequence(std::shared_ptr<const Sequence> sequence,
                                         std::shared_ptr<VideoFrameSource> video,
                                         const QString& videoProblem) {
  clear();
  sequence_ = std::move(sequence);
  video_ = std::move(video);
  const Sequence* seq = sequence_.get();
  cloudWorker_->setHandler([this, seq](int frame) {
    std::shared_ptr<const PointCloud> cloud;
    QString error;
    try {
      cloud = seq->lidarFrame(static_cast<std::size_t>(frame));
    } catch (const std::exception& e) {
      error = QString::fromUtf8(e.what());
    }
    QMetaObject::invokeMethod(
        this, [this, frame, cloud, error] { onCloudLoaded(frame, cloud, error); },
        Qt::QueuedConnection);
  });
  if (video_) {
    video_->setReadyCallback([this](const FrameResult& r) {
      if (r.prefetched) return;
      QImage img;
      if (r.image) img = ui::toQImage(*r.image);  // copies: the cache keeps its frame
      QMetaObject::invokeMethod(
          this,
          [this, index = r.index, img, error = QString::fromStdString(r.error)] {
            onVideoFrame(index, img, error);
          },
          Qt::QueuedConnection);
    });
    panes_.video->setMessage(tr("decoding..."));
  } else {
    panes_.video->clear();
    panes_.video->setMessage(videoProblem.isEmpty() ? tr("This sequence has no video")
                                                    : videoProblem);
  }
  trajectoryLayer_->setTrajectory(sequence_->lidarTrajectory());
  sceneLayers_->setSequence(sequence_);
  const auto& lt = sequence_->lidarTimes();
  clocks_ = pipeline::defaultStreamClocks(nullptr, lt.empty() ? 0.0 : lt.front());
  buildTimelineLanes();
  std::vector<double> times = sequence_->lidarTimes();
  if (times.empty() && !sequence_->lidarTrajectory().empty())
    for (const auto& p : sequence_->lidarTrajectory()) times.push_back(p.time);
  if (!times.empty()) panes_.timeline->setExtent(times.front(), times.back());
  panes_.playback->setFrameTimes(std::move(times));  // emits currentFrameChanged(0)
}

void SequenceViewController::clear() {
  cloudWorker_->setHandler({});
  if (video_) video_->setReadyCallback({});
  video_.reset();
  sequence_.reset();
  lidarLayer_->clear();
  sceneLayers_->clear();
  trajectoryLayer_->setTrajectory({});
  wantedVideoFrame_ = wantedLidarFrame_ = videoInFlight_ = lidarFailedFrame_ = -1;
  cameraInitialized_ = false;
  if (gate_) gate_->release();
  laneExtras_ = {};
  laneTracks_.reset();
  panes_.video->clear();
  panes_.timeline->setLanes({});
  panes_.viewport->requestRender();
}

int SequenceViewController::shownLidarFrame() const {
  return lidarLayer_->tag();
}

void SequenceViewController::waitForLidarIdle() {
  cloudWorker_->waitIdle();
}

int SequenceViewController::videoFrameForTime(double masterTime) const {
  if (!video_ || !sequence_) return -1;
  return pipeline::videoFrameAtMasterTime(video_->index(), clocks_.video.model, masterTime);
}

void SequenceViewController::setStreamClocks(const pipeline::StreamClocks& clocks) {
  clocks_ = clocks;
  if (!sequence_) return;
  buildTimelineLanes();
  onFrameChanged(panes_.playback->currentFrame(), panes_.playback->currentTime());
}

void SequenceViewController::setLaneExtras(int imuFrames, double imuRate,
                                           std::shared_ptr<const overlay::OverlayInputs> tracks,
                                           ProjectLaneData project) {
  laneExtras_.imuFrames = imuFrames;
  laneExtras_.imuRate = imuRate;
  laneExtras_.project = std::move(project);
  laneTracks_ = std::move(tracks);
  if (sequence_) buildTimelineLanes();
}

void SequenceViewController::onFrameChanged(int frame, double time) {
  if (!sequence_) return;
  // A step draws the 3D view once its cloud and bodies are in and composes the window once
  // the whole frame is in, or at the deadline if a piece is late (a scrub still shows
  // frames): not once per piece as each arrives.
  panes_.viewport->holdRenders(stepDeadlineMs_);
  if (gate_ && panes_.viewport->isVisible()) gate_->hold(stepDeadlineMs_);
  if (frame < static_cast<int>(sequence_->lidarFrameCount())) {
    wantedLidarFrame_ = frame;
    if (sequence_->hasLidarFrame(static_cast<std::size_t>(frame)))
      cloudWorker_->request(frame);
    else  // a gap of the capture: no points, rather than the last frame's left on screen
      lidarLayer_->setCloud(PointCloud{}, frame);
  }
  trajectoryLayer_->setCurrentIndex(frame);
  sceneLayers_->setFrame(frame);
  if (video_) {
    wantedVideoFrame_ = videoFrameForTime(time);
    if (wantedVideoFrame_ >= 0) video_->request(wantedVideoFrame_);
    videoInFlight_ = wantedVideoFrame_;
  }
  panes_.timeline->setPlayheadTime(time);
  updateInspector(frame, time);
  panes_.viewport->requestRender();
  releaseRendersIfFrameComplete();
}

void SequenceViewController::releaseRendersIfFrameComplete() {
  if (lidarLayer_->tag() == wantedLidarFrame_ && !sceneLayers_->bodiesPending())
    panes_.viewport->releaseRenders();
  if (gate_ && !frameInProgress()) gate_->release();
}

void SequenceViewController::onCloudLoaded(int frame, std::shared_ptr<const PointCloud> cloud,
                                           QString error) {
  if (!sequence_) return;
  if (!error.isEmpty()) {
    lidarFailedFrame_ = frame;
    panes_.inspector->setSection(tr("Frame"), {{tr("error"), error}});
    panes_.viewport->releaseRenders();
    releaseRendersIfFrameComplete();
    return;
  }
  lidarLayer_->setCloud(*cloud, frame);
  if (!cameraInitialized_ && cloud->size() > 0) {
    cameraInitialized_ = true;
    panes_.viewport->resetCamera();
  }
  panes_.viewport->requestRender();
  releaseRendersIfFrameComplete();
  emit lidarFrameShown(frame);
}

void SequenceViewController::onVideoFrame(int frame, QImage image, QString error) {
  const bool arrived = frame == videoInFlight_;
  if (arrived) videoInFlight_ = -1;  // shown or failed: no longer on its way
  if (video_ && showDecodedVideoFrame(frame, wantedVideoFrame_, panes_.video->frameIndex(),
                                      !error.isEmpty())) {
    if (!error.isEmpty()) {
      panes_.video->setMessage(error);
    } else {
      panes_.video->setFrame(frame, std::move(image));
      emit videoFrameShown(frame);
    }
  }
  if (arrived) releaseRendersIfFrameComplete();
}

void SequenceViewController::setBookmarks(std::vector<double> times) {
  bookmarks_ = std::move(times);
  if (sequence_) buildTimelineLanes();
}

void SequenceViewController::buildTimelineLanes() {
  LaneInputs in = laneExtras_;
  in.lidarTimes = sequence_->lidarTimes();
  in.lidarGaps = sequence_->lidarTimeline().gaps;
  in.clocks = clocks_;
  in.bookmarks = bookmarks_;
  if (video_) {
    const auto& idx = video_->index();
    in.videoStreamTimes.reserve(static_cast<std::size_t>(idx.frameCount()));
    for (int i = 0; i < idx.frameCount(); ++i) in.videoStreamTimes.push_back(idx.seconds(i));
  }
  if (laneTracks_) {
    in.boxesByVideoFrame = &laneTracks_->boxesByVideoFrame;
    in.performerTrack = laneTracks_->performerTrack;
  }
  panes_.timeline->setLanes(app::buildTimelineLanes(in));
}

void SequenceViewController::updateInspector(int frame, double time) {
  ui::InspectorPanel::Rows rows;
  rows.emplace_back(tr("LiDAR frame"),
                    QString("%1 / %2").arg(frame).arg(sequence_->lidarFrameCount()));
  rows.emplace_back(tr("master time"), QString::number(time, 'f', 3) + " s");
  if (frame < static_cast<int>(sequence_->lidarFrameCount()))
    rows.emplace_back(tr("file"), sequence_->hasLidarFrame(static_cast<std::size_t>(frame))
                                      ? QString::fromStdString(
                                            sequence_->lidarFramePath(frame).filename().string())
                                      : tr("none: a gap in the capture (no PCD at this time)"));
  if (video_) {
    rows.emplace_back(tr("video frame"), QString::number(wantedVideoFrame_));
    rows.emplace_back(tr("video clock"), QString::fromStdString(clocks_.video.source));
  }
  const auto& traj = sequence_->lidarTrajectory();
  if (frame >= 0 && frame < static_cast<int>(traj.size())) {
    const auto& p = traj[static_cast<std::size_t>(frame)].translation;
    rows.emplace_back(
        tr("sensor"),
        QString("%1, %2, %3").arg(p.x(), 0, 'f', 2).arg(p.y(), 0, 'f', 2).arg(p.z(), 0, 'f', 2));
  }
  panes_.inspector->setSection(tr("Frame"), rows);
}

}  // namespace s4d::app
