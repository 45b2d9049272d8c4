#pragma once
// File > Export... (Ctrl+E): asks for a folder and the parts, refuses a non-empty folder
// unless the user confirms overwriting, and runs core/export exportSequence on the job
// runner with a progress dialog that can cancel. The open project is read through a
// snapshot (the studio holds its lock). Reports the files written, or an error naming the
// file and the problem.

#include <QObject>
#include <QPointer>
#include <QStringList>
#include <functional>

#include "core/export/export_sequence.h"

class QAction;
class QProgressDialog;

namespace s4d::app {

class MainWindow;

class ExportController : public QObject {
  Q_OBJECT
 public:
  explicit ExportController(MainWindow* window);

  QAction* action() const { return action_; }
  // Shows the dialog (the action's slot).
  void showDialog();
  // Starts the export (what the dialog does on OK): returns the job id, or 0 when refused
  // (no sequence, or a non-empty folder the user did not agree to overwrite).
  int startExport(const QString& folder, const ExportParts& parts, ExportOptions options = {});
  // Asked before writing into a non-empty folder; the default asks with a message box.
  // Tests replace it.
  void setConfirmOverwrite(std::function<bool(const QString& folder)> confirm) {
    confirm_ = std::move(confirm);
  }
  // Result boxes are not shown when false (tests and scripted runs).
  void setShowResults(bool show) { showResults_ = show; }
  const QStringList& lastFiles() const { return lastFiles_; }

 signals:
  void exportFinished(const QStringList& files, const QStringList& notes);
  void exportFailed(const QString& message, bool cancelled);

 private:
  void closeProgress();
  void report(const QString& title, const QString& text, bool error);

  MainWindow* window_;
  QAction* action_;
  QPointer<QProgressDialog> progress_;
  std::function<bool(const QString&)> confirm_;
  QStringList lastFiles_;
  QString lastFolder_;
  bool showResults_ = true;
};

}  // namespace s4d::app
