#include "widgets/panels/sync_panel.h"

#include <QGridLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTreeWidget>
#include <QVBoxLayout>

namespace s4d::ui {

SyncPanel::SyncPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("syncPanel");
  tree_ = new QTreeWidget(this);
  tree_->setObjectName("syncPeakList");
  tree_->setRootIsDecorated(false);
  tree_->setColumnCount(4);
  tree_->setHeaderLabels({tr("Stream"), tr("Time (s)"), tr("Source"), tr("Residual")});
  tree_->header()->setSectionResizeMode(3, QHeaderView::Stretch);
  auto button = [this](const QString& text, const QString& tip) {
    auto* b = new QPushButton(text, this);
    b->setToolTip(tip);
    return b;
  };
  detect_ = button(tr("Detect"), tr("Suggest jump peaks in every stream (on a worker)"));
  cancel_ = button(tr("Cancel"), tr("Stop the running detection"));
  acceptAll_ = button(tr("Accept all"), tr("Store every suggestion (one undo step)"));
  confirm_ = button(tr("Confirm"), tr("Store the selected suggestion"));
  mark_ = button(tr("Mark (K)"), tr("A manual peak at the playhead on the selected lane"));
  delete_ = button(tr("Delete"), tr("Delete the selected peak or suggestion"));
  fit_ = button(tr("Fit clocks"), tr("Fit and store the video and IMU clock models"));
  clocks_ = new QLabel(this);
  clocks_->setObjectName("syncClocks");
  clocks_->setWordWrap(true);
  clocks_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  status_ = new QLabel(this);
  status_->setObjectName("syncStatus");
  status_->setWordWrap(true);
  auto* buttons = new QGridLayout;
  int cell = 0;
  for (QPushButton* b : {detect_, cancel_, acceptAll_, confirm_, mark_, delete_, fit_}) {
    buttons->addWidget(b, cell / 4, cell % 4);
    ++cell;
  }
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addLayout(buttons);
  layout->addWidget(tree_, 1);
  layout->addWidget(clocks_);
  layout->addWidget(status_);
  connect(detect_, &QPushButton::clicked, this, &SyncPanel::detectRequested);
  connect(cancel_, &QPushButton::clicked, this, &SyncPanel::cancelRequested);
  connect(acceptAll_, &QPushButton::clicked, this, &SyncPanel::acceptAllRequested);
  connect(mark_, &QPushButton::clicked, this, &SyncPanel::markRequested);
  connect(fit_, &QPushButton::clicked, this, &SyncPanel::fitRequested);
  connect(confirm_, &QPushButton::clicked, this, [this] {
    if (!selectedId().isEmpty()) emit confirmRequested(selectedId());
  });
  connect(delete_, &QPushButton::clicked, this, [this] {
    if (!selectedId().isEmpty()) emit deleteRequested(selectedId());
  });
  connect(tree_, &QTreeWidget::itemSelectionChanged, this, [this] {
    updateButtons();
    emit selectionChanged(selectedId());
  });
  updateButtons();
}

void SyncPanel::setRows(const std::vector<SyncPanelRow>& rows) {
  const QString keep = selectedId();
  {
    const QSignalBlocker block(tree_);
    tree_->clear();
    rows_ = rows;
    for (const SyncPanelRow& r : rows_) {
      auto* item =
          new QTreeWidgetItem({r.stream, QString::number(r.time, 'f', 4), r.source, r.residual});
      item->setData(0, Qt::UserRole, r.id);
      if (r.source == "suggestion") {
        for (int c = 0; c < 4; ++c) item->setForeground(c, QColor(140, 140, 150));
      } else if (r.source == "manual") {
        item->setForeground(2, QColor(40, 120, 220));
      }
      tree_->addTopLevelItem(item);
    }
    for (int c = 0; c < 3; ++c) tree_->resizeColumnToContents(c);
  }
  selectId(keep);
  updateButtons();
  if (selectedId() != keep) emit selectionChanged(selectedId());
}

int SyncPanel::rowCount() const {
  return static_cast<int>(rows_.size());
}

QString SyncPanel::selectedId() const {
  const auto items = tree_->selectedItems();
  return items.isEmpty() ? QString() : items.front()->data(0, Qt::UserRole).toString();
}

void SyncPanel::selectId(const QString& id) {
  if (id.isEmpty()) return;
  for (int i = 0; i < tree_->topLevelItemCount(); ++i) {
    QTreeWidgetItem* item = tree_->topLevelItem(i);
    if (item->data(0, Qt::UserRole).toString() == id) {
      tree_->setCurrentItem(item);
      return;
    }
  }
}

void SyncPanel::setClockSummary(const QString& text) {
  clocks_->setText(text);
}
QString SyncPanel::clockSummary() const {
  return clocks_->text();
}
void SyncPanel::setStatus(const QString& text) {
  status_->setText(text);
}
QString SyncPanel::status() const {
  return status_->text();
}

void SyncPanel::setBusy(bool busy) {
  busy_ = busy;
  updateButtons();
}

void SyncPanel::updateButtons() {
  const QString id = selectedId();
  detect_->setEnabled(!busy_);
  cancel_->setEnabled(busy_);
  confirm_->setEnabled(id.startsWith("suggestion/"));
  delete_->setEnabled(!id.isEmpty());
}

}  // namespace s4d::ui
