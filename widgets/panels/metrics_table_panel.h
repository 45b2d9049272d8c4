#pragma once
// A summary table of error statistics: one row per metric (MPJPE, PA-MPJPE, G-MPJPE, ATE,
// RPE), the columns evo prints (rmse, mean, median, std, min, max) and the unit, under a
// caption naming what was compared. Thin: the numbers come from the caller.

#include <QString>
#include <QStringList>
#include <QWidget>
#include <array>
#include <vector>

class QLabel;
class QTableWidget;

namespace s4d::ui {

struct MetricsRow {
  QString name;                    // "MPJPE"
  QString unit;                    // "mm"
  std::array<double, 6> values{};  // rmse, mean, median, std, min, max
};

class MetricsTablePanel : public QWidget {
  Q_OBJECT
 public:
  explicit MetricsTablePanel(QWidget* parent = nullptr);

  static const QStringList& columnNames();  // rmse ... max
  void setRows(const QString& caption, std::vector<MetricsRow> rows);
  void clear(const QString& caption = {});
  const std::vector<MetricsRow>& rows() const { return rows_; }
  QString caption() const;
  QTableWidget* table() const { return table_; }

 private:
  QLabel* caption_;
  QTableWidget* table_;
  std::vector<MetricsRow> rows_;
};

}  // namespace s4d::ui
