#include "app/plugins/plugin_manager.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonObject>
#include <QLibrary>
#include <QPluginLoader>
#include <QStandardPaths>
#include <algorithm>
#include <filesystem>

#include "core/base/log.h"
#include "core/base/version.h"
#include "core/project/project_store.h"

namespace s4d::app {

// One per plugin: registrations wait in `pending` until initialize() has returned, so a
// plugin that throws half-way leaves nothing behind.
class PluginManager::Host final : public plugin::PluginHost {
 public:
  Host(PluginManager& manager, QString pluginName)
      : manager_(manager), name_(std::move(pluginName)) {}

  int interfaceVersion() const override { return plugin::kInterfaceVersion; }
  QString applicationVersion() const override { return QStringLiteral(S4D_VERSION_STRING); }
  bool hasGui() const override { return manager_.options_.gui; }
  QString sequenceFolder() const override { return manager_.sequenceFolder_; }

  QString projectValue(const QString& key) const override {
    try {
      const auto& access = manager_.projectAccess_;
      const auto value = access.get ? access.get(kind(), key.toStdString())
                                    : store().get(kind(), key.toStdString());
      return value ? QString::fromStdString(*value) : QString();
    } catch (const plugin::PluginError&) {
      throw;
    } catch (const std::exception& e) {
      throw plugin::PluginError(e.what());
    }
  }
  void setProjectValue(const QString& key, const QString& json) override {
    try {
      const auto& access = manager_.projectAccess_;
      if (access.put)
        access.put(kind(), key.toStdString(), json.toStdString());
      else
        store().put(kind(), key.toStdString(), json.toStdString());
    } catch (const plugin::PluginError&) {
      throw;
    } catch (const std::exception& e) {
      throw plugin::PluginError(e.what());
    }
  }
  void log(plugin::LogLevel level, const QString& message) override {
    const std::string text = "[" + name_.toStdString() + "] " + message.toStdString();
    switch (level) {
      case plugin::LogLevel::Debug:
        log::debug(text);
        break;
      case plugin::LogLevel::Info:
        log::info(text);
        break;
      case plugin::LogLevel::Warning:
        log::warning(text);
        break;
      case plugin::LogLevel::Error:
        log::error(text);
        break;
    }
  }

  void addDetectionImporter(std::unique_ptr<plugin::DetectionImporter> importer) override {
    if (importer) detectionImporters.push_back({name_, std::move(importer)});
  }
  void addMotionImporter(std::unique_ptr<plugin::MotionImporter> importer) override {
    if (importer) motionImporters.push_back({name_, std::move(importer)});
  }
  void addExporter(std::unique_ptr<plugin::Exporter> exporter) override {
    if (exporter) exporters.push_back({name_, std::move(exporter)});
  }
  void addAction(const QString& id, const QString& text, const QString& shortcut,
                 std::function<void()> run) override {
    if (!manager_.options_.gui || !run) return;
    actions.push_back({name_, "plugin." + name_ + "." + id, text, shortcut, std::move(run)});
  }

  std::vector<Registered<plugin::DetectionImporter>> detectionImporters;
  std::vector<Registered<plugin::MotionImporter>> motionImporters;
  std::vector<Registered<plugin::Exporter>> exporters;
  std::vector<PluginAction> actions;

 private:
  std::string kind() const { return "plugin." + name_.toStdString(); }
  ProjectStore& store() const {
    ProjectStore* s = manager_.project();
    if (!s) throw plugin::PluginError("no project is open (open a sequence first)");
    return *s;
  }
  PluginManager& manager_;
  QString name_;
};

namespace {

template <class T>
T* findByName(const std::vector<Registered<T>>& items, const QString& name) {
  for (const auto& r : items)
    if (r.item->name() == name) return r.item.get();
  T* only = nullptr;
  int count = 0;
  for (const auto& r : items) {
    if (r.plugin == name) {
      only = r.item.get();
      ++count;
    }
  }
  return count == 1 ? only : nullptr;
}

template <class T>
void moveInto(std::vector<T>& from, std::vector<T>& to) {
  for (auto& x : from) to.push_back(std::move(x));
  from.clear();
}

}  // namespace

PluginManager::PluginManager(PluginManagerOptions options) : options_(std::move(options)) {}

// Plugin objects stay loaded for the life of the process (QPluginLoader keeps the library);
// the registered items are destroyed here, before the libraries could ever go.
PluginManager::~PluginManager() = default;

QStringList PluginManager::defaultFolders() {
  QStringList folders;
  const QString exeDir =
      QCoreApplication::instance() ? QCoreApplication::applicationDirPath() : QString();
  if (!exeDir.isEmpty()) folders << QDir::cleanPath(exeDir + "/../lib/sloper4d-studio/plugins");
  const QByteArray env = qgetenv("S4D_PLUGIN_PATH");
  if (!env.isEmpty()) {
    for (const QString& f : QString::fromLocal8Bit(env).split(':', Qt::SkipEmptyParts))
      folders << f;
  } else {
    folders << QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation) +
                   "/sloper4d-studio/plugins";
  }
  return folders;
}

