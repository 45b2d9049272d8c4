#include "amass_plugin.h"

#include <QDir>

#include "amass_writer.h"

namespace s4d::amass {
namespace {

class AmassExporter final : public plugin::Exporter {
 public:
  QString name() const override { return QStringLiteral("amass"); }
  QString title() const override { return QStringLiteral("Motion as AMASS .npz..."); }
  QString exportSequence(const plugin::SequenceData& sequence, const QString& outFolder) override {
    const plugin::Motion motion = sequence.motion();
    const QString path = QDir(outFolder).filePath(sequence.name() + "_amass.npz");
    writeAmassNpz(path, motion);
    return QStringLiteral("%1 frames at %2 fps (%3) -> %4")
        .arg(motion.poses.size())
        .arg(motion.framerate)
        .arg(motion.gender, path);
  }
};

}  // namespace

void AmassPlugin::initialize(plugin::PluginHost& host) {
  host.addExporter(std::make_unique<AmassExporter>());
}

}  // namespace s4d::amass
