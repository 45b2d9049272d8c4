#pragma once
// Shows the studio's log messages (from any thread) in a dock.

#include <QPlainTextEdit>

namespace s4d::ui {

class LogPanel : public QPlainTextEdit {
  Q_OBJECT
 public:
  explicit LogPanel(QWidget* parent = nullptr);
  ~LogPanel() override;

 public slots:
  void appendMessage(int level, const QString& message);
};

}  // namespace s4d::ui
