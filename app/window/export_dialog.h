#pragma once
// File > Export...: the output folder and which parts to write (labels, tracks, trajectories,
// overlay video, report). Only collects the choice; ExportController runs the export.

#include <QDialog>
#include <QString>

#include "core/export/export_sequence.h"

class QCheckBox;
class QLineEdit;
class QPushButton;

namespace s4d::app {

class ExportDialog : public QDialog {
  Q_OBJECT
 public:
  explicit ExportDialog(QWidget* parent = nullptr);

  void setFolder(const QString& folder);
  QString folder() const;
  void setParts(const ExportParts& parts);
  ExportParts parts() const;

 private:
  void updateOk();

  QLineEdit* folder_;
  QCheckBox *labels_, *tracks_, *trajectories_, *video_, *report_;
  QPushButton* ok_ = nullptr;
};

}  // namespace s4d::app
