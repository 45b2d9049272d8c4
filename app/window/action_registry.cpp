#include "app/window/action_registry.h"

#include <QMenuBar>
#include <QSettings>
#include <QWidget>

namespace s4d::app {

ActionRegistry::ActionRegistry(QWidget* owner) : QObject(owner), owner_(owner) {}

QAction* ActionRegistry::add(const QString& id, const QString& text, const QString& category,
                             const QKeySequence& shortcut) {
  auto* a = new QAction(text, owner_);
  a->setObjectName(id);
  a->setProperty("category", category);
  a->setProperty("defaultShortcut", shortcut);
  a->setShortcut(shortcut);
  a->setShortcutContext(Qt::WindowShortcut);
  owner_->addAction(a);  // shortcuts work even when the action is in no visible menu
  actions_.push_back(a);
  return a;
}

QAction* ActionRegistry::action(const QString& id) const {
  for (QAction* a : actions_)
    if (a->objectName() == id) return a;
  return nullptr;
}

QAction* ActionRegistry::actionForShortcut(const QKeySequence& shortcut) const {
  if (shortcut.isEmpty()) return nullptr;
  for (QAction* a : actions_)
    for (const QKeySequence& k : a->shortcuts())
      if (k == shortcut) return a;
  return nullptr;
}

QString ActionRegistry::menuForMnemonic(const QKeySequence& shortcut) const {
  if (shortcut.isEmpty()) return {};
  // Only the menu bar's own menus: a submenu's mnemonic works only while its menu is open.
  for (const QMenuBar* bar : owner_->findChildren<QMenuBar*>())
    for (const QAction* menu : bar->actions())
      if (QKeySequence::mnemonic(menu->text()) == shortcut)
        return QString(menu->text()).remove('&');
  return {};
}

QKeySequence ActionRegistry::defaultShortcut(const QString& id) const {
  QAction* a = action(id);
  return a ? a->property("defaultShortcut").value<QKeySequence>() : QKeySequence();
}

QString ActionRegistry::setShortcut(const QString& id, const QKeySequence& shortcut) {
  QAction* a = action(id);
  if (!a) return tr("unknown action %1").arg(id);
  if (QAction* other = actionForShortcut(shortcut); other && other != a)
    return tr("%1 is already the shortcut of \"%2\"")
        .arg(shortcut.toString(QKeySequence::NativeText), other->text());
  // Qt calls a key both a menu mnemonic and an action's shortcut "ambiguous" and runs neither.
  if (const QString menu = menuForMnemonic(shortcut); !menu.isEmpty())
    return tr("%1 opens the %2 menu").arg(shortcut.toString(QKeySequence::NativeText), menu);
  a->setShortcut(shortcut);
  QSettings settings;
  settings.setValue("shortcuts/" + id, shortcut.toString(QKeySequence::PortableText));
  return {};
}

void ActionRegistry::loadUserShortcuts() {
  QSettings settings;
  settings.beginGroup("shortcuts");
  for (const QString& id : settings.childKeys()) {
    QAction* a = action(id);
    const QKeySequence key(settings.value(id).toString(), QKeySequence::PortableText);
    if (a && !actionForShortcut(key) && menuForMnemonic(key).isEmpty()) a->setShortcut(key);
  }
  settings.endGroup();
}

QStringList ActionRegistry::dropMenuMnemonicShortcuts() {
  QStringList changed;
  for (QAction* a : actions_) {
    if (menuForMnemonic(a->shortcut()).isEmpty()) continue;
    a->setShortcut({});
    const QKeySequence fallback = defaultShortcut(a->objectName());
    if (!actionForShortcut(fallback) && menuForMnemonic(fallback).isEmpty())
      a->setShortcut(fallback);
    changed << a->objectName();
  }
  return changed;
}

}  // namespace s4d::app
