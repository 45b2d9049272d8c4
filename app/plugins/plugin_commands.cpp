#include "app/plugins/plugin_commands.h"

#include <nlohmann/json.hpp>
#include <ostream>

#include "app/plugins/plugin_manager.h"
#include "app/plugins/plugin_runs.h"
#include "core/commands/args.h"
#include "core/commands/command.h"

namespace s4d::app {
namespace {

std::unique_ptr<PluginManager> loadPlugins() {
  auto manager =
      std::make_unique<PluginManager>(PluginManagerOptions{PluginManager::defaultFolders(), false});
  manager->loadAll();
  return manager;
}

std::string str(const QString& s) {
  return s.toStdString();
}

int runPlugins(cli::CommandContext& ctx) {
  cli::ArgParser args;
  args.flag("json");
  args.parse(ctx.args, 0, 0);
  const auto manager = loadPlugins();
  auto provided = [&](const QString& plugin) {
    nlohmann::json p = {{"detection_importers", nlohmann::json::array()},
                        {"motion_importers", nlohmann::json::array()},
                        {"exporters", nlohmann::json::array()}};
    for (const auto& r : manager->detectionImporters())
      if (r.plugin == plugin) p["detection_importers"].push_back(str(r.item->name()));
    for (const auto& r : manager->motionImporters())
      if (r.plugin == plugin) p["motion_importers"].push_back(str(r.item->name()));
    for (const auto& r : manager->exporters())
      if (r.plugin == plugin) p["exporters"].push_back(str(r.item->name()));
    return p;
  };
  if (args.has("json")) {
    nlohmann::json folders = nlohmann::json::array(), list = nlohmann::json::array();
    for (const QString& f : PluginManager::defaultFolders()) folders.push_back(str(f));
    for (const PluginRecord& r : manager->records()) {
      nlohmann::json j = {{"file", str(r.file)},       {"name", str(r.name)},
                          {"version", str(r.version)}, {"kind", str(r.kind)},
                          {"author", str(r.author)},   {"description", str(r.description)},
                          {"loaded", r.loaded},        {"problem", str(r.problem)}};
      if (r.loaded) j["provides"] = provided(r.name);
      list.push_back(std::move(j));
    }
    ctx.out << nlohmann::json{{"folders", folders}, {"plugins", list}}.dump(2) << "\n";
    return cli::kExitOk;
  }
  ctx.out << "plugin folders:";
  for (const QString& f : PluginManager::defaultFolders()) ctx.out << " " << str(f);
  ctx.out << "\n";
  if (manager->records().empty()) ctx.out << "no plugins found\n";
  for (const PluginRecord& r : manager->records()) {
    if (r.loaded) {
      const nlohmann::json p = provided(r.name);
      ctx.out << "loaded   " << str(r.name) << " " << str(r.version) << " (" << str(r.kind) << ", "
              << str(r.author) << ")  " << str(r.file) << "\n";
      for (const char* key : {"detection_importers", "motion_importers", "exporters"})
        for (const auto& n : p[key])
          ctx.out << "           " << key << ": " << n.get<std::string>() << "\n";
    } else {
      ctx.out << "refused  " << str(r.file) << ": " << str(r.problem) << "\n";
    }
  }
  return cli::kExitOk;
}

int runImport(cli::CommandContext& ctx) {
  cli::ArgParser args;
  args.option("seq").option("out").flag("force");
  args.parse(ctx.args, 2, 2);
  const QString name = QString::fromStdString(args.positional()[0]);
  const QString input = QString::fromStdString(args.positional()[1]);
  const QString seq = QString::fromStdString(args.require("seq"));
  const auto manager = loadPlugins();
  manager->setSequenceFolder(seq);
  const ImportOptions options{QString::fromStdString(args.get("out")), args.has("force")};
  RunResult result;
  if (auto* importer = manager->findDetectionImporter(name)) {
    result = runDetectionImport(*importer, input, seq, options);
  } else if (auto* motion = manager->findMotionImporter(name)) {
    result = runMotionImport(*motion, input, seq, options);
  } else {
    throw cli::UsageError("no loaded plugin provides an importer named '" + args.positional()[0] +
                          "' (see --headless plugins)");
  }
  ctx.out << str(result.summary) << "\n";
  return cli::kExitOk;
}

int runExportWith(cli::CommandContext& ctx) {
  cli::ArgParser args;
  args.option("out");
  args.parse(ctx.args, 2, 2);
  const QString name = QString::fromStdString(args.positional()[0]);
  const QString seq = QString::fromStdString(args.positional()[1]);
  const QString out = QString::fromStdString(args.require("out"));
  const auto manager = loadPlugins();
  manager->setSequenceFolder(seq);
  auto* exporter = manager->findExporter(name);
  if (!exporter) {
    throw cli::UsageError("no loaded plugin provides an exporter named '" + args.positional()[0] +
                          "' (see --headless plugins)");
  }
  ctx.out << str(runExport(*exporter, seq, out).summary) << "\n";
  return cli::kExitOk;
}

}  // namespace

void registerPluginCommands() {
  if (cli::findCommand("plugins")) return;
  cli::registerCommand({"plugins",
                        "list the loaded plugins (and the refused ones, with the reason)",
                        "plugins [--json]\n  Searches <install>/lib/sloper4d-studio/plugins and "
                        "~/.local/share/sloper4d-studio/plugins\n  (or the folders of "
                        "S4D_PLUGIN_PATH, colon separated).",
                        &runPlugins});
  cli::registerCommand(
      {"import", "run a plugin's importer (detections or motion) into a sequence",
       "import NAME INPUT --seq SEQ [--out FILE] [--force]\n"
       "  NAME: the importer's name or its plugin's. Detections go to the sequence's COCO\n"
       "  detections file (<seq>_detections_coco.json), motion to <seq>/imported/NAME_motion.npz,\n"
       "  unless --out; an existing output is kept unless --force.",
       &runImport});
  cli::registerCommand(
      {"export-with", "run a plugin's exporter on a sequence",
       "export-with NAME SEQ --out DIR\n  NAME: the exporter's name or its plugin's.",
       &runExportWith});
}

}  // namespace s4d::app