void PluginManager::loadAll() {
  if (loadedAll_) return;
  loadedAll_ = true;
  for (const QString& folder : options_.folders) {
    const QDir dir(folder);
    if (!dir.exists()) continue;
    for (const QFileInfo& info : dir.entryInfoList(QDir::Files, QDir::Name)) {
      if (QLibrary::isLibrary(info.fileName())) load(info.absoluteFilePath());
    }
  }
}

PluginRecord& PluginManager::refuse(PluginRecord& record, const QString& problem) {
  record.loaded = false;
  record.problem = problem;
  log::warning("plugin ", record.file.toStdString(), " refused: ", problem.toStdString());
  return record;
}

const PluginRecord& PluginManager::load(const QString& file) {
  records_.push_back({});
  PluginRecord& record = records_.back();
  record.file = QFileInfo(file).absoluteFilePath();

  QPluginLoader loader(record.file);
  // Resolve every symbol at load: a plugin with a missing symbol is refused now instead of
  // crashing the studio when the symbol is first called.
  loader.setLoadHints(QLibrary::ResolveAllSymbolsHint);
  const QJsonObject meta = loader.metaData();
  if (meta.isEmpty()) {
    return refuse(
        record,
        QStringLiteral("not a Qt plugin (no plugin metadata): %1").arg(loader.errorString()));
  }
  const QString iid = meta.value("IID").toString();
  const QString prefix = QString::fromLatin1(plugin::kInterfaceIdPrefix);
  const QJsonObject md = meta.value("MetaData").toObject();
  record.name = md.value("name").toString();
  record.version = md.value("version").toString();
  record.kind = md.value("kind").isArray() ? md.value("kind").toVariant().toStringList().join(", ")
                                           : md.value("kind").toString();
  record.author = md.value("author").toString();
  record.description = md.value("description").toString();
  if (!iid.startsWith(prefix)) {
    return refuse(record,
                  QStringLiteral("not a SLOPER4D Studio plugin: interface id '%1', expected '%2'")
                      .arg(iid, QStringLiteral(S4D_PLUGIN_IID)));
  }
  bool numeric = false;
  const int version = iid.mid(prefix.size()).toInt(&numeric);
  if (!numeric || version != plugin::kInterfaceVersion) {
    return refuse(
        record,
        QStringLiteral("built for plugin interface version %1; this studio provides version %2 "
                       "(rebuild the plugin against this studio's studio_plugin.h)")
            .arg(iid.mid(prefix.size()))
            .arg(plugin::kInterfaceVersion));
  }
  for (const char* key : {"name", "version", "kind", "author"}) {
    const QJsonValue v = md.value(key);
    const bool present = v.isArray() ? !v.toArray().isEmpty() : !v.toString().isEmpty();
    if (!present)
      return refuse(
          record,
          QStringLiteral("metadata has no '%1' (needs name, version, kind, author)").arg(key));
  }
  for (const PluginRecord& other : records_) {
    if (&other != &record && other.loaded && other.name == record.name) {
      return refuse(record, QStringLiteral("a plugin named '%1' is already loaded from %2")
                                .arg(record.name, other.file));
    }
  }
  QObject* root = loader.instance();
  if (!root) return refuse(record, QStringLiteral("cannot load: %1").arg(loader.errorString()));
  auto* studioPlugin = qobject_cast<plugin::StudioPlugin*>(root);
  if (!studioPlugin)
    return refuse(record, QStringLiteral("its root object does not implement StudioPlugin"));

  auto host = std::make_unique<Host>(*this, record.name);
  try {
    studioPlugin->initialize(*host);
  } catch (const std::exception& e) {
    return refuse(record,
                  QStringLiteral("initialize() failed: %1").arg(QString::fromUtf8(e.what())));
  } catch (...) {
    return refuse(record, QStringLiteral("initialize() failed with an unknown exception"));
  }
  moveInto(host->detectionImporters, detectionImporters_);
  moveInto(host->motionImporters, motionImporters_);
  moveInto(host->exporters, exporters_);
  moveInto(host->actions, actions_);
  hosts_.push_back(std::move(host));
  record.loaded = true;
  log::info("plugin ", record.name.toStdString(), " ", record.version.toStdString(),
            " loaded from ", record.file.toStdString());
  return record;
}

plugin::DetectionImporter* PluginManager::findDetectionImporter(const QString& name) const {
  return findByName(detectionImporters_, name);
}
plugin::MotionImporter* PluginManager::findMotionImporter(const QString& name) const {
  return findByName(motionImporters_, name);
}
plugin::Exporter* PluginManager::findExporter(const QString& name) const {
  return findByName(exporters_, name);
}

ProjectStore* PluginManager::project() {
  if (sequenceFolder_.isEmpty()) return nullptr;
  if (!ownProject_ || ownProjectFolder_ != sequenceFolder_) {
    ownProject_.reset();
    try {
      ownProject_ =
          std::make_unique<ProjectStore>(ProjectStore::defaultPath(sequenceFolder_.toStdString()));
      ownProjectFolder_ = sequenceFolder_;
    } catch (const std::exception& e) {
      throw plugin::PluginError(e.what());
    }
  }
  return ownProject_.get();
}

}  // namespace s4d::app
