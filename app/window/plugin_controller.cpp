#include "app/window/plugin_controller.h"

#include <QApplication>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QMessageBox>
#include <QStatusBar>
#include <QThread>
#include <filesystem>

#include "app/jobs/job_runner.h"
#include "app/plugins/plugin_manager.h"
#include "app/plugins/plugin_runs.h"
#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/main_window.h"
#include "app/window/plugins_dialog.h"
#include "core/base/log.h"
#include "core/project/project_store.h"
#include "core/sequence/sequence_layout.h"

namespace s4d::app {

PluginController::PluginController(MainWindow* window, Menus menus)
    : QObject(window), window_(window) {
  setObjectName("pluginController");
  manager_ =
      std::make_unique<PluginManager>(PluginManagerOptions{PluginManager::defaultFolders(), true});
  // Plugin code may run on a job worker; the project belongs to the GUI thread. Reads are
  // served on the GUI thread only (actions), writes from a worker are queued to it.
  manager_->setProjectAccess(
      {[this](const std::string& kind, const std::string& key) -> std::optional<std::string> {
         if (QThread::currentThread() != thread()) {
           throw plugin::PluginError(
               "project values can be read in actions only (not while importing or exporting)");
         }
         ProjectSession* project = window_->project();
         if (!project) throw plugin::PluginError("no writable project is open");
         return project->store().get(kind, key);
       },
       [this](const std::string& kind, const std::string& key, const std::string& json) {
         auto put = [this, kind, key, json] {
           ProjectSession* project = window_->project();
           if (!project)
             return log::warning("plugin value ", kind, "/", key, " dropped: no writable project");
           try {
             project->store().put(kind, key, json);
           } catch (const std::exception& e) {
             log::warning("plugin value ", kind, "/", key, " not saved: ", e.what());
           }
         };
         if (QThread::currentThread() == thread()) {
           if (!window_->project()) throw plugin::PluginError("no writable project is open");
           put();
         } else {
           QMetaObject::invokeMethod(this, put, Qt::QueuedConnection);
         }
       }});
  manager_->loadAll();
  connect(window, &MainWindow::sequenceOpened, this, [this](const QString& folder) {
    sequenceFolder_ = folder;
    manager_->setSequenceFolder(folder);
  });
  populate(menus);
}

// The registered items live in the manager; the plugin libraries stay loaded.
PluginController::~PluginController() = default;

void PluginController::populate(Menus menus) {
  ActionRegistry* actions = window_->actions();
  const QString category = tr("Plugins");
  connect(actions->add("plugins.list", tr("Installed plugins..."), category), &QAction::triggered,
          this, &PluginController::showPluginsDialog);
  menus.plugins->addAction(actions->action("plugins.list"));
  if (!manager_->actions().empty()) menus.plugins->addSeparator();
  for (const PluginAction& pa : manager_->actions()) {
    const QKeySequence wanted(pa.shortcut, QKeySequence::PortableText);
    const bool free = !wanted.isEmpty() && !actions->actionForShortcut(wanted);
    if (!free && !wanted.isEmpty()) {
      log::warning("plugin ", pa.plugin.toStdString(), ": shortcut ", pa.shortcut.toStdString(),
                   " of ", pa.id.toStdString(),
                   " is taken; the action has none (set one in the F1 cheat sheet)");
    }
    QAction* a = actions->add(pa.id, pa.text, category, free ? wanted : QKeySequence());
    auto run = pa.run;
    connect(a, &QAction::triggered, this, [run, id = pa.id] {
      try {
        run();
      } catch (const std::exception& e) {
        log::error("plugin action ", id.toStdString(), " failed: ", e.what());
      }
    });
    menus.plugins->addAction(a);
  }

  for (const auto& r : manager_->detectionImporters()) {
    auto* importer = r.item.get();
    QAction* a = actions->add("import." + importer->name(), importer->title(), tr("File"));
    connect(a, &QAction::triggered, this, [this, importer] { importDetections(importer); });
    menus.importMenu->addAction(a);
  }
  for (const auto& r : manager_->motionImporters()) {
    auto* importer = r.item.get();
    QAction* a = actions->add("import.motion." + importer->name(), importer->title(), tr("File"));
    connect(a, &QAction::triggered, this, [this, importer] { importMotion(importer); });
    menus.importMenu->addAction(a);
  }
  for (const auto& r : manager_->exporters()) {
    auto* exporter = r.item.get();
    QAction* a = actions->add("export." + exporter->name(), exporter->title(), tr("File"));
    connect(a, &QAction::triggered, this, [this, exporter] { exportWith(exporter); });
    menus.exportMenu->addAction(a);
  }
  menus.importMenu->setEnabled(!menus.importMenu->actions().isEmpty());
  menus.exportMenu->setEnabled(!menus.exportMenu->actions().isEmpty());
}

void PluginController::showPluginsDialog() {
  auto* d = new PluginsDialog(*manager_, PluginManager::defaultFolders(), window_);
  d->setAttribute(Qt::WA_DeleteOnClose);
  d->open();
}

bool PluginController::needSequence() {
  if (!sequenceFolder_.isEmpty()) return true;
  QMessageBox::information(window_, tr("No sequence"), tr("Open a sequence first."));
  return false;
}

void PluginController::importDetections(plugin::DetectionImporter* importer) {
  if (!needSequence()) return;
  const QString input =
      importer->inputIsFolder()
          ? QFileDialog::getExistingDirectory(window_, importer->title())
          : QFileDialog::getOpenFileName(window_, importer->title(), {}, importer->fileFilter());
  if (input.isEmpty()) return;
  const SequenceLayout layout = discoverSequence(sequenceFolder_.toStdString());
  if (!layout.detectionsCoco.empty() &&
      QMessageBox::question(window_, tr("Replace the detections?"),
                            tr("%1 exists. Replace it with the imported detections?")
                                .arg(QString::fromStdString(layout.detectionsCoco.string()))) !=
          QMessageBox::Yes) {
    return;
  }
  const QString seq = sequenceFolder_;
  auto result = std::make_shared<RunResult>();
  window_->jobs()->submit(
      tr("Import %1").arg(importer->name()),
      [importer, input, seq, result](JobContext&) {
        *result = runDetectionImport(*importer, input, seq, {{}, true});
      },
      [this, result, seq] {
        window_->statusBar()->showMessage(result->summary, 8000);
        log::info("import: ", result->summary.toStdString());
        emit sequenceFilesChanged(seq);
      },
      [this](const QString& message, bool cancelled) {
        if (!cancelled) QMessageBox::warning(window_, tr("Import failed"), message);
      });
}

void PluginController::importMotion(plugin::MotionImporter* importer) {
  if (!needSequence()) return;
  const QString input =
      QFileDialog::getOpenFileName(window_, importer->title(), {}, importer->fileFilter());
  if (input.isEmpty()) return;
  const QString seq = sequenceFolder_;
  auto result = std::make_shared<RunResult>();
  window_->jobs()->submit(
      tr("Import motion %1").arg(importer->name()),
      [importer, input, seq, result](JobContext&) {
        *result = runMotionImport(*importer, input, seq, {{}, true});
      },
      [this, result] {
        window_->statusBar()->showMessage(result->summary, 8000);
        log::info("import: ", result->summary.toStdString());
      },
      [this](const QString& message, bool cancelled) {
        if (!cancelled) QMessageBox::warning(window_, tr("Import failed"), message);
      });
}

void PluginController::exportWith(plugin::Exporter* exporter) {
  if (!needSequence()) return;
  const QString out = QFileDialog::getExistingDirectory(window_, exporter->title());
  if (out.isEmpty()) return;
  const QString seq = sequenceFolder_;
  auto result = std::make_shared<RunResult>();
  window_->jobs()->submit(
      tr("Export %1").arg(exporter->name()),
      [exporter, seq, out, result](JobContext&) { *result = runExport(*exporter, seq, out); },
      [this, result] {
        window_->statusBar()->showMessage(result->summary, 8000);
        log::info("export: ", result->summary.toStdString());
      },
      [this](const QString& message, bool cancelled) {
        if (!cancelled) QMessageBox::warning(window_, tr("Export failed"), message);
      });
}

}  // namespace s4d::app
