#include "app/window/track_edit_controller.h"

#include <QAction>
#include <QDockWidget>
#include <QMenu>
#include <QMenuBar>
#include <algorithm>
#include <functional>
#include <map>

#include "app/jobs/job_runner.h"
#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/main_window.h"
#include "app/window/review_panes_controller.h"
#include "app/window/sequence_view_controller.h"
#include "app/window/timeline_lanes.h"
#include "core/base/error.h"
#include "core/formats/coco_json.h"
#include "core/formats/mot_text.h"
#include "core/overlay/overlay_projection.h"
#include "core/overlay/overlay_sources.h"
#include "core/pipeline/sequence_detections.h"
#include "core/sequence/sequence.h"
#include "core/track/performer_coverage.h"
#include "core/track/track_commands.h"
#include "core/track/track_navigation.h"
#include "core/track/track_review.h"
#include "core/track/track_set.h"
#include "core/track/tracker.h"
#include "widgets/panels/track_panel.h"
#include "widgets/timeline/playback_controller.h"
#include "widgets/timeline/timeline_widget.h"
#include "widgets/video/video_pane.h"

namespace s4d::app {
namespace {

// The performer's LiDAR points of every LiDAR frame projected into the video frame shown at
// that time, for the coverage check (a few hundred points per frame: milliseconds).
std::vector<track::CoverageFrame> projectPerformerPoints(const overlay::OverlayInputs& in,
                                                         const std::vector<int>& videoFrameOf) {
  std::vector<track::CoverageFrame> frames;
  if (!in.camera) return frames;
  const std::size_t n =
      std::min({in.performerPoints.size(), in.lidarTrajectory.size(), videoFrameOf.size()});
  frames.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    frames[i].videoFrame = videoFrameOf[i];
    if (in.performerPoints[i].empty() || videoFrameOf[i] < 0) continue;
    const overlay::OverlayCamera camera(
        *in.camera, overlay::worldToCamera(in.lidarTrajectory[i], in.lidarToCamera));
    for (const Eigen::Vector3f& p : in.performerPoints[i]) {
      const auto pixel = camera.project(p.cast<double>());
      if (pixel && camera.insideImage(*pixel)) frames[i].pixels.push_back({pixel->x(), pixel->y()});
    }
  }
  return frames;
}

}  // namespace

