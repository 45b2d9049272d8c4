// A Qt plugin for some other application (another interface id).
#include <QObject>
#include <QtPlugin>

class WrongIidPlugin : public QObject {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID "org.example.SomeOtherApp.Plugin/1" FILE "broken.json")
};

#include "wrong_iid.moc"
