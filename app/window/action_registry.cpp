#include "app/window/action_registry.h"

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

QKeySequence ActionRegistry::defaultShortcut(const QString& id) const {
  QAction* a = action(id);
  return a ? a->property("defaultShortcut").value<QKeySequence>() : QKeySequence();
}

QString ActionRegistry::setShortcut(const QString& id, const QKeySequence& shortcut) {
  QAction* a = action(id);
  if (!a) return tr("unknown action %1").arg(id);
  if (QAction* other = actionForShortcut(shortcut); other && other != a)
    return tr("%1 is already the shortcut of \"%2\"").arg(shortcut.toString(QKeySequence::NativeText), other->text());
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
    if (a && !actionForShortcut(key)) a->setShortcut(key);
  }
  settings.endGroup();
}

}  // namespace s4d::app