TrackEditController::TrackEditController(MainWindow* window) : QObject(window), window_(window) {
  setObjectName("trackEditController");
  panel_ = new ui::TrackPanel(window);
  auto* dock = new QDockWidget(tr("Tracks"), window);
  dock->setObjectName("tracksDock");
  dock->setWidget(panel_);
  window->addDockWidget(Qt::RightDockWidgetArea, dock);

  struct Spec {
    const char* id;
    QString text;
    const char* key;
    std::function<void()> run;
  };
  const std::vector<Spec> specs = {
      {"tracks.import", tr("Track the detections into the project"), "Ctrl+T",
       [this] { importFromDetections(); }},
      {"tracks.merge", tr("Merge the first picked track into the second (or accept the join)"), "M",
       [this] { mergePicked(); }},
      {"tracks.acceptJoin", tr("Accept the highlighted join suggestion"), "A",
       [this] { acceptSuggestion(panel_->selectedSuggestion()); }},
      {"tracks.split", tr("Split the selected track at the playhead"), "Alt+M",
       [this] { splitAtPlayhead(); }},
      {"tracks.reassign", tr("Give the first pick the second pick's ID from the playhead on"),
       "Shift+R", [this] { reassignFromPlayhead(); }},
      {"tracks.reassignFrame",
       tr("Give the first pick the second pick's ID on the playhead frame only"), "Ctrl+Shift+R",
       [this] { reassignOnPlayheadFrame(); }},
      {"tracks.drawBox",
       tr("Draw a box for the selected track (or a new track): drag in the video (or Shift+drag)"),
       "Alt+B", [this] { startDrawBox(); }},
      {"tracks.delete", tr("Delete the selected track (in the loop range when set)"), "Del",
       [this] { deleteSelected(); }},
      {"tracks.interpolate", tr("Interpolate the selected track's gaps (loop range or all)"),
       "Ctrl+I", [this] { interpolateSelected(); }},
      {"tracks.performer", tr("Mark the selected track as the performer"), "P",
       [this] { setPerformerToSelected(); }},
      {"tracks.outside", tr("Mark the loop range of the selected track outside the image"),
       "Shift+O", [this] { markLoopRange(true); }},
      {"tracks.occluded", tr("Mark the loop range of the selected track occluded"), "Shift+H",
       [this] { markLoopRange(false); }},
      {"tracks.copyBox", tr("Add the selected track's nearest box on the playhead frame"),
       "Shift+B", [this] { copyBoxFromNeighbour(); }},
      {"tracks.nextEnd", tr("Next track start or end"), "Alt+]", [this] { jumpToTrackEnd(+1); }},
      {"tracks.prevEnd", tr("Previous track start or end"), "Alt+[",
       [this] { jumpToTrackEnd(-1); }},
  };
  ActionRegistry* a = window->actions();
  QMenuBar* bar = window->menuBar();
  QAction* help = nullptr;  // the Tracks menu goes before Help
  for (QAction* m : bar->actions())
    if (m->text().contains(tr("Help"))) help = m;
  auto* menu = new QMenu(tr("T&racks"), bar);
  if (help)
    bar->insertMenu(help, menu);
  else
    bar->addMenu(menu);
  menu->setObjectName("tracksMenu");
  for (const Spec& s : specs) {
    QAction* act = a->add(s.id, s.text, tr("Tracks"), QKeySequence(QString::fromLatin1(s.key)));
    connect(act, &QAction::triggered, this, s.run);
    menu->addAction(act);
  }
  menu->addSeparator();
  menu->addAction(dock->toggleViewAction());

  connect(panel_, &ui::TrackPanel::trackSelected, this, &TrackEditController::pickTrack);
  connect(panel_, &ui::TrackPanel::suggestionActivated, this,
          &TrackEditController::acceptSuggestion);
  connect(panel_, &ui::TrackPanel::checkActivated, this, [this](int videoFrame, int trackId) {
    window_->playback()->setCurrentFrame(lidarFrameOfVideoFrame(videoFrame));
    if (trackId >= 0) pickTrack(trackId);
  });
  connect(window->videoPane(), &ui::VideoPane::pixelPicked, this,
          &TrackEditController::pickAtPixel);
  // A click on a bar of the timeline's tracks lane picks that track (bars are labelled #id).
  connect(window->timeline(), &ui::TimelineWidget::spanClicked, this, [this](int lane, int span) {
    const auto& lanes = window_->timeline()->lanes();
    if (lane < 0 || lane >= static_cast<int>(lanes.size())) return;
    const auto& l = lanes[static_cast<std::size_t>(lane)];
    if (l.id != "tracks" || span < 0 || span >= static_cast<int>(l.spans.size())) return;
    bool ok = false;
    const int id = l.spans[static_cast<std::size_t>(span)].label.mid(1).toInt(&ok);
    if (ok) pickTrack(id);
  });
  connect(window, &MainWindow::sequenceOpened, this, &TrackEditController::onSequenceOpened);
  connect(window->reviewPanes(), &ReviewPanesController::extrasLoaded, this, [this] {
    coverage_.clear();  // the performer's points may have changed
    refresh();
  });
  // The boxes layer may have been toggled: box editing follows it.
  connect(window->reviewPanes(), &ReviewPanesController::overlayShown, this,
          &TrackEditController::updateVideoEditing);
  connect(window->videoPane(), &ui::VideoPane::boxEdited, this, &TrackEditController::setBoxByHand);
  a->loadUserShortcuts();
}

TrackEditController::~TrackEditController() = default;

