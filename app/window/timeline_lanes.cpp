#include "app/window/timeline_lanes.h"

#include <QCoreApplication>
#include <algorithm>
#include <climits>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "core/overlay/overlay_primitives.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"

namespace s4d::app {
namespace {

QString tr(const char* text) {
  return QCoreApplication::translate("TimelineLanes", text);
}

nlohmann::json parse(const std::string& text) {
  return nlohmann::json::parse(text, nullptr, false);
}

double number(const nlohmann::json& j, const char* key, double fallback) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}

QString text(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string()
             ? QString::fromStdString(j[key].get<std::string>())
             : QString();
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
  for (const auto& e : store.list(annotation_kinds::kSyncPeak)) {
    const auto j = parse(e.value);
    const double t = number(j, "time", NAN);
    const QString key = QString::fromStdString(e.key);
    const QString stream = key.section('/', 0, 0);
    if (!std::isfinite(t) || stream.isEmpty()) continue;
    // Peaks are stored on their stream's clock.
    double master = t;
    if (stream == "rgb" || stream == "video")
      master = clocks.video.model.toMaster(t);
    else if (stream == "mocap" || stream == "imu")
      master = clocks.imu.model.toMaster(t);
    out.peaks.push_back({stream, key, master});
  }
  std::sort(out.peaks.begin(), out.peaks.end(), [](const PeakMark& a, const PeakMark& b) {
    return a.stream != b.stream ? a.stream < b.stream : a.masterTime < b.masterTime;
  });
  for (const auto& e : store.list(annotation_kinds::kSegment)) {
    const auto j = parse(e.value);
    SegmentMark s;
    s.id = QString::fromStdString(e.key);
    s.first = static_cast<int>(number(j, "first", -1));
    s.last = static_cast<int>(number(j, "last", -1));
    s.label = text(j, "label");
    if (s.first < 0 || s.last < s.first) continue;
    if (const auto r = store.get(annotation_kinds::kFitResult, e.key))
      s.state = text(parse(*r), "state");
    out.segments.push_back(s);
  }
  for (const auto& e : store.list(annotation_kinds::kReviewItem)) {
    const auto j = parse(e.value);
    const int f = static_cast<int>(number(j, "frame", -1));
    if (f >= 0) out.reviewItems.push_back({f, text(j, "problem"), text(j, "state")});
  }
  std::sort(out.reviewItems.begin(), out.reviewItems.end(),
            [](const ReviewMark& a, const ReviewMark& b) { return a.frame < b.frame; });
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
