#pragma once
// The SLOPER4D Studio plugin interface (Qt Core only; see docs/plugins.md).
//
// A plugin is a Qt plugin (QPluginLoader) whose root object implements StudioPlugin and
// whose metadata JSON names it: {"name", "version", "kind", "author", "description"}.
// The interface id carries the interface version: the studio refuses a plugin built for
// another version before running any of its code. In initialize() the plugin registers
// importers, exporters and actions with the PluginHost: the plugin's only door into the
// studio.

#include <QString>
#include <QtPlugin>
#include <array>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

// Bump the number with any change to a class below (the studio refuses other numbers).
#define S4D_PLUGIN_IID "org.sloper4d.studio.Plugin/1"

namespace s4d::plugin {

inline constexpr int kInterfaceVersion = 1;
inline constexpr const char* kInterfaceIdPrefix = "org.sloper4d.studio.Plugin/";

// Throw this for bad input (a malformed file, missing data): the studio shows the message
// (headless: prints it and exits with code 3). It should name the file and the problem.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// --- Data exchanged with the studio (plain values, owned by whoever holds them) ---

struct Keypoint {
  double x = 0, y = 0, confidence = 0;  // image pixels; COCO visibility or detector score
};

// COCO-17 order: nose, eyes (L, R), ears (L, R), shoulders, elbows, wrists, hips, knees,
// ankles, each left then right.
inline constexpr int kCocoJointCount = 17;

struct PersonDetection {
  int frame = 0;                          // 0-based video frame
  int trackId = -1;                       // -1 when not tracked
  double x1 = 0, y1 = 0, x2 = 0, y2 = 0;  // box corners, pixels
  double score = 1;
  bool hasKeypoints = false;
  std::array<Keypoint, kCocoJointCount> keypoints{};
};

// SMPL motion: per frame 72 axis-angle values (global orientation, then 23 joints) and a
// translation in metres; one shape for the whole motion.
struct Motion {
  double framerate = 0;
  std::vector<std::array<double, 72>> poses;
  std::vector<std::array<double, 3>> trans;
  std::array<double, 10> betas{};
  QString gender = QStringLiteral("neutral");
};

// What an exporter may read of the sequence it exports (loaded on demand by the studio).
class SequenceData {
 public:
  virtual ~SequenceData() = default;
  virtual QString folder() const = 0;
  virtual QString name() const = 0;
  // The performer's SMPL motion from the labels; throws PluginError when there is none.
  virtual Motion motion() const = 0;
  // The sequence's 2D person detections; empty when it has none.
  virtual std::vector<PersonDetection> detections() const = 0;
};

// --- What a plugin provides ---

class DetectionImporter {
 public:
  virtual ~DetectionImporter() = default;
  virtual QString name() const = 0;        // short id for `--headless import NAME`
  virtual QString title() const = 0;       // menu text, e.g. "OpenPose JSON detections"
  virtual QString fileFilter() const = 0;  // file dialog filter, e.g. "OpenPose (*.json)"
  // True when the input is a folder (e.g. one JSON file per frame), false for one file.
  virtual bool inputIsFolder() const { return false; }
  virtual std::vector<PersonDetection> importDetections(const QString& input) = 0;
};

class MotionImporter {
 public:
  virtual ~MotionImporter() = default;
  virtual QString name() const = 0;
  virtual QString title() const = 0;
  virtual QString fileFilter() const = 0;
  virtual Motion importMotion(const QString& file) = 0;
};

class Exporter {
 public:
  virtual ~Exporter() = default;
  virtual QString name() const = 0;
  virtual QString title() const = 0;
  // Writes into outFolder (created by the studio); returns a one-line summary.
  virtual QString exportSequence(const SequenceData& sequence, const QString& outFolder) = 0;
};

enum class LogLevel { Debug, Info, Warning, Error };

// The studio's side, as far as plugins can see it.
class PluginHost {
 public:
  virtual ~PluginHost() = default;
  virtual int interfaceVersion() const = 0;
  virtual QString applicationVersion() const = 0;
  virtual bool hasGui() const = 0;
  // The open sequence folder (GUI) or the one a headless command works on; may be empty.
  virtual QString sequenceFolder() const = 0;
  // Per-plugin key/value storage in the sequence's project file (values are JSON text).
  // projectValue returns an empty string for a missing key; both throw PluginError when no
  // project is open.
  virtual QString projectValue(const QString& key) const = 0;
  virtual void setProjectValue(const QString& key, const QString& json) = 0;
  virtual void log(LogLevel level, const QString& message) = 0;

  virtual void addDetectionImporter(std::unique_ptr<DetectionImporter> importer) = 0;
  virtual void addMotionImporter(std::unique_ptr<MotionImporter> importer) = 0;
  virtual void addExporter(std::unique_ptr<Exporter> exporter) = 0;
  // A GUI action in the Plugins menu (ignored headless). `shortcut` is a suggestion in
  // QKeySequence text form ("Ctrl+Alt+O"), dropped when another action already uses it.
  virtual void addAction(const QString& id, const QString& text, const QString& shortcut,
                         std::function<void()> run) = 0;
};

// The plugin's root object: class MyPlugin : public QObject, public StudioPlugin, with
// Q_OBJECT, Q_PLUGIN_METADATA(IID S4D_PLUGIN_IID FILE "my_plugin.json") and
// Q_INTERFACES(s4d::plugin::StudioPlugin).
class StudioPlugin {
 public:
  virtual ~StudioPlugin() = default;
  virtual void initialize(PluginHost& host) = 0;
};

}  // namespace s4d::plugin

Q_DECLARE_INTERFACE(s4d::plugin::StudioPlugin, S4D_PLUGIN_IID)
