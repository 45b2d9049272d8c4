#include "widgets/panels/layer_panel.h"

#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPixmap>
#include <QToolButton>
#include <QVBoxLayout>

namespace s4d::ui {

LayerPanel::LayerPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("layerPanel");
  auto* outer = new QVBoxLayout(this);
  rows_ = new QVBoxLayout;
  rows_->setSpacing(2);
  outer->addLayout(rows_);
  auto* form = new QFormLayout;
  colourBy_ = new QComboBox(this);
  colourBy_->setObjectName("lidarColourBy");
  form->addRow(tr("LiDAR colour"), colourBy_);
  outer->addLayout(form);
  outer->addStretch(1);
  connect(colourBy_, &QComboBox::activated, this, &LayerPanel::colourByChosen);
}

void LayerPanel::addLayer(const QString& id, const QString& name, const QColor& colour,
                          bool visible) {
  Row row;
  auto* line = new QHBoxLayout;
  row.check = new QCheckBox(name, this);
  row.check->setObjectName("layer_" + id);
  row.check->setChecked(visible);
  line->addWidget(row.check, 1);
  row.colour = colour;
  if (colour.isValid()) {
    row.swatch = new QToolButton(this);
    row.swatch->setObjectName("colour_" + id);
    row.swatch->setToolTip(tr("Colour of %1").arg(name));
    paintSwatch(row);
    line->addWidget(row.swatch);
    connect(row.swatch, &QToolButton::clicked, this, [this, id] {
      const QColor chosen = QColorDialog::getColor(layers_[id].colour, this, tr("Layer colour"));
      if (!chosen.isValid()) return;
      setLayerColour(id, chosen);
      emit colourChosen(id, chosen);
    });
  }
  connect(row.check, &QCheckBox::toggled, this,
          [this, id](bool on) { emit visibilityToggled(id, on); });
  rows_->addLayout(line);
  layers_[id] = row;
}

void LayerPanel::paintSwatch(Row& row) {
  QPixmap pix(16, 16);
  pix.fill(row.colour);
  row.swatch->setIcon(QIcon(pix));
}

void LayerPanel::setLayerVisible(const QString& id, bool visible) {
  auto it = layers_.find(id);
  if (it == layers_.end()) return;
  const QSignalBlocker block(it->second.check);
  it->second.check->setChecked(visible);
}

void LayerPanel::setLayerColour(const QString& id, const QColor& colour) {
  auto it = layers_.find(id);
  if (it == layers_.end() || !it->second.swatch) return;
  it->second.colour = colour;
  paintSwatch(it->second);
}

void LayerPanel::setLayerName(const QString& id, const QString& name) {
  auto it = layers_.find(id);
  if (it == layers_.end()) return;
  it->second.check->setText(name);
  if (it->second.swatch) it->second.swatch->setToolTip(tr("Colour of %1").arg(name));
}

QString LayerPanel::layerName(const QString& id) const {
  auto it = layers_.find(id);
  return it == layers_.end() ? QString() : it->second.check->text();
}

void LayerPanel::setLayerAvailable(const QString& id, bool available, const QString& reason) {
  auto it = layers_.find(id);
  if (it == layers_.end()) return;
  it->second.check->setEnabled(available);
  it->second.check->setToolTip(available ? QString() : reason);
}

void LayerPanel::setColourByChoices(const QStringList& names, int current) {
  const QSignalBlocker block(colourBy_);
  colourBy_->clear();
  colourBy_->addItems(names);
  colourBy_->setCurrentIndex(current);
}

void LayerPanel::setColourBy(int index) {
  const QSignalBlocker block(colourBy_);
  colourBy_->setCurrentIndex(index);
}

bool LayerPanel::layerVisible(const QString& id) const {
  auto it = layers_.find(id);
  return it != layers_.end() && it->second.check->isChecked();
}

QCheckBox* LayerPanel::checkBox(const QString& id) const {
  auto it = layers_.find(id);
  return it == layers_.end() ? nullptr : it->second.check;
}

}  // namespace s4d::ui
