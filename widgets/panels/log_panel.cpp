#include "widgets/panels/log_panel.h"

#include <QMetaObject>
#include <QTime>

#include "core/base/log.h"

namespace s4d::ui {

LogPanel::LogPanel(QWidget* parent) : QPlainTextEdit(parent) {
  setObjectName("logPanel");
  setReadOnly(true);
  setMaximumBlockCount(5000);
  log::setSink(
      [](log::Level level, const std::string& message, void* user) {
        // May be called from a worker: hop to the GUI thread.
        QMetaObject::invokeMethod(static_cast<LogPanel*>(user), "appendMessage", Qt::QueuedConnection,
                                  Q_ARG(int, static_cast<int>(level)),
                                  Q_ARG(QString, QString::fromStdString(message)));
      },
      this);
}

LogPanel::~LogPanel() { log::setSink(nullptr, nullptr); }

void LogPanel::appendMessage(int level, const QString& message) {
  static const char* names[] = {"debug", "info", "warning", "error"};
  const QString tag = level >= 0 && level < 4 ? names[level] : "";
  appendPlainText(QTime::currentTime().toString("HH:mm:ss") + " [" + tag + "] " + message);
}

}  // namespace s4d::ui
