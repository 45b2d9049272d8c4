#include "core/sync/sequence_sync.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "core/base/error.h"
#include "core/body/procedural_body.h"
#include "core/formats/coco_json.h"
#include "core/formats/mot_text.h"
#include "core/labels/labels.h"
#include "core/mocap/bvh_to_smpl.h"
#include "core/npz/npz.h"
#include "core/sequence/labels_timeline.h"
#include "core/sequence/sequence.h"
#include "core/sequence/sequence_layout.h"

namespace s4d::sync {
namespace fs = std::filesystem;
namespace {

// The first file in `dir` whose name ends with `suffix` (sorted by name), or empty.
void finishStream(StreamSync& s, const std::vector<double>& lidarPeaks,
                  const SequenceSyncOptions& o) {
  s.match = matchPeaks(s.peaks, lidarPeaks, o.match);
  if (s.match.pairs.empty()) {
    s.message = s.stream + ": no peaks matched the LiDAR peaks: " + s.match.message;
    return;
  }
  // One pair out of several peaks on both sides: no interval between the stream's peaks
  // matches one between the LiDAR's, so any pair fits as well as another; a model from it
  // would be a guess.
  if (s.match.pairs.size() == 1 && s.peaks.size() >= 2 && lidarPeaks.size() >= 2) {
    s.message = s.stream + ": none of the " + std::to_string(s.peaks.size()) +
                " peaks' spacings matches the " + std::to_string(lidarPeaks.size()) +
                " LiDAR peaks' (within " + std::to_string(o.match.tolerance) +
                " s): no clock fitted; check or give the peak times";
    s.match.pairs.clear();
    s.match.indices.clear();
    return;
  }
  s.fit = fitClock(s.match.pairs, o.fit);
  s.message = s.match.message;
}

// A jump seen by the IMU and re-timed in the LiDAR stream.
struct JumpTiming {
  double imuTime = 0, lidarTime = 0;
};

// The LiDAR jumps the IMU confirmed (matched pairs). With `retime`, each matched LiDAR
// suggestion first moves to the time where the LiDAR foot signal best matches the IMU jump's
// waveform (only those that fit are kept), and the IMU clock is refitted.
void confirmLidarPeaks(SequenceSync& out, const Waveform& imuWave, const Waveform& lidarWave,
                       const SequenceSyncOptions& o, bool retime,
                       std::map<std::size_t, JumpTiming>& jumps) {
  StreamSync& imu = out.imu;
  if (!imu.fit) return;
  int moved = 0;
  for (std::size_t k = 0; k < imu.match.indices.size(); ++k) {
    const auto [si, mi] = imu.match.indices[k];
    if (!retime) {
      jumps[mi] = {imu.peaks[si], out.lidarPeaks[mi]};
      continue;
    }
    const WaveformAlignment a =
        alignToTemplate(imuWave, imu.peaks[si], lidarWave, out.lidarPeaks[mi], o.waveform);
    if (!a.valid) continue;
    jumps[mi] = {imu.peaks[si], a.time};
    out.lidarPeaks[mi] = a.time;
    imu.match.pairs[k].master = a.time;
    ++moved;
  }
  if (moved) imu.fit = fitClock(imu.match.pairs, o.fit);
}

// The same for the video suggestions matched to re-timed LiDAR peaks; refits the clock.
void retimeVideoPeaks(StreamSync& video, const Waveform& imuWave, const Waveform& videoWave,
                      const SequenceSyncOptions& o,
                      const std::map<std::size_t, JumpTiming>& jumps) {
  if (!video.fit) return;
  int moved = 0;
  for (std::size_t k = 0; k < video.match.indices.size(); ++k) {
    const auto [si, mi] = video.match.indices[k];
    const auto jump = jumps.find(mi);
    if (jump == jumps.end()) continue;
    const WaveformAlignment a =
        alignToTemplate(imuWave, jump->second.imuTime, videoWave, video.peaks[si], o.waveform);
    if (!a.valid) continue;
    video.peaks[si] = a.time;
    video.match.pairs[k] = {a.time, jump->second.lidarTime};
    ++moved;
  }
  if (moved) video.fit = fitClock(video.match.pairs, o.fit);
}

// Median horizontal position of the performer's LiDAR points within 0.3 s of master time t
// (z = 0: the lifting only needs the vertical plane through it); nullopt without points.
std::optional<Eigen::Vector3d> performerAnchor(const std::vector<double>& times,
                                               const std::vector<std::vector<Eigen::Vector3f>>& pts,
                                               double t) {
  std::vector<double> xs, ys;
  for (std::size_t i = 0; i < times.size() && i < pts.size(); ++i) {
    if (std::abs(times[i] - t) > 0.3) continue;
    for (const Eigen::Vector3f& p : pts[i]) {
      xs.push_back(p.x());
      ys.push_back(p.y());
    }
  }
  if (xs.empty()) return std::nullopt;
  const auto mid = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  return Eigen::Vector3d(mid(xs), mid(ys), 0.0);
}

// Re-times the matched video peaks by the performer's lifted world heights (video_heights.h)
// and refits, a few times: each fit gives better camera poses for the next.
// Confirmed LiDAR jumps (`masterJumps`) left without a video peak (the image apex was too
// far off to match) are then looked for where the clock puts them.
void retimeVideoInWorld(StreamSync& video, const VideoObservations& obs, const CameraPath& camera,
                        const std::vector<double>& lidarTimes,
                        const std::vector<std::vector<Eigen::Vector3f>>& pts,
                        const std::vector<double>& masterJumps, const SequenceSyncOptions& o) {
  if (!video.fit || camera.empty()) return;
  std::vector<std::optional<Eigen::Vector3d>> anchors;
  for (const PeakPair& p : video.match.pairs)
    anchors.push_back(performerAnchor(lidarTimes, pts, p.master));
  int keypointJumps = 0, moved = 0;
  for (int round = 0; round < o.videoWorldRounds; ++round) {
    moved = keypointJumps = 0;
    for (std::size_t k = 0; k < video.match.pairs.size(); ++k) {
      if (!anchors[k]) continue;
      const std::size_t si = video.match.indices[k].first;
      const VideoApex a =
          liftedVideoApex(obs, camera, video.fit->clock, *anchors[k], video.peaks[si], o.videoApex);
      if (!a.valid) continue;
      video.peaks[si] = a.time;
      video.match.pairs[k].stream = a.time;
      ++moved;
      keypointJumps += a.fromKeypoints ? 1 : 0;
    }
    if (!moved) return;
    video.fit = fitClock(video.match.pairs, o.fit);
  }
  int found = 0;
  for (const double master : o.findMissingVideoJumps ? masterJumps : std::vector<double>{}) {
    bool paired = false;
    for (const PeakPair& p : video.match.pairs)
      paired = paired || std::abs(p.master - master) < 0.3;
    const auto anchor = paired ? std::nullopt : performerAnchor(lidarTimes, pts, master);
    if (!anchor) continue;
    const double guess = video.fit->clock.toStream(master);
    const VideoApex a = liftedVideoApex(obs, camera, video.fit->clock, *anchor, guess, o.videoApex);
    if (!a.valid || std::abs(video.fit->clock.toMaster(a.time) - master) > o.match.tolerance)
      continue;
    video.match.indices.push_back({video.peaks.size(), video.match.indices.size()});
    video.peaks.push_back(a.time);
    video.peakScores.push_back(0.5);
    video.match.pairs.push_back({a.time, master});
    ++found;
  }
  if (found) {
    // Pairs in stream time order, as the fit's residuals are.
    std::vector<std::size_t> order(video.match.pairs.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return video.match.pairs[a].stream < video.match.pairs[b].stream;
    });
    PeakMatch sorted = video.match;
    for (std::size_t k = 0; k < order.size(); ++k) {
      sorted.pairs[k] = video.match.pairs[order[k]];
      sorted.indices[k] = video.match.indices[order[k]];
    }
    video.match = std::move(sorted);
    video.fit = fitClock(video.match.pairs, o.fit);
    video.fit->notes.push_back(std::to_string(found) +
                               " video peaks found by world heights where the clock put a "
                               "confirmed LiDAR jump");
  }
  video.fit->notes.push_back(std::to_string(moved) + " video peaks timed by world heights (" +
                             std::to_string(keypointJumps) + " from keypoints, the rest from " +
                             "box bottoms)");
}

}  // namespace

