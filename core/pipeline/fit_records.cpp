#include "core/pipeline/fit_records.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/eval/joint_metrics.h"
#include "core/project/annotation_commands.h"
#include "core/project/annotation_kinds.h"
#include "core/project/macro_command.h"
#include "core/project/project_store.h"
#include "core/sequence/sequence_layout.h"

namespace s4d::pipeline {
namespace {

using nlohmann::json;

}  // namespace

json lossTermsJson(const fit::LossTerms& l) {
  return {{"mesh_to_points", l.meshToPoints},
          {"contact", l.contact},
          {"foot_slide", l.footSlide},
          {"prior", l.prior},
          {"prior_velocity", l.priorVelocity},
          {"smooth_trans", l.smoothTrans},
          {"smooth_orient", l.smoothOrient},
          {"smooth_joints", l.smoothJoints},
          {"boundary", l.boundary},
          {"pose_prior", l.posePrior},
          {"total", l.total()}};
}

namespace {

// NaN is not JSON: frames without data are null.
json nullableArray(const std::vector<double>& v) {
  json a = json::array();
  for (const double x : v) a.push_back(std::isfinite(x) ? json(x) : json(nullptr));
  return a;
}

// FNV-1a, enough to tell inputs apart (not a security hash).
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(std::string_view s) {
    for (const unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    h = (h ^ 0xff) * 1099511628211ull;  // separator
  }
};

void addFile(Fnv& f, const std::filesystem::path& p) {
  std::error_code ec;
  f.add(p.filename().string());
  const auto size = std::filesystem::file_size(p, ec);
  f.add(ec ? "missing" : std::to_string(size));
  const auto time = std::filesystem::last_write_time(p, ec);
  f.add(ec ? "-" : std::to_string(time.time_since_epoch().count()));
}

}  // namespace

std::string fitRecordKey(const std::string& method, int first, int last) {
  return method + "_" + std::to_string(first) + "_" + std::to_string(last);
}

FitRecord makeFitRecord(const fit::FitResult& segment, const std::vector<SmplPose>& poses,
                        const std::vector<Eigen::Vector3d>& trans, int motionFirst,
                        const fit::FitInput& input, const std::string& method,
                        const std::string& fingerprint) {
  FitRecord r;
  r.method = method;
  r.first = segment.first;
  r.last = segment.last;
  r.key = fitRecordKey(method, r.first, r.last);
  r.fingerprint = fingerprint;
  const int a = r.first - motionFirst, b = r.last - motionFirst;
  if (a < 0 || b >= static_cast<int>(poses.size()) || poses.size() != trans.size())
    throw InvalidArgument("fit record: the segment lies outside the fitted motion");
  r.poses.assign(poses.begin() + a, poses.begin() + b + 1);
  r.trans.assign(trans.begin() + a, trans.begin() + b + 1);
  r.betas = input.betas;
  r.frameDataRms = segment.frameDataRms;
  r.frameDataRmsImu = segment.frameDataRmsImu;
  r.seconds = segment.seconds;
  r.iterations = segment.iterations;
  r.initial = segment.initial;
  r.final = segment.final;
  r.termination = segment.termination;
  if (segment.failed()) {
    r.state = "failed";
    r.failure = segment.failure;
  }
  return r;
}

std::unique_ptr<Command> storeFitRecordCommand(const FitRecord& r) {
  json metrics = {{"seconds", r.seconds},
                  {"iterations", r.iterations},
                  {"initial", lossTermsJson(r.initial)},
                  {"final", lossTermsJson(r.final)},
                  {"frame_data_rms", nullableArray(r.frameDataRms)},
                  {"frame_data_rms_imu", nullableArray(r.frameDataRmsImu)}};
  if (r.imuGlobalMpjpe) metrics["imu_g_mpjpe_mm"] = *r.imuGlobalMpjpe;
  if (r.fitGlobalMpjpe) metrics["fit_g_mpjpe_mm"] = *r.fitGlobalMpjpe;
  if (!r.termination.empty()) metrics["termination"] = r.termination;
  json result = {
      {"state", r.state}, {"method", r.method}, {"input", r.fingerprint}, {"metrics", metrics}};
  if (!r.failure.empty()) result["failure"] = r.failure;
  if (!r.cameraFrames.empty()) {
    json poses = json::array();
    for (const Eigen::Matrix4d& m : r.cameraPoses) {
      json flat = json::array();
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) flat.push_back(m(a, b));
      poses.push_back(std::move(flat));
    }
    result["camera"] = {{"video_frames", r.cameraFrames}, {"cam_pose", std::move(poses)}};
    if (r.cameraRmsBefore) result["camera"]["keypoint_rms_px_before"] = *r.cameraRmsBefore;
    if (r.cameraRmsAfter) result["camera"]["keypoint_rms_px_after"] = *r.cameraRmsAfter;
  }
  json motion = {{"first", r.first}, {"last", r.last}, {"method", r.method}, {"betas", r.betas}};
  motion["poses"] = json::array();
  motion["trans"] = json::array();
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    motion["poses"].push_back(r.poses[i]);
    motion["trans"].push_back({r.trans[i].x(), r.trans[i].y(), r.trans[i].z()});
  }
  const json segment = {{"first", r.first}, {"last", r.last}, {"label", r.method + " fit"}};
  std::vector<std::unique_ptr<Command>> parts;
  parts.push_back(
      std::make_unique<SetAnnotationCommand>(annotation_kinds::kSegment, r.key, segment.dump()));
  parts.push_back(
      std::make_unique<SetAnnotationCommand>(annotation_kinds::kFitMotion, r.key, motion.dump()));
  parts.push_back(
      std::make_unique<SetAnnotationCommand>(annotation_kinds::kFitResult, r.key, result.dump()));
  return std::make_unique<MacroCommand>(
      "Fit frames " + std::to_string(r.first) + ".." + std::to_string(r.last), std::move(parts));
}

