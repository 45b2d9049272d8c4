// Right interface, but initialize() calls a function that no library defines.
#include "sloper4d/studio_plugin.h"

int s4d_function_that_does_not_exist(int);

class MissingSymbolPlugin : public QObject, public s4d::plugin::StudioPlugin {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID S4D_PLUGIN_IID FILE "broken.json")
  Q_INTERFACES(s4d::plugin::StudioPlugin)

 public:
  void initialize(s4d::plugin::PluginHost& host) override {
    host.log(s4d::plugin::LogLevel::Info, QString::number(s4d_function_that_does_not_exist(1)));
  }
};

#include "missing_symbol.moc"
