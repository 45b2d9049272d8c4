#pragma once
// Finds, checks and loads studio plugins (QPluginLoader) from the install's plugin folder
// and the user's, and keeps what they registered. A plugin is refused, with the reason
// kept for `--headless plugins` and the Plugins dialog, when it has no Qt plugin metadata,
// another interface id or version, incomplete metadata, a name already taken, unresolved
// symbols, or an initialize() that throws. Qt Core only (used headless too).

#include <QString>
#include <QStringList>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "plugins/include/sloper4d/studio_plugin.h"

namespace s4d {
class ProjectStore;
}

namespace s4d::app {

struct PluginRecord {
  QString file;
  QString name, version, kind, author, description;  // from the metadata (when readable)
  bool loaded = false;
  QString problem;  // why it was refused (empty when loaded)
};

struct PluginAction {
  QString plugin;  // owner name
  QString id;      // "plugin.<plugin>.<id>"
  QString text, shortcut;
  std::function<void()> run;
};

template <class T>
struct Registered {
  QString plugin;
  std::unique_ptr<T> item;
};

struct PluginManagerOptions {
  QStringList folders;  // searched in order; the first plugin of a name wins
  bool gui = false;     // actions are collected only with a GUI
};

class PluginManager {
 public:
  explicit PluginManager(PluginManagerOptions options);
  ~PluginManager();
  PluginManager(const PluginManager&) = delete;
  PluginManager& operator=(const PluginManager&) = delete;

  // <dir of the executable>/../lib/sloper4d-studio/plugins, then the user folder
  // (~/.local/share/sloper4d-studio/plugins), or instead of that one the folders in
  // S4D_PLUGIN_PATH (colon separated).
  static QStringList defaultFolders();

  // Loads every plugin of the folders (once; later calls do nothing).
  void loadAll();
  // Checks and loads one file; returns its record (also kept in records()).
  const PluginRecord& load(const QString& file);

  const std::vector<PluginRecord>& records() const { return records_; }
  const std::vector<Registered<plugin::DetectionImporter>>& detectionImporters() const {
    return detectionImporters_;
  }
  const std::vector<Registered<plugin::MotionImporter>>& motionImporters() const {
    return motionImporters_;
  }
  const std::vector<Registered<plugin::Exporter>>& exporters() const { return exporters_; }
  const std::vector<PluginAction>& actions() const { return actions_; }

  // Lookup by the item's name, or by its plugin's name when that plugin has one such item.
  plugin::DetectionImporter* findDetectionImporter(const QString& name) const;
  plugin::MotionImporter* findMotionImporter(const QString& name) const;
  plugin::Exporter* findExporter(const QString& name) const;

  // The sequence plugins see through PluginHost::sequenceFolder() and the project values.
  void setSequenceFolder(const QString& folder) { sequenceFolder_ = folder; }
  const QString& sequenceFolder() const { return sequenceFolder_; }
  // Where project values go. Without access functions the sequence's default project file
  // is opened when a plugin first asks; the GUI gives functions over its open project
  // (they may be called from a worker: an importer runs off the GUI thread).
  struct ProjectAccess {
    // (kind, key) -> the JSON text, or nullopt when missing; throws when no project.
    std::function<std::optional<std::string>(const std::string&, const std::string&)> get;
    std::function<void(const std::string&, const std::string&, const std::string&)> put;
  };
  void setProjectAccess(ProjectAccess access) { projectAccess_ = std::move(access); }

 private:
  class Host;
  friend class Host;
  ProjectStore* project();
  PluginRecord& refuse(PluginRecord& record, const QString& problem);

  PluginManagerOptions options_;
  bool loadedAll_ = false;
  std::vector<PluginRecord> records_;
  std::vector<std::unique_ptr<Host>> hosts_;
  std::vector<Registered<plugin::DetectionImporter>> detectionImporters_;
  std::vector<Registered<plugin::MotionImporter>> motionImporters_;
  std::vector<Registered<plugin::Exporter>> exporters_;
  std::vector<PluginAction> actions_;
  QString sequenceFolder_;
  ProjectAccess projectAccess_;
  std::unique_ptr<ProjectStore> ownProject_;
  QString ownProjectFolder_;
};

}  // namespace s4d::app