namespace {

// The undo text's verb of a decision; InvalidArgument for a state a user cannot set.
const char* decisionVerb(const std::string& state) {
  if (state == "accepted") return "Accept";
  if (state == "rejected") return "Reject";
  if (state == "pending") return "Reopen";
  throw InvalidArgument("fit state must be pending, accepted or rejected");
}

}  // namespace

std::unique_ptr<Command> setFitStateCommand(ProjectStore& store, const std::string& key,
                                            const std::string& state) {
  const std::string verb = decisionVerb(state);
  const auto text = store.get(annotation_kinds::kFitResult, key);
  if (!text) throw InvalidArgument("no fit result '" + key + "' in the project");
  json v = json::parse(*text, nullptr, false);
  if (!v.is_object())
    throw FormatError(store.file().string(), "fit.result '" + key + "' is not an object");
  if (state == "accepted" && v.value("state", "") == "failed")
    throw InvalidArgument("fit " + key + " failed (" +
                          v.value("failure", std::string("no reason")) +
                          "): a failed fit cannot be accepted");
  v["state"] = state;
  return std::make_unique<SetAnnotationCommand>(annotation_kinds::kFitResult, key, v.dump(),
                                                verb + " fit " + key);
}

FitDecision decideFitsCommand(ProjectStore& store, int first, int last, const std::string& state) {
  const std::string verb = decisionVerb(state);
  FitDecision d;
  std::vector<std::unique_ptr<Command>> parts;
  for (const FitSummary& s : readFitSummaries(store)) {
    if (s.first < first || s.last > last || s.state == state) continue;
    if (s.state == "failed") {
      if (state == "accepted") d.skippedFailed.push_back(s.key);
      if (state == "accepted" || state == "pending") continue;
    }
    parts.push_back(setFitStateCommand(store, s.key, state));
    d.keys.push_back(s.key);
  }
  if (parts.empty()) return d;
  d.command = std::make_unique<MacroCommand>(verb + " " + std::to_string(parts.size()) +
                                                 " fit(s) in frames " + std::to_string(first) +
                                                 ".." + std::to_string(last),
                                             std::move(parts));
  return d;
}

std::vector<StoredSegment> readStoredSegments(ProjectStore& store) {
  std::vector<StoredSegment> out;
  for (const AnnotationEntry& e : store.list(annotation_kinds::kSegment)) {
    const json j = json::parse(e.value, nullptr, false);
    if (!j.is_object() || !j.contains("first") || !j.contains("last") ||
        !j["first"].is_number_integer() || !j["last"].is_number_integer())
      continue;
    StoredSegment s;
    s.key = e.key;
    s.first = j["first"].get<int>();
    s.last = j["last"].get<int>();
    if (s.first < 0 || s.last < s.first) continue;
    if (j.contains("label") && j["label"].is_string()) s.label = j["label"];
    if (const auto r = store.get(annotation_kinds::kFitResult, e.key)) {
      const json v = json::parse(*r, nullptr, false);
      s.state = v.is_object() && v.contains("state") && v["state"].is_string()
                    ? v["state"].get<std::string>()
                    : "pending";
    }
    out.push_back(std::move(s));
  }
  std::sort(out.begin(), out.end(),
            [](const StoredSegment& a, const StoredSegment& b) { return a.first < b.first; });
  return out;
}

