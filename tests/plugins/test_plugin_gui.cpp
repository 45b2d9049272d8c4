// The example plugins in the real main window (offscreen): File > Import / Export and the
// Plugins menu are filled from them, their actions are in the action registry (so in the
// F1 sheet, with the suggested shortcut), the Plugins dialog lists them, and a project
// value a plugin writes from a worker thread reaches the open project.
#include <QAction>
#include <QApplication>
#include <QMenu>
#include <QMenuBar>
#include <QSignalSpy>
#include <QTest>
#include <QTreeWidget>
#include <fstream>
#include <thread>

#include "app/plugins/plugin_manager.h"
#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/main_window.h"
#include "app/window/plugin_controller.h"
#include "core/project/project_store.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "test_support.h"

using namespace s4d;

namespace {

QMenu* menuTitled(QWidget* parent, const QString& title) {
  for (QMenu* m : parent->findChildren<QMenu*>())
    if (m->title() == title) return m;
  return nullptr;
}

QStringList texts(const QMenu* menu) {
  QStringList out;
  for (QAction* a : menu->actions())
    if (!a->isSeparator()) out << a->text();
  return out;
}

}  // namespace

class PluginGuiTest : public QObject {
  Q_OBJECT
  std::unique_ptr<test::TempDir> dir_;
  QString seq_;

 private slots:
  void initTestCase() {
    dir_ = std::make_unique<test::TempDir>("plugin_gui");
    synth::SynthOptions o = synth::lightSynthOptions(5.0);
    o.lidarBeams = 16;
    o.lidarColumns = 128;
    o.videoWidth = 160;
    o.videoHeight = 90;
    NullJobContext job;
    seq_ = QString::fromStdString(
        synth::generateCapture(o, dir_->path() / "seq", job).sequenceDir.string());
  }

  void menusAndActionsComeFromThePlugins() {
    app::MainWindow w;
    w.show();
    QMenu* importMenu = menuTitled(&w, "&Import");
    QMenu* exportMenu = menuTitled(&w, "&Export");
    QMenu* plugins = menuTitled(&w, "P&lugins");
    QVERIFY(importMenu && exportMenu && plugins);
    QCOMPARE(texts(importMenu), QStringList{"OpenPose JSON detections (folder)..."});
    QCOMPARE(texts(exportMenu), QStringList{"Motion as AMASS .npz..."});
    QCOMPARE(texts(plugins),
             (QStringList{"Installed plugins...", "OpenPose: log the last import"}));
    QAction* action = w.actions()->action("plugin.openpose.lastImport");
    QVERIFY(action);
    QCOMPARE(action->property("category").toString(), QString("Plugins"));
    QCOMPARE(action->shortcut(), QKeySequence("Ctrl+Alt+O"));
    QVERIFY(w.actions()->action("import.openpose"));
    QVERIFY(w.actions()->action("export.amass"));

    auto* controller = w.findChild<app::PluginController*>("pluginController");
    QVERIFY(controller);
    controller->showPluginsDialog();
    auto* list = w.findChild<QTreeWidget*>("pluginList");
    QVERIFY(list);
    QCOMPARE(list->topLevelItemCount(), 2);
    for (int i = 0; i < 2; ++i) QCOMPARE(list->topLevelItem(i)->text(4), QString("loaded"));
    w.close();
  }

  void aWorkerWriteReachesTheOpenProject() {
    app::MainWindow w;
    w.show();
    QSignalSpy opened(&w, &app::MainWindow::sequenceOpened);
    w.openSequence(seq_);
    QVERIFY(opened.wait(60000));
    QVERIFY(w.project());
    auto* controller = w.findChild<app::PluginController*>("pluginController");
    auto* importer = controller->manager().findDetectionImporter("openpose");
    QVERIFY(importer);
    const auto input = dir_->path() / "op";
    std::filesystem::create_directories(input);
    std::ofstream(input / "c_000000000003_keypoints.json") << "{\"people\":[]}";
    std::size_t count = 99;
    std::thread worker(
        [&] { count = importer->importDetections(QString::fromStdString(input.string())).size(); });
    worker.join();
    QCOMPARE(count, std::size_t(0));
    QTRY_VERIFY_WITH_TIMEOUT(w.project()->store().get("plugin.openpose", "last_import").has_value(),
                             5000);
    QVERIFY(w.project()->store().get("plugin.openpose", "last_import")->find("\"files\":1") !=
            std::string::npos);
    // The action reads it back on the GUI thread (and must not throw out of the slot).
    w.actions()->action("plugin.openpose.lastImport")->trigger();
    w.close();
  }
};

QTEST_MAIN(PluginGuiTest)
#include "test_plugin_gui.moc"
