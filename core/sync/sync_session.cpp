#include "core/sync/sync_session.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/project/annotation_commands.h"
#include "core/project/annotation_kinds.h"
#include "core/project/macro_command.h"
#include "core/project/project_store.h"
#include "core/sync/sequence_sync.h"

namespace s4d::sync {
namespace {

using nlohmann::json;

std::string peakValue(double time, const std::string& source) {
  return json{{"time", time}, {"source", source}}.dump();
}

void requireFinite(double t, const char* what) {
  if (!std::isfinite(t)) throw InvalidArgument(std::string("sync: ") + what + " is not finite");
}

// `stream` peaks matched to `master` peaks and fitted; residuals by stored key.
StreamFit fitStream(PeakStream stream, const std::vector<SyncPeak>& streamPeaks,
                    const std::vector<SyncPeak>& master, const PeakMatchOptions& match,
                    const ClockFitOptions& fitOptions) {
  StreamFit out;
  out.stream = stream;
  const std::string name = streamName(stream);
  if (streamPeaks.empty() || master.empty()) {
    out.message = name + (streamPeaks.empty() ? ": no peaks marked" : ": no LiDAR peaks marked");
    return out;
  }
  std::vector<double> s, m;
  for (const SyncPeak& p : streamPeaks) s.push_back(p.time);
  for (const SyncPeak& p : master) m.push_back(p.time);
  out.match = matchPeaks(s, m, match);
  if (out.match.pairs.empty()) {
    out.message = name + ": no peak matched the LiDAR peaks: " + out.match.message;
    return out;
  }
  out.fit = fitClock(out.match.pairs, fitOptions);
  out.message = out.match.message;
  // fitClock sorts its pairs by stream time; matched pairs are already in that order.
  for (std::size_t k = 0; k < out.match.indices.size() && k < out.fit->residuals.size(); ++k) {
    const auto [si, mi] = out.match.indices[k];
    out.residualByKey.push_back({streamPeaks[si].key, out.fit->residuals[k]});
    out.residualByKey.push_back({master[mi].key, out.fit->residuals[k]});
  }
  return out;
}

}  // namespace

const char* streamName(PeakStream stream) {
  switch (stream) {
    case PeakStream::Lidar:
      return "lidar";
    case PeakStream::Rgb:
      return "rgb";
    case PeakStream::Mocap:
      return "mocap";
  }
  return "lidar";
}

std::optional<PeakStream> parseStream(const std::string& name) {
  if (name == "lidar") return PeakStream::Lidar;
  if (name == "rgb" || name == "video") return PeakStream::Rgb;
  if (name == "mocap" || name == "imu") return PeakStream::Mocap;
  return std::nullopt;
}

std::optional<double> SessionFit::residualOf(const std::string& key) const {
  for (const StreamFit* f : {&mocap, &rgb})
    for (const auto& [k, r] : f->residualByKey)
      if (k == key) return r;
  return std::nullopt;
}

SyncSession::SyncSession(ProjectStore& store, Push push) : store_(store), push_(std::move(push)) {
  reload();
}

SyncSession::~SyncSession() = default;

std::vector<SyncPeak> readStoredPeaks(ProjectStore& store) {
  std::vector<SyncPeak> peaks;
  for (const AnnotationEntry& e : store.list(annotation_kinds::kSyncPeak)) {
    const auto slash = e.key.find('/');
    const auto stream = parseStream(e.key.substr(0, slash));
    if (slash == std::string::npos || !stream) continue;
    const json j = json::parse(e.value, nullptr, false);
    if (!j.is_object() || !j.contains("time") || !j["time"].is_number()) continue;
    SyncPeak p;
    p.stream = *stream;
    p.key = e.key;
    p.time = j["time"].get<double>();
    if (j.contains("source") && j["source"].is_string()) p.source = j["source"].get<std::string>();
    if (std::isfinite(p.time)) peaks.push_back(std::move(p));
  }
  std::sort(peaks.begin(), peaks.end(), [](const SyncPeak& a, const SyncPeak& b) {
    return a.stream != b.stream ? a.stream < b.stream : a.time < b.time;
  });
  return peaks;
}

void SyncSession::reload() {
  peaks_ = readStoredPeaks(store_);
}

std::vector<SyncPeak> SyncSession::peaksOf(PeakStream stream) const {
  std::vector<SyncPeak> out;
  for (const SyncPeak& p : peaks_)
    if (p.stream == stream) out.push_back(p);
  return out;
}

const SyncPeak* SyncSession::find(const std::string& key) const {
  for (const SyncPeak& p : peaks_)
    if (p.key == key) return &p;
  return nullptr;
}

bool SyncSession::hasManualPeaks(PeakStream stream) const {
  return std::any_of(peaks_.begin(), peaks_.end(),
                     [&](const SyncPeak& p) { return p.stream == stream && p.source == "manual"; });
}

void SyncSession::setSuggestions(std::vector<SyncPeak> suggestions) {
  for (SyncPeak& s : suggestions) s.key.clear();
  suggestions_ = std::move(suggestions);
}

std::vector<SyncPeak> SyncSession::suggestionsOf(const SequenceSync& r) {
  std::vector<SyncPeak> out;
  auto add = [&](PeakStream stream, const std::vector<double>& times,
                 const std::vector<double>& scores) {
    for (std::size_t i = 0; i < times.size(); ++i)
      out.push_back({stream, {}, times[i], "auto", i < scores.size() ? scores[i] : 1.0});
  };
  add(PeakStream::Lidar, r.lidarPeaks, r.lidarScores);
  add(PeakStream::Rgb, r.video.peaks, r.video.peakScores);
  add(PeakStream::Mocap, r.imu.peaks, r.imu.peakScores);
  return out;
}

std::string SyncSession::freeKey(PeakStream stream) {
  const std::string prefix = std::string(streamName(stream)) + "/";
  long next = 0;
  auto consider = [&](const std::string& key) {
    if (key.rfind(prefix, 0) != 0) return;
    char* end = nullptr;
    const long id = std::strtol(key.c_str() + prefix.size(), &end, 10);
    if (end && *end == '\0') next = std::max(next, id + 1);
  };
  for (const AnnotationEntry& e : store_.list(annotation_kinds::kSyncPeak, prefix)) consider(e.key);
  for (const std::string& k : reservedKeys_) consider(k);
  std::string key = prefix + std::to_string(next);
  if (macro_) reservedKeys_.push_back(key);
  return key;
}

void SyncSession::push(std::unique_ptr<Command> command) {
  if (macro_) {
    macro_->add(std::move(command));
    return;
  }
  push_(std::move(command));
  reload();
}

void SyncSession::beginMacro(const std::string& text) {
  if (macro_) throw InvalidArgument("SyncSession: a macro is already open");
  macro_ = std::make_unique<MacroCommand>(text);
  reservedKeys_.clear();
}

void SyncSession::endMacro() {
  if (!macro_) throw InvalidArgument("SyncSession: no macro is open");
  std::unique_ptr<MacroCommand> m = std::move(macro_);
  reservedKeys_.clear();
  if (m->size() > 0) push_(std::move(m));
  reload();
}

std::string SyncSession::addPeak(PeakStream stream, double time, const std::string& source) {
  requireFinite(time, "the peak time");
  const std::string key = freeKey(stream);
  push(std::make_unique<SetAnnotationCommand>(annotation_kinds::kSyncPeak, key,
                                              peakValue(time, source),
                                              "Add " + std::string(streamName(stream)) + " peak"));
  return key;
}

void SyncSession::movePeak(const std::string& key, double time, const std::string& dragTag) {
  requireFinite(time, "the peak time");
  if (!find(key)) throw InvalidArgument("sync: no stored peak '" + key + "'");
  push(std::make_unique<SetAnnotationCommand>(annotation_kinds::kSyncPeak, key,
                                              peakValue(time, "manual"), "Move sync peak",
                                              dragTag.empty() ? "" : "sync.move." + dragTag));
}

void SyncSession::deletePeak(const std::string& key) {
  if (!find(key)) throw InvalidArgument("sync: no stored peak '" + key + "'");
  push(std::make_unique<SetAnnotationCommand>(annotation_kinds::kSyncPeak, key, std::nullopt,
                                              "Delete sync peak"));
}

std::string SyncSession::confirmSuggestion(std::size_t index) {
  if (index >= suggestions_.size())
    throw InvalidArgument("sync: no suggestion " + std::to_string(index));
  const SyncPeak s = suggestions_[index];
  const std::string key = addPeak(s.stream, s.time, "auto");
  suggestions_.erase(suggestions_.begin() + static_cast<std::ptrdiff_t>(index));
  return key;
}

void SyncSession::dropSuggestion(std::size_t index) {
  if (index >= suggestions_.size())
    throw InvalidArgument("sync: no suggestion " + std::to_string(index));
  suggestions_.erase(suggestions_.begin() + static_cast<std::ptrdiff_t>(index));
}

std::size_t SyncSession::acceptSuggestions(const std::vector<PeakStream>& streams) {
  auto wanted = [&](PeakStream s) {
    return std::find(streams.begin(), streams.end(), s) != streams.end();
  };
  const bool outer = macro_ != nullptr;
  if (!outer) beginMacro("Accept sync suggestions");
  std::size_t stored = 0;
  std::vector<SyncPeak> kept;
  for (const SyncPeak& p : peaks_)
    if (wanted(p.stream) && p.source == "auto")
      push(
          std::make_unique<SetAnnotationCommand>(annotation_kinds::kSyncPeak, p.key, std::nullopt));
  for (const SyncPeak& s : suggestions_) {
    if (!wanted(s.stream)) {
      kept.push_back(s);
      continue;
    }
    push(std::make_unique<SetAnnotationCommand>(annotation_kinds::kSyncPeak, freeKey(s.stream),
                                                peakValue(s.time, "auto")));
    ++stored;
  }
  suggestions_ = std::move(kept);
  if (!outer) endMacro();
  return stored;
}

SessionFit SyncSession::fit(const SessionFitOptions& o) const {
  SessionFit out;
  const std::vector<SyncPeak> lidar = peaksOf(PeakStream::Lidar);
  out.mocap = fitStream(PeakStream::Mocap, peaksOf(PeakStream::Mocap), lidar, o.match, o.fit);
  // As synchronizeSequence: the video matches the LiDAR jumps the IMU confirmed when there
  // are two or more (a spurious LiDAR peak could pair with a spurious video one).
  std::vector<SyncPeak> confirmed;
  for (const auto& [si, mi] : out.mocap.match.indices) confirmed.push_back(lidar[mi]);
  ClockFitOptions videoFit = o.fit;
  if (o.videoFps > 0) videoFit.dropTolerance = std::max(videoFit.dropTolerance, 1.0 / o.videoFps);
  out.rgb = fitStream(PeakStream::Rgb, peaksOf(PeakStream::Rgb),
                      confirmed.size() >= 2 ? confirmed : lidar, o.match, videoFit);
  return out;
}

void SyncSession::storeClocks(const SessionFit& fit) {
  auto command = std::make_unique<MacroCommand>("Fit sync clocks");
  for (const StreamFit* f : {&fit.rgb, &fit.mocap})
    if (f->fit)
      command->add(std::make_unique<SetAnnotationCommand>(
          annotation_kinds::kClockModel, streamName(f->stream), clockValueJson(*f->fit)));
  if (command->size() == 0)
    throw InvalidArgument("sync: no stream has a fitted clock to store (" + fit.rgb.message + "; " +
                          fit.mocap.message + ")");
  push(std::move(command));
}

std::string clockValueJson(const ClockFit& fit) {
  if (fit.clock.segments.empty()) throw InvalidArgument("clockValueJson: no segments");
  const ClockModel& first = fit.clock.segments.front().model;
  json segments = json::array();
  for (const auto& s : fit.clock.segments)
    segments.push_back(
        {{"stream_start", std::isfinite(s.streamStart) ? json(s.streamStart) : json(nullptr)},
         {"offset", s.model.offset},
         {"scale", 1 + s.model.drift}});
  return json{{"offset", first.offset},       {"scale", 1 + first.drift}, {"drift", first.drift},
              {"reference", "lidar"},         {"segments", segments},     {"rms", fit.rms()},
              {"pairs", fit.residuals.size()}}
      .dump();
}

std::optional<PiecewiseClock> parseClockValue(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  auto model = [](const json& o) -> std::optional<ClockModel> {
    if (!o.is_object() || !o.contains("offset") || !o["offset"].is_number()) return std::nullopt;
    ClockModel m{o["offset"].get<double>(), 0.0};
    if (o.contains("scale") && o["scale"].is_number()) m.drift = o["scale"].get<double>() - 1;
    if (!std::isfinite(m.offset) || !std::isfinite(m.drift)) return std::nullopt;
    return m;
  };
  const auto first = model(j);
  if (!first) return std::nullopt;
  PiecewiseClock clock;
  if (j.contains("segments") && j["segments"].is_array() && !j["segments"].empty()) {
    for (const json& s : j["segments"]) {
      const auto m = model(s);
      if (!m) return std::nullopt;
      const bool open = !s.contains("stream_start") || !s["stream_start"].is_number();
      clock.segments.push_back(
          {open ? -std::numeric_limits<double>::infinity() : s["stream_start"].get<double>(), *m});
    }
  } else {
    clock.segments.push_back({-std::numeric_limits<double>::infinity(), *first});
  }
  return clock;
}

}  // namespace s4d::sync
