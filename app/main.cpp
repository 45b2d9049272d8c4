// sloper4d-studio: the desktop studio, or `--headless COMMAND` for batch work.
#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QStandardPaths>
#include <QTimer>
#include <cstring>
#include <iostream>

#include "app/headless.h"
#include "app/window/main_window.h"
#include "core/base/log.h"
#include "core/base/version.h"
#include "widgets/viewport/vtk_gl_widget.h"

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--version") == 0) {
      std::cout << "sloper4d-studio " << S4D_VERSION_STRING << "\n";
      return 0;
    }
    if (std::strcmp(argv[i], "--headless") == 0) {
      if (i != 1) {
        std::cerr << "error: --headless must be the first argument\n";
        return 2;
      }
      return s4d::app::runHeadless(argc, argv);
    }
  }

  s4d::ui::VtkGlWidget::prepareApplication();  // before QApplication
  QApplication app(argc, argv);
  QApplication::setApplicationName("sloper4d-studio");
  QApplication::setOrganizationName("sloper4d-studio");
  QApplication::setApplicationVersion(S4D_VERSION_STRING);

  QCommandLineParser parser;
  parser.setApplicationDescription("SLOPER4D Studio: annotate and review scene-aware 4D human capture.\n"
                                   "Batch mode: sloper4d-studio --headless help");
  parser.addHelpOption();
  parser.addPositionalArgument("sequence", "A SLOPER4D sequence folder, or a project file (.s4dproj) in one.",
                               "[SEQUENCE|PROJECT]");
  QCommandLineOption demo("demo", "Open the built-in demo sequence (generated on first use).");
  QCommandLineOption logLevel("log-level", "debug, info, warning or error (default info).", "level", "info");
  QCommandLineOption logFile("log-file", "Also write the log to this file.", "file");
  QCommandLineOption project("project", "Project file to use (default: <sequence>/<sequence>.s4dproj).", "file");
  parser.addOptions({demo, logLevel, logFile, project});
  if (!parser.parse(QApplication::arguments())) {
    std::cerr << "error: " << parser.errorText().toStdString() << "\n" << parser.helpText().toStdString();
    return 2;
  }
  if (parser.isSet("help")) parser.showHelp(0);
  try {
    s4d::log::setLevel(s4d::log::parseLevel(parser.value(logLevel).toStdString()));
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  const QString logPath = parser.isSet(logFile)
                              ? parser.value(logFile)
                              : QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) + "/studio.log";
  s4d::log::openFile(logPath.toStdString());
  s4d::log::info("SLOPER4D Studio ", S4D_VERSION_STRING, " starting; platform ", QApplication::platformName().toStdString());

  s4d::app::MainWindow window;
  if (parser.isSet(project)) window.setProjectFileOverride(parser.value(project));
  window.show();
  const QStringList positional = parser.positionalArguments();
  if (positional.size() > 1) {
    std::cerr << "error: give at most one sequence folder\n";
    return 2;
  }
  QTimer::singleShot(0, &window, [&] {
    if (parser.isSet(demo)) window.openDemo();
    else if (!positional.isEmpty()) {
      // A project file (double-clicked: the desktop entry passes it) opens its sequence,
      // the folder it lives in, with that project.
      const QFileInfo arg(positional.front());
      if (arg.isFile() && arg.suffix() == "s4dproj") {
        window.setProjectFileOverride(arg.absoluteFilePath());
        window.openSequence(arg.absolutePath());
      } else {
        window.openSequence(positional.front());
      }
    }
  });
  return app.exec();
}
