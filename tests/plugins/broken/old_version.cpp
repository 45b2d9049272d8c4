// A studio plugin built against interface version 0: refused before any of its code runs.
#include <QObject>
#include <QtPlugin>

class OldVersionPlugin : public QObject {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID "org.sloper4d.studio.Plugin/0" FILE "broken.json")
};

#include "old_version.moc"
