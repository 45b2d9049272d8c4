#include "app/window/shortcuts_dialog.h"

#include <QDialogButtonBox>
#include <QHeaderView>
#include <QKeySequenceEdit>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include "app/window/action_registry.h"

namespace s4d::app {

ShortcutsDialog::ShortcutsDialog(ActionRegistry* registry, QWidget* parent)
    : QDialog(parent), registry_(registry), table_(new QTableWidget(this)), status_(new QLabel(this)) {
  setWindowTitle(tr("Keyboard shortcuts"));
  setObjectName("shortcutsDialog");
  resize(560, 620);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(new QLabel(tr("Click a shortcut to change it; a shortcut in use elsewhere is refused."), this));
  table_->setColumnCount(3);
  table_->setHorizontalHeaderLabels({tr("Category"), tr("Action"), tr("Shortcut")});
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->hide();
  layout->addWidget(table_);
  layout->addWidget(status_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);
  fill();
}

void ShortcutsDialog::fill() {
  const auto& actions = registry_->actions();
  table_->setRowCount(static_cast<int>(actions.size()));
  for (int row = 0; row < static_cast<int>(actions.size()); ++row) {
    QAction* a = actions[static_cast<std::size_t>(row)];
    table_->setItem(row, 0, new QTableWidgetItem(a->property("category").toString()));
    table_->setItem(row, 1, new QTableWidgetItem(a->text().remove('&')));
    auto* edit = new QKeySequenceEdit(a->shortcut(), table_);
    const QString id = a->objectName();
    connect(edit, &QKeySequenceEdit::editingFinished, this, [this, edit, id, a] {
      const QString problem = registry_->setShortcut(id, edit->keySequence());
      status_->setText(problem.isEmpty() ? tr("Saved.") : problem);
      if (!problem.isEmpty()) edit->setKeySequence(a->shortcut());
    });
    table_->setCellWidget(row, 2, edit);
  }
  table_->resizeColumnsToContents();
}

}  // namespace s4d::app
