#include "openpose_plugin.h"

#include <QJsonDocument>
#include <QJsonObject>

#include "openpose_reader.h"

namespace s4d::openpose {
namespace {

class OpenPoseImporter final : public plugin::DetectionImporter {
 public:
  explicit OpenPoseImporter(plugin::PluginHost& host) : host_(host) {}
  QString name() const override { return QStringLiteral("openpose"); }
  QString title() const override { return QStringLiteral("OpenPose JSON detections (folder)..."); }
  QString fileFilter() const override {
    return QStringLiteral("OpenPose JSON (*_keypoints.json *.json)");
  }
  bool inputIsFolder() const override { return true; }

  std::vector<plugin::PersonDetection> importDetections(const QString& input) override {
    FolderResult result = readOpenPose(input);
    const QJsonObject note{{"input", input},
                           {"files", result.files},
                           {"detections", static_cast<int>(result.detections.size())},
                           {"body25_files", result.body25Files},
                           {"coco18_files", result.coco18Files}};
    host_.log(plugin::LogLevel::Info, QStringLiteral("%1 detections from %2 OpenPose files in %3")
                                          .arg(result.detections.size())
                                          .arg(result.files)
                                          .arg(input));
    try {  // a note for the action; an import without a project is fine
      host_.setProjectValue(QStringLiteral("last_import"),
                            QString::fromUtf8(QJsonDocument(note).toJson(QJsonDocument::Compact)));
    } catch (const plugin::PluginError&) {
    }
    return std::move(result.detections);
  }

 private:
  plugin::PluginHost& host_;
};

}  // namespace

void OpenPosePlugin::initialize(plugin::PluginHost& host) {
  host.addDetectionImporter(std::make_unique<OpenPoseImporter>(host));
  plugin::PluginHost* h = &host;
  host.addAction(QStringLiteral("lastImport"), QStringLiteral("OpenPose: log the last import"),
                 QStringLiteral("Ctrl+Alt+O"), [h] {
                   try {
                     const QString note = h->projectValue(QStringLiteral("last_import"));
                     h->log(plugin::LogLevel::Info,
                            note.isEmpty()
                                ? QStringLiteral("no OpenPose import into this sequence yet")
                                : QStringLiteral("last OpenPose import: ") + note);
                   } catch (const plugin::PluginError& e) {
                     h->log(plugin::LogLevel::Warning, QString::fromUtf8(e.what()));
                   }
                 });
}

}  // namespace s4d::openpose