void TrackEditController::onSequenceOpened() {
  firstPick_ = secondPick_ = -1;
  videoFrameOfLidar_.clear();
  coverage_.clear();
  disconnect(projectConnection_);
  // Connected after the review panes' own refresh, so the project's tracks win the lanes.
  if (ProjectSession* p = window_->project())
    projectConnection_ = connect(p, &ProjectSession::changed, this, &TrackEditController::refresh);
  refresh();
}

void TrackEditController::setStatus(const QString& text) {
  panel_->setStatus(text);
}

int TrackEditController::playheadVideoFrame() const {
  return window_->sequenceView()->videoFrameForCurrentTime();
}

int TrackEditController::lidarFrameOfVideoFrame(int videoFrame) const {
  if (videoFrameOfLidar_.empty()) return 0;
  // The LiDAR frame whose video frame is nearest (the playhead moves in LiDAR frames).
  const auto it =
      std::lower_bound(videoFrameOfLidar_.begin(), videoFrameOfLidar_.end(), videoFrame);
  int i = static_cast<int>(it - videoFrameOfLidar_.begin());
  i = std::min(i, static_cast<int>(videoFrameOfLidar_.size()) - 1);
  if (i > 0 && std::abs(videoFrameOfLidar_[std::size_t(i - 1)] - videoFrame) <=
                   std::abs(videoFrameOfLidar_[std::size_t(i)] - videoFrame))
    --i;
  return i;
}

bool TrackEditController::loopVideoRange(int& first, int& last) const {
  ui::PlaybackController* pb = window_->playback();
  const auto& times = pb->frameTimes();
  if (!pb->hasLoop() || pb->loopLast() >= static_cast<int>(times.size())) return false;
  first = window_->sequenceView()->videoFrameForTime(times[std::size_t(pb->loopFirst())]);
  last = window_->sequenceView()->videoFrameForTime(times[std::size_t(pb->loopLast())]);
  return first >= 0 && last >= first;
}

void TrackEditController::refresh() {
  tracks_ = {};
  hints_.clear();
  checkItems_.clear();
  ProjectSession* project = window_->project();
  const Sequence* seq = window_->sequenceView()->sequence();
  if (seq && videoFrameOfLidar_.empty()) {
    for (const double t : window_->playback()->frameTimes())
      videoFrameOfLidar_.push_back(window_->sequenceView()->videoFrameForTime(t));
    // No video opened yet: build the table on a later refresh.
    if (std::all_of(videoFrameOfLidar_.begin(), videoFrameOfLidar_.end(),
                    [](int v) { return v < 0; }))
      videoFrameOfLidar_.clear();
  }
  QString problem;
  if (project) {
    try {
      tracks_ = track::loadProjectTracks(project->store());
    } catch (const std::exception& e) {
      problem = QString::fromStdString(e.what());
    }
  }
  if (!tracks_.boxes.empty()) hints_ = track::suggestJoins(tracks_.boxes);
  // Drop picks of tracks that are gone.
  std::vector<ui::TrackRow> rows;
  bool firstAlive = false, secondAlive = false;
  for (const track::TrackSpan& s : track::trackSpans(tracks_.boxes)) {
    rows.push_back({s.id, s.firstFrame, s.lastFrame, s.boxCount, tracks_.performer == s.id});
    firstAlive |= s.id == firstPick_;
    secondAlive |= s.id == secondPick_;
  }
  if (!firstAlive) firstPick_ = -1;
  if (!secondAlive) secondPick_ = -1;
  panel_->setTracks(rows);
  panel_->setSelectedTrack(selectedTrack());
  std::vector<ui::SuggestionRow> suggestions;
  for (const track::JoinHint& h : hints_)
    suggestions.push_back({h.endingId, h.startingId, h.gap, h.score});
  panel_->setSuggestions(suggestions);

  std::vector<ui::CheckRow> checks;
  for (const track::TrackReviewItem& item : track::reviewTracks(tracks_.boxes)) {
    checks.push_back({item.frame, item.trackId, QString::fromStdString(item.message)});
  }
  const pipeline::SequenceExtras* extras = window_->reviewPanes()->extras();
  if (coverage_.empty() && extras && extras->overlay && !videoFrameOfLidar_.empty())
    coverage_ = projectPerformerPoints(*extras->overlay, videoFrameOfLidar_);
  const auto uncovered = track::uncoveredPerformerFrames(coverage_, tracks_);
  for (std::size_t i = 0; i < uncovered.size();) {
    std::size_t j = i;  // consecutive LiDAR frames are one item
    while (j + 1 < uncovered.size() && uncovered[j + 1].index == uncovered[j].index + 1) ++j;
    checks.push_back({uncovered[i].videoFrame, *tracks_.performer,
                      tr("the LiDAR sees the performer but the performer's box misses the "
                         "points on video frames %1-%2")
                          .arg(uncovered[i].videoFrame)
                          .arg(uncovered[j].videoFrame)});
    i = j + 1;
  }
  for (const track::PerformerGap& g : track::performerGaps(tracks_)) {
    checks.push_back({g.firstFrame, *tracks_.performer,
                      tr("performer has no box on frames %1-%2 (add, interpolate, or mark "
                         "outside / occluded)")
                          .arg(g.firstFrame)
                          .arg(g.lastFrame)});
  }
  std::sort(checks.begin(), checks.end(), [](const ui::CheckRow& a, const ui::CheckRow& b) {
    return a.videoFrame < b.videoFrame;
  });
  for (const ui::CheckRow& c : checks) checkItems_.push_back({c.videoFrame, c.problem});
  panel_->setChecks(checks);
  if (!problem.isEmpty())
    setStatus(problem);
  else if (tracks_.boxes.empty())
    setStatus(project ? tr("No tracks in the project: Ctrl+T tracks the sequence's detections.")
                      : tr("No project open."));
  pushLanes();
  pushOverlayBoxes();
  updateVideoEditing();
  emit tracksChanged();
}

