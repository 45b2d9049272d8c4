// The fit controller offscreen on a light generated sequence: two segments queued from the
// loop range and by frames, stored as pending fits (listed with their errors, fitted body
// and RMS curves shown), accepted and undone, marked stale by a calibration change, and a
// cancelled fit that stores nothing; human-point edits reach the fit and mark fits stale;
// presets are picked, refused when bad and remembered.
#include <QAction>
#include <QSettings>
#include <QSignalSpy>
#include <QTest>
#include <cmath>

#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/fit_controller.h"
#include "app/window/main_window.h"
#include "app/window/review_panes_controller.h"
#include "app/window/scene_layers_controller.h"
#include "app/window/sequence_view_controller.h"
#include "core/fit/fit_presets.h"
#include "core/pipeline/fit_records.h"
#include "core/project/annotation_commands.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "test_support.h"
#include "widgets/panels/fit_panel.h"
#include "widgets/panels/plot_panel.h"
#include "widgets/timeline/playback_controller.h"
#include "widgets/timeline/timeline_widget.h"

using namespace s4d;

class FitControllerTest : public QObject {
  Q_OBJECT
  std::unique_ptr<test::TempDir> dir_;
  QString seq_;
  std::unique_ptr<app::MainWindow> w_;
  app::FitController* fit_ = nullptr;

  void openFresh(const char* projectName) {
    w_ = std::make_unique<app::MainWindow>();
    w_->setProjectFileOverride(QString::fromStdString((dir_->path() / projectName).string()));
    fit_ = w_->findChild<app::FitController*>();
    if (!fit_) fit_ = new app::FitController(w_.get());
    fit_->options().iterations = 6;  // short fits: the test checks the plumbing
    fit_->options().outerRounds = 2;
    w_->show();
    QSignalSpy loaded(w_->sequenceView()->sceneLayers(), &app::SceneLayersController::dataLoaded);
    w_->openSequence(seq_);
    QVERIFY(loaded.wait(60000));
    QVERIFY(w_->project());
    QVERIFY(w_->sequenceView()->sceneLayers()->data());
  }

 private slots:
  void initTestCase() {
    dir_ = std::make_unique<test::TempDir>("fitcontroller");
    NullJobContext job;
    seq_ = QString::fromStdString(
        synth::generateCapture(synth::lightSynthOptions(6.0), dir_->path() / "seq", job)
            .sequenceDir.string());
  }
  void cleanup() { w_.reset(); }

