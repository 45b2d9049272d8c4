#include "widgets/panels/calibration_panel.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTreeWidget>
#include <QVBoxLayout>

namespace s4d::ui {
namespace {

const QColor kOutlier(230, 70, 60);
const QColor kRepick(240, 170, 40);

QLabel* wrappedLabel(const QString& name, QWidget* parent) {
  auto* l = new QLabel(parent);
  l->setObjectName(name);
  l->setWordWrap(true);
  l->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return l;
}

}  // namespace

CalibrationPanel::CalibrationPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("calibrationPanel");
  auto button = [this](const QString& text, const QString& tip) {
    auto* b = new QPushButton(text, this);
    b->setToolTip(tip);
    return b;
  };
  pick_ = button(tr("Pick pairs"), tr("Click a pixel in the video and its point in the 3D view, "
                                      "in either order"));
  pick_->setCheckable(true);
  solve_ = button(tr("Solve"), tr("PnP from the pairs; stores lidar2cam (one undo step)"));
  delete_ = button(tr("Delete"), tr("Delete the selected pair"));
  repick_ = button(tr("Re-pick"), tr("The next pixel and point replace the selected pair"));
  method_ = new QComboBox(this);
  method_->setObjectName("calibMethod");
  method_->addItems({tr("RANSAC + LM"), tr("EPnP + LM")});
  hint_ = wrappedLabel("calibPickHint", this);
  tree_ = new QTreeWidget(this);
  tree_->setObjectName("calibPairList");
  tree_->setRootIsDecorated(false);
  tree_->setColumnCount(5);
  tree_->setHeaderLabels({tr("#"), tr("Frame"), tr("Pixel"), tr("Point (m)"), tr("Residual")});
  tree_->header()->setSectionResizeMode(4, QHeaderView::Stretch);
  solveSummary_ = wrappedLabel("calibSolveSummary", this);

  auto* pnpButtons = new QGridLayout;
  pnpButtons->addWidget(pick_, 0, 0);
  pnpButtons->addWidget(solve_, 0, 1);
  pnpButtons->addWidget(method_, 0, 2);
  pnpButtons->addWidget(repick_, 1, 0);
  pnpButtons->addWidget(delete_, 1, 1);

  ground_ = button(tr("Fit ground"), tr("RANSAC plane in the scene map (on a worker)"));
  height_ = new QDoubleSpinBox(this);
  height_->setObjectName("groundHeight");
  height_->setRange(-1000, 1000);
  height_->setDecimals(3);
  height_->setSingleStep(0.01);
  height_->setSuffix(tr(" m"));
  applyHeight_ = button(tr("Set height"), tr("Store the edited ground height (one undo step)"));
  groundSummary_ = wrappedLabel("groundSummary", this);
  auto* groundBox = new QGroupBox(tr("Ground plane (R_WL)"), this);
  auto* g = new QGridLayout(groundBox);
  g->addWidget(ground_, 0, 0);
  g->addWidget(height_, 0, 1);
  g->addWidget(applyHeight_, 0, 2);
  g->addWidget(groundSummary_, 1, 0, 1, 3);

  imu_ = button(tr("Align IMU"), tr("Align the IMU root trajectory to the performer's LiDAR "
                                    "trajectory (R_WI)"));
  imuSummary_ = wrappedLabel("imuSummary", this);
  auto* imuBox = new QGroupBox(tr("IMU to world (R_WI)"), this);
  auto* i = new QHBoxLayout(imuBox);
  i->addWidget(imu_);
  i->addWidget(imuSummary_, 1);

  status_ = wrappedLabel("calibStatus", this);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addLayout(pnpButtons);
  layout->addWidget(hint_);
  layout->addWidget(tree_, 1);
  layout->addWidget(solveSummary_);
  layout->addWidget(groundBox);
  layout->addWidget(imuBox);
  layout->addWidget(status_);

  connect(pick_, &QPushButton::toggled, this, [this](bool on) {
    pickMode_ = on;
    emit pickModeToggled(on);
  });
  connect(solve_, &QPushButton::clicked, this, &CalibrationPanel::solveRequested);
  connect(delete_, &QPushButton::clicked, this, [this] {
    if (!selectedKey().isEmpty()) emit deleteRequested(selectedKey());
  });
  connect(repick_, &QPushButton::clicked, this, [this] {
    if (!selectedKey().isEmpty()) emit repickRequested(selectedKey());
  });
  connect(ground_, &QPushButton::clicked, this, &CalibrationPanel::groundRequested);
  connect(applyHeight_, &QPushButton::clicked, this,
          [this] { emit groundHeightEdited(height_->value()); });
  connect(imu_, &QPushButton::clicked, this, &CalibrationPanel::imuRequested);
  connect(tree_, &QTreeWidget::itemSelectionChanged, this, [this] {
    updateButtons();
    emit selectionChanged(selectedKey());
  });
  updateButtons();
}

