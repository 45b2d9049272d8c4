#include "widgets/panels/fit_panel.h"

#include <QComboBox>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTreeWidget>
#include <QVBoxLayout>

namespace s4d::ui {

FitPanel::FitPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("fitPanel");
  tree_ = new QTreeWidget(this);
  tree_->setObjectName("fitList");
  tree_->setRootIsDecorated(false);
  tree_->setColumnCount(4);
  tree_->setHeaderLabels({tr("Frames"), tr("State"), tr("Metrics"), tr("Time")});
  tree_->header()->setSectionResizeMode(2, QHeaderView::Stretch);
  fit_ = new QPushButton(tr("Fit segment"), this);
  fit_->setToolTip(tr("Fit the loop range (or k frames from the playhead)"));
  accept_ = new QPushButton(tr("Accept"), this);
  reject_ = new QPushButton(tr("Reject"), this);
  cancel_ = new QPushButton(tr("Cancel fits"), this);
  status_ = new QLabel(this);
  status_->setObjectName("fitStatus");
  status_->setWordWrap(true);
  preset_ = new QComboBox(this);
  preset_->setObjectName("fitPreset");
  preset_->setToolTip(tr("Fit options of new fits: a built-in preset or a JSON preset file"));
  auto* presetLabel = new QLabel(tr("&Preset:"), this);
  presetLabel->setBuddy(preset_);
  auto* buttons = new QHBoxLayout;
  for (QPushButton* b : {fit_, accept_, reject_, cancel_}) buttons->addWidget(b);
  auto* presetRow = new QHBoxLayout;
  presetRow->addWidget(presetLabel);
  presetRow->addWidget(preset_, 1);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addLayout(buttons);
  layout->addLayout(presetRow);
  layout->addWidget(tree_, 1);
  layout->addWidget(status_);
  connect(fit_, &QPushButton::clicked, this, &FitPanel::fitRequested);
  connect(cancel_, &QPushButton::clicked, this, &FitPanel::cancelRequested);
  connect(accept_, &QPushButton::clicked, this, [this] {
    if (!selectedKey().isEmpty()) emit acceptRequested(selectedKey());
  });
  connect(reject_, &QPushButton::clicked, this, [this] {
    if (!selectedKey().isEmpty()) emit rejectRequested(selectedKey());
  });
  connect(preset_, &QComboBox::activated, this, [this](int index) {
    const QString value = preset_->itemData(index).toString();
    if (value.isEmpty())
      emit presetFileRequested();
    else
      emit presetChosen(value);
  });
  connect(tree_, &QTreeWidget::itemSelectionChanged, this, [this] {
    updateButtons();
    emit selectionChanged(selectedKey());
  });
  updateButtons();
}

void FitPanel::setRows(const std::vector<FitPanelRow>& rows) {
  const QString keep = selectedKey();
  {
    const QSignalBlocker block(tree_);
    tree_->clear();
    rows_ = rows;
    for (const FitPanelRow& r : rows_) {
      auto* item = new QTreeWidgetItem({r.frames, r.state, r.metrics, r.time});
      item->setData(0, Qt::UserRole, r.key);
      if (r.state.contains("stale")) item->setForeground(1, QColor(200, 120, 0));
      if (r.state == "accepted") item->setForeground(1, QColor(0, 150, 0));
      if (r.state.startsWith("failed")) item->setForeground(1, QColor(200, 30, 30));
      item->setToolTip(2, r.metrics);
      tree_->addTopLevelItem(item);
    }
    for (int c = 0; c < 4; ++c)
      if (c != 2) tree_->resizeColumnToContents(c);
  }
  selectKey(keep);
  updateButtons();
  if (selectedKey() != keep) emit selectionChanged(selectedKey());
}

int FitPanel::rowCount() const {
  return static_cast<int>(rows_.size());
}

QString FitPanel::selectedKey() const {
  const auto items = tree_->selectedItems();
  return items.isEmpty() ? QString() : items.front()->data(0, Qt::UserRole).toString();
}

void FitPanel::selectKey(const QString& key) {
  if (key.isEmpty()) return;
  for (int i = 0; i < tree_->topLevelItemCount(); ++i) {
    QTreeWidgetItem* item = tree_->topLevelItem(i);
    if (item->data(0, Qt::UserRole).toString() == key) {
      tree_->setCurrentItem(item);
      return;
    }
  }
}

void FitPanel::setStatus(const QString& text) {
  status_->setText(text);
}
QString FitPanel::status() const {
  return status_->text();
}

void FitPanel::setPresets(const QStringList& builtins, const QString& current) {
  const QSignalBlocker block(preset_);
  preset_->clear();
  for (const QString& name : builtins) preset_->addItem(name, name);
  if (!current.isEmpty() && !builtins.contains(current)) {
    preset_->addItem(QFileInfo(current).fileName(), current);
    preset_->setItemData(preset_->count() - 1, current, Qt::ToolTipRole);
  }
  preset_->addItem(tr("From file..."), QString());
  const int index = preset_->findData(current);
  preset_->setCurrentIndex(index >= 0 ? index : 0);
}

QString FitPanel::currentPreset() const {
  return preset_->currentData().toString();
}

bool FitPanel::canAccept() const {
  return accept_->isEnabled();
}

void FitPanel::updateButtons() {
  const bool has = !selectedKey().isEmpty();
  bool acceptable = has;
  for (const FitPanelRow& r : rows_)
    if (has && r.key == selectedKey()) acceptable = r.acceptable;
  accept_->setEnabled(acceptable);
  reject_->setEnabled(has);
}

}  // namespace s4d::ui
