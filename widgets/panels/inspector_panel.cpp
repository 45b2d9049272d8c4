#include "widgets/panels/inspector_panel.h"

#include <QHeaderView>
#include <QTreeWidget>
#include <QVBoxLayout>

namespace s4d::ui {

InspectorPanel::InspectorPanel(QWidget* parent) : QWidget(parent), tree_(new QTreeWidget(this)) {
  setObjectName("inspector");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  tree_->setColumnCount(2);
  tree_->setHeaderLabels({tr("Property"), tr("Value")});
  tree_->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  tree_->setRootIsDecorated(true);
  tree_->setAlternatingRowColors(true);
  layout->addWidget(tree_);
}

static QTreeWidgetItem* findSection(QTreeWidget* tree, const QString& name) {
  for (int i = 0; i < tree->topLevelItemCount(); ++i)
    if (tree->topLevelItem(i)->text(0) == name) return tree->topLevelItem(i);
  return nullptr;
}

void InspectorPanel::setSection(const QString& section, const Rows& rows) {
  QTreeWidgetItem* item = findSection(tree_, section);
  if (!item) {
    item = new QTreeWidgetItem(tree_, {section});
    item->setFirstColumnSpanned(true);
  }
  // Update rows in place so expansion state and scroll position survive per-frame updates.
  while (item->childCount() > static_cast<int>(rows.size())) delete item->takeChild(item->childCount() - 1);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    QTreeWidgetItem* child = static_cast<int>(i) < item->childCount() ? item->child(static_cast<int>(i)) : new QTreeWidgetItem(item);
    child->setText(0, rows[i].first);
    child->setText(1, rows[i].second);
    child->setToolTip(1, rows[i].second);
  }
  item->setExpanded(true);
}

void InspectorPanel::clearSection(const QString& section) { delete findSection(tree_, section); }

QString InspectorPanel::value(const QString& section, const QString& key) const {
  if (QTreeWidgetItem* item = findSection(tree_, section))
    for (int i = 0; i < item->childCount(); ++i)
      if (item->child(i)->text(0) == key) return item->child(i)->text(1);
  return {};
}

}  // namespace s4d::ui
