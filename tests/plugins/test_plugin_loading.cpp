// Loading: the two example plugins load with their metadata and registrations; broken
// plugins are refused with a reason, without crashing and without leaving anything behind.
#include <gtest/gtest.h>

#include <QFile>
#include <fstream>

#include "plugin_test_env.h"
#include "test_support.h"

namespace s4d::test {
namespace {

const app::PluginRecord* recordNamed(const app::PluginManager& m, const QString& name) {
  for (const auto& r : m.records())
    if (r.name == name) return &r;
  return nullptr;
}

const app::PluginRecord* recordOfFile(const app::PluginManager& m, const QString& fileNamePart) {
  for (const auto& r : m.records())
    if (r.file.contains(fileNamePart)) return &r;
  return nullptr;
}

TEST(PluginLoading, LoadsBothExamplePluginsWithTheirMetadata) {
  const auto m = loadExamplePlugins();
  const auto* openpose = recordNamed(*m, "openpose");
  const auto* amass = recordNamed(*m, "amass");
  ASSERT_TRUE(openpose && amass);
  EXPECT_TRUE(openpose->loaded) << openpose->problem.toStdString();
  EXPECT_TRUE(amass->loaded) << amass->problem.toStdString();
  EXPECT_EQ(openpose->version, "1.0.0");
  EXPECT_EQ(openpose->kind, "detection-importer, action");
  EXPECT_EQ(amass->kind, "exporter");
  EXPECT_FALSE(amass->author.isEmpty());
  ASSERT_NE(m->findDetectionImporter("openpose"), nullptr);
  EXPECT_TRUE(m->findDetectionImporter("openpose")->inputIsFolder());
  ASSERT_NE(m->findExporter("amass"), nullptr);
  EXPECT_EQ(m->findExporter("openpose"), nullptr);
  EXPECT_EQ(m->findDetectionImporter("nothing"), nullptr);
  // Headless: the action of the OpenPose plugin is not collected.
  EXPECT_TRUE(m->actions().empty());
}

TEST(PluginLoading, WithAGuiTheActionsAreCollected) {
  app::PluginManager m({{examplePluginDir()}, true});
  m.loadAll();
  ASSERT_EQ(m.actions().size(), 1u);
  EXPECT_EQ(m.actions()[0].id, "plugin.openpose.lastImport");
  EXPECT_EQ(m.actions()[0].plugin, "openpose");
  EXPECT_EQ(m.actions()[0].shortcut, "Ctrl+Alt+O");
}

TEST(PluginLoading, TheSameNameTwiceIsRefused) {
  app::PluginManager m({{examplePluginDir(), examplePluginDir()}, false});
  m.loadAll();
  int loaded = 0, refusedDuplicates = 0;
  for (const auto& r : m.records()) {
    loaded += r.loaded;
    refusedDuplicates += r.problem.contains("is already loaded from");
  }
  EXPECT_EQ(loaded, 2);
  EXPECT_EQ(refusedDuplicates, 2);
  EXPECT_EQ(m.exporters().size(), 1u);
}

TEST(PluginLoading, BrokenPluginsAreRefusedWithTheReason) {
  TempDir dir("broken_plugins");
  // A file that only looks like a library.
  std::ofstream(dir / "libtruncated.so") << "\x7f"
                                            "ELF garbage";
  app::PluginManager m({{brokenPluginDir(), QString::fromStdString(dir.path().string())}, false});
  m.loadAll();
  struct Case {
    const char* file;
    const char* problem;
  };
  for (const Case& c :
       {Case{"no_metadata", "not a Qt plugin (no plugin metadata)"},
        Case{"wrong_iid",
             "not a SLOPER4D Studio plugin: interface id 'org.example.SomeOtherApp.Plugin/1'"},
        Case{"old_version", "built for plugin interface version 0; this studio provides version 1"},
        Case{"missing_symbol", "s4d_function_that_does_not_exist"},
        Case{"throws", "initialize() failed: the plugin's configuration is missing"},
        Case{"no_name", "metadata has no 'name'"}, Case{"truncated", "not a Qt plugin"}}) {
    const auto* r = recordOfFile(m, c.file);
    ASSERT_NE(r, nullptr) << c.file;
    EXPECT_FALSE(r->loaded) << c.file;
    EXPECT_TRUE(r->problem.contains(c.problem)) << c.file << ": " << r->problem.toStdString();
  }
  EXPECT_EQ(m.records().size(), 7u);
  // The throwing plugin registered an exporter before it threw: it was discarded.
  EXPECT_TRUE(m.exporters().empty());
  EXPECT_TRUE(m.detectionImporters().empty());
}

TEST(PluginLoading, UserFolderComesFromTheEnvironment) {
  const QByteArray saved = qgetenv("S4D_PLUGIN_PATH");
  qputenv("S4D_PLUGIN_PATH", "/tmp/a:/tmp/b");
  const QStringList folders = app::PluginManager::defaultFolders();
  qunsetenv("S4D_PLUGIN_PATH");
  ASSERT_EQ(folders.size(), 3);
  EXPECT_TRUE(folders[0].endsWith("/lib/sloper4d-studio/plugins"));
  EXPECT_EQ(folders[1], "/tmp/a");
  EXPECT_EQ(folders[2], "/tmp/b");
  const QStringList byDefault = app::PluginManager::defaultFolders();
  ASSERT_EQ(byDefault.size(), 2);
  EXPECT_TRUE(byDefault[1].endsWith("/sloper4d-studio/plugins"));
  EXPECT_TRUE(byDefault[1].contains("/share/")) << byDefault[1].toStdString();
  if (!saved.isEmpty()) qputenv("S4D_PLUGIN_PATH", saved);
}

}  // namespace
}  // namespace s4d::test