void TrackEditController::pushLanes() {
  ProjectSession* project = window_->project();
  const pipeline::SequenceExtras* extras = window_->reviewPanes()->extras();
  if (!project || !extras || tracks_.boxes.empty()) return;
  auto lanesTracks = std::make_shared<overlay::OverlayInputs>();
  lanesTracks->boxesByVideoFrame = track::boxesByFrame(tracks_.boxes);
  lanesTracks->performerTrack = tracks_.performer.value_or(-1);
  ProjectLaneData lanes;
  try {
    lanes = readProjectLaneData(project->store(), window_->sequenceView()->streamClocks());
  } catch (const std::exception&) {
    // The review panes show the same problem; the tracks lane still updates.
  }
  for (const auto& [videoFrame, text] : checkItems_)
    lanes.reviewItems.push_back({lidarFrameOfVideoFrame(videoFrame), text, "open"});
  window_->sequenceView()->setLaneExtras(extras->imuFrames, extras->imuRate, std::move(lanesTracks),
                                         std::move(lanes));
}

void TrackEditController::pushOverlayBoxes() {
  // One owner of the overlay's boxes: the project's tracks when it holds any, else (null)
  // the sequence's detection files, drawn by the overlay worker either way.
  if (tracks_.boxes.empty()) return window_->reviewPanes()->setTrackBoxes(nullptr);
  auto boxes = std::make_shared<overlay::TrackBoxes>();
  boxes->byVideoFrame = track::boxesByFrame(tracks_.boxes);
  boxes->performerTrack = tracks_.performer.value_or(-1);
  window_->reviewPanes()->setTrackBoxes(std::move(boxes));
}

void TrackEditController::updateVideoEditing() {
  ui::VideoPane* video = window_->videoPane();
  video->setBoxEditingEnabled(window_->project() && window_->reviewPanes()->layers().boxes);
  std::vector<int> picked;
  for (const int id : {firstPick_, secondPick_})
    if (id >= 0) picked.push_back(id);
  video->setHighlightedTracks(std::move(picked));
  const int id = selectedTrack();
  std::map<int, Box2d> boxes;
  for (const Detection& d : tracks_.boxes)
    if (d.trackId == id) boxes[d.frame] = d.box;
  video->setEditableTrack(id, id >= 0 && tracks_.performer == id, std::move(boxes));
}