  void queuedFitsAreStoredAcceptedAndUndone() {
    openFresh("fit.s4dproj");
    const auto* data = w_->sequenceView()->sceneLayers()->data();
    QCOMPARE(data->imu.rowAt(10), 10);  // generated: one label row per LiDAR frame
    QVERIFY(w_->actions()->action("fit.segment"));
    QCOMPARE(w_->actions()->action("fit.segment")->shortcut(), QKeySequence(tr("Ctrl+F")));
    QSignalSpy stored(fit_, &app::FitController::fitStored);
    w_->playback()->setLoopRange(10, 39);
    w_->actions()->action("fit.segment")->trigger();
    QVERIFY(fit_->fitFrames(60, 84));
    QCOMPARE(fit_->pendingRequests(), 2);
    QVERIFY(fit_->panel()->rowCount() >= 2);  // running + queued rows
    QTRY_COMPARE_WITH_TIMEOUT(stored.count(), 2, 120000);
    QCOMPARE(fit_->pendingRequests(), 0);

    const auto& s = fit_->summaries();
    QCOMPARE(s.size(), std::size_t(2));
    QCOMPARE(s[0].first, 10);
    QCOMPARE(s[0].last, 39);
    QCOMPARE(s[1].first, 60);
    QCOMPARE(s[0].state, std::string("pending"));
    QVERIFY(!fit_->isStale(s[0]));
    QVERIFY(s[0].imuGlobalMpjpe && s[0].fitGlobalMpjpe);
    QVERIFY2(*s[0].fitGlobalMpjpe < *s[0].imuGlobalMpjpe,
             qPrintable(QString("%1 -> %2").arg(*s[0].imuGlobalMpjpe).arg(*s[0].fitGlobalMpjpe)));
    QCOMPARE(fit_->panel()->rowCount(), 2);
    QVERIFY(fit_->panel()->row(0).metrics.contains("G-MPJPE"));
    // The newest fit is previewed: the fitted body and the before/after RMS curves.
    QCOMPARE(fit_->panel()->selectedKey(), QString::fromStdString(s[1].key));
    QVERIFY(w_->sequenceView()->sceneLayers()->hasAcceptedFit());
    const ui::Plot* plot = w_->reviewPanes()->plotPanel()->plot("fit.rms");
    QVERIFY(plot);
    QCOMPARE(plot->curves.size(), std::size_t(2));
    QCOMPARE(plot->curves[1].values.size(), std::size_t(25));

    // Accept the first, undo it (Ctrl+Z goes through the project), undo the stored fit too.
    const QString key = QString::fromStdString(s[0].key);
    fit_->panel()->selectKey(key);
    w_->actions()->action("fit.accept")->trigger();
    QCOMPARE(fit_->summaries()[0].state, std::string("accepted"));
    QCOMPARE(fit_->panel()->row(0).state, QString("accepted"));
    QVERIFY(w_->project()->undo());
    QCOMPARE(fit_->summaries()[0].state, std::string("pending"));
    QVERIFY(w_->project()->undo());
    QCOMPARE(fit_->summaries().size(), std::size_t(1));
    QVERIFY(w_->project()->redo());
    QCOMPARE(fit_->summaries().size(), std::size_t(2));
    QVERIFY(fit_->reject(key));
    QCOMPARE(fit_->summaries()[0].state, std::string("rejected"));

    // A human-point edit makes the fits stale; undoing it makes them fresh again.
    w_->project()->push(std::make_unique<SetFrameItemCommand>(annotation_kinds::kHumanPointEdit, 0,
                                                              20, R"({"invalid": true})"));
    QVERIFY(fit_->isStale(fit_->summaries()[0]));
    QVERIFY(w_->project()->undo());
    QVERIFY(!fit_->isStale(fit_->summaries()[0]));

    // A new calibration makes both fits stale.
    w_->project()->push(std::make_unique<SetAnnotationCommand>(
        annotation_kinds::kExtrinsics, "lidar2cam",
        R"({"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]})"));
    QVERIFY(fit_->isStale(fit_->summaries()[0]));
    QVERIFY(fit_->panel()->row(1).state.contains("stale"));
  }

  void pointEditsReachTheFit() {
    openFresh("edits.s4dproj");
    // Frames 12..15 marked invalid: the fit has no points there (no RMS).
    for (int f = 12; f <= 15; ++f)
      w_->project()->push(std::make_unique<SetFrameItemCommand>(annotation_kinds::kHumanPointEdit,
                                                                0, f, R"({"invalid": true})"));
    QSignalSpy stored(fit_, &app::FitController::fitStored);
    QVERIFY(fit_->fitFrames(10, 29));
    QTRY_COMPARE_WITH_TIMEOUT(stored.count(), 1, 120000);
    const auto& s = fit_->summaries();
    QCOMPARE(s.size(), std::size_t(1));
    QVERIFY(!fit_->isStale(s[0]));
    QCOMPARE(s[0].frameDataRms.size(), std::size_t(20));
    for (int i = 0; i < 20; ++i)
      QCOMPARE(std::isfinite(s[0].frameDataRms[i]), i + 10 < 12 || i + 10 > 15);
  }

  void failedFitIsShownAsFailedAndCannotBeAccepted() {
    openFresh("failed.s4dproj");
    // A fit whose solve failed, as the fit worker stores it.
    pipeline::FitRecord r;
    r.first = 30;
    r.last = 49;
    r.key = pipeline::fitRecordKey("joint", 30, 49);
    r.state = "failed";
    r.failure = "round 1: Residual and Jacobian evaluation failed.";
    r.poses.assign(20, SmplPose{});
    r.trans.assign(20, Eigen::Vector3d::Zero());
    w_->project()->push(pipeline::storeFitRecordCommand(r));
    QTRY_COMPARE(fit_->panel()->rowCount(), 1);
    QCOMPARE(fit_->panel()->row(0).state, QString("failed"));
    QVERIFY(fit_->panel()->row(0).metrics.contains("Jacobian"));
    fit_->panel()->selectKey(QString::fromStdString(r.key));
    QVERIFY(!fit_->panel()->canAccept());
    QVERIFY(!fit_->accept(QString::fromStdString(r.key)));
    QVERIFY(fit_->panel()->status().contains("cannot be accepted"));
    QCOMPARE(fit_->summaries()[0].state, std::string("failed"));
    // The segments lane marks it failed.
    const auto markedFailed = [this] {
      for (const auto& l : w_->timeline()->lanes())
        if (l.id == "segments")
          for (const auto& s : l.spans)
            if (s.label.contains("failed")) return true;
      return false;
    };
    QTRY_VERIFY(markedFailed());
    QVERIFY(w_->project()->undo());
    QTRY_COMPARE(fit_->panel()->rowCount(), 0);
  }

  void presetsArePickedAndRemembered() {
    openFresh("presets.s4dproj");
    QVERIFY(fit_->choosePreset("fast"));
    QCOMPARE(fit_->options().iterations, fit::builtinFitPreset("fast").iterations);
    QCOMPARE(fit_->panel()->currentPreset(), QString("fast"));
    QCOMPARE(QSettings().value("fit/preset").toString(), QString("fast"));
    QVERIFY(!fit_->choosePreset(QString::fromStdString((dir_->path() / "none.json").string())));
    QVERIFY(fit_->panel()->status().contains("none.json"));
    QCOMPARE(fit_->preset(), QString("fast"));
    const auto file = dir_->path() / "mine.json";
    fit::FitOptions mine;
    mine.segmentFrames = 40;
    mine.overlapFrames = 5;
    fit::writeFitPreset(file, mine);
    QVERIFY(fit_->choosePreset(QString::fromStdString(file.string())));
    QCOMPARE(fit_->options().segmentFrames, 40);
    QCOMPARE(fit_->panel()->currentPreset(), QString::fromStdString(file.string()));
    // A new window picks the remembered preset up.
    openFresh("presets2.s4dproj");
    QCOMPARE(fit_->preset(), QString::fromStdString(file.string()));
    QVERIFY(fit_->choosePreset("default"));
  }

  void cancelledFitStoresNothing() {
    openFresh("cancel.s4dproj");
    fit_->options().iterations = 200;
    fit_->options().outerRounds = 5;
    QSignalSpy failed(fit_, &app::FitController::fitFailed);
    QVERIFY(fit_->fitFrames(0, 99));
    QVERIFY(fit_->fitFrames(20, 40));
    fit_->cancelAll();
    QTRY_COMPARE_WITH_TIMEOUT(fit_->pendingRequests(), 0, 60000);
    QCOMPARE(failed.count(), 0);
    QCOMPARE(fit_->summaries().size(), std::size_t(0));
    QVERIFY(!fit_->fitFrames(0, 1));  // fewer than 3 frames: refused with a reason
    QVERIFY(fit_->panel()->status().contains("fewer than 3"));
  }
};

QTEST_MAIN(FitControllerTest)
#include "test_fit_controller.moc"
