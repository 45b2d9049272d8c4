#pragma once
// The annotator's synchronisation as the project stores it (annotation_kinds.h):
//   sync.peak  "<stream>/<id>" -> {"time": s on the stream's own clock, "source": auto|manual}
//   sync.clock "<stream>"      -> {"offset", "scale" (= 1 + drift), "reference": "lidar",
//                                  "drift", "segments": [...], "rms", "pairs"}
// with stream = lidar (the master clock) | rgb | mocap. Every edit is one Command, handed to
// the caller's push function (UndoStack::push headless, ProjectSession::push in the GUI), so
// each step undoes on its own. Qt-free.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/sync/clock_model.h"
#include "core/sync/peak_matching.h"

namespace s4d {
class Command;
class MacroCommand;
class ProjectStore;
}  // namespace s4d

namespace s4d::sync {

struct SequenceSync;

enum class PeakStream { Lidar, Rgb, Mocap };
// "lidar", "rgb", "mocap" (the project's names).
const char* streamName(PeakStream stream);
// Also accepts the headless names "video" and "imu"; nullopt for anything else.
std::optional<PeakStream> parseStream(const std::string& name);

struct SyncPeak {
  PeakStream stream = PeakStream::Lidar;
  std::string key;              // sync.peak key; empty for a suggestion not yet stored
  double time = 0;              // on the stream's own clock
  std::string source = "auto";  // "auto" (a detector's suggestion) or "manual"
  double score = 1;             // suggestions: the detector's 0..1 score
};

// The project's stored peaks (sync.peak), by stream then time; unreadable entries (a key
// without a known stream, a value without a finite time) are skipped.
std::vector<SyncPeak> readStoredPeaks(ProjectStore& store);

// The fit of one stream (rgb or mocap) against the LiDAR peaks.
struct StreamFit {
  PeakStream stream = PeakStream::Rgb;
  std::optional<ClockFit> fit;  // empty when no peak matched (see message)
  PeakMatch match;
  // Residual (master - model, seconds) of every stored peak key that was matched; a key of
  // this stream or of the LiDAR peak it was paired with.
  std::vector<std::pair<std::string, double>> residualByKey;
  std::string message;
  bool frameDrop() const { return fit && fit->frameDrop(); }
};

struct SessionFit {
  SessionFit() { mocap.stream = PeakStream::Mocap; }
  StreamFit rgb, mocap;
  // The residual of a stored peak in either fit; nullopt when it was not matched.
  std::optional<double> residualOf(const std::string& key) const;
};

struct SessionFitOptions {
  PeakMatchOptions match;
  ClockFitOptions fit;
  double videoFps = 0;  // > 0: the video's drop tolerance is at least one frame period
};

class SyncSession {
 public:
  using Push = std::function<void(std::unique_ptr<Command>)>;
  // Reads the stored peaks now; call reload() after the store changed (undo, redo).
  SyncSession(ProjectStore& store, Push push);
  ~SyncSession();

  void reload();
  // Stored peaks by stream, then time (entries that cannot be read are skipped).
  const std::vector<SyncPeak>& peaks() const { return peaks_; }
  std::vector<SyncPeak> peaksOf(PeakStream stream) const;
  const SyncPeak* find(const std::string& key) const;
  bool hasManualPeaks(PeakStream stream) const;

  // Detector suggestions kept in memory until confirmed (times on each stream's clock).
  void setSuggestions(std::vector<SyncPeak> suggestions);
  // Suggestions of a SequenceSync result: its LiDAR, video and IMU peaks.
  static std::vector<SyncPeak> suggestionsOf(const SequenceSync& result);
  const std::vector<SyncPeak>& suggestions() const { return suggestions_; }
  // Forgets one suggestion (nothing is stored). Throws InvalidArgument for a bad index.
  void dropSuggestion(std::size_t index);

  // Each of these pushes one undo step (and reloads). Throws InvalidArgument for an unknown
  // key or index, or a time that is not finite.
  std::string addPeak(PeakStream stream, double time, const std::string& source = "manual");
  // The moved peak becomes manual. Moves of one key with the same dragTag merge into one step.
  void movePeak(const std::string& key, double time, const std::string& dragTag = {});
  void deletePeak(const std::string& key);
  std::string confirmSuggestion(std::size_t index);
  // Stores every suggestion of the given streams as an auto peak, replacing the auto peaks
  // those streams had (manual ones stay); nothing is pushed when nothing changes. Returns
  // how many peaks were stored.
  std::size_t acceptSuggestions(const std::vector<PeakStream>& streams = {
                                    PeakStream::Lidar, PeakStream::Rgb, PeakStream::Mocap});

  // Matches the stored rgb and mocap peaks to the stored LiDAR peaks and fits the clocks.
  SessionFit fit(const SessionFitOptions& options = {}) const;
  // Stores the fitted clocks (sync.clock rgb / mocap) as one undo step.
  void storeClocks(const SessionFit& fit);

  // One undo step made of several edits: the session's pushes between begin and end are
  // collected into one MacroCommand named `text` (pushed by endMacro, if not empty).
  void beginMacro(const std::string& text);
  void endMacro();

 private:
  void push(std::unique_ptr<Command> command);
  std::string freeKey(PeakStream stream);

  ProjectStore& store_;
  Push push_;
  std::vector<SyncPeak> peaks_, suggestions_;
  std::unique_ptr<MacroCommand> macro_;
  std::vector<std::string> reservedKeys_;  // keys handed out inside the open macro
};

// The JSON value of sync.clock for a fit (first segment's offset and scale, all segments).
std::string clockValueJson(const ClockFit& fit);
// Reads a stored sync.clock value; nullopt when it is not an object with a finite offset.
std::optional<PiecewiseClock> parseClockValue(const std::string& json);

}  // namespace s4d::sync
