#pragma once
// The sync dock: every jump peak per stream (time on its own clock, source, residual after
// the fit), the detector's suggestions not yet accepted, a line per fitted clock (offset,
// drift, rms, frame drop), and the buttons of the sync actions. Thin: the SyncController
// fills it and handles the requests.

#include <QString>
#include <QWidget>
#include <vector>

class QTreeWidget;
class QPushButton;
class QLabel;

namespace s4d::ui {

struct SyncPanelRow {
  QString id;        // the sync.peak key, or "suggestion/<index>"
  QString stream;    // lidar | rgb | mocap
  double time = 0;   // seconds on the stream's clock
  QString source;    // auto | manual | suggestion
  QString residual;  // "+3.1 ms", "" when not matched
};

class SyncPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SyncPanel(QWidget* parent = nullptr);

  // Keeps the selected id selected when it is still listed.
  void setRows(const std::vector<SyncPanelRow>& rows);
  int rowCount() const;
  const SyncPanelRow& row(int index) const { return rows_.at(static_cast<std::size_t>(index)); }
  QString selectedId() const;
  void selectId(const QString& id);
  // One line per stream clock ("rgb: offset ... drift ... rms ...").
  void setClockSummary(const QString& text);
  QString clockSummary() const;
  void setStatus(const QString& text);
  QString status() const;
  void setBusy(bool busy);  // a detection is running: Cancel enabled, Detect disabled

 signals:
  void detectRequested();
  void cancelRequested();
  void acceptAllRequested();
  void confirmRequested(const QString& id);
  void markRequested();
  void deleteRequested(const QString& id);
  void fitRequested();
  void selectionChanged(const QString& id);

 private:
  void updateButtons();

  QTreeWidget* tree_;
  QPushButton *detect_, *cancel_, *acceptAll_, *confirm_, *mark_, *delete_, *fit_;
  QLabel *clocks_, *status_;
  std::vector<SyncPanelRow> rows_;
  bool busy_ = false;
};

}  // namespace s4d::ui
