#pragma once
// The built-in demo: a synthetic capture generated once into the user's cache folder and
// reused afterwards (a marker file says the generation finished).

#include <filesystem>

#include "core/base/job.h"

namespace s4d::app {

// $S4D_DEMO_DIR, else $XDG_CACHE_HOME/sloper4d-studio/demo-v<version>, else ~/.cache/...
std::filesystem::path demoSequenceDir();
bool demoSequenceReady(const std::filesystem::path& dir);
// Generates into a temporary sibling folder and renames it into place, so an interrupted
// generation never leaves a half demo behind.
void generateDemoSequence(const std::filesystem::path& dir, JobContext& job);

}  // namespace s4d::app
