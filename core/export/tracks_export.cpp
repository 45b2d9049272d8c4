#include "core/export/tracks_export.h"

#include "core/body/lbs.h"
#include "core/export/motion_eval.h"
#include "core/formats/mot_text.h"
#include "core/formats/trajectory_io.h"

namespace s4d {
namespace {

Trajectory bodyTrajectory(const BodyModel& model, const SmplMotion& motion,
                          const std::vector<double>& times, JobContext& job) {
  LbsOptions o;
  o.withVertices = false;
  const auto joints = evaluateMotion(model, motion, o, &job).joints;
  Trajectory t = pelvisTrajectory(motion, joints);
  for (std::size_t i = 0; i < t.size() && i < times.size(); ++i) t[i].time = times[i];
  return t;
}

}  // namespace

bool exportTracks(const ExportInputs& in, const std::filesystem::path& path) {
  if (in.tracks.empty()) return false;
  writeMot(path, in.tracks);
  return true;
}

std::vector<double> labelFrameTimes(const ExportInputs& in) {
  const auto& traj = in.labels.firstPerson.lidarTraj;
  const std::size_t n = in.labels.frameNum.size();
  std::vector<double> times(n);
  const auto& pcdTimes = in.sequence->lidarTimes();
  for (std::size_t i = 0; i < n; ++i) {
    const auto f = in.labels.frameNum[i];
    if (traj.size() == n) {
      times[i] = traj[i][8];
    } else if (f >= 0 && std::size_t(f) < pcdTimes.size()) {
      times[i] = pcdTimes[std::size_t(f)];
    } else {
      times[i] = double(i) / (in.labels.framerate > 0 ? in.labels.framerate : 20.0);
    }
  }
  return times;
}

std::vector<std::filesystem::path> exportTrajectories(const ExportInputs& in,
                                                      const BodyModel& model,
                                                      const std::filesystem::path& dir,
                                                      JobContext& job) {
  std::vector<std::filesystem::path> written;
  const std::string name = in.sequence->name();
  const std::vector<double> times = labelFrameTimes(in);
  Trajectory sensor = in.sequence->lidarTrajectory();
  if (sensor.empty()) {
    for (const auto& r : in.labels.firstPerson.lidarTraj) {
      TimedPose p;
      p.time = r[8];
      p.translation = {r[1], r[2], r[3]};
      p.rotation = Eigen::Quaterniond(r[7], r[4], r[5], r[6]).normalized();
      sensor.push_back(p);
    }
  }
  if (!sensor.empty()) {
    written.push_back(dir / (name + "_sensor.tum"));
    writeTumTrajectory(written.back(), sensor);
  }
  if (in.motion.motion.size() > 0) {
    SubJobContext sub(job, 0.0, 0.5);
    written.push_back(dir / (name + "_performer.tum"));
    writeTumTrajectory(written.back(), bodyTrajectory(model, in.motion.motion, times, sub));
  }
  const SmplMotion& scanner = in.labels.firstPerson.motion;
  if (scanner.size() > 0 && scanner.size() == scanner.trans.size()) {
    SubJobContext sub(job, 0.5, 1.0);
    written.push_back(dir / (name + "_scanner_body.tum"));
    writeTumTrajectory(written.back(), bodyTrajectory(model, scanner, times, sub));
  }
  return written;
}

}  // namespace s4d
