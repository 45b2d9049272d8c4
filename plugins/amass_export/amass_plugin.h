#pragma once
// The AMASS plugin: exports the performer's SMPL motion as <out>/<sequence>_amass.npz.

#include <QObject>

#include "sloper4d/studio_plugin.h"

namespace s4d::amass {

class AmassPlugin : public QObject, public plugin::StudioPlugin {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID S4D_PLUGIN_IID FILE "amass_plugin.json")
  Q_INTERFACES(s4d::plugin::StudioPlugin)

 public:
  void initialize(plugin::PluginHost& host) override;
};

}  // namespace s4d::amass
