#pragma once
// The keyboard cheat sheet (F1): every action with its shortcut, editable in place; a
// shortcut that another action already uses is refused with the reason.

#include <QDialog>

class QTableWidget;
class QLabel;

namespace s4d::app {

class ActionRegistry;

class ShortcutsDialog : public QDialog {
  Q_OBJECT
 public:
  ShortcutsDialog(ActionRegistry* registry, QWidget* parent = nullptr);

 private:
  void fill();
  ActionRegistry* registry_;
  QTableWidget* table_;
  QLabel* status_;
};

}  // namespace s4d::app
