#pragma once
// The fit dock: one row per fitted segment (frames, state, errors, loss, time; queued and
// running fits too), the buttons that act on the fits and the preset picker (built-in
// presets, a preset file, "From file..."). Thin: the FitController fills the rows and the
// presets and handles the requests.

#include <QString>
#include <QStringList>
#include <QWidget>
#include <vector>

class QTreeWidget;
class QPushButton;
class QLabel;
class QComboBox;

namespace s4d::ui {

struct FitPanelRow {
  QString key;             // fit record key ("" for queued / running fits)
  QString frames;          // "120..219"
  QString state;           // pending | accepted | rejected | queued | running | stale ...
  QString metrics;         // "G-MPJPE 31.2 -> 10.1 mm, RMS 12 mm"
  QString time;            // "3.1 s"
  bool acceptable = true;  // false for a failed fit (and queued / running rows)
};

class FitPanel : public QWidget {
  Q_OBJECT
 public:
  explicit FitPanel(QWidget* parent = nullptr);

  // Keeps the selected key selected when it is still listed.
  void setRows(const std::vector<FitPanelRow>& rows);
  int rowCount() const;
  const FitPanelRow& row(int index) const { return rows_.at(static_cast<std::size_t>(index)); }
  QString selectedKey() const;
  void selectKey(const QString& key);
  bool canAccept() const;  // the Accept button's state for the selected row
  void setStatus(const QString& text);
  QString status() const;
  // The picker lists `builtins`, then `current` when it is a file, then "From file...".
  void setPresets(const QStringList& builtins, const QString& current);
  QString currentPreset() const;  // a built-in name or a file path

 signals:
  void fitRequested();
  void acceptRequested(const QString& key);
  void rejectRequested(const QString& key);
  void cancelRequested();
  void selectionChanged(const QString& key);
  void presetChosen(const QString& nameOrFile);
  void presetFileRequested();  // "From file..." picked: the controller asks for the file

 private:
  void updateButtons();

  QTreeWidget* tree_;
  QPushButton *fit_, *accept_, *reject_, *cancel_;
  QLabel* status_;
  QComboBox* preset_;
  std::vector<FitPanelRow> rows_;
};

}  // namespace s4d::ui
