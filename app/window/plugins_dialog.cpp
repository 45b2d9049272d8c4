#include "app/window/plugins_dialog.h"

#include <QDialogButtonBox>
#include <QHeaderView>
#include <QLabel>
#include <QTreeWidget>
#include <QVBoxLayout>

#include "app/plugins/plugin_manager.h"

namespace s4d::app {

PluginsDialog::PluginsDialog(const PluginManager& manager, const QStringList& folders,
                             QWidget* parent)
    : QDialog(parent) {
  setObjectName("pluginsDialog");
  setWindowTitle(tr("Plugins"));
  resize(900, 360);
  auto* layout = new QVBoxLayout(this);
  auto* tree = new QTreeWidget(this);
  tree->setObjectName("pluginList");
  tree->setHeaderLabels(
      {tr("Plugin"), tr("Version"), tr("Kind"), tr("Author"), tr("Status"), tr("File")});
  tree->setRootIsDecorated(false);
  for (const PluginRecord& r : manager.records()) {
    auto* item = new QTreeWidgetItem(
        tree, {r.name.isEmpty() ? tr("(unnamed)") : r.name, r.version, r.kind, r.author,
               r.loaded ? tr("loaded") : tr("refused: %1").arg(r.problem), r.file});
    item->setToolTip(0, r.description);
    item->setToolTip(4, r.loaded ? r.description : r.problem);
    if (!r.loaded) item->setForeground(4, QColor(200, 60, 40));
  }
  tree->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  layout->addWidget(tree);
  auto* where = new QLabel(tr("Searched: %1").arg(folders.join("  ·  ")), this);
  where->setWordWrap(true);
  where->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(where);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);
}

}  // namespace s4d::app
