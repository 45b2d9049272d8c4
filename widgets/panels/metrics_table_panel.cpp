#include "widgets/panels/metrics_table_panel.h"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

namespace s4d::ui {

MetricsTablePanel::MetricsTablePanel(QWidget* parent) : QWidget(parent) {
  setObjectName("metricsTable");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  caption_ = new QLabel(this);
  caption_->setWordWrap(true);
  caption_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  table_ = new QTableWidget(this);
  QStringList headers = columnNames();
  headers << tr("unit");
  table_->setColumnCount(static_cast<int>(headers.size()));
  table_->setHorizontalHeaderLabels(headers);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  // Room for the five metrics without scrolling, even in a crowded dock area.
  table_->setMinimumHeight(table_->horizontalHeader()->sizeHint().height() +
                           6 * table_->verticalHeader()->defaultSectionSize());
  layout->addWidget(caption_);
  layout->addWidget(table_, 1);
  clear(tr("No evaluation yet: Review > Evaluate against ground truth."));
}

const QStringList& MetricsTablePanel::columnNames() {
  static const QStringList names = {"rmse", "mean", "median", "std", "min", "max"};
  return names;
}

void MetricsTablePanel::setRows(const QString& caption, std::vector<MetricsRow> rows) {
  rows_ = std::move(rows);
  caption_->setText(caption);
  table_->setRowCount(static_cast<int>(rows_.size()));
  QStringList names;
  for (int r = 0; r < static_cast<int>(rows_.size()); ++r) {
    const MetricsRow& row = rows_[static_cast<std::size_t>(r)];
    names << row.name;
    // Millimetres to 0.1 mm, metres to 0.1 mm as well.
    const int decimals = row.unit == "m" ? 4 : 1;
    for (int c = 0; c < 6; ++c) {
      auto* item = new QTableWidgetItem(
          QString::number(row.values[static_cast<std::size_t>(c)], 'f', decimals));
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      item->setData(Qt::UserRole, row.values[static_cast<std::size_t>(c)]);  // the exact value
      table_->setItem(r, c, item);
    }
    table_->setItem(r, 6, new QTableWidgetItem(row.unit));
  }
  table_->setVerticalHeaderLabels(names);
}

void MetricsTablePanel::clear(const QString& caption) {
  rows_.clear();
  table_->setRowCount(0);
  caption_->setText(caption);
}

QString MetricsTablePanel::caption() const {
  return caption_->text();
}

}  // namespace s4d::ui
