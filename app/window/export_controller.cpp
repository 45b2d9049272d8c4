#include "app/window/export_controller.h"

#include <QAction>
#include <QDir>
#include <QMenu>
#include <QMessageBox>
#include <QProgressDialog>
#include <QStatusBar>
#include <QTemporaryDir>
#include <cstdlib>
#include <memory>

#include "app/jobs/job_runner.h"
#include "app/project/project_session.h"
#include "app/project/project_snapshot.h"
#include "app/window/action_registry.h"
#include "app/window/export_dialog.h"
#include "app/window/main_window.h"
#include "app/window/sequence_view_controller.h"
#include "core/sequence/sequence.h"

namespace s4d::app {
namespace {

bool folderHasFiles(const QString& folder) {
  const QDir dir(folder);
  return dir.exists() && !dir.isEmpty(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden);
}

}  // namespace

ExportController::ExportController(MainWindow* window) : QObject(window), window_(window) {
  setObjectName("exportController");
  action_ = window->actions()->add("file.export", tr("&Export Sequence..."), tr("File"),
                                   QKeySequence(tr("Ctrl+E")));
  connect(action_, &QAction::triggered, this, &ExportController::showDialog);
  if (auto* menu = window->findChild<QMenu*>("fileMenu")) {
    QAction* quit = window->actions()->action("file.quit");
    menu->insertAction(quit, action_);
    menu->insertSeparator(quit);
  }
  window->actions()->loadUserShortcuts();
  confirm_ = [this](const QString& folder) {
    return QMessageBox::question(window_, tr("Folder is not empty"),
                                 tr("%1 already holds files. Export into it and replace files "
                                    "of the same names?")
                                     .arg(folder)) == QMessageBox::Yes;
  };
}

void ExportController::showDialog() {
  if (!window_->sequenceView()->sequence())
    return report(tr("Nothing to export"), tr("Open a sequence first."), true);
  auto* dialog = new ExportDialog(window_);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  if (!lastFolder_.isEmpty()) dialog->setFolder(lastFolder_);
  connect(dialog, &QDialog::accepted, this,
          [this, dialog] { startExport(dialog->folder(), dialog->parts()); });
  dialog->open();
}

int ExportController::startExport(const QString& folder, const ExportParts& parts,
                                  ExportOptions options) {
  const auto sequence = window_->sequenceView()->sharedSequence();
  if (!sequence) {
    report(tr("Nothing to export"), tr("Open a sequence first."), true);
    return 0;
  }
  if (!options.force && folderHasFiles(folder)) {
    if (!confirm_ || !confirm_(folder)) {
      window_->statusBar()->showMessage(tr("Export cancelled: %1 is not empty").arg(folder), 5000);
      return 0;
    }
    options.force = true;
  }
  lastFolder_ = folder;
  // The worker reads a snapshot of the open project: the studio holds its lock.
  auto scratch = std::make_shared<QTemporaryDir>();
  if (ProjectSession* project = window_->project()) {
    try {
      options.projectFile =
          snapshotProject(project->store(),
                          std::filesystem::path(scratch->path().toStdString()) / "export.s4dproj");
      options.projectOrigin = project->store().file();
    } catch (const std::exception& e) {
      report(tr("Export failed"), QString::fromUtf8(e.what()), true);
      return 0;
    }
  }
  if (options.modelNpz.empty())
    if (const char* env = std::getenv("S4D_SMPL_MODEL")) options.modelNpz = env;
  auto result = std::make_shared<ExportResult>();
  const std::filesystem::path seqDir = sequence->layout().root;
  const std::filesystem::path outDir = folder.toStdString();
  JobRunner* jobs = window_->jobs();
  const int id = jobs->submit(
      tr("Exporting to %1").arg(folder),
      [result, seqDir, outDir, parts, options, scratch](JobContext& job) {
        *result = exportSequence(seqDir, outDir, parts, options, job);
      },
      [this, result] {
        closeProgress();
        QStringList files, notes;
        for (const auto& f : result->files) files << QString::fromStdString(f.string());
        for (const auto& n : result->notes) notes << QString::fromStdString(n);
        lastFiles_ = files;
        QString text = tr("Wrote %1 files:\n%2").arg(files.size()).arg(files.join('\n'));
        if (!notes.isEmpty()) text += tr("\n\nSkipped:\n%1").arg(notes.join('\n'));
        window_->statusBar()->showMessage(tr("Exported %1 files").arg(files.size()), 8000);
        report(tr("Export finished"), text, false);
        emit exportFinished(files, notes);
      },
      [this](const QString& message, bool cancelled) {
        closeProgress();
        if (cancelled)
          window_->statusBar()->showMessage(tr("Export cancelled"), 5000);
        else
          report(tr("Export failed"), message, true);
        emit exportFailed(message, cancelled);
      });
  closeProgress();
  progress_ =
      new QProgressDialog(tr("Exporting to %1 ...").arg(folder), tr("Cancel"), 0, 1000, window_);
  progress_->setObjectName("exportProgress");
  progress_->setAttribute(Qt::WA_DeleteOnClose);
  progress_->setWindowModality(Qt::NonModal);
  progress_->setMinimumDuration(0);
  progress_->setAutoClose(false);
  progress_->setAutoReset(false);
  connect(progress_.data(), &QProgressDialog::canceled, jobs, [jobs, id] { jobs->cancel(id); });
  connect(jobs, &JobRunner::jobProgress, progress_.data(),
          [p = progress_, id](int job, double fraction, const QString& stage) {
            if (job != id || !p) return;
            p->setValue(static_cast<int>(fraction * 1000));
            p->setLabelText(stage);
          });
  progress_->show();
  return id;
}

void ExportController::closeProgress() {
  if (!progress_) return;
  // Closing a progress dialog emits canceled(): the finished job must not be cancelled.
  QObject::disconnect(progress_.data(), &QProgressDialog::canceled, nullptr, nullptr);
  progress_->close();
}

void ExportController::report(const QString& title, const QString& text, bool error) {
  if (error) window_->statusBar()->showMessage(text, 10000);
  if (!showResults_) return;
  // Non-blocking: the GUI keeps running while the box is up.
  auto* box = new QMessageBox(error ? QMessageBox::Warning : QMessageBox::Information, title, text,
                              QMessageBox::Ok, window_);
  box->setObjectName(error ? "exportErrorBox" : "exportResultBox");
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

}  // namespace s4d::app
