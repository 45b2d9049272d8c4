// The plugin tests need a QCoreApplication (QPluginLoader, applicationDirPath).
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <filesystem>

#include "core/base/job.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "plugin_test_env.h"
#include "test_support.h"

namespace s4d::test {

std::unique_ptr<app::PluginManager> loadExamplePlugins() {
  auto manager =
      std::make_unique<app::PluginManager>(app::PluginManagerOptions{{examplePluginDir()}, false});
  manager->loadAll();
  return manager;
}

const std::filesystem::path& generatedSequence() {
  static TempDir dir("plugins_seq");
  static const std::filesystem::path seq = [] {
    NullJobContext job;
    synth::generateCapture(synth::lightSynthOptions(5), dir / "seq001_synth", job);
    return dir / "seq001_synth";
  }();
  return seq;
}

std::filesystem::path copyOfGeneratedSequence(const std::filesystem::path& dir) {
  const auto target = dir / generatedSequence().filename();
  std::filesystem::copy(generatedSequence(), target, std::filesystem::copy_options::recursive);
  return target;
}

}  // namespace s4d::test

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
