#pragma once
// Every user action of the studio with an id, a category and a default shortcut. Shortcuts
// are configurable (stored in QSettings); a shortcut already in use, or a menu bar menu's
// mnemonic (Alt+letter), is refused.

#include <QAction>
#include <QKeySequence>
#include <QObject>
#include <QString>
#include <QStringList>
#include <vector>

namespace s4d::app {

class ActionRegistry : public QObject {
  Q_OBJECT
 public:
  explicit ActionRegistry(QWidget* owner);

  QAction* add(const QString& id, const QString& text, const QString& category,
               const QKeySequence& shortcut = {});
  QAction* action(const QString& id) const;
  const std::vector<QAction*>& actions() const { return actions_; }

  // Returns an empty string on success, else why it was refused (a conflict).
  QString setShortcut(const QString& id, const QKeySequence& shortcut);
  QKeySequence defaultShortcut(const QString& id) const;
  // The action that already uses this shortcut, if any.
  QAction* actionForShortcut(const QKeySequence& shortcut) const;
  // The menu-bar menu whose mnemonic (Alt+letter) this shortcut is, if any.
  QString menuForMnemonic(const QKeySequence& shortcut) const;
  void loadUserShortcuts();
  // Once every menu exists: a stored shortcut that became a menu's mnemonic (loaded while that
  // menu was not yet built) goes back to its default, or to none if that clashes too. Returns
  // the ids of the actions changed.
  QStringList dropMenuMnemonicShortcuts();

 private:
  QWidget* owner_;
  std::vector<QAction*> actions_;
};

}  // namespace s4d::app
