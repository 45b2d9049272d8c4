#pragma once
// Shared by the plugin tests: where the plugins were built, and one generated sequence
// per test binary (a light 5 s capture; generating it takes a few seconds).

#include <filesystem>
#include <memory>

#include "app/plugins/plugin_manager.h"

namespace s4d::test {

inline QString examplePluginDir() {
  return QStringLiteral(S4D_PLUGIN_BUILD_DIR);
}
inline QString brokenPluginDir() {
  return QStringLiteral(S4D_BROKEN_PLUGIN_DIR);
}

// The example plugins, loaded from the build tree.
std::unique_ptr<app::PluginManager> loadExamplePlugins();

// A generated sequence folder; tests copy it when they change it.
const std::filesystem::path& generatedSequence();

// Copies the generated sequence into `dir` / "seq" and returns that folder.
std::filesystem::path copyOfGeneratedSequence(const std::filesystem::path& dir);

}  // namespace s4d::test