std::vector<FitSummary> readFitSummaries(ProjectStore& store) {
  const std::string file = store.file().string();
  std::vector<FitSummary> out;
  for (const AnnotationEntry& e : store.list(annotation_kinds::kFitResult)) {
    const json v = json::parse(e.value, nullptr, false);
    if (!v.is_object()) throw FormatError(file, "fit.result '" + e.key + "' is not an object");
    FitSummary s;
    s.key = e.key;
    try {
      s.state = v.value("state", "pending");
      s.method = v.value("method", "joint");
      s.fingerprint = v.value("input", "");
      s.failure = v.value("failure", "");
      if (const auto seg = store.get(annotation_kinds::kSegment, e.key)) {
        const json j = json::parse(*seg);
        s.first = j.at("first").get<int>();
        s.last = j.at("last").get<int>();
      }
      const json m = v.value("metrics", json::object());
      s.seconds = m.value("seconds", 0.0);
      s.iterations = m.value("iterations", 0);
      if (m.contains("final")) s.finalLoss = m["final"].value("total", 0.0);
      if (m.contains("initial")) s.initialLoss = m["initial"].value("total", 0.0);
      if (m.contains("imu_g_mpjpe_mm")) s.imuGlobalMpjpe = m["imu_g_mpjpe_mm"].get<double>();
      if (m.contains("fit_g_mpjpe_mm")) s.fitGlobalMpjpe = m["fit_g_mpjpe_mm"].get<double>();
      for (const auto& [name, out] : {std::pair{"frame_data_rms", &s.frameDataRms},
                                      std::pair{"frame_data_rms_imu", &s.frameDataRmsImu}})
        if (m.contains(name))
          for (const auto& x : m[name])
            out->push_back(x.is_number() ? x.get<double>() : std::nan(""));
    } catch (const json::exception& ex) {
      throw FormatError(file, "fit.result '" + e.key + "': " + ex.what());
    }
    out.push_back(std::move(s));
  }
  std::sort(out.begin(), out.end(), [](const FitSummary& a, const FitSummary& b) {
    return a.first != b.first ? a.first < b.first : a.key < b.key;
  });
  return out;
}

std::optional<FitRecord> readFitMotion(ProjectStore& store, const std::string& key) {
  const auto text = store.get(annotation_kinds::kFitMotion, key);
  if (!text) return std::nullopt;
  const std::string file = store.file().string();
  FitRecord r;
  r.key = key;
  try {
    const json m = json::parse(*text);
    r.first = m.at("first").get<int>();
    r.last = m.at("last").get<int>();
    r.method = m.value("method", "joint");
    const auto& poses = m.at("poses");
    const auto& trans = m.at("trans");
    if (poses.size() != trans.size() || static_cast<int>(poses.size()) != r.last - r.first + 1)
      throw FormatError(file, "fit.motion '" + key + "' does not have one pose per frame");
    for (std::size_t i = 0; i < poses.size(); ++i) {
      r.poses.push_back(poses[i].get<SmplPose>());
      const auto t = trans[i].get<std::array<double, 3>>();
      r.trans.emplace_back(t[0], t[1], t[2]);
    }
    if (m.contains("betas")) r.betas = m["betas"].get<std::array<double, 10>>();
  } catch (const json::exception& ex) {
    throw FormatError(file, "fit.motion '" + key + "': " + ex.what());
  }
  return r;
}

void addTruthErrors(FitRecord& r, const fit::FitInput& in, const SmplMotion& truth) {
  if (r.first < 0 || r.last >= static_cast<int>(truth.size()) ||
      r.last >= static_cast<int>(in.frames.size()) ||
      r.poses.size() != static_cast<std::size_t>(r.last - r.first + 1))
    throw InvalidArgument("fit record " + r.key + ": the truth or the input does not cover it");
  SmplMotion t, imu, fitted;
  t.betas = imu.betas = fitted.betas = in.betas;
  for (int i = r.first; i <= r.last; ++i) {
    const auto k = static_cast<std::size_t>(i);
    t.poses.push_back(truth.poses[k]);
    t.trans.push_back(truth.trans[k]);
    imu.poses.push_back(in.frames[k].imuPose);
    imu.trans.push_back(in.frames[k].imuTrans);
  }
  fitted.poses = r.poses;
  fitted.trans = r.trans;
  r.imuGlobalMpjpe = eval::compareMotions(*in.model, imu, t, false).meanGlobalMpjpe;
  r.fitGlobalMpjpe = eval::compareMotions(*in.model, fitted, t, false).meanGlobalMpjpe;
}

std::vector<fit::HumanPointEdit> readHumanPointEdits(ProjectStore& store) {
  std::vector<fit::HumanPointEdit> out;
  for (const FrameItem& item : store.trackItems(annotation_kinds::kHumanPointEdit, 0))
    out.push_back({item.frame, item.value});
  return out;
}

std::string fitInputFingerprint(const std::filesystem::path& sequenceDir, ProjectStore* store) {
  Fnv f;
  const SequenceLayout layout = discoverSequence(sequenceDir);
  addFile(f, layout.labels);
  addFile(f, layout.sceneMap);
  if (store) {
    for (const char* kind :
         {annotation_kinds::kClockModel, annotation_kinds::kSyncPeak, annotation_kinds::kIntrinsics,
          annotation_kinds::kExtrinsics, annotation_kinds::kImuToWorld}) {
      f.add(kind);
      for (const AnnotationEntry& e : store->list(kind)) f.add(e.key), f.add(e.value);
    }
    // Human-point edits are frame items (track 0).
    for (const FrameItem& item : store->trackItems(annotation_kinds::kHumanPointEdit, 0))
      f.add(std::to_string(item.frame)), f.add(item.value);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(f.h));
  return hex;
}

}  // namespace s4d::pipeline
