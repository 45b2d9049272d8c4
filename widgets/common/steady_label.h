#pragma once
// A label whose text changes often (the status bar's frame and time, once per step). A
// QLabel's size follows its text, so each new text asks its layout to lay out again, and in
// a QMainWindow's status bar that climbs to the window's own layout: every dock is placed
// again and Qt's dock animator makes a QPropertyAnimation for each of them, on every step.
// This label's size is fixed and only ever grows (to fit a longer text), so a new text that
// fits just repaints the label.

#include <QLabel>

namespace s4d::ui {

class SteadyLabel : public QLabel {
  Q_OBJECT
 public:
  explicit SteadyLabel(QWidget* parent = nullptr);
  // Shows `text`; grows the label if the text needs more room, never shrinks it.
  void setSteadyText(const QString& text);
};

}  // namespace s4d::ui
