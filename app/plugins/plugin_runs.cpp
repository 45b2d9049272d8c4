#include "app/plugins/plugin_runs.h"

#include <array>
#include <filesystem>
#include <memory>
#include <optional>

#include "core/base/error.h"
#include "core/formats/coco_json.h"
#include "core/formats/mot_text.h"
#include "core/labels/labels.h"
#include "core/npz/npz.h"
#include "core/sequence/sequence_layout.h"

namespace s4d::app {
namespace fs = std::filesystem;

Detection toCoreDetection(const plugin::PersonDetection& d) {
  Detection c;
  c.frame = d.frame;
  c.trackId = d.trackId;
  c.box = {d.x1, d.y1, d.x2, d.y2};
  c.score = d.score;
  c.hasKeypoints = d.hasKeypoints;
  for (int j = 0; j < kCocoJointCount; ++j)
    c.keypoints[j] = {d.keypoints[j].x, d.keypoints[j].y, d.keypoints[j].confidence};
  return c;
}

plugin::PersonDetection toPluginDetection(const Detection& c) {
  plugin::PersonDetection d;
  d.frame = c.frame;
  d.trackId = c.trackId;
  d.x1 = c.box.x1, d.y1 = c.box.y1, d.x2 = c.box.x2, d.y2 = c.box.y2;
  d.score = c.score;
  d.hasKeypoints = c.hasKeypoints;
  for (int j = 0; j < kCocoJointCount; ++j)
    d.keypoints[j] = {c.keypoints[j].x, c.keypoints[j].y, c.keypoints[j].confidence};
  return d;
}

namespace {

class FolderSequenceData final : public plugin::SequenceData {
 public:
  explicit FolderSequenceData(SequenceLayout layout) : layout_(std::move(layout)) {}
  QString folder() const override { return QString::fromStdString(layout_.root.string()); }
  QString name() const override { return QString::fromStdString(layout_.name); }

  plugin::Motion motion() const override {
    if (layout_.labels.empty())
      throw plugin::PluginError("the sequence has no labels file (<seq>_labels.pkl)");
    const labels::Labels l = labels::readLabels(layout_.labels);
    const SmplMotion& m =
        l.secondPerson.motion.size() ? l.secondPerson.motion : l.firstPerson.motion;
    if (m.size() == 0)
      throw plugin::PluginError(layout_.labels.string() + ": no SMPL motion in the labels");
    plugin::Motion out;
    out.framerate = m.framerate > 0 ? m.framerate : l.framerate;
    out.poses.assign(m.poses.begin(), m.poses.end());
    out.trans.reserve(m.trans.size());
    for (const auto& t : m.trans) out.trans.push_back({t.x(), t.y(), t.z()});
    out.betas = m.betas;
    out.gender = QString::fromStdString(m.gender);
    return out;
  }

  std::vector<plugin::PersonDetection> detections() const override {
    std::vector<plugin::PersonDetection> out;
    if (!layout_.detectionsCoco.empty()) {
      for (const CocoResult& r : readCocoResults(layout_.detectionsCoco)) {
        plugin::PersonDetection d = toPluginDetection(r.detection);
        d.frame = static_cast<int>(r.imageId);  // the studio's files use the frame as image id
        out.push_back(d);
      }
    } else if (!layout_.detectionsMot.empty()) {
      for (const Detection& d : readMot(layout_.detectionsMot)) out.push_back(toPluginDetection(d));
    }
    return out;
  }

 private:
  SequenceLayout layout_;
};

// Runs plugin code, turning its PluginError into a FormatError about `input`.
template <class F>
auto callPlugin(const QString& input, F&& f) {
  try {
    return f();
  } catch (const plugin::PluginError& e) {
    throw FormatError(input.toStdString(), e.what());
  }
}

fs::path checkedOutput(const fs::path& out, bool overwrite) {
  if (fs::exists(out) && !overwrite) {
    throw OutputExists(out.string());
  }
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  return out;
}

}  // namespace

std::unique_ptr<plugin::SequenceData> openSequenceData(const QString& sequenceFolder) {
  return std::make_unique<FolderSequenceData>(discoverSequence(sequenceFolder.toStdString()));
}

RunResult runDetectionImport(plugin::DetectionImporter& importer, const QString& input,
                             const QString& sequenceFolder, const ImportOptions& options) {
  const SequenceLayout layout = discoverSequence(sequenceFolder.toStdString());
  fs::path out = options.outFile.toStdString();
  if (out.empty()) {
    out = layout.detectionsCoco.empty() ? layout.root / (layout.name + "_detections_coco.json")
                                        : layout.detectionsCoco;
  }
  checkedOutput(out, options.overwrite);
  const auto detections = callPlugin(input, [&] { return importer.importDetections(input); });
  std::vector<CocoResult> results;
  results.reserve(detections.size());
  int lastFrame = -1;
  for (const plugin::PersonDetection& d : detections) {
    if (d.frame < 0)
      throw FormatError(input.toStdString(),
                        "the importer gave a negative frame " + std::to_string(d.frame));
    CocoResult r;
    r.detection = toCoreDetection(d);
    r.imageId = d.frame;
    results.push_back(r);
    lastFrame = std::max(lastFrame, d.frame);
  }
  writeCocoResults(out, results);
  return {QString::fromStdString(out.string()), QStringLiteral("%1 detections over %2 frames -> %3")
                                                    .arg(results.size())
                                                    .arg(lastFrame + 1)
                                                    .arg(QString::fromStdString(out.string()))};
}

RunResult runMotionImport(plugin::MotionImporter& importer, const QString& input,
                          const QString& sequenceFolder, const ImportOptions& options) {
  fs::path out = options.outFile.toStdString();
  if (out.empty()) {
    out = fs::path(sequenceFolder.toStdString()) / "imported" /
          (importer.name().toStdString() + "_motion.npz");
  }
  checkedOutput(out, options.overwrite);
  const plugin::Motion m = callPlugin(input, [&] { return importer.importMotion(input); });
  const std::uint64_t n = m.poses.size();
  if (m.trans.size() != n) {
    throw FormatError(input.toStdString(), "the importer gave " + std::to_string(n) +
                                               " poses but " + std::to_string(m.trans.size()) +
                                               " translations");
  }
  std::vector<double> poses, trans;
  poses.reserve(n * 72);
  trans.reserve(n * 3);
  for (const auto& p : m.poses) poses.insert(poses.end(), p.begin(), p.end());
  for (const auto& t : m.trans) trans.insert(trans.end(), t.begin(), t.end());
  const double rate[1] = {m.framerate};
  writeNpz(out, {{"poses", NpyArray::fromValues<double>({n, 72}, poses)},
                 {"trans", NpyArray::fromValues<double>({n, 3}, trans)},
                 {"betas", NpyArray::fromValues<double>({10}, m.betas)},
                 {"mocap_framerate", NpyArray::fromValues<double>({}, rate)}});
  return {QString::fromStdString(out.string()), QStringLiteral("%1 motion frames at %2 fps -> %3")
                                                    .arg(n)
                                                    .arg(m.framerate)
                                                    .arg(QString::fromStdString(out.string()))};
}

RunResult runExport(plugin::Exporter& exporter, const QString& sequenceFolder,
                    const QString& outFolder) {
  const auto data = openSequenceData(sequenceFolder);
  fs::create_directories(outFolder.toStdString());
  const QString summary =
      callPlugin(sequenceFolder, [&] { return exporter.exportSequence(*data, outFolder); });
  return {outFolder, summary};
}

}  // namespace s4d::app
