#pragma once
// Lists the plugins the studio found: loaded ones with their metadata, refused ones with
// the reason, and the folders searched.

#include <QDialog>

namespace s4d::app {

class PluginManager;

class PluginsDialog : public QDialog {
  Q_OBJECT
 public:
  PluginsDialog(const PluginManager& manager, const QStringList& folders,
                QWidget* parent = nullptr);
};

}  // namespace s4d::app
