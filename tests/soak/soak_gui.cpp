// On-demand GUI soak (scripts/soak.sh --gui; never built by default, never run by ctest):
// the real main window under xvfb on a generated sequence, repeating for S4D_SOAK_SECONDS
// rounds of "scrub across the timeline, fit a segment, accept it, undo both, redo, undo,
// export", sampling the process's resident memory after every round.
//
// It fails (exit 1) when
//  - any step fails or times out, or VTK reports an error or a warning;
//  - the resident memory after the warm-up rounds grows beyond the warm-up peak plus the
//    caches' budgets (LiDAR frames, decoded video) plus a fixed slack: memory that grows with
//    repetition instead of staying inside the caches' limits.
// Leaked objects (VTK's included) are left to LeakSanitizer: scripts/soak.sh runs this with
// liblsan preloaded, so an object still allocated at exit fails the run (exit 23).
//
//   soak_gui SEQUENCE_DIR WORK_DIR
#include <QAction>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QTest>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "app/project/project_session.h"
#include "app/window/action_registry.h"
#include "app/window/export_controller.h"
#include "app/window/fit_controller.h"
#include "app/window/main_window.h"
#include "app/window/scene_layers_controller.h"
#include "app/window/sequence_view_controller.h"
#include "core/export/export_sequence.h"
#include "core/sequence/sequence.h"
#include "core/video/video_frame_source.h"
#include "tests/widgets/vtk_error_guard.h"
#include "widgets/timeline/playback_controller.h"

using namespace s4d;
namespace fs = std::filesystem;

namespace {

// VmRSS of this process in MiB (Linux /proc).
double residentMiB() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      double kb = 0;
      in >> kb;
      return kb / 1024.0;
    }
    in.ignore(1 << 12, '\n');
  }
  return 0;
}

double envNumber(const char* name, double fallback) {
  const QByteArray v = qgetenv(name);
  bool ok = false;
  const double d = v.toDouble(&ok);
  return ok ? d : fallback;
}

int fail(const char* what) {
  std::fprintf(stderr, "soak_gui: FAILED: %s\n", what);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  QApplication qapp(argc, argv);
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SEQUENCE_DIR WORK_DIR\n", argv[0]);
    return 2;
  }
  const QString sequence = QString::fromLocal8Bit(argv[1]);
  const fs::path work = fs::path(argv[2]);
  fs::create_directories(work);
  const double seconds = envNumber("S4D_SOAK_SECONDS", 600);
  const int warmupRounds = static_cast<int>(envNumber("S4D_SOAK_WARMUP_ROUNDS", 3));
  const double slackMiB = envNumber("S4D_SOAK_SLACK_MB", 64);
  CountingOutputWindow* vtkErrors = installVtkErrorGuard();

  int status = 0;
  {
    app::MainWindow window;
    window.setProjectFileOverride(QString::fromStdString((work / "soak.s4dproj").string()));
    auto* fitter = window.findChild<app::FitController*>();
    auto* exporter = window.findChild<app::ExportController*>();
    if (!fitter || !exporter) return fail("the main window has no fit or export controller");
    fitter->options().iterations = 8;  // the soak checks repetition, not accuracy
    fitter->options().outerRounds = 2;
    exporter->setShowResults(false);
    exporter->setConfirmOverwrite([](const QString&) { return true; });
    window.resize(1600, 1000);
    window.show();
    {
      QSignalSpy loaded(window.sequenceView()->sceneLayers(),
                        &app::SceneLayersController::dataLoaded);
      window.openSequence(sequence);
      if (!loaded.wait(300000) || !window.project()) return fail("the sequence did not open");
    }
    ui::PlaybackController* playback = window.playback();
    const int frames = playback->frameCount();
    if (frames < 100) return fail("the sequence has fewer than 100 frames");
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> startOf(0, frames - 41);

    std::printf("%6s %9s %9s %9s %9s %10s\n", "round", "scrub_s", "fit_s", "export_s", "rss_mb",
                "bound_mb");
    QElapsedTimer total;
    total.start();
    double warmupPeak = 0;
    // The caches may legitimately fill after the warm-up: their budgets are allowed on top.
    const double cacheMiB = SequenceOpenOptions{}.frameCacheBytes / (1024.0 * 1024.0) +
                            static_cast<double>(VideoFrameSourceOptions{}.cacheMegabytes);
    for (int round = 1; total.elapsed() < seconds * 1000.0 || round <= warmupRounds + 1; ++round) {
      QElapsedTimer t;
      // Scrub: 240 playhead moves across the whole timeline at about 60 Hz.
      t.start();
      for (int i = 0; i < 240; ++i) {
        playback->setCurrentFrame(
            static_cast<int>((static_cast<long long>(i) * 7919 + round * 131) % frames));
        QTest::qWait(16);
      }
      const double scrubS = t.elapsed() / 1000.0;

      // Fit a 40-frame segment, accept it, undo the accept and the fit, redo, undo.
      t.restart();
      const int first = startOf(rng);
      QSignalSpy stored(fitter, &app::FitController::fitStored);
      QSignalSpy fitFailed(fitter, &app::FitController::fitFailed);
      playback->setLoopRange(first, first + 39);
      window.actions()->action("fit.segment")->trigger();
      if (!stored.wait(600000)) {
        status = fail(fitFailed.isEmpty() ? "a fit did not finish"
                                          : qPrintable(fitFailed.front().front().toString()));
        break;
      }
      window.actions()->action("fit.accept")->trigger();
      if (!window.project()->undo() || !window.project()->undo() || !window.project()->redo() ||
          !window.project()->undo()) {
        status = fail("undo/redo of the fit was refused");
        break;
      }
      playback->setLoopRange(1, 0);
      const double fitS = t.elapsed() / 1000.0;

      // Export labels, tracks, trajectories and the report into a fresh folder.
      t.restart();
      const fs::path out = work / "export";
      fs::remove_all(out);
      ExportParts parts;
      parts.video = false;  // the overlay video is exercised by test_eval_export
      QSignalSpy finished(exporter, &app::ExportController::exportFinished);
      QSignalSpy exportFailed(exporter, &app::ExportController::exportFailed);
      if (exporter->startExport(QString::fromStdString(out.string()), parts, ExportOptions{}) <=
              0 ||
          !finished.wait(600000)) {
        status = fail(exportFailed.isEmpty() ? "an export did not finish"
                                             : qPrintable(exportFailed.front().front().toString()));
        break;
      }
      const double exportS = t.elapsed() / 1000.0;

      const double rss = residentMiB();
      if (round <= warmupRounds) warmupPeak = std::max(warmupPeak, rss);
      const double bound = warmupPeak + cacheMiB + slackMiB;
      std::printf("%6d %9.2f %9.2f %9.2f %9.1f %10.1f\n", round, scrubS, fitS, exportS, rss,
                  round <= warmupRounds ? 0.0 : bound);
      std::fflush(stdout);
      if (round > warmupRounds && rss > bound) {
        status = fail("resident memory grew beyond the warm-up peak plus the caches' budgets");
        break;
      }
      if (vtkErrors->errors > 0) {
        status = fail("VTK reported an error or a warning");
        break;
      }
    }
    fitter->cancelAll();
  }
  if (status == 0) std::printf("soak_gui: passed\n");
  return status;
}
