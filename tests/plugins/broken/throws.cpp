// Registers an exporter, then throws in initialize(): refused, and nothing it registered
// stays behind.
#include "sloper4d/studio_plugin.h"

namespace {
class NeverExporter final : public s4d::plugin::Exporter {
 public:
  QString name() const override { return "never"; }
  QString title() const override { return "never"; }
  QString exportSequence(const s4d::plugin::SequenceData&, const QString&) override { return {}; }
};
}  // namespace

class ThrowingPlugin : public QObject, public s4d::plugin::StudioPlugin {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID S4D_PLUGIN_IID FILE "broken.json")
  Q_INTERFACES(s4d::plugin::StudioPlugin)

 public:
  void initialize(s4d::plugin::PluginHost& host) override {
    host.addExporter(std::make_unique<NeverExporter>());
    throw std::runtime_error("the plugin's configuration is missing");
  }
};

#include "throws.moc"