SequenceSync synchronizeSequence(const fs::path& dir, const SequenceSyncOptions& o,
                                 JobContext* job) {
  auto stage = [job](double fraction, const char* what) {
    if (!job) return;
    job->throwIfCancelled();
    job->reportProgress(fraction, what);
  };
  stage(0.0, "reading the labels");
  // The parts as every command finds them (by name: a folder or FIFO named like the labels is
  // refused by its reader, naming it, instead of being called missing).
  const SequenceLayout layout = discoverSequence(dir);
  const fs::path labelsPath = layout.labels;
  if (labelsPath.empty()) throw FormatError(dir.string(), "no <seq>_labels.pkl (sync needs it)");
  const labels::Labels L = labels::readLabels(labelsPath);
  {  // the LiDAR peaks are timed by the labels' rows: they must sit on the capture's frames
    SequenceOpenOptions open;
    open.summarizeStreams = false;
    requireLabelsOnTimeline(L, labelsPath.string(), Sequence::open(dir, open)->lidarTimeline());
  }
  SequenceSync out;
  out.video.stream = "video";
  out.imu.stream = "imu";

  stage(0.2, "LiDAR jump suggestions");
  // LiDAR: the master clock.
  Waveform lidarWave;
  const auto& traj = L.firstPerson.lidarTraj;
  std::vector<double> times(traj.size());
  for (std::size_t i = 0; i < traj.size(); ++i) times[i] = traj[i][8];
  std::vector<std::vector<Eigen::Vector3f>> pts(times.size());
  {
    std::map<std::int64_t, std::size_t> indexOfId;
    for (std::size_t i = 0; i < L.frameNum.size(); ++i) indexOfId[L.frameNum[i]] = i;
    const auto& sp = L.secondPerson;
    for (std::size_t k = 0; k < sp.pointFrame.size() && k < sp.pointClouds.size(); ++k) {
      const auto it = indexOfId.find(sp.pointFrame[k]);
      if (it != indexOfId.end() && it->second < pts.size()) pts[it->second] = sp.pointClouds[k];
    }
  }
  if (!o.lidarPeaks.empty()) {
    out.lidarPeaks = o.lidarPeaks;
    out.lidarScores.assign(o.lidarPeaks.size(), 1.0);
  } else {
    lidarWave = {times, lidarFootSignal(pts, o.lidar.minPoints, o.lidar.footBand)};
    for (const PeakCandidate& c : lidarJumpCandidates(times, pts, o.lidar)) {
      out.lidarPeaks.push_back(c.time);
      out.lidarScores.push_back(c.score);
    }
  }
  SequenceSyncOptions opt = o;
  if (!L.firstPerson.lidarTraj.empty()) {
    opt.match.masterStart = L.firstPerson.lidarTraj.front()[8];
    opt.match.masterEnd = L.firstPerson.lidarTraj.back()[8];
  }
  if (out.lidarPeaks.empty())
    throw InvalidArgument("sync: no jump found in the LiDAR stream of " + dir.string() +
                          ": give the peak times (--lidar-peaks)");

  stage(0.35, "IMU jumps (forward kinematics)");
  // IMU: jumps in the mocap motion at its native rate.
  Waveform imuWave;
  std::map<std::size_t, JumpTiming> jumps;  // by LiDAR peak index, once re-timed
  const fs::path imuPath = layout.imuNpz;
  if (imuPath.empty()) {
    out.imu.message = "imu: no mocap_data/*.npz";
  } else {
    const SmplMotion motion = mocap::readSmplMotionNpz(imuPath);  // before the (slower) body model
    const BodyModel model =
        o.modelNpz.empty() ? makeProceduralBodyModel() : BodyModel::load(o.modelNpz);
    const FootHeights feet = computeFootHeights(model, motion);
    if (!o.imuPeaks.empty()) {
      out.imu.peaks = o.imuPeaks;
    } else {
      for (const JumpPeak& j : detectJumpPeaks(feet, o.imu)) out.imu.peaks.push_back(j.time);
    }
    out.imu.peakScores.assign(out.imu.peaks.size(), 1.0);
    imuWave.times = feet.times;
    for (std::size_t k = 0; k < feet.times.size(); ++k)
      imuWave.values.push_back(0.5 * (feet.left[k] + feet.right[k]));
    finishStream(out.imu, out.lidarPeaks, opt);
    confirmLidarPeaks(out, imuWave, lidarWave, opt,
                      o.refineLidarByWaveform && !lidarWave.times.empty(), jumps);
  }

  stage(0.7, "video jump suggestions");
  // Video: the performer's box from the tracked detections.
  if (!o.videoPeaks.empty()) {
    out.video.peaks = o.videoPeaks;
    out.video.peakScores.assign(o.videoPeaks.size(), 1.0);
    finishStream(out.video, out.lidarPeaks, opt);
  } else {
    const fs::path motPath = layout.detectionsMot;
    const double fps = L.rgbInfo ? L.rgbInfo->camera.fps : 0;
    if (motPath.empty() || !(fps > 0)) {
      out.video.message = "video: no <seq>_tracks_mot.txt or no RGB_info fps";
    } else {
      const std::vector<Detection> dets = readMot(motPath);
      int frames = 0;
      for (const Detection& d : dets) frames = std::max(frames, d.frame + 1);
      std::vector<std::pair<int, Box2d>> hints;
      if (L.rgbFrames)
        for (std::size_t i = 0; i < L.rgbFrames->bbox.size(); ++i) {
          if (!L.rgbFrames->bbox[i] || i >= L.rgbFrames->fileBasename.size()) continue;
          const double t = std::atof(L.rgbFrames->fileBasename[i].c_str());
          hints.push_back({static_cast<int>(std::lround(t * fps)), *L.rgbFrames->bbox[i]});
        }
      std::vector<double> videoTimes(frames);
      for (int j = 0; j < frames; ++j) videoTimes[j] = j / fps;
      // A video peak is timed to about a frame: a drop must exceed one frame period.
      opt.fit.dropTolerance = std::max(opt.fit.dropTolerance, 1.0 / fps);
      VideoPeakOptions vo = o.video;
      if (vo.imageHeight == 0 && L.rgbInfo) vo.imageHeight = L.rgbInfo->camera.height;
      const std::vector<std::optional<Box2d>> boxes = performerBoxes(dets, hints, frames);
      for (const PeakCandidate& c : videoJumpCandidates(videoTimes, boxes, vo)) {
        out.video.peaks.push_back(c.time);
        out.video.peakScores.push_back(c.score);
      }
      if (jumps.size() >= 2) {
        // Match against the LiDAR jumps the IMU confirmed: a spurious LiDAR suggestion can
        // otherwise pair with a spurious video one.
        std::vector<double> confirmed;
        std::map<std::size_t, JumpTiming> byConfirmed;
        for (const auto& [index, jump] : jumps) {
          byConfirmed[confirmed.size()] = jump;
          confirmed.push_back(jump.lidarTime);
        }
        finishStream(out.video, confirmed, opt);
        if (o.refineByWaveform)
          retimeVideoPeaks(out.video, imuWave, {videoTimes, videoFootSignal(boxes, vo.imageHeight)},
                           opt, byConfirmed);
      } else {
        finishStream(out.video, out.lidarPeaks, opt);
      }
      // Camera poses need increasing trajectory times (a real file may repeat one).
      const bool increasing = std::adjacent_find(times.begin(), times.end(),
                                                 std::greater_equal<double>()) == times.end();
      if (o.videoWorldRounds > 0 && L.rgbInfo && L.rgbInfo->camera.valid() && !traj.empty() &&
          increasing) {
        VideoObservations obs;
        obs.camera = L.rgbInfo->camera;
        obs.camera.fps = fps;
        obs.boxes = boxes;
        const fs::path cocoPath = layout.detectionsCoco;
        if (!cocoPath.empty()) {
          std::vector<Detection> withKeypoints;
          for (CocoResult& r : readCocoResults(cocoPath)) {
            r.detection.frame = static_cast<int>(r.imageId);  // image id = video frame
            withKeypoints.push_back(r.detection);
          }
          obs.keypoints = performerKeypoints(boxes, withKeypoints);
        }
        std::vector<Eigen::Isometry3d> poses;
        for (const auto& row : traj) {
          Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
          p.linear() = Eigen::Quaterniond(row[7], row[4], row[5], row[6]).normalized().matrix();
          p.translation() = Eigen::Vector3d(row[1], row[2], row[3]);
          poses.push_back(p);
        }
        const CameraPath camera(times, poses, Eigen::Isometry3d(L.rgbInfo->lidarToCamera));
        std::vector<double> confirmedJumps;
        for (const auto& [index, jump] : jumps) confirmedJumps.push_back(jump.lidarTime);
        retimeVideoInWorld(out.video, obs, camera, times, pts, confirmedJumps, opt);
      }
    }
  }
  stage(1.0, "done");
  return out;
}

}  // namespace s4d::sync