bool TrackEditController::push(track::TrackCommand&& command) {
  ProjectSession* project = window_->project();
  if (!project) {
    setStatus(tr("No project open."));
    return false;
  }
  if (!command.ok()) {
    setStatus(tr("Refused: %1").arg(QString::fromStdString(command.explanation)));
    return false;
  }
  const QString done = QString::fromStdString(command.explanation);
  try {
    project->push(std::move(command.command));
  } catch (const std::exception& e) {
    setStatus(tr("Not saved: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  setStatus(done + tr(" (Ctrl+Z undoes)"));
  return true;
}

bool TrackEditController::importFromDetections() {
  const Sequence* seq = window_->sequenceView()->sequence();
  if (!seq || !window_->project()) {
    setStatus(tr("Open a sequence with a project first."));
    return false;
  }
  if (importJob_) return false;
  const SequenceLayout layout = seq->layout();
  if (layout.detectionsCoco.empty() && layout.detectionsMot.empty()) {
    setStatus(tr("The sequence has no detections file."));
    return false;
  }
  auto result = std::make_shared<std::vector<Detection>>();
  setStatus(tr("Tracking the detections..."));
  importJob_ = window_->jobs()->submit(
      tr("Tracking the detections"),
      [layout, result](JobContext& job) {
        *result =
            track::trackDetections(pipeline::readSequenceDetections(layout).detections, {}, &job)
                .detections;
      },
      [this, result] {
        importJob_ = 0;
        push(track::importTracksCommand(tracks_, *result));
      },
      [this](const QString& message, bool cancelled) {
        importJob_ = 0;
        setStatus(cancelled ? tr("Tracking cancelled.") : message);
      });
  return true;
}

void TrackEditController::pickTrack(int id) {
  if (id < 0) return;
  if (id != secondPick_) {
    firstPick_ = secondPick_;
    secondPick_ = id;
  }
  if (firstPick_ == secondPick_) firstPick_ = -1;
  panel_->setSelectedTrack(id);
  setStatus(
      firstPick_ >= 0
          ? tr("Picked track %1, then %2: M merges %1 into %2.").arg(firstPick_).arg(secondPick_)
          : tr("Picked track %1.").arg(secondPick_));
  updateVideoEditing();
}

void TrackEditController::pickAtPixel(double u, double v) {
  const overlay::FrameOverlay* shown = window_->videoPane()->overlay();
  const int frame = shown ? shown->videoFrame : playheadVideoFrame();
  const int id = track::trackAtPixel(tracks_.boxes, frame, u, v);
  if (id >= 0) pickTrack(id);
}

bool TrackEditController::mergePicked() {
  if (firstPick_ >= 0 && secondPick_ >= 0)
    return push(track::mergeTracksCommand(tracks_, secondPick_, firstPick_));
  return acceptSuggestion(panel_->selectedSuggestion());
}

bool TrackEditController::acceptSuggestion(int row) {
  if (row < 0 || row >= static_cast<int>(hints_.size())) {
    setStatus(tr("No join suggestion to accept."));
    return false;
  }
  return push(track::acceptJoinCommand(tracks_, hints_[std::size_t(row)]));
}

bool TrackEditController::splitAtPlayhead() {
  if (selectedTrack() < 0) return setStatus(tr("Pick a track first.")), false;
  return push(track::splitTrackCommand(tracks_, selectedTrack(), playheadVideoFrame()));
}

bool TrackEditController::reassignFromPlayhead() {
  if (firstPick_ < 0 || secondPick_ < 0)
    return setStatus(tr("Pick the track to change, then the track whose ID it gets.")), false;
  return push(track::reassignTrackCommand(tracks_, firstPick_, secondPick_, playheadVideoFrame(),
                                          track::ReassignScope::kFromFrameOn));
}

bool TrackEditController::reassignOnPlayheadFrame() {
  if (firstPick_ < 0 || secondPick_ < 0)
    return setStatus(tr("Pick the track to change, then the track whose ID it gets.")), false;
  return push(track::reassignTrackCommand(tracks_, firstPick_, secondPick_, playheadVideoFrame(),
                                          track::ReassignScope::kOneFrame));
}

bool TrackEditController::setBoxByHand(int trackId, int videoFrame, const Box2d& box) {
  const bool fresh = trackId < 0;
  const int id = fresh ? track::nextFreeTrackId(tracks_.boxes) : trackId;
  if (!push(track::setTrackBoxCommand(tracks_, id, videoFrame, box))) return false;
  if (fresh) pickTrack(id);
  return true;
}

void TrackEditController::startDrawBox() {
  if (!window_->project()) return setStatus(tr("No project open."));
  ui::VideoPane* video = window_->videoPane();
  updateVideoEditing();
  if (!video->boxEditingEnabled()) return setStatus(tr("Show the boxes layer first (Alt+1)."));
  video->setDrawMode(true);
  setStatus(selectedTrack() >= 0
                ? tr("Drag in the video to draw track %1's box on this frame (Esc cancels).")
                      .arg(selectedTrack())
                : tr("Drag in the video to draw a box for a new track (Esc cancels)."));
}

bool TrackEditController::deleteSelected() {
  if (selectedTrack() < 0) return setStatus(tr("Pick a track first.")), false;
  int first = 0, last = 0;
  if (loopVideoRange(first, last))
    return push(track::deleteTrackCommand(tracks_, selectedTrack(), first, last));
  return push(track::deleteTrackCommand(tracks_, selectedTrack()));
}

bool TrackEditController::interpolateSelected() {
  if (selectedTrack() < 0) return setStatus(tr("Pick a track first.")), false;
  int first = 0, last = 0;
  if (loopVideoRange(first, last))
    return push(track::interpolateTrackCommand(tracks_, selectedTrack(), first, last));
  return push(track::interpolateTrackCommand(tracks_, selectedTrack()));
}

bool TrackEditController::setPerformerToSelected() {
  if (selectedTrack() < 0) return setStatus(tr("Pick a track first.")), false;
  return push(track::setPerformerCommand(tracks_, selectedTrack()));
}

bool TrackEditController::markLoopRange(bool outside) {
  if (selectedTrack() < 0) return setStatus(tr("Pick a track first.")), false;
  int first = 0, last = 0;
  if (!loopVideoRange(first, last))
    return setStatus(tr("Set a loop range first (I and O).")), false;
  return push(track::markTrackRangeCommand(
      tracks_, selectedTrack(), first, last,
      outside ? track::TrackFrameState::kOutside : track::TrackFrameState::kOccluded));
}

bool TrackEditController::copyBoxFromNeighbour() {
  const int id = selectedTrack();
  if (id < 0) return setStatus(tr("Pick a track first.")), false;
  const int frame = playheadVideoFrame();
  const Detection* nearest = nullptr;
  for (const Detection& d : tracks_.boxes)
    if (d.trackId == id &&
        (!nearest || std::abs(d.frame - frame) < std::abs(nearest->frame - frame)))
      nearest = &d;
  if (!nearest) return setStatus(tr("Track %1 has no box to copy.").arg(id)), false;
  return push(track::setTrackBoxCommand(tracks_, id, frame, nearest->box));
}

bool TrackEditController::jumpToTrackEnd(int direction) {
  const int frame = playheadVideoFrame();
  // The playhead moves in LiDAR frames: skip ends that land on the same LiDAR frame.
  const int here = lidarFrameOfVideoFrame(frame);
  for (std::optional<int> f = track::adjacentTrackEnd(tracks_.boxes, frame, direction); f;
       f = track::adjacentTrackEnd(tracks_.boxes, *f, direction)) {
    const int target = lidarFrameOfVideoFrame(*f);
    if (target == here) continue;
    window_->playback()->setCurrentFrame(target);
    return true;
  }
  setStatus(tr("No further track end."));
  return false;
}

}  // namespace s4d::app
