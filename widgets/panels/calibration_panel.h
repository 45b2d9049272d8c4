#pragma once
// The calibration dock: the picked 2D-3D pairs (frame, pixel, point, residual after the
// last solve; outliers in red), the pick-mode toggle and what the next click should be, the
// solve method and its result (RMS, inliers of pairs), the ground plane (normal, tilt, RMS;
// the height editable) and R_WI (yaw, RMS). Thin: the CalibrationController fills it and
// handles the requests.

#include <QString>
#include <QWidget>
#include <vector>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QTreeWidget;

namespace s4d::ui {

struct CalibrationPanelRow {
  QString key;  // calib.correspondence key
  int videoFrame = -1, lidarFrame = -1;
  double u = 0, v = 0;
  double x = 0, y = 0, z = 0;
  QString residual;  // "0.84 px", "" before a solve
  bool outlier = false;
  bool repicking = false;  // the next pick replaces this pair
};

class CalibrationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit CalibrationPanel(QWidget* parent = nullptr);

  // Keeps the selected key selected when it is still listed.
  void setRows(const std::vector<CalibrationPanelRow>& rows);
  int rowCount() const { return static_cast<int>(rows_.size()); }
  const CalibrationPanelRow& row(int index) const {
    return rows_.at(static_cast<std::size_t>(index));
  }
  // The row's colour as drawn (red for outliers), for tests.
  QColor rowColour(int index) const;
  QString selectedKey() const;
  void selectKey(const QString& key);

  void setPickMode(bool on);
  bool pickMode() const { return pickMode_; }
  void setPickHint(const QString& text);  // what the next click should be
  QString pickHint() const;
  int methodIndex() const;  // 0: RANSAC + LM, 1: EPnP + LM
  void setSolveSummary(const QString& text);
  QString solveSummary() const;
  void setGroundSummary(const QString& text, bool hasPlane, double height);
  QString groundSummary() const;
  void setImuSummary(const QString& text);
  QString imuSummary() const;
  void setStatus(const QString& text);
  QString status() const;
  void setBusy(bool busy);  // a ground fit is running

 signals:
  void pickModeToggled(bool on);
  void solveRequested();
  void deleteRequested(const QString& key);
  void repickRequested(const QString& key);
  void groundRequested();
  void groundHeightEdited(double height);
  void imuRequested();
  void selectionChanged(const QString& key);

 private:
  void updateButtons();

  QTreeWidget* tree_;
  QPushButton *pick_, *solve_, *delete_, *repick_, *ground_, *applyHeight_, *imu_;
  QComboBox* method_;
  QDoubleSpinBox* height_;
  QLabel *hint_, *solveSummary_, *groundSummary_, *imuSummary_, *status_;
  std::vector<CalibrationPanelRow> rows_;
  bool pickMode_ = false, busy_ = false, hasPlane_ = false;
};

}  // namespace s4d::ui
