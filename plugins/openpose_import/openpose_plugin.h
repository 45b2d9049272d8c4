#pragma once
// The OpenPose plugin: a detection importer for OpenPose JSON output, and an action that
// logs what the last import into the open sequence brought in (kept in its project).

#include <QObject>

#include "sloper4d/studio_plugin.h"

namespace s4d::openpose {

class OpenPosePlugin : public QObject, public plugin::StudioPlugin {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID S4D_PLUGIN_IID FILE "openpose_plugin.json")
  Q_INTERFACES(s4d::plugin::StudioPlugin)

 public:
  void initialize(plugin::PluginHost& host) override;
};

}  // namespace s4d::openpose
