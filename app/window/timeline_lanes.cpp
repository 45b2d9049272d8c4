#include "app/window/timeline_lanes.h"

#include <QCoreApplication>
#include <algorithm>
#include <climits>
#include <cmath>
#include <map>

#include "core/mapping/trajectory_review.h"
#include "core/overlay/overlay_primitives.h"
#include "core/pipeline/fit_records.h"
#include "core/project/project_store.h"
#include "core/sync/sync_session.h"

namespace s4d::app {
namespace {

QString tr(const char* text) {
  return QCoreApplication::translate("TimelineLanes", text);
}

QColor segmentColour(const QString& state) {
  if (state == "accepted") return {90, 200, 110};
  if (state == "rejected") return {220, 80, 70};
  if (state == "pending") return {90, 150, 240};  // fitted, not reviewed yet
  if (state == "failed") return {200, 60, 170};   // the solve failed: cannot be accepted
  return {120, 120, 130};                         // not fitted
}

double lidarTime(const std::vector<double>& t, int frame) {
  if (t.empty()) return 0;
  return t[static_cast<std::size_t>(std::clamp(frame, 0, static_cast<int>(t.size()) - 1))];
}

ui::TimelineLane trackLane(const LaneInputs& in) {
  ui::TimelineLane lane{tr("Tracks"), QColor(200, 200, 200), {}, {}};
  lane.id = "tracks";
  std::map<int, std::vector<int>> framesOf;
  for (std::size_t f = 0; f < in.boxesByVideoFrame->size(); ++f)
    for (const Detection& d : (*in.boxesByVideoFrame)[f])
      if (d.trackId >= 0) framesOf[d.trackId].push_back(static_cast<int>(f));
  std::vector<std::pair<int, int>> order;  // (-length, id): the longest first, performer top
  for (const auto& [id, frames] : framesOf)
    order.emplace_back(id == in.performerTrack ? INT_MIN : -static_cast<int>(frames.size()), id);
  std::sort(order.begin(), order.end());
  if (static_cast<int>(order.size()) > in.maxTrackRows) {
    lane.name = tr("Tracks %1/%2").arg(in.maxTrackRows).arg(order.size());
    order.resize(static_cast<std::size_t>(in.maxTrackRows));
  }
  const auto videoMaster = [&](int f) {
    const auto& vt = in.videoStreamTimes;
    const double s = f < static_cast<int>(vt.size()) ? vt[static_cast<std::size_t>(f)] : 0.0;
    return in.clocks.video.model.toMaster(s);
  };
  const double frameGap =
      in.videoStreamTimes.size() > 1 ? in.videoStreamTimes[1] - in.videoStreamTimes[0] : 1 / 30.0;
  for (std::size_t row = 0; row < order.size(); ++row) {
    const int id = order[row].second;
    const auto c = overlay::trackColour(id);
    const auto& frames = framesOf[id];
    // Runs of frames with gaps of at most two frames are one bar.
    for (std::size_t i = 0; i < frames.size();) {
      std::size_t j = i;
      while (j + 1 < frames.size() && frames[j + 1] - frames[j] <= 3) ++j;
      ui::TimelineSpan s{videoMaster(frames[i]), videoMaster(frames[j]) + frameGap,
                         QColor(c.r, c.g, c.b), QString("#%1").arg(id)};
      s.row = static_cast<int>(row);
      s.highlighted = id == in.performerTrack;
      lane.spans.push_back(s);
      i = j + 1;
    }
  }
  lane.rows = std::max<int>(1, static_cast<int>(order.size()));
  return lane;
}

}  // namespace

ProjectLaneData readProjectLaneData(ProjectStore& store, const pipeline::StreamClocks& clocks) {
  ProjectLaneData out;
  for (const sync::SyncPeak& p : sync::readStoredPeaks(store)) {
    // Peaks are stored on their stream's clock.
    double master = p.time;
    if (p.stream == sync::PeakStream::Rgb)
      master = clocks.video.model.toMaster(p.time);
    else if (p.stream == sync::PeakStream::Mocap)
      master = clocks.imu.model.toMaster(p.time);
    out.peaks.push_back(
        {QString(sync::streamName(p.stream)), QString::fromStdString(p.key), master});
  }
  std::sort(out.peaks.begin(), out.peaks.end(), [](const PeakMark& a, const PeakMark& b) {
    return a.stream != b.stream ? a.stream < b.stream : a.masterTime < b.masterTime;
  });
  for (const pipeline::StoredSegment& s : pipeline::readStoredSegments(store))
    out.segments.push_back({QString::fromStdString(s.key), QString::fromStdString(s.label), s.first,
                            s.last, QString::fromStdString(s.state)});
  for (const mapping::StoredReviewItem& r : mapping::readReviewItems(store))
    out.reviewItems.push_back(
        {r.frame, QString::fromStdString(r.problem), QString::fromStdString(r.state)});
  return out;
}

std::vector<ui::TimelineLane> buildTimelineLanes(const LaneInputs& in) {
  std::vector<ui::TimelineLane> lanes;
  auto add = [&](QString id, QString name, QColor colour) -> ui::TimelineLane& {
    lanes.push_back(ui::TimelineLane{std::move(name), colour, {}, {}});
    lanes.back().id = std::move(id);
    return lanes.back();
  };
  // A gap is a frame without points: it gets a mark on its own lane, not a LiDAR tick.
  std::vector<double> frames, gaps;
  frames.reserve(in.lidarTimes.size());
  for (std::size_t i = 0, g = 0; i < in.lidarTimes.size(); ++i) {
    while (g < in.lidarGaps.size() && in.lidarGaps[g] < i) ++g;
    (g < in.lidarGaps.size() && in.lidarGaps[g] == i ? gaps : frames).push_back(in.lidarTimes[i]);
  }
  add("lidar", tr("LiDAR"), QColor(110, 180, 250)).instants = std::move(frames);
  if (!gaps.empty())
    add("lidar.gaps", tr("LiDAR gaps"), QColor(235, 70, 60)).instants = std::move(gaps);
  if (!in.videoStreamTimes.empty()) {
    auto& v = add("video", tr("Video"), QColor(140, 220, 140));
    v.instants.reserve(in.videoStreamTimes.size());
    for (double t : in.videoStreamTimes) v.instants.push_back(in.clocks.video.model.toMaster(t));
  }
  if (in.imuFrames > 0 && in.imuRate > 0) {
    auto& imu = add("imu", tr("IMU"), QColor(230, 150, 230));
    imu.instants.reserve(static_cast<std::size_t>(in.imuFrames));
    for (int k = 0; k < in.imuFrames; ++k)
      imu.instants.push_back(in.clocks.imu.model.toMaster(k / in.imuRate));
  }
  if (in.boxesByVideoFrame && !in.boxesByVideoFrame->empty()) lanes.push_back(trackLane(in));
  for (const char* stream : {"lidar", "rgb", "mocap"}) {
    std::vector<double> times;
    for (const auto& p : in.project.peaks)
      if (p.stream == stream) times.push_back(p.masterTime);
    if (times.empty()) continue;
    auto& lane = add(QString("peaks.") + stream, tr("Peaks %1").arg(stream), QColor(255, 210, 80));
    lane.instants = std::move(times);
    lane.draggable = true;
  }
  if (!in.project.segments.empty()) {
    auto& seg = add("segments", tr("Segments"), QColor(120, 120, 130));
    for (const auto& s : in.project.segments)
      seg.spans.push_back({lidarTime(in.lidarTimes, s.first), lidarTime(in.lidarTimes, s.last),
                           segmentColour(s.state),
                           (s.label.isEmpty() ? s.id : s.label) +
                               (s.state == "failed" ? tr(" (failed)") : QString())});
  }
  if (!in.project.reviewItems.empty()) {
    auto& rev = add("review", tr("Review"), QColor(240, 110, 90));
    for (const auto& r : in.project.reviewItems)
      rev.instants.push_back(lidarTime(in.lidarTimes, r.frame));
    std::sort(rev.instants.begin(), rev.instants.end());
  }
  add("bookmarks", tr("Bookmarks"), QColor(250, 170, 60)).instants = in.bookmarks;
  return lanes;
}

}  // namespace s4d::app