void CalibrationPanel::setRows(const std::vector<CalibrationPanelRow>& rows) {
  const QString keep = selectedKey();
  {
    const QSignalBlocker block(tree_);
    tree_->clear();
    rows_ = rows;
    for (const CalibrationPanelRow& r : rows_) {
      auto* item = new QTreeWidgetItem(
          {r.key, tr("%1 / L%2").arg(r.videoFrame).arg(r.lidarFrame),
           QString("%1, %2").arg(r.u, 0, 'f', 1).arg(r.v, 0, 'f', 1),
           QString("%1, %2, %3").arg(r.x, 0, 'f', 2).arg(r.y, 0, 'f', 2).arg(r.z, 0, 'f', 2),
           r.residual + (r.outlier ? tr("  OUTLIER") : QString()) +
               (r.repicking ? tr("  (re-picking)") : QString())});
      item->setData(0, Qt::UserRole, r.key);
      const QColor c = rowColour(static_cast<int>(tree_->topLevelItemCount()));
      if (c.isValid())
        for (int col = 0; col < 5; ++col) item->setForeground(col, c);
      tree_->addTopLevelItem(item);
    }
    for (int c = 0; c < 4; ++c) tree_->resizeColumnToContents(c);
  }
  selectKey(keep);
  updateButtons();
  if (selectedKey() != keep) emit selectionChanged(selectedKey());
}

QColor CalibrationPanel::rowColour(int index) const {
  const CalibrationPanelRow& r = rows_.at(static_cast<std::size_t>(index));
  if (r.repicking) return kRepick;
  return r.outlier ? kOutlier : QColor();
}

QString CalibrationPanel::selectedKey() const {
  const auto items = tree_->selectedItems();
  return items.isEmpty() ? QString() : items.front()->data(0, Qt::UserRole).toString();
}

void CalibrationPanel::selectKey(const QString& key) {
  if (key.isEmpty()) return;
  for (int i = 0; i < tree_->topLevelItemCount(); ++i) {
    QTreeWidgetItem* item = tree_->topLevelItem(i);
    if (item->data(0, Qt::UserRole).toString() == key) {
      tree_->setCurrentItem(item);
      return;
    }
  }
}

void CalibrationPanel::setPickMode(bool on) {
  pickMode_ = on;
  const QSignalBlocker block(pick_);
  pick_->setChecked(on);
}

void CalibrationPanel::setPickHint(const QString& text) {
  hint_->setText(text);
}
QString CalibrationPanel::pickHint() const {
  return hint_->text();
}
int CalibrationPanel::methodIndex() const {
  return method_->currentIndex();
}
void CalibrationPanel::setSolveSummary(const QString& text) {
  solveSummary_->setText(text);
}
QString CalibrationPanel::solveSummary() const {
  return solveSummary_->text();
}

void CalibrationPanel::setGroundSummary(const QString& text, bool hasPlane, double height) {
  groundSummary_->setText(text);
  hasPlane_ = hasPlane;
  if (hasPlane) height_->setValue(height);
  updateButtons();
}
QString CalibrationPanel::groundSummary() const {
  return groundSummary_->text();
}
void CalibrationPanel::setImuSummary(const QString& text) {
  imuSummary_->setText(text);
}
QString CalibrationPanel::imuSummary() const {
  return imuSummary_->text();
}
void CalibrationPanel::setStatus(const QString& text) {
  status_->setText(text);
}
QString CalibrationPanel::status() const {
  return status_->text();
}

void CalibrationPanel::setBusy(bool busy) {
  busy_ = busy;
  updateButtons();
}

void CalibrationPanel::updateButtons() {
  const bool selected = !selectedKey().isEmpty();
  delete_->setEnabled(selected);
  repick_->setEnabled(selected);
  ground_->setEnabled(!busy_);
  height_->setEnabled(hasPlane_);
  applyHeight_->setEnabled(hasPlane_);
}

}  // namespace s4d::ui
