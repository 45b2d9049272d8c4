#pragma once
// The GUI side of plugins: loads them at start-up, fills the Plugins menu (the list of
// loaded and refused plugins, then the plugins' own actions, all in the action registry)
// and File > Import / Export with the plugins' importers and exporters, which run on the
// job runner against the open sequence.

#include <QObject>
#include <QString>
#include <memory>

class QMenu;

namespace s4d::plugin {
class DetectionImporter;
class MotionImporter;
class Exporter;
}  // namespace s4d::plugin

namespace s4d::app {

class MainWindow;
class PluginManager;

class PluginController : public QObject {
  Q_OBJECT
 public:
  struct Menus {
    QMenu* plugins = nullptr;
    QMenu* importMenu = nullptr;
    QMenu* exportMenu = nullptr;
  };
  PluginController(MainWindow* window, Menus menus);
  ~PluginController() override;

  PluginManager& manager() { return *manager_; }
  void showPluginsDialog();

 signals:
  // An importer wrote into the sequence folder: the window reopens it to show the data.
  void sequenceFilesChanged(const QString& folder);

 private:
  void populate(Menus menus);
  void importDetections(plugin::DetectionImporter* importer);
  void importMotion(plugin::MotionImporter* importer);
  void exportWith(plugin::Exporter* exporter);
  bool needSequence();

  MainWindow* window_;
  std::unique_ptr<PluginManager> manager_;
  QString sequenceFolder_;
};

}  // namespace s4d::app
