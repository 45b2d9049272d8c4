// Right interface, but its metadata lacks the plugin's name.
#include "sloper4d/studio_plugin.h"

class NoNamePlugin : public QObject, public s4d::plugin::StudioPlugin {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID S4D_PLUGIN_IID FILE "no_name.json")
  Q_INTERFACES(s4d::plugin::StudioPlugin)

 public:
  void initialize(s4d::plugin::PluginHost&) override {}
};

#include "no_name.moc"
